#pragma once
//! \file tof_to_color.hpp
//! Time-of-flight → colour registration of sec. 2.3.1 (after [Fischer 10]): the ToF depth image
//! is first upsampled by a factor of 3 with bilinear interpolation (204×204 → 612×612); each
//! upsampled pixel is mapped to 3D in the ToF camera, moved into the colour camera with the
//! extrinsic calibration (Eq. 1: x_col = R x_tof + T), projected with the colour intrinsics and
//! lens distortion (Eq. 2: u_col = M x_col / z_col) and given the colour found there (bilinear
//! sampling of the native-resolution colour image). Pixels without valid depth, or whose point
//! lies behind the colour camera or outside its image, are marked invalid.
//!
//! The result is organized on the upsampled ToF pixel grid. Its fields match
//! mop::features::ObjectView (color, points, camera; `valid` is the object mask before
//! segmentation), so a caller builds the descriptor input as
//! `ObjectView{fused.color, fused.valid, fused.points, fused.camera}`.

#include <opencv2/core.hpp>
#include <vector>

#include "mop/core/camera.hpp"
#include "mop/io/calibration.hpp"

namespace mop::fusion {

struct TofToColorOptions {
  //! Bilinear upsampling factor of the ToF depth before fusion (sec. 2.3.1: 3). 1 = none.
  int upsample_factor = 3;
  //! True when the ToF image holds the distance along each pixel's ray (what a PMD camera
  //! measures) rather than z-depth along the optical axis [m].
  bool radial_depth = false;
  //! Depth outside [min_depth_m, max_depth_m] counts as missing [m].
  double min_depth_m = 0.05;
  double max_depth_m = 20.0;
  void validate() const;
};

//! One fused view on the upsampled ToF grid (612×612 for the dissertation's 204×204 PMD camera).
struct FusedView {
  cv::Mat color;         //!< CV_8UC3 BGR sampled from the colour image; black where invalid
  cv::Mat points;        //!< CV_32FC3 x y z [m] in the colour camera frame; NaN where invalid
  cv::Mat valid;         //!< CV_8UC1 255 = valid depth that projects into the colour image
  cv::Mat color_coords;  //!< CV_32FC2 u_col (x, y) [px] in the colour image; NaN where invalid
  //! The upsampled ToF camera; its pose T_camera_in_world is T_tof_in_color, i.e. "world" is
  //! the colour camera frame in which `points` are expressed.
  PinholeCamera camera;
  std::size_t validCount() const;
};

//! Registers ToF depth to a colour image. Construction precomputes the back-projection rays of
//! the upsampled ToF grid (undistorted once), so one object serves every view of a rig.
class TofToColorRegistration {
 public:
  explicit TofToColorRegistration(const io::TofColorCalibration& calibration,
                                  TofToColorOptions options = {});

  //! `tof_depth`: CV_32FC1 metres at the ToF camera's native resolution (0 or NaN = missing);
  //! `color`: CV_8UC3 at the colour camera's resolution. DataError when sizes or types do not
  //! match the calibration, when the depth has no valid pixel, or when no valid pixel projects
  //! into the colour image (a calibration that does not fit the images).
  FusedView fuse(const cv::Mat& color, const cv::Mat& tof_depth) const;

  //! Step 1 alone: bilinear upsampling by the configured factor with OpenCV's pixel-centre
  //! convention; a pixel is missing when any input pixel with nonzero weight is missing.
  cv::Mat upsampleDepth(const cv::Mat& tof_depth) const;

  const PinholeCamera& upsampledTofCamera() const { return tof_up_; }
  const io::TofColorCalibration& calibration() const { return calibration_; }
  const TofToColorOptions& options() const { return options_; }

 private:
  io::TofColorCalibration calibration_;
  TofToColorOptions options_;
  PinholeCamera tof_up_;
  std::vector<float> rays_;  //!< per upsampled pixel: undistorted normalized (x/z, y/z)
};

}  // namespace mop::fusion
