#pragma once
//! \file rgbd_frame.hpp
//! An RGB-D frame: colour image, metric depth registered to the colour pixels, optional
//! object mask, and the camera that took it.

#include <opencv2/core.hpp>
#include <string>

#include "mop/core/camera.hpp"

namespace mop {

//! Depth values that are not finite or not positive mean "no measurement".
inline bool isValidDepth(float z) { return z > 0.0f && z < 1e30f; }

struct RgbdFrame {
  cv::Mat color;         //!< CV_8UC3, BGR (OpenCV order)
  cv::Mat depth;         //!< CV_32FC1, metric z-depth [m] per colour pixel; 0 or NaN = missing
  cv::Mat mask;          //!< CV_8UC1, 255 = object, 0 = background; empty = no mask
  PinholeCamera camera;  //!< intrinsics of colour and depth (registered), pose in world

  int width() const { return color.cols; }
  int height() const { return color.rows; }
  //! Number of pixels with valid depth (inside the mask when there is one).
  std::size_t validDepthCount() const;
  //! Throws DataError when types or sizes are inconsistent; `what` prefixes the message
  //! (e.g. the file it came from).
  void validate(const std::string& what = "RGB-D frame") const;
};

}  // namespace mop
