#pragma once
// Helpers for the simulator tests: analytic ray casting against a box.

#include <Eigen/Geometry>
#include <limits>
#include <optional>

#include "mop/core/camera.hpp"

namespace mop::test {

//! Distance t along the ray o + t d to an axis-aligned box centred on the origin with full edge
//! lengths `size` (slab method), or nullopt.
inline std::optional<double> rayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                    const Eigen::Vector3d& size) {
  double t0 = -std::numeric_limits<double>::infinity(),
         t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double h = size[a] / 2;
    if (std::abs(d[a]) < 1e-15) {
      if (o[a] < -h || o[a] > h) return std::nullopt;
      continue;
    }
    double ta = (-h - o[a]) / d[a], tb = (h - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1 || t1 <= 0) return std::nullopt;
  return t0 > 0 ? t0 : t1;
}

//! Camera-frame z of the box surface seen through image point (u, v), or nullopt; the box is
//! posed by T_box_in_camera. Uses camera.ray() so lens distortion is accounted for.
inline std::optional<double> boxDepth(const PinholeCamera& cam,
                                      const Eigen::Isometry3d& T_box_in_camera,
                                      const Eigen::Vector3d& size, double u, double v) {
  const Eigen::Vector3d r = cam.ray(Eigen::Vector2d(u, v));
  const Eigen::Vector3d d = r / r.z();  // z = 1 so t is the camera z
  const Eigen::Isometry3d inv = T_box_in_camera.inverse();
  const auto t = rayBox(inv.translation(), inv.linear() * d, size);
  if (!t) return std::nullopt;
  return *t;
}

}  // namespace mop::test
