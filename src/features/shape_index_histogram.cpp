#include "mop/features/shape_index_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/features/options_json.hpp"
#include "surface_points.hpp"

namespace mop::features {

void ShapeIndexOptions::validate() const {
  requireField(bins >= 1, "ShapeIndexOptions.bins", bins, "must be >= 1");
  requireField(std::isfinite(radius) && radius > 0, "ShapeIndexOptions.radius", radius,
               "must be a finite distance > 0 [m]");
  requireField(sample_step >= 1, "ShapeIndexOptions.sample_step", sample_step, "must be >= 1");
  requireField(window_samples >= 3 && window_samples % 2 == 1, "ShapeIndexOptions.window_samples",
               window_samples, "must be odd and >= 3");
  requireField(min_neighbours >= 6, "ShapeIndexOptions.min_neighbours", min_neighbours,
               "must be >= 6 (a quadric has 6 coefficients)");
  requireField(std::isfinite(min_curvedness) && min_curvedness >= 0,
               "ShapeIndexOptions.min_curvedness", min_curvedness, "must be finite and >= 0 [1/m]");
}

float shapeIndex(float k1, float k2) {
  // Eq. (3), sec. 2.4.2.2, with 2/π so that s ∈ [−1, 1]; atan2 handles κ1 = κ2.
  constexpr float kTwoOverPi = 0.63661977236758134f;
  if (k1 > k2) std::swap(k1, k2);
  return kTwoOverPi * std::atan2(k2 + k1, k2 - k1);
}

namespace {

//! Focal length [px] used to turn the metric radius into a pixel window.
float focalLength(const ObjectView& view) {
  const Intrinsics& in = view.camera.intrinsics();
  const double f = 0.5 * (in.fx + in.fy);
  if (!(f > 0) || !std::isfinite(f))
    throw DataError("shape_index: the view's camera has no valid focal length (fx = " +
                    std::to_string(in.fx) + ", fy = " + std::to_string(in.fy) + ")");
  return static_cast<float>(f);
}

//! Principal curvatures at pixel (r, c) from the quadric fit; false when the fit is not possible.
bool fitAt(const ObjectView& view, const ShapeIndexOptions& o, float focal, int r, int c, float& k1,
           float& k2) {
  const cv::Vec3f P = view.points.at<cv::Vec3f>(r, c);
  const float z = P[2];
  if (!(z > 0)) return false;
  const float rad = static_cast<float>(o.radius);
  const float inv_rad = 1.0f / rad;
  const int half = (o.window_samples - 1) / 2;
  const float window_px = rad * focal / z;  // half window [px]
  const int stride = std::max(1, static_cast<int>(std::lround(window_px / half)));
  const int rows = view.points.rows, cols = view.points.cols;
  const bool has_mask = !view.mask.empty();

  // Normal equations of the least-squares quadric fit, monomials m = (x², xy, y², x, y, 1) in
  // coordinates scaled by 1/radius; only the upper triangle of mᵀm is accumulated.
  float s[6][6] = {};
  float t[6] = {};
  int count = 0;
  for (int i = -half; i <= half; ++i) {
    const int rr = r + i * stride;
    if (rr < 0 || rr >= rows) continue;
    const cv::Vec3f* prow = view.points.ptr<cv::Vec3f>(rr);
    const uchar* mrow = has_mask ? view.mask.ptr<uchar>(rr) : nullptr;
    for (int j = -half; j <= half; ++j) {
      const int cc = c + j * stride;
      if (cc < 0 || cc >= cols) continue;
      if (mrow && mrow[cc] == 0) continue;
      const cv::Vec3f Q = prow[cc];
      const float x = (Q[0] - P[0]) * inv_rad, y = (Q[1] - P[1]) * inv_rad,
                  h = (Q[2] - P[2]) * inv_rad;
      const float d2 = x * x + y * y + h * h;
      if (!(d2 <= 1.0f)) continue;  // also rejects NaN points
      const float m[6] = {x * x, x * y, y * y, x, y, 1.0f};
      for (int a = 0; a < 6; ++a) {
        for (int b = a; b < 6; ++b) s[a][b] += m[a] * m[b];
        t[a] += m[a] * h;
      }
      ++count;
    }
  }
  if (count < o.min_neighbours) return false;
  // Solve the (symmetric, positive semi-definite) normal equations by an unpivoted LDLᵀ in
  // double; a layout whose pivots collapse (D_min ≤ 1e-9 · |D|_max) is degenerate. (Eigen's
  // LDLT pivots: 12 % slower on this 6 × 6 system, measured on the Kinect frame's candidates;
  // Eigen has no unpivoted LDLᵀ.)
  double lo[6][6], D[6], q[6];
  for (int j = 0; j < 6; ++j) {
    double dj = s[j][j];
    for (int k = 0; k < j; ++k) dj -= lo[j][k] * lo[j][k] * D[k];
    D[j] = dj;
    if (!(dj > 0)) return false;
    for (int i = j + 1; i < 6; ++i) {
      double v = s[j][i];  // A(i, j) from the upper triangle
      for (int k = 0; k < j; ++k) v -= lo[i][k] * lo[j][k] * D[k];
      lo[i][j] = v / dj;
    }
  }
  double d_max = 0, d_min = D[0];
  for (double dj : D) {
    d_max = std::max(d_max, dj);
    d_min = std::min(d_min, dj);
  }
  if (!(d_min > 1e-9 * d_max)) return false;  // degenerate layout
  for (int i = 0; i < 6; ++i) {               // L y = t, then y / D, then Lᵀ q = y
    double v = t[i];
    for (int k = 0; k < i; ++k) v -= lo[i][k] * q[k];
    q[i] = v;
  }
  for (int i = 0; i < 6; ++i) q[i] /= D[i];
  for (int i = 5; i >= 0; --i) {
    double v = q[i];
    for (int k = i + 1; k < 6; ++k) v -= lo[k][i] * q[k];
    q[i] = v;
  }

  // Curvatures of the graph z = h(x, y) at the origin (Monge patch). Derivatives in scaled
  // coordinates: slopes are unchanged, second derivatives scale by 1/radius.
  const double hx = q[3], hy = q[4];
  const double hxx = 2.0 * q[0], hxy = q[1], hyy = 2.0 * q[2];
  const double E = 1 + hx * hx, F = hx * hy, G = 1 + hy * hy;
  const double W = std::sqrt(1 + hx * hx + hy * hy);
  const double L = hxx / W, M = hxy / W, N = hyy / W;
  const double det = E * G - F * F;
  const double H = (E * N - 2 * F * M + G * L) / (2 * det);  // mean curvature
  const double K = (L * N - M * M) / det;                    // Gaussian curvature
  const double disc = std::sqrt(std::max(0.0, H * H - K));
  const double scale = inv_rad;  // back to [1/m]
  k1 = static_cast<float>((H - disc) * scale);
  k2 = static_cast<float>((H + disc) * scale);
  return std::isfinite(k1) && std::isfinite(k2);
}

}  // namespace

cv::Mat principalCurvatures(const ObjectView& view, const ShapeIndexOptions& options) {
  options.validate();
  detail::checkPointView(view, "shape_index");
  const float focal = focalLength(view);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat out(view.points.size(), CV_32FC2, cv::Scalar(nan, nan));
  const int rows = view.points.rows, cols = view.points.cols, step = options.sample_step;
#pragma omp parallel for schedule(dynamic, 4)
  for (int r = 0; r < rows; r += step) {
    cv::Vec2f* o = out.ptr<cv::Vec2f>(r);
    for (int c = 0; c < cols; c += step) {
      if (!detail::isObjectPixel(view, r, c)) continue;
      float k1, k2;
      if (fitAt(view, options, focal, r, c, k1, k2)) o[c] = cv::Vec2f(k1, k2);
    }
  }
  return out;
}

Json ShapeIndexOptions::toJson() const {
  return {{"bins", bins},
          {"radius", radius},
          {"sample_step", sample_step},
          {"window_samples", window_samples},
          {"min_neighbours", min_neighbours},
          {"min_curvedness", min_curvedness}};
}

ShapeIndexOptions ShapeIndexOptions::fromJson(const Json& j, const std::string& where) {
  rejectUnknownOptions(
      j, {"bins", "radius", "sample_step", "window_samples", "min_neighbours", "min_curvedness"},
      where);
  ShapeIndexOptions o;
  readOption(j, "bins", o.bins, where);
  readOption(j, "radius", o.radius, where);
  readOption(j, "sample_step", o.sample_step, where);
  readOption(j, "window_samples", o.window_samples, where);
  readOption(j, "min_neighbours", o.min_neighbours, where);
  readOption(j, "min_curvedness", o.min_curvedness, where);
  o.validate();
  return o;
}

ShapeIndexHistogram::ShapeIndexHistogram(ShapeIndexOptions options) : options_(options) {
  options_.validate();
}

std::vector<float> ShapeIndexHistogram::compute(const ObjectView& view) const {
  detail::checkPointView(view, "shape_index");
  const ShapeIndexOptions& o = options_;
  const float focal = focalLength(view);
  const int bins = o.bins;
  const int rows = view.points.rows, cols = view.points.cols, step = o.sample_step;
  const float min_c2 = static_cast<float>(o.min_curvedness * o.min_curvedness);
  std::vector<std::int64_t> counts(static_cast<std::size_t>(bins), 0);
  std::int64_t fitted = 0;
#pragma omp parallel
  {
    std::vector<std::int64_t> local(static_cast<std::size_t>(bins), 0);
    std::int64_t local_fitted = 0;
#pragma omp for schedule(dynamic, 4) nowait
    for (int r = 0; r < rows; r += step) {
      for (int c = 0; c < cols; c += step) {
        if (!detail::isObjectPixel(view, r, c)) continue;
        float k1, k2;
        if (!fitAt(view, o, focal, r, c, k1, k2)) continue;
        ++local_fitted;
        if (0.5f * (k1 * k1 + k2 * k2) < min_c2) continue;  // planar: no shape index
        const float s = shapeIndex(k1, k2);
        const int b = std::clamp(static_cast<int>((s + 1.0f) * 0.5f * bins), 0, bins - 1);
        ++local[static_cast<std::size_t>(b)];
      }
    }
#pragma omp critical
    {
      fitted += local_fitted;
      for (int b = 0; b < bins; ++b)
        counts[static_cast<std::size_t>(b)] += local[static_cast<std::size_t>(b)];
    }
  }
  std::vector<float> hist(static_cast<std::size_t>(bins), 0.0f);
  if (fitted == 0) return hist;
  for (int b = 0; b < bins; ++b)
    hist[static_cast<std::size_t>(b)] =
        static_cast<float>(static_cast<double>(counts[static_cast<std::size_t>(b)]) / fitted);
  return hist;
}

}  // namespace mop::features
