#pragma once
//! \file kinect_model.hpp
//! Kinect (structured-light, PrimeSense) depth camera model, applied to a rendering made
//! through the colour camera, so that depth comes out registered to colour (one 640 × 480
//! pixel grid, as the Kinect frames in ../shared/data/kinect-frames and the mOSD clouds).
//!
//! What it reproduces (docs/sim.md compares each with the real frames):
//!  - Depth from disparity: the IR camera and the projector are `baseline_m` apart; a surface
//!    at depth z has disparity d = f·b / z [px]; the device measures d with Gaussian noise
//!    σ_d and reports it in steps of `disparity_step_px` (1/8 px), so z = f·b / d̂ and the depth
//!    error grows with the square of the distance: σ_z ≈ z² / (f·b) · σ_d, and the step between
//!    representable depths is z² / (f·b) · 1/8 px (Khoshelham & Elberink 2012, Eq. 8-9).
//!  - Missing returns where the pattern cannot be seen: points the projector does not light
//!    (the shadow beside the near side of every depth edge), points hidden from the IR camera
//!    (its occlusion on the other side, since depth is re-projected to the colour camera),
//!    surfaces darker than `min_ir_reflectance` in the infrared, specular surfaces away from
//!    normal incidence, surfaces less opaque than `min_opacity`, grazing angles beyond
//!    `max_incidence_deg`, depths outside [min_range_m, max_range_m], a share of the pixels
//!    at depth edges (the correlation window straddles two surfaces), and the border band
//!    that registration to the colour camera leaves empty.
//!  - Output quantised to the 16-bit millimetre depth of the recorded frames.

#include <cstdint>
#include <opencv2/core.hpp>

#include "mop/core/camera.hpp"
#include "mop/sim/renderer.hpp"

namespace mop::sim {

struct KinectOptions {
  Intrinsics intrinsics;      //!< the colour (registered) camera: 640 × 480, fx = fy = 525 px
  double baseline_m = 0.075;  //!< IR camera – projector distance [m]
  double disparity_step_px = 0.125;  //!< reported disparity resolution (1/8 px) [px]
  //! σ of the disparity before quantisation [px]; chosen so that the residual of the floor
  //! plane at 1.2-1.8 m matches the real frames (docs/sim.md).
  double disparity_noise_px = 0.045;
  //! Projector and IR camera positions along the colour camera's x axis [m], which decide the
  //! side and width of the projector's shadow (f·|x_p|·(1/z_near − 1/z_far) px beside a near
  //! surface) and of the IR camera's occlusion (0 = none). The device's geometry is x_p = −5 cm,
  //! x_ir = +2.5 cm; the registered real frames show holes on the right of near surfaces only,
  //! 0.31-0.39 of the 5 cm width, so the defaults are the effective values fitted to them
  //! (docs/sim.md, "Kinect model").
  double projector_x_m = -0.03;
  double ir_camera_x_m = 0.0;
  double min_range_m = 0.5;          //!< nearer surfaces give no depth [m]
  double max_range_m = 5.0;          //!< farther surfaces give no depth [m]
  double min_ir_reflectance = 0.06;  //!< darker surfaces (infrared) return nothing
  double min_opacity = 0.9;          //!< less opaque surfaces return nothing
  double max_incidence_deg = 80.0;   //!< more grazing views return nothing [deg]
  double specular_lobe_deg =
      15.0;  //!< specular surfaces return only within this of normal incidence [deg]
  double min_specularity = 0.5;  //!< tof_specularity from which a surface counts as specular
  //! Probability that a pixel next to a depth edge (a jump > edge_jump_m to a 4-neighbour) is
  //! missing.
  double edge_dropout = 0.3;
  double edge_jump_m = 0.03;  //!< depth difference that makes an edge [m]
  //! Border rows/columns left empty by registration to the colour camera (real frames: 15 rows
  //! at the top, 6 at the bottom, 31 columns on the right) [px].
  int border_top = 15, border_bottom = 6, border_left = 0, border_right = 31;
  double depth_unit_m = 0.001;  //!< output quantum (16-bit millimetres) [m]; 0 = none
  double color_noise = 2.0;     //!< σ of the colour noise [counts]
  //! Throws InvalidArgument naming the field and value.
  void validate() const;
};

struct KinectImage {
  cv::Mat color;        //!< CV_8UC3 BGR, registered with depth
  cv::Mat depth;        //!< CV_32FC1 z [m], 0 = missing
  cv::Mat object_id;    //!< CV_32SC1 rendered ids (ground truth, also where depth is missing)
  cv::Mat ideal_depth;  //!< CV_32FC1 the rendered, noise-free depth [m] (0 = no surface)
};

//! Kinect sensor: renders a scene through the colour camera and simulates the depth sensor.
class KinectSensor {
 public:
  explicit KinectSensor(const KinectOptions& options = {});
  const KinectOptions& options() const { return options_; }
  //! The colour camera at pose T_camera_in_world.
  PinholeCamera camera(
      const Eigen::Isometry3d& T_camera_in_world = Eigen::Isometry3d::Identity()) const;
  //! Renders colour, depth, ids and surface attributes and simulates the sensor (seeded).
  KinectImage render(Renderer& renderer, const Scene& scene,
                     const Eigen::Isometry3d& T_camera_in_world, std::uint64_t seed) const;
  //! Simulates the sensor on a rendering with depth and surface outputs at the camera's size.
  KinectImage simulate(const RenderResult& rendered, std::uint64_t seed) const;

 private:
  KinectOptions options_;
};

//! The disparity a Kinect reports for a surface at depth z (noise-free, quantised) [px].
double kinectDisparity(double z_m, const KinectOptions& options);
//! The depth of a reported disparity [m].
double kinectDepthFromDisparity(double disparity_px, const KinectOptions& options);

//! Pixels of an (ideal) depth image that a point source at x = offset_m along the camera's x
//! axis (a projector, or a second camera) cannot see: scanning each row, a pixel is hidden when
//! a pixel on the source's side maps to the same or an earlier column of the source's view
//! (column u − f·offset / z, rectified geometry). CV_8UC1, 255 = hidden. Pixels without depth
//! are never hidden.
cv::Mat occludedFrom(const cv::Mat& depth, double fx, double offset_m);

}  // namespace mop::sim
