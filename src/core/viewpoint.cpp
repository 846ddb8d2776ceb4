#include "mop/core/viewpoint.hpp"

#include <algorithm>
#include <cmath>

namespace mop {

Eigen::Vector3d Viewpoint::direction() const {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

Viewpoint Viewpoint::fromDirection(const Eigen::Vector3d& d) {
  const Eigen::Vector3d u = d.normalized();
  return {std::acos(std::clamp(u.z(), -1.0, 1.0)), std::atan2(u.y(), u.x())};
}

double angleBetween(const Viewpoint& a, const Viewpoint& b) {
  // Spherical law of cosines in a numerically stable form (haversine).
  const double s1 = std::sin((b.theta - a.theta) / 2), s2 = std::sin((b.phi - a.phi) / 2);
  const double h = s1 * s1 + std::sin(a.theta) * std::sin(b.theta) * s2 * s2;
  return 2 * std::asin(std::sqrt(std::clamp(h, 0.0, 1.0)));
}

Viewpoint sampleViewBand(Rng& rng, double theta_min, double theta_max, double phi_min,
                         double phi_max) {
  const double c = rng.uniform(std::cos(theta_max), std::cos(theta_min));
  Viewpoint v;
  v.theta = std::acos(std::clamp(c, -1.0, 1.0));  // θ's draw first
  v.phi = rng.uniform(phi_min, phi_max);
  return v;
}

}  // namespace mop
