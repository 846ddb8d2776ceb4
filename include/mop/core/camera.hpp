#pragma once
//! \file camera.hpp
//! Pinhole camera model: intrinsics, Brown–Conrady distortion (OpenCV's k1 k2 p1 p2 k3
//! convention) and extrinsics. Camera frame: x right, y down, z forward (optical axis).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

namespace mop {

//! Intrinsic parameters of a pinhole camera [pixels].
struct Intrinsics {
  double fx = 525.0;  //!< focal length along x [px]
  double fy = 525.0;  //!< focal length along y [px]
  double cx = 319.5;  //!< principal point x [px]
  double cy = 239.5;  //!< principal point y [px]
  int width = 640;    //!< image width [px]
  int height = 480;   //!< image height [px]

  //! Throws InvalidArgument naming the field when a value is impossible.
  void validate() const;
  //! The 3×3 matrix M of Eq. (2).
  Eigen::Matrix3d matrix() const;
  //! Intrinsics of the same camera with the image resized by `factor` (pixel-centre convention).
  Intrinsics scaled(double factor) const;
  bool operator==(const Intrinsics& o) const;
};

//! Lens distortion, OpenCV convention. All zero = ideal pinhole.
struct Distortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  bool isZero() const { return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0; }
  //! Applies distortion to normalized image coordinates (x/z, y/z).
  Eigen::Vector2d distort(const Eigen::Vector2d& xn) const;
  //! Inverts distort() by fixed-point iteration (converges for the moderate distortion of real
  //! lenses; |error| < 1e-10 in normalized units after at most 20 iterations).
  Eigen::Vector2d undistort(const Eigen::Vector2d& xd) const;
};

//! A calibrated camera. `T_camera_in_world` maps camera coordinates into the world frame.
class PinholeCamera {
 public:
  PinholeCamera() = default;
  PinholeCamera(const Intrinsics& intrinsics, const Distortion& distortion = {},
                const Eigen::Isometry3d& T_camera_in_world = Eigen::Isometry3d::Identity());

  const Intrinsics& intrinsics() const { return intrinsics_; }
  const Distortion& distortion() const { return distortion_; }
  const Eigen::Isometry3d& T_camera_in_world() const { return T_camera_in_world_; }
  void setPose(const Eigen::Isometry3d& T_camera_in_world) {
    T_camera_in_world_ = T_camera_in_world;
  }
  int width() const { return intrinsics_.width; }
  int height() const { return intrinsics_.height; }

  //! Projects a point given in the camera frame [m] to pixel coordinates (with distortion).
  //! Returns nullopt for points at or behind the camera (z <= 0).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_in_camera) const;
  //! Same for a world point.
  std::optional<Eigen::Vector2d> projectWorld(const Eigen::Vector3d& p_in_world) const;
  //! True when the pixel lies inside the image ([-0.5, w-0.5) × [-0.5, h-0.5)).
  bool inImage(const Eigen::Vector2d& pixel) const;
  //! Back-projects a pixel with metric depth z [m] (distance along the optical axis) to a 3D
  //! point in the camera frame, undoing distortion.
  Eigen::Vector3d backProject(const Eigen::Vector2d& pixel, double depth) const;
  //! Unit ray direction in the camera frame through a pixel.
  Eigen::Vector3d ray(const Eigen::Vector2d& pixel) const;

 private:
  Intrinsics intrinsics_;
  Distortion distortion_;
  Eigen::Isometry3d T_camera_in_world_ = Eigen::Isometry3d::Identity();
};

}  // namespace mop
