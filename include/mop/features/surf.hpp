#pragma once
//! \file surf.hpp
//! SURF, Speeded-Up Robust Features (Bay et al., CVIU 110(3), 2008), sec. 2.4.1.1, written here
//! because Debian's OpenCV has no xfeatures2d.
//!
//! Detector ("fast-Hessian"): on the integral image of the grey image, the Hessian is
//! approximated with box filters D_xx, D_yy, D_xy of size L = 3·(2^(o+1)·(i+1) + 1) for octave
//! o and interval i (9, 15, 21, 27; 15, 27, 39, 51; ...), normalised by L², and
//! det = D_xx·D_yy − (0.9·D_xy)² (Bay eq. 3 / 4). Responses are sampled every
//! initial_step·2^o pixels; local maxima over 3×3×3 neighbours in (x, y, interval) above the
//! threshold are refined by fitting a 3D quadratic (offset = −H⁻¹∇, kept when all |offsets| ≤
//! 0.5). Scale s = 1.2·L/9 [px].
//! Orientation: Haar wavelet responses (side 4s) at the sample points of radius 6s (step s),
//! Gaussian-weighted (σ = 2s); the direction of the largest sum vector over a sliding 60°
//! window. Upright SURF (U-SURF) skips it.
//! Descriptor: a 20s square aligned with the orientation, 4×4 sub-regions of 5×5 samples
//! (spacing s), Haar responses of side 2s rotated into the keypoint frame, Gaussian-weighted
//! (σ = 3.3s), per sub-region (Σdx, Σdy, Σ|dx|, Σ|dy|) → 64 values normalised to unit length.
//!
//! On an ObjectView, SURF runs on the grey object (pixels outside the mask set to 0) cropped to
//! the mask's bounding box plus a margin, so the background never contributes.

#include <vector>

#include "mop/core/json.hpp"
#include "mop/features/descriptor.hpp"

namespace mop::features {

struct SurfOptions {
  //! Minimum det(H) of a keypoint, for intensities scaled to [0, 1] (the value used by the
  //! original SURF implementation's examples, 0.0004 ≈ OpenCV's hessianThreshold 26 on 0..255).
  double hessian_threshold = 0.0004;
  int octaves = 4;        //!< octaves of filter sizes (Bay: 4 is enough for images of this size)
  int initial_step = 1;   //!< sampling step of octave 0 [px]; doubles every octave
  bool upright = false;   //!< U-SURF: no orientation (faster, not rotation invariant)
  int max_keypoints = 0;  //!< keep only the strongest n keypoints (0 = all)
  int margin = 8;         //!< object crop margin around the mask's bounding box [px]
  void validate() const;
  Json toJson() const;
  static SurfOptions fromJson(const Json& j, const std::string& where = "surf");
};

struct SurfKeypoint {
  float x = 0, y = 0;     //!< position [px] in the image given to detect()
  float scale = 0;        //!< s = 1.2·L/9 [px]
  float response = 0;     //!< det(H) (intensities in [0, 1])
  float orientation = 0;  //!< dominant orientation [rad], 0 when upright
  int laplacian = 0;      //!< sign of the trace of H (+1 dark blob, −1 bright blob)
};

class Surf : public LocalDescriptor {
 public:
  explicit Surf(SurfOptions options = {});
  std::string name() const override { return "surf"; }
  Modality modality() const override { return Modality::k2D; }
  int localDim() const override { return 64; }
  //! SURF descriptors of the masked object (n × 64 CV_32F; n = 0 when nothing is detected).
  cv::Mat computeLocal(const ObjectView& view) const override;

  //! Detector on a CV_8UC1 image (also the benchmark entry point).
  std::vector<SurfKeypoint> detect(const cv::Mat& gray) const;
  //! Orientation (unless upright) and descriptors for the keypoints on the same image: n × 64.
  //! Keypoints whose orientation is set here are updated in place.
  cv::Mat describe(const cv::Mat& gray, std::vector<SurfKeypoint>& keypoints) const;
  //! detect + describe on a CV_8UC1 image.
  cv::Mat detectAndDescribe(const cv::Mat& gray,
                            std::vector<SurfKeypoint>* keypoints = nullptr) const;
  const SurfOptions& options() const { return options_; }

 private:
  SurfOptions options_;
};

}  // namespace mop::features
