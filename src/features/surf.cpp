// SURF (Bay et al. 2008), sec. 2.4.1.1. See surf.hpp for the method and its parameters.

#include "mop/features/surf.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/features/options_json.hpp"
#include "object_image.hpp"
#include "surf_layers.hpp"

namespace mop::features {

void SurfOptions::validate() const {
  requireField(std::isfinite(hessian_threshold) && hessian_threshold >= 0, "surf.hessian_threshold",
               hessian_threshold, "must be finite and >= 0");
  requireField(octaves >= 1 && octaves <= 6, "surf.octaves", octaves, "must be in [1, 6]");
  requireField(initial_step >= 1 && initial_step <= 4, "surf.initial_step", initial_step,
               "must be in [1, 4]");
  requireField(max_keypoints >= 0, "surf.max_keypoints", max_keypoints, "must be >= 0");
  requireField(margin >= 0, "surf.margin", margin, "must be >= 0");
}

Json SurfOptions::toJson() const {
  return {{"hessian_threshold", hessian_threshold}, {"octaves", octaves},
          {"initial_step", initial_step},           {"upright", upright},
          {"max_keypoints", max_keypoints},         {"margin", margin}};
}

SurfOptions SurfOptions::fromJson(const Json& j, const std::string& where) {
  rejectUnknownOptions(
      j, {"hessian_threshold", "octaves", "initial_step", "upright", "max_keypoints", "margin"},
      where);
  SurfOptions o;
  readOption(j, "hessian_threshold", o.hessian_threshold, where);
  readOption(j, "octaves", o.octaves, where);
  readOption(j, "initial_step", o.initial_step, where);
  readOption(j, "upright", o.upright, where);
  readOption(j, "max_keypoints", o.max_keypoints, where);
  readOption(j, "margin", o.margin, where);
  o.validate();
  return o;
}

namespace {

using detail::computeLayer;
using detail::Integral;
using detail::Layer;
using detail::subsampleLayer;

constexpr int kIntervals = 4;  // filter sizes per octave (Bay: 4)

int filterSize(int octave, int interval) { return 3 * ((1 << (octave + 1)) * (interval + 1) + 1); }

// 3D quadratic fit around a maximum (Brown & Lowe 2002): offset = −H⁻¹ ∇ in (x, y, interval).
bool interpolate(const Layer& lo, const Layer& mid, const Layer& hi, int sx, int sy, float off[3]) {
  const float v = mid.at(sx, sy);
  const float dx = 0.5f * (mid.at(sx + 1, sy) - mid.at(sx - 1, sy));
  const float dy = 0.5f * (mid.at(sx, sy + 1) - mid.at(sx, sy - 1));
  const float ds = 0.5f * (hi.at(sx, sy) - lo.at(sx, sy));
  const float dxx = mid.at(sx + 1, sy) + mid.at(sx - 1, sy) - 2 * v;
  const float dyy = mid.at(sx, sy + 1) + mid.at(sx, sy - 1) - 2 * v;
  const float dss = hi.at(sx, sy) + lo.at(sx, sy) - 2 * v;
  const float dxy = 0.25f * (mid.at(sx + 1, sy + 1) - mid.at(sx - 1, sy + 1) -
                             mid.at(sx + 1, sy - 1) + mid.at(sx - 1, sy - 1));
  const float dxs =
      0.25f * (hi.at(sx + 1, sy) - hi.at(sx - 1, sy) - lo.at(sx + 1, sy) + lo.at(sx - 1, sy));
  const float dys =
      0.25f * (hi.at(sx, sy + 1) - hi.at(sx, sy - 1) - lo.at(sx, sy + 1) + lo.at(sx, sy - 1));
  const cv::Matx33f H(dxx, dxy, dxs, dxy, dyy, dys, dxs, dys, dss);
  cv::Vec3f x;
  if (!cv::solve(H, cv::Vec3f(-dx, -dy, -ds), x, cv::DECOMP_LU)) return false;
  if (!(std::fabs(x[0]) <= 1.f && std::fabs(x[1]) <= 1.f && std::fabs(x[2]) <= 1.f)) return false;
  off[0] = x[0];
  off[1] = x[1];
  off[2] = x[2];
  return true;
}

// Samples of the orientation assignment: radius 6s on a grid of step s, Gaussian σ = 2s.
struct OrientationSample {
  int i, j;
  float w;
};
const std::vector<OrientationSample>& orientationSamples() {
  static const std::vector<OrientationSample> samples = [] {
    std::vector<OrientationSample> s;
    for (int j = -6; j <= 6; ++j)
      for (int i = -6; i <= 6; ++i)
        if (i * i + j * j < 36) s.push_back({i, j, std::exp(-(i * i + j * j) / 8.0f)});
    return s;
  }();
  return samples;
}

float dominantOrientation(const Integral& I, const SurfKeypoint& kp) {
  const auto& samples = orientationSamples();
  const float s = kp.scale;
  const int k = std::max(2, 2 * static_cast<int>(std::lround(2 * s)));  // Haar side 4s
  struct R {
    float angle, dx, dy;
  };
  std::array<R, 128> resp;
  int n = 0;
  for (const auto& p : samples) {
    const int x = static_cast<int>(std::floor(kp.x + p.i * s + 0.5f));
    const int y = static_cast<int>(std::floor(kp.y + p.j * s + 0.5f));
    float dx, dy;
    I.haar(x, y, k, dx, dy);
    dx *= p.w;
    dy *= p.w;
    if (dx == 0 && dy == 0) continue;
    resp[n++] = {std::atan2(dy, dx), dx, dy};
  }
  if (n == 0) return 0.f;
  std::sort(resp.begin(), resp.begin() + n,
            [](const R& a, const R& b) { return a.angle < b.angle; });
  // Sliding window of π/3 over the circle: each start sample, the window [a, a + π/3).
  constexpr float kWindow = static_cast<float>(CV_PI / 3.0);
  constexpr float kTwoPi = static_cast<float>(2 * CV_PI);
  float best = -1.f, best_x = 0.f, best_y = 0.f;
  float sx = 0.f, sy = 0.f;
  int end = 0, count = 0;  // window holds samples start..end-1 (indices modulo n)
  for (int start = 0; start < n; ++start) {
    if (count == 0) {
      end = start;
    }
    while (count < n) {
      const int e = end % n;
      float a = resp[e].angle + (end >= n ? kTwoPi : 0.f);
      if (a - resp[start].angle >= kWindow) break;
      sx += resp[e].dx;
      sy += resp[e].dy;
      ++end;
      ++count;
    }
    const float m = sx * sx + sy * sy;
    if (m > best) {
      best = m;
      best_x = sx;
      best_y = sy;
    }
    sx -= resp[start].dx;  // slide: drop the start sample
    sy -= resp[start].dy;
    --count;
  }
  return std::atan2(best_y, best_x);
}

// Gaussian weights (σ = 3.3s) of the 20 × 20 descriptor samples at (u − 9.5, v − 9.5)·s.
const std::array<float, 400>& descriptorWeights() {
  static const std::array<float, 400> w = [] {
    std::array<float, 400> t{};
    for (int v = 0; v < 20; ++v)
      for (int u = 0; u < 20; ++u) {
        const float fu = u - 9.5f, fv = v - 9.5f;
        t[v * 20 + u] = std::exp(-(fu * fu + fv * fv) / (2.0f * 3.3f * 3.3f));
      }
    return t;
  }();
  return w;
}

inline int roundPixel(float v) { return static_cast<int>(std::floor(v + 0.5f)); }

void describeOne(const Integral& I, const SurfKeypoint& kp, float* out) {
  const float s = kp.scale;
  const float co = std::cos(kp.orientation), si = std::sin(kp.orientation);
  const int k = std::max(2, 2 * static_cast<int>(std::lround(s)));  // Haar side 2s
  const auto& weights = descriptorWeights();
  std::fill(out, out + 64, 0.f);
  for (int v = 0; v < 20; ++v) {
    const float fv = v - 9.5f;
    for (int u = 0; u < 20; ++u) {
      const float fu = u - 9.5f;
      const float px = kp.x + s * (co * fu - si * fv);
      const float py = kp.y + s * (si * fu + co * fv);
      float rx, ry;
      I.haar(roundPixel(px), roundPixel(py), k, rx, ry);
      const float w = weights[v * 20 + u];
      const float dx = w * (co * rx + si * ry);   // along the keypoint's x axis
      const float dy = w * (-si * rx + co * ry);  // along its y axis
      float* cell = out + 4 * ((v / 5) * 4 + u / 5);
      cell[0] += dx;
      cell[1] += dy;
      cell[2] += std::fabs(dx);
      cell[3] += std::fabs(dy);
    }
  }
  double n2 = 0;
  for (int i = 0; i < 64; ++i) n2 += static_cast<double>(out[i]) * out[i];
  if (n2 <= 0) return;  // a flat neighbourhood: the zero vector, never NaN
  const float inv = static_cast<float>(1.0 / std::sqrt(n2));
  for (int i = 0; i < 64; ++i) out[i] *= inv;
}

void checkGray(const cv::Mat& gray) {
  if (gray.type() != CV_8UC1)
    throw DataError("SURF: expected a CV_8UC1 image (type " + std::to_string(gray.type()) + ")");
}

}  // namespace

Surf::Surf(SurfOptions options) : options_(options) { options_.validate(); }

std::vector<SurfKeypoint> Surf::detect(const cv::Mat& gray) const {
  checkGray(gray);
  std::vector<SurfKeypoint> kps;
  if (gray.cols < 9 || gray.rows < 9) return kps;
  const Integral I(gray);
  const float thr = static_cast<float>(options_.hessian_threshold);
  std::array<Layer, kIntervals> layers;
  for (int o = 0; o < options_.octaves; ++o) {
    const int step = options_.initial_step << o;
    if (filterSize(o, kIntervals - 1) > std::min(gray.cols, gray.rows)) break;
    // Octave o's two smallest filter sizes are octave o − 1's second and fourth, at twice the
    // step: taken from those layers instead of recomputed.
    int first_new = 0;
    if (o > 0) {
      std::array<Layer, 2> shared;
      subsampleLayer(I, layers[1], shared[0]);
      subsampleLayer(I, layers[3], shared[1]);
      layers[0] = std::move(shared[0]);
      layers[1] = std::move(shared[1]);
      first_new = 2;
    }
    for (int i = first_new; i < kIntervals; ++i) {
      layers[i].L = filterSize(o, i);
      layers[i].step = step;
      computeLayer(I, layers[i]);
    }
    for (int i = 1; i + 1 < kIntervals; ++i) {
      const Layer &lo = layers[i - 1], &mid = layers[i], &hi = layers[i + 1];
      // Candidates need all 26 neighbours inside the largest filter's valid range.
      for (int sy = hi.y0 + 1; sy <= hi.y1 - 1; ++sy) {
        for (int sx = hi.x0 + 1; sx <= hi.x1 - 1; ++sx) {
          const float v = mid.at(sx, sy);
          if (v <= thr) continue;
          bool is_max = true;
          for (int dy = -1; dy <= 1 && is_max; ++dy)
            for (int dx = -1; dx <= 1 && is_max; ++dx) {
              if (lo.at(sx + dx, sy + dy) >= v || hi.at(sx + dx, sy + dy) >= v) is_max = false;
              if ((dx || dy) && mid.at(sx + dx, sy + dy) >= v) is_max = false;
            }
          if (!is_max) continue;
          float off[3];
          if (!interpolate(lo, mid, hi, sx, sy, off)) continue;
          SurfKeypoint kp;
          kp.x = (sx + off[0]) * step;
          kp.y = (sy + off[1]) * step;
          const float L = mid.L + off[2] * (hi.L - mid.L);
          kp.scale = 1.2f * L / 9.0f;
          kp.response = v;
          kp.laplacian = mid.lap[static_cast<std::size_t>(sy) * mid.nx + sx];
          kps.push_back(kp);
        }
      }
    }
  }
  if (options_.max_keypoints > 0 && static_cast<int>(kps.size()) > options_.max_keypoints) {
    std::stable_sort(kps.begin(), kps.end(), [](const SurfKeypoint& a, const SurfKeypoint& b) {
      return a.response > b.response;
    });
    kps.resize(options_.max_keypoints);
  }
  return kps;
}

cv::Mat Surf::describe(const cv::Mat& gray, std::vector<SurfKeypoint>& keypoints) const {
  checkGray(gray);
  cv::Mat out(static_cast<int>(keypoints.size()), 64, CV_32F);
  if (keypoints.empty()) return out;
  const Integral I(gray);
  for (std::size_t n = 0; n < keypoints.size(); ++n) {
    auto& kp = keypoints[n];
    kp.orientation = options_.upright ? 0.f : dominantOrientation(I, kp);
    describeOne(I, kp, out.ptr<float>(static_cast<int>(n)));
  }
  return out;
}

cv::Mat Surf::detectAndDescribe(const cv::Mat& gray, std::vector<SurfKeypoint>* keypoints) const {
  std::vector<SurfKeypoint> kps = detect(gray);
  cv::Mat d = describe(gray, kps);
  if (keypoints) *keypoints = std::move(kps);
  return d;
}

cv::Mat Surf::computeLocal(const ObjectView& view) const {
  detail::checkColorView(view, "surf");
  const detail::GrayObject g = detail::grayObject(view, options_.margin);
  if (g.roi.empty()) return cv::Mat(0, 64, CV_32F);
  return detectAndDescribe(g.gray);
}

}  // namespace mop::features
