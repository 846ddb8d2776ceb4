#include "mop/core/camera.hpp"

#include <cmath>

#include "mop/core/check.hpp"

namespace mop {

void Intrinsics::validate() const {
  requireField(std::isfinite(fx) && fx > 0, "Intrinsics.fx", fx, "must be a positive focal length");
  requireField(std::isfinite(fy) && fy > 0, "Intrinsics.fy", fy, "must be a positive focal length");
  requireField(std::isfinite(cx), "Intrinsics.cx", cx, "must be finite");
  requireField(std::isfinite(cy), "Intrinsics.cy", cy, "must be finite");
  requireField(width > 0 && width <= 65536, "Intrinsics.width", width, "must be in 1..65536");
  requireField(height > 0 && height <= 65536, "Intrinsics.height", height, "must be in 1..65536");
}

Eigen::Matrix3d Intrinsics::matrix() const {
  Eigen::Matrix3d M;
  M << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return M;
}

Intrinsics Intrinsics::scaled(double f) const {
  requireField(std::isfinite(f) && f > 0, "scale factor", f, "must be positive");
  Intrinsics s = *this;
  s.fx = fx * f;
  s.fy = fy * f;
  // Pixel centres: continuous coordinate u maps to (u + 0.5) * f - 0.5.
  s.cx = (cx + 0.5) * f - 0.5;
  s.cy = (cy + 0.5) * f - 0.5;
  s.width = static_cast<int>(std::lround(width * f));
  s.height = static_cast<int>(std::lround(height * f));
  return s;
}

bool Intrinsics::operator==(const Intrinsics& o) const {
  return fx == o.fx && fy == o.fy && cx == o.cx && cy == o.cy && width == o.width &&
         height == o.height;
}

Eigen::Vector2d Distortion::distort(const Eigen::Vector2d& xn) const {
  const double x = xn.x(), y = xn.y();
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  return {x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
          y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y};
}

Eigen::Vector2d Distortion::undistort(const Eigen::Vector2d& xd) const {
  if (isZero()) return xd;
  // Newton's method on distort(x) = xd with the analytic Jacobian, started at xd.
  Eigen::Vector2d x = xd;
  for (int it = 0; it < 20; ++it) {
    const Eigen::Vector2d err = distort(x) - xd;
    if (err.squaredNorm() < 1e-26) break;
    const double u = x.x(), v = x.y();
    const double r2 = u * u + v * v;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double dradial = k1 + r2 * (2 * k2 + 3 * k3 * r2);  // d radial / d r2
    Eigen::Matrix2d J;
    J(0, 0) = radial + 2 * u * u * dradial + 2 * p1 * v + 6 * p2 * u;
    J(0, 1) = 2 * u * v * dradial + 2 * p1 * u + 2 * p2 * v;
    J(1, 0) = 2 * u * v * dradial + 2 * p1 * u + 2 * p2 * v;
    J(1, 1) = radial + 2 * v * v * dradial + 6 * p1 * v + 2 * p2 * u;
    x -= J.inverse() * err;
  }
  return x;
}

PinholeCamera::PinholeCamera(const Intrinsics& intrinsics, const Distortion& distortion,
                             const Eigen::Isometry3d& T_camera_in_world)
    : intrinsics_(intrinsics), distortion_(distortion), T_camera_in_world_(T_camera_in_world) {
  intrinsics_.validate();
}

std::optional<Eigen::Vector2d> PinholeCamera::project(const Eigen::Vector3d& p) const {
  if (!(p.z() > 0)) return std::nullopt;
  const Eigen::Vector2d xn(p.x() / p.z(), p.y() / p.z());
  const Eigen::Vector2d xd = distortion_.distort(xn);
  return Eigen::Vector2d(intrinsics_.fx * xd.x() + intrinsics_.cx,
                         intrinsics_.fy * xd.y() + intrinsics_.cy);
}

std::optional<Eigen::Vector2d> PinholeCamera::projectWorld(
    const Eigen::Vector3d& p_in_world) const {
  return project(T_camera_in_world_.inverse() * p_in_world);
}

bool PinholeCamera::inImage(const Eigen::Vector2d& px) const {
  return px.x() >= -0.5 && px.y() >= -0.5 && px.x() < intrinsics_.width - 0.5 &&
         px.y() < intrinsics_.height - 0.5;
}

Eigen::Vector3d PinholeCamera::backProject(const Eigen::Vector2d& px, double depth) const {
  const Eigen::Vector2d xd((px.x() - intrinsics_.cx) / intrinsics_.fx,
                           (px.y() - intrinsics_.cy) / intrinsics_.fy);
  const Eigen::Vector2d xn = distortion_.undistort(xd);
  return {xn.x() * depth, xn.y() * depth, depth};
}

Eigen::Vector3d PinholeCamera::ray(const Eigen::Vector2d& px) const {
  return backProject(px, 1.0).normalized();
}

}  // namespace mop
