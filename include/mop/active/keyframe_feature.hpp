#pragma once
//! \file keyframe_feature.hpp
//! The low-dimensional representation that decides keyframes (sec. 3.2.1): "converting the
//! images to CIE L*a*b* colour space and selecting high energy frequencies of the
//! Fourier-transformed colour planes". The segmented object is cropped to its mask's bounding
//! box, resampled to size × size, each of L*, a*, b* is Fourier-transformed, and the amplitudes
//! of the window × window lowest frequencies (centred on DC) of the three planes are
//! concatenated and normalised to unit length. The recognition feature stays the a*b*
//! histogram (sec. 3.2).

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace mop::active {

struct FourierKeyframeOptions {
  int size = 32;   //!< side of the resampled object crop [px]
  int window = 5;  //!< odd: frequencies −w/2 … w/2 per axis are kept (5 × 5 × 3 = 75 values)
  void validate() const;
};

//! The keyframe feature of the masked object pixels of a BGR image (CV_8UC3; mask CV_8UC1,
//! non-zero = object). All zero when the mask is empty. Pixels outside the mask are set to the
//! object's mean colour, so the crop's outline does not dominate the spectrum.
Eigen::VectorXf fourierKeyframeFeature(const cv::Mat& bgr, const cv::Mat& mask,
                                       const FourierKeyframeOptions& options = {});

}  // namespace mop::active
