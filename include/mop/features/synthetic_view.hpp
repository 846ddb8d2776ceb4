#pragma once
//! \file synthetic_view.hpp
//! Ray-cast views of analytic shapes (sphere, capped cylinder, box, quadric height field) with a
//! procedural texture: exact geometry for the descriptor tests and a realistic, reproducible
//! input for the feature benchmark (a 612 × 612 fused view like the dissertation's, sec. 2.3.1).

#include <Eigen/Geometry>
#include <cstdint>

#include "mop/core/camera.hpp"
#include "mop/features/descriptor.hpp"

namespace mop::features {

enum class SyntheticShape {
  kSphere,      //!< radius size.x()
  kCylinder,    //!< radius size.x(), height size.y(), axis = object y, with caps
  kBox,         //!< edge lengths size.x() × size.y() × size.z(), centred
  kHeightField  //!< z = ½ curv_x x² + ½ curv_y y² + slope_x x + slope_y y, |x| <= size.x(),
                //!< |y| <= size.y() (object frame)
};

struct SyntheticViewOptions {
  SyntheticShape shape = SyntheticShape::kCylinder;
  Eigen::Vector3d size{0.05, 0.20, 0.05};  //!< see SyntheticShape [m]
  double curv_x = 0, curv_y = 0;           //!< height-field curvatures [1/m]
  double slope_x = 0, slope_y = 0;         //!< height-field slopes
  //! Pose of the shape in the camera frame (default: 0.6 m in front of the camera).
  Eigen::Isometry3d T_object_in_camera = Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.6));
  //! See the far side: the camera is inside a sphere or cylinder and looks at its inner wall.
  bool inside = false;
  //! 612 × 612 pixels, focal length 840 px (≈ 40° field of view, the fused view of sec. 2.3.1).
  Intrinsics intrinsics{840.0, 840.0, 305.5, 305.5, 612, 612};
  double depth_noise = 0.0;    //!< std of Gaussian noise added along each ray [m]
  double texture_cell = 0.02;  //!< size of the texture's random-colour cells [m]
  std::uint64_t seed = 0;      //!< texture colours, noise, and ObjectView::seed
  void validate() const;       //!< throws InvalidArgument naming the field
};

//! Colour (shaded texture; grey background), mask (255 where a ray hits) and organized points
//! (camera frame [m], NaN where no hit).
ObjectView renderSyntheticView(const SyntheticViewOptions& options);

//! The benchmark's household object: a textured can-like cylinder (radius 5 cm, height 20 cm)
//! 0.55 m in front of the camera, axis tilted 20° towards it, 1 mm depth noise.
SyntheticViewOptions householdObjectViewOptions(std::uint64_t seed = 1);

//! `s` placed `distance_m` in front of the camera (translation only) and seen on the turntable
//! ToF's grid with its noise: 204 × 204 px, f = 280 px, σ = 1 % of the distance
//! (sim::TofOptions::relative_noise). For tests of descriptor options under ToF noise.
SyntheticViewOptions onTofGrid(SyntheticViewOptions s, double distance_m, std::uint64_t seed);

}  // namespace mop::features
