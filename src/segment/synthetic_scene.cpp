#include "mop/segment/synthetic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "mop/core/rng.hpp"

namespace mop::segment {

namespace {

// Ray / oriented-box intersection (slab method). Returns t of entry and the hit face (0..5).
bool rayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
            const Eigen::Isometry3d& T_cam_in_box, const Eigen::Vector3d& size, double& t_hit,
            int& face, Eigen::Vector3d& local) {
  const Eigen::Vector3d lo = T_cam_in_box * o, ld = T_cam_in_box.linear() * d;
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  int f = -1;
  for (int a = 0; a < 3; ++a) {
    const double h = 0.5 * size[a];
    if (std::abs(ld[a]) < 1e-12) {
      if (std::abs(lo[a]) > h) return false;
      continue;
    }
    double ta = (-h - lo[a]) / ld[a], tb = (h - lo[a]) / ld[a];
    int fa = 2 * a, fb = 2 * a + 1;
    if (ta > tb) {
      std::swap(ta, tb);
      std::swap(fa, fb);
    }
    if (ta > t0) {
      t0 = ta;
      f = fa;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  if (f < 0) return false;
  t_hit = t0;
  face = f;
  local = lo + t0 * ld;
  return true;
}

cv::Vec3d hsvToBgr(double h, double s, double v) {
  const double c = v * s, hp = std::fmod(h / 60.0, 6.0),
               x = c * (1 - std::abs(std::fmod(hp, 2) - 1));
  double r = 0, g = 0, b = 0;
  if (hp < 1)
    r = c, g = x;
  else if (hp < 2)
    r = x, g = c;
  else if (hp < 3)
    g = c, b = x;
  else if (hp < 4)
    g = x, b = c;
  else if (hp < 5)
    r = x, b = c;
  else
    r = c, b = x;
  const double m = v - c;
  return cv::Vec3d(255 * (b + m), 255 * (g + m), 255 * (r + m));
}

}  // namespace

SyntheticInHandScene makeSyntheticInHandScene(std::uint64_t seed,
                                              const SyntheticInHandOptions& opt) {
  Rng rng(seed);
  SyntheticInHandScene s;
  Intrinsics k{opt.fx,    opt.fx,    (opt.width - 1) / 2.0, (opt.height - 1) / 2.0,
               opt.width, opt.height};
  s.camera = PinholeCamera(k);

  // The held object: a box 5–10 cm per side, 30–40 cm in front of the eye, random attitude.
  s.object_size =
      Eigen::Vector3d(rng.uniform(0.05, 0.10), rng.uniform(0.05, 0.10), rng.uniform(0.05, 0.10));
  const Eigen::Vector3d centre(rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02),
                               rng.uniform(0.30, 0.40));
  Eigen::Quaterniond qr(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  qr.normalize();
  s.T_object_in_camera = Eigen::Translation3d(centre) * qr;
  s.T_expected_in_camera =
      Eigen::Translation3d(centre + Eigen::Vector3d(rng.normal(0, opt.expected_offset_error),
                                                    rng.normal(0, opt.expected_offset_error),
                                                    rng.normal(0, opt.expected_offset_error)));

  // Object faces: saturated hues, each with stripes of a second colour.
  struct Face {
    cv::Vec3d a, b;
    double period, angle;
  };
  std::vector<Face> faces(6);
  const double base_hue = rng.uniform(0, 360);
  for (auto& f : faces) {
    f.a = hsvToBgr(std::fmod(base_hue + rng.uniform(-40, 40) + 360, 360), rng.uniform(0.6, 0.9),
                   rng.uniform(0.6, 0.95));
    f.b = hsvToBgr(std::fmod(base_hue + rng.uniform(-60, 60) + 360, 360), rng.uniform(0.3, 0.9),
                   rng.uniform(0.3, 0.9));
    f.period = rng.uniform(0.01, 0.03);
    f.angle = rng.uniform(0, M_PI);
  }
  // Hand: a grey slab under the object (in the object's -y direction of the camera).
  const Eigen::Vector3d hand_size(0.07, 0.02, 0.08);
  const Eigen::Isometry3d T_hand_in_cam =
      Eigen::Translation3d(centre + Eigen::Vector3d(0, 0.5 * s.object_size.maxCoeff() + 0.01, 0)) *
      Eigen::Quaterniond::Identity();
  // Background plane at z = zb with tiles of muted colours (wall, table, clutter).
  const double zb = rng.uniform(0.8, 1.5);
  const int tiles = 12;
  std::vector<cv::Vec3d> tile_colors(tiles * tiles);
  for (auto& c : tile_colors)
    c = hsvToBgr(rng.uniform(0, 360), rng.uniform(0.0, 0.35), rng.uniform(0.25, 0.9));
  const double tile = rng.uniform(0.05, 0.12);  // [m]

  const Eigen::Isometry3d T_cam_in_obj = s.T_object_in_camera.inverse();
  const Eigen::Isometry3d T_cam_in_hand = T_hand_in_cam.inverse();
  auto shade = [&](const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, bool& is_obj) {
    is_obj = false;
    double t_obj = std::numeric_limits<double>::infinity(), t_hand = t_obj;
    int face = 0, hface = 0;
    Eigen::Vector3d lp, hp;
    const bool hit_obj = rayBox(origin, dir, T_cam_in_obj, s.object_size, t_obj, face, lp);
    const bool hit_hand =
        opt.hand && rayBox(origin, dir, T_cam_in_hand, hand_size, t_hand, hface, hp);
    if (hit_obj && (!hit_hand || t_obj < t_hand)) {
      is_obj = true;
      const Face& f = faces[face];
      const int ax = face / 2;
      const double u = lp[(ax + 1) % 3], v = lp[(ax + 2) % 3];
      const double w = u * std::cos(f.angle) + v * std::sin(f.angle);
      const bool stripe = std::fmod(std::abs(w), f.period) < 0.4 * f.period;
      // Lambert-like shading from the face normal (the light is at the camera).
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[ax] = (face % 2) ? 1 : -1;
      const double lam = 0.55 + 0.45 * std::abs((s.T_object_in_camera.linear() * n).dot(dir));
      return (stripe ? f.b : f.a) * lam;
    }
    if (hit_hand) return cv::Vec3d(120, 118, 115) * (0.8 + 0.2 * (hface % 2));
    const double t = (zb - origin.z()) / dir.z();
    const Eigen::Vector3d p = origin + t * dir;
    auto wrap = [&](double v) {
      const int i = static_cast<int>(std::floor(v / tile)) % tiles;
      return i < 0 ? i + tiles : i;
    };
    cv::Vec3d c = tile_colors[wrap(p.x()) * tiles + wrap(p.y())];
    // Fine non-periodic texture on the background (fabric, wood): smooth value noise on a
    // 1 cm lattice.
    auto hash = [](int x, int y) {
      return double(mixSeed((std::uint64_t(std::uint32_t(x)) << 32) ^ std::uint32_t(y)) >> 11) /
             double(1ULL << 53);
    };
    const double gx = p.x() / 0.01, gy = p.y() / 0.01;
    const int x0 = static_cast<int>(std::floor(gx)), y0 = static_cast<int>(std::floor(gy));
    const double fx = gx - x0, fy = gy - y0;
    const double n = (1 - fy) * ((1 - fx) * hash(x0, y0) + fx * hash(x0 + 1, y0)) +
                     fy * ((1 - fx) * hash(x0, y0 + 1) + fx * hash(x0 + 1, y0 + 1));
    c *= 0.75 + 0.25 * n;
    return c;
  };

  auto render = [&](const Eigen::Vector3d& origin, cv::Mat& img, cv::Mat* mask,
                    std::uint64_t noise_seed) {
    Rng nrng(noise_seed);
    img.create(opt.height, opt.width, CV_8UC3);
    if (mask) *mask = cv::Mat::zeros(opt.height, opt.width, CV_8U);
    for (int y = 0; y < opt.height; ++y)
      for (int x = 0; x < opt.width; ++x) {
        const Eigen::Vector3d dir = s.camera.ray(Eigen::Vector2d(x, y));
        bool is_obj = false;
        cv::Vec3d c = shade(origin, dir, is_obj);
        cv::Vec3b& out = img.at<cv::Vec3b>(y, x);
        for (int ch = 0; ch < 3; ++ch)
          out[ch] = cv::saturate_cast<uchar>(c[ch] + nrng.normal(0, opt.noise_sigma));
        if (mask && is_obj) mask->at<uchar>(y, x) = 255;
      }
  };
  render(Eigen::Vector3d::Zero(), s.left, &s.mask, deriveSeed(seed, 1));
  render(Eigen::Vector3d(s.baseline, 0, 0), s.right, nullptr, deriveSeed(seed, 2));
  return s;
}

}  // namespace mop::segment
