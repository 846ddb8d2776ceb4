#pragma once
//! \file geometry.hpp
//! The geometric vocabulary every module shares: π, degree/radian conversion, and the camera
//! pose that looks from one point at another. APIs name their units (`…_deg`, `…_rad`, or say
//! "[rad]" in the comment); these are the only conversions.

#include <Eigen/Geometry>

namespace mop {

inline constexpr double kPi = 3.14159265358979323846;
//! Degrees → radians as a factor (x · kRadPerDeg); deg2rad(x) = x · π / 180 rounds differently
//! in the last bit, and both are kept so that results stay what they were.
inline constexpr double kRadPerDeg = kPi / 180.0;
inline constexpr double kDegPerRad = 180.0 / kPi;

constexpr double deg2rad(double d) { return d * kPi / 180.0; }
constexpr double rad2deg(double r) { return r * 180.0 / kPi; }

//! The pose (camera → world) of a camera at `eye` looking at `target`, with the image's up
//! direction towards `up` (camera axes: x right, y down, z forward). When the view is parallel to
//! `up` (looking straight down or up) x is any unit vector orthogonal to the view.
Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

}  // namespace mop
