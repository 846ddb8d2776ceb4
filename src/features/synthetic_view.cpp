#include "mop/features/synthetic_view.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "mop/core/check.hpp"
#include "mop/core/geometry.hpp"
#include "mop/core/rng.hpp"

namespace mop::features {

void SyntheticViewOptions::validate() const {
  requireField(size.allFinite() && size.minCoeff() > 0, "SyntheticViewOptions.size",
               size.transpose(), "must be finite and > 0 [m]");
  requireField(std::isfinite(curv_x) && std::isfinite(curv_y), "SyntheticViewOptions.curv_x/y",
               curv_x, "must be finite");
  requireField(std::isfinite(slope_x) && std::isfinite(slope_y), "SyntheticViewOptions.slope_x/y",
               slope_x, "must be finite");
  requireField(depth_noise >= 0 && std::isfinite(depth_noise), "SyntheticViewOptions.depth_noise",
               depth_noise, "must be finite and >= 0 [m]");
  requireField(texture_cell > 0 && std::isfinite(texture_cell), "SyntheticViewOptions.texture_cell",
               texture_cell, "must be finite and > 0 [m]");
  intrinsics.validate();
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Hit {
  double t = kInf;
  Eigen::Vector3d normal;  // object frame, outward
};

void consider(Hit& best, bool farthest, double t, const Eigen::Vector3d& n) {
  if (!(t > 1e-9)) return;
  if (best.t == kInf || (farthest ? t > best.t : t < best.t)) {
    best.t = t;
    best.normal = n;
  }
}

Hit intersect(const SyntheticViewOptions& o, const Eigen::Vector3d& org, const Eigen::Vector3d& d) {
  Hit h;
  const bool far = o.inside;
  switch (o.shape) {
    case SyntheticShape::kSphere: {
      const double r = o.size.x();
      const double b = org.dot(d), c = org.squaredNorm() - r * r, disc = b * b - c;
      if (disc < 0) break;
      for (double t : {-b - std::sqrt(disc), -b + std::sqrt(disc)})
        consider(h, far, t, (org + t * d) / r);
      break;
    }
    case SyntheticShape::kCylinder: {
      const double r = o.size.x(), hh = 0.5 * o.size.y();
      const double a = d.x() * d.x() + d.z() * d.z();
      if (a > 1e-15) {
        const double b = org.x() * d.x() + org.z() * d.z();
        const double c = org.x() * org.x() + org.z() * org.z() - r * r;
        const double disc = b * b - a * c;
        if (disc >= 0)
          for (double t : {(-b - std::sqrt(disc)) / a, (-b + std::sqrt(disc)) / a}) {
            const Eigen::Vector3d p = org + t * d;
            if (std::abs(p.y()) <= hh) consider(h, far, t, Eigen::Vector3d(p.x(), 0, p.z()) / r);
          }
      }
      if (std::abs(d.y()) > 1e-15)
        for (double yc : {-hh, hh}) {
          const double t = (yc - org.y()) / d.y();
          const Eigen::Vector3d p = org + t * d;
          if (p.x() * p.x() + p.z() * p.z() <= r * r)
            consider(h, far, t, Eigen::Vector3d(0, yc > 0 ? 1 : -1, 0));
        }
      break;
    }
    case SyntheticShape::kBox: {
      const Eigen::Vector3d half = 0.5 * o.size;
      for (int axis = 0; axis < 3; ++axis) {
        if (std::abs(d[axis]) < 1e-15) continue;
        for (double s : {-1.0, 1.0}) {
          const double t = (s * half[axis] - org[axis]) / d[axis];
          const Eigen::Vector3d p = org + t * d;
          bool in = true;
          for (int k = 0; k < 3; ++k)
            if (k != axis && std::abs(p[k]) > half[k]) in = false;
          if (in) consider(h, far, t, s * Eigen::Vector3d::Unit(axis));
        }
      }
      break;
    }
    case SyntheticShape::kHeightField: {
      const double a = o.curv_x, b = o.curv_y, gx = o.slope_x, gy = o.slope_y;
      const double A = 0.5 * (a * d.x() * d.x() + b * d.y() * d.y());
      const double B = a * org.x() * d.x() + b * org.y() * d.y() + gx * d.x() + gy * d.y() - d.z();
      const double C = 0.5 * (a * org.x() * org.x() + b * org.y() * org.y()) + gx * org.x() +
                       gy * org.y() - org.z();
      double roots[2] = {kInf, kInf};
      if (std::abs(A) < 1e-12) {
        if (std::abs(B) > 1e-15) roots[0] = -C / B;
      } else {
        const double disc = B * B - 4 * A * C;
        if (disc >= 0) {
          roots[0] = (-B - std::sqrt(disc)) / (2 * A);
          roots[1] = (-B + std::sqrt(disc)) / (2 * A);
        }
      }
      for (double t : roots) {
        if (t == kInf) continue;
        const Eigen::Vector3d p = org + t * d;
        if (std::abs(p.x()) > o.size.x() || std::abs(p.y()) > o.size.y()) continue;
        // Surface normal of z = f(x, y) pointing to −z (towards a camera looking along +z).
        const Eigen::Vector3d n(a * p.x() + gx, b * p.y() + gy, -1.0);
        consider(h, false, t, n.normalized());
      }
      break;
    }
  }
  return h;
}

cv::Vec3b cellColour(std::uint64_t seed, const Eigen::Vector3d& p, double cell) {
  const auto ix = static_cast<std::int64_t>(std::floor(p.x() / cell));
  const auto iy = static_cast<std::int64_t>(std::floor(p.y() / cell));
  const auto iz = static_cast<std::int64_t>(std::floor(p.z() / cell));
  const std::uint64_t hsh = mixSeed(seed ^ mixSeed(static_cast<std::uint64_t>(ix) * 73856093ULL ^
                                                   static_cast<std::uint64_t>(iy) * 19349663ULL ^
                                                   static_cast<std::uint64_t>(iz) * 83492791ULL));
  return cv::Vec3b(static_cast<uchar>(40 + (hsh & 0xff) % 200),
                   static_cast<uchar>(40 + ((hsh >> 8) & 0xff) % 200),
                   static_cast<uchar>(40 + ((hsh >> 16) & 0xff) % 200));
}

}  // namespace

ObjectView renderSyntheticView(const SyntheticViewOptions& o) {
  o.validate();
  ObjectView v;
  v.camera = PinholeCamera(o.intrinsics);
  v.seed = o.seed;
  const int W = o.intrinsics.width, H = o.intrinsics.height;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  v.points.create(H, W, CV_32FC3);
  v.points.setTo(cv::Scalar(nan, nan, nan));
  v.mask = cv::Mat::zeros(H, W, CV_8UC1);
  v.color.create(H, W, CV_8UC3);
  std::mt19937_64 gen(deriveSeed(o.seed, 1));
  std::normal_distribution<double> noise(0.0, 1.0);
  const Eigen::Isometry3d T_camera_in_object = o.T_object_in_camera.inverse();
  const Eigen::Vector3d org = T_camera_in_object.translation();
  const Eigen::Vector3d light = Eigen::Vector3d(-0.3, -0.5, -1.0).normalized();  // camera frame
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      const Eigen::Vector3d ray = v.camera.ray(Eigen::Vector2d(c, r));  // unit, camera frame
      const Eigen::Vector3d d = T_camera_in_object.linear() * ray;
      const Hit h = intersect(o, org, d);
      const double n_draw = o.depth_noise > 0 ? noise(gen) : 0.0;  // drawn per pixel always
      if (h.t == kInf) {
        const uchar g = static_cast<uchar>(110 + ((r / 16 + c / 16) % 2) * 20);
        v.color.at<cv::Vec3b>(r, c) = cv::Vec3b(g, g, g);
        continue;
      }
      const Eigen::Vector3d p_obj = org + h.t * d;
      const Eigen::Vector3d p_cam = (h.t + o.depth_noise * n_draw) * ray;
      v.points.at<cv::Vec3f>(r, c) =
          cv::Vec3f(static_cast<float>(p_cam.x()), static_cast<float>(p_cam.y()),
                    static_cast<float>(p_cam.z()));
      v.mask.at<uchar>(r, c) = 255;
      const Eigen::Vector3d n_cam = o.T_object_in_camera.linear() * h.normal;
      const double shade = 0.35 + 0.65 * std::abs(n_cam.dot(light));
      const cv::Vec3b base = cellColour(o.seed, p_obj, o.texture_cell);
      v.color.at<cv::Vec3b>(r, c) =
          cv::Vec3b(static_cast<uchar>(base[0] * shade), static_cast<uchar>(base[1] * shade),
                    static_cast<uchar>(base[2] * shade));
    }
  return v;
}

SyntheticViewOptions householdObjectViewOptions(std::uint64_t seed) {
  SyntheticViewOptions o;
  o.shape = SyntheticShape::kCylinder;
  o.size = Eigen::Vector3d(0.05, 0.20, 0.05);
  o.T_object_in_camera = Eigen::Translation3d(0.0, 0.0, 0.55) *
                         Eigen::AngleAxisd(deg2rad(20.0), Eigen::Vector3d::UnitX());
  o.depth_noise = 0.001;
  o.seed = seed;
  return o;
}

SyntheticViewOptions onTofGrid(SyntheticViewOptions s, double distance_m, std::uint64_t seed) {
  s.T_object_in_camera = Eigen::Translation3d(0.0, 0.0, distance_m);
  s.intrinsics = Intrinsics{280.0, 280.0, 101.5, 101.5, 204, 204};
  s.depth_noise = 0.01 * distance_m;
  s.seed = seed;
  return s;
}

}  // namespace mop::features
