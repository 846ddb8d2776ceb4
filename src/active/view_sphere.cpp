#include "mop/active/view_sphere.hpp"

#include <algorithm>
#include <cmath>

#include "mop/core/check.hpp"

namespace mop::active {

double wrapAngle(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a <= 0) a += 2 * kPi;
  return a - kPi;
}

void ViewRegion::validate() const {
  requireField(theta_min >= 0 && theta_min < theta_max, "ViewRegion.theta_min", theta_min,
               "must be in [0, theta_max)");
  requireField(theta_max <= kPi, "ViewRegion.theta_max", theta_max, "must be <= pi");
  requireField(phi_min < phi_max && phi_max - phi_min <= 2 * kPi, "ViewRegion.phi_max", phi_max,
               "must exceed phi_min by at most 2 pi");
}

bool ViewRegion::contains(const Viewpoint& v) const {
  if (v.theta < theta_min - 1e-12 || v.theta > theta_max + 1e-12) return false;
  // Bring φ into [phi_min, phi_min + 2π).
  double p = std::fmod(v.phi - phi_min, 2 * kPi);
  if (p < 0) p += 2 * kPi;
  return p <= phi_max - phi_min + 1e-12;
}

Viewpoint ViewRegion::sample(Rng& rng) const {
  return sampleViewBand(rng, theta_min, theta_max, phi_min, phi_max);
}

std::vector<Viewpoint> ViewRegion::grid(double step) const {
  requireField(step > 0, "grid step", step, "must be positive");
  std::vector<Viewpoint> g;
  const int nt = static_cast<int>(std::floor((theta_max - theta_min) / step + 1e-9)) + 1;
  const int np = static_cast<int>(std::floor((phi_max - phi_min) / step + 1e-9)) + 1;
  for (int i = 0; i < nt; ++i)
    for (int j = 0; j < np; ++j) g.push_back({theta_min + i * step, phi_min + j * step});
  return g;
}

ViewRegion ViewRegion::grown(double margin) const {
  ViewRegion g = *this;
  if (!(margin > 0)) return g;
  g.theta_min = std::max(0.0, theta_min - margin);
  g.theta_max = std::min(kPi, theta_max + margin);
  const double extra = std::min(margin, std::max(0.0, (2 * kPi - (phi_max - phi_min)) / 2));
  g.phi_min = phi_min - extra;
  g.phi_max = phi_max + extra;
  return g;
}

Viewpoint ViewRegion::clamp(const Viewpoint& v) const {
  Viewpoint c = v;
  c.theta = std::clamp(v.theta, theta_min, theta_max);
  double p = std::fmod(v.phi - phi_min, 2 * kPi);
  if (p < 0) p += 2 * kPi;
  const double width = phi_max - phi_min;
  if (p > width) p = (p - width < 2 * kPi - p) ? width : 0.0;  // nearer border
  c.phi = phi_min + p;
  return c;
}

}  // namespace mop::active
