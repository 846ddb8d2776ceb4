#include "mop/sim/inhand_viewpoint.hpp"

#include <algorithm>
#include <cmath>

#include "mop/core/check.hpp"
#include "mop/core/geometry.hpp"

namespace mop::sim {

namespace {
double clampUnit(double x) { return std::min(1.0, std::max(-1.0, x)); }
}  // namespace

Eigen::Vector3d tiltedHandX(const Eigen::Vector3d& G_in_N) {
  const Eigen::Vector3d G = G_in_N.normalized();
  const Eigen::Vector3d Nx = Eigen::Vector3d::UnitX(), Nz = Eigen::Vector3d::UnitZ();
  // Projection of G into the N_x × N_y plane and the in-plane axis perpendicular to it.
  Eigen::Vector3d Gp(G.x(), G.y(), 0.0);
  const double n = Gp.norm();
  if (n < 1e-12) return Nx;
  Gp /= n;
  const Eigen::Vector3d axis = Nz.cross(Gp);  // in-plane, ⟂ Gp
  // Tilting the plane about `axis` by the angle between Gp and G maps Gp onto G and keeps
  // `axis` fixed; N_x = (N_x·Gp) Gp + (N_x·axis) axis is carried along with it.
  return Nx.dot(Gp) * G + Nx.dot(axis) * axis;
}

Viewpoint viewpointFromGaze(const Eigen::Vector3d& G_in_N) {
  requireField(G_in_N.allFinite() && G_in_N.norm() > 1e-12, "gaze vector norm", G_in_N.norm(),
               "must be finite and non-zero");
  const Eigen::Vector3d G = G_in_N.normalized();
  Viewpoint v;
  v.theta = std::acos(clampUnit(G.z()));  // Eq. (11)
  // Eq. (12), |φ|; at the poles (G ∥ N_z) the azimuth is undefined and reported as 0.
  if (std::hypot(G.x(), G.y()) < 1e-12) return v;
  v.phi = std::acos(clampUnit(G.dot(tiltedHandX(G))));
  if (G.y() < 0.0 && v.phi > 0.0) v.phi = 2 * kPi - v.phi;  // side of N_x
  if (v.phi >= 2 * kPi) v.phi -= 2 * kPi;
  return v;
}

Viewpoint viewpointOf(const Eigen::Isometry3d& T_N_in_root, const Eigen::Vector3d& eye_in_root) {
  const Eigen::Vector3d G_in_root = eye_in_root - T_N_in_root.translation();
  return viewpointFromGaze(T_N_in_root.linear().transpose() * G_in_root);
}

Eigen::Vector3d gazeFromViewpoint(const Viewpoint& v) { return v.direction(); }

double viewpointAngleDeg(const Viewpoint& a, const Viewpoint& b) {
  return std::acos(clampUnit(gazeFromViewpoint(a).dot(gazeFromViewpoint(b)))) * kDegPerRad;
}

}  // namespace mop::sim
