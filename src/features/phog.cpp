// PHOG (Bosch et al. 2007), sec. 2.4.1.2. See phog.hpp.

#include "mop/features/phog.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/features/options_json.hpp"
#include "object_image.hpp"

namespace mop::features {

void PhogOptions::validate() const {
  requireField(levels >= 1 && levels <= 5, "phog.levels", levels, "must be in [1, 5]");
  requireField(bins >= 2 && bins <= 360, "phog.bins", bins, "must be in [2, 360]");
  requireField(angle_range == 180.0 || angle_range == 360.0, "phog.angle_range", angle_range,
               "must be 180 (unsigned) or 360 (signed)");
  requireField(std::isfinite(canny_low) && canny_low >= 0, "phog.canny_low", canny_low,
               "must be finite and >= 0");
  requireField(std::isfinite(canny_high) && canny_high >= canny_low, "phog.canny_high", canny_high,
               "must be finite and >= canny_low");
}

Json PhogOptions::toJson() const {
  return {{"levels", levels}, {"bins", bins},           {"angle_range", angle_range},
          {"canny", canny},   {"canny_low", canny_low}, {"canny_high", canny_high}};
}

PhogOptions PhogOptions::fromJson(const Json& j, const std::string& where) {
  rejectUnknownOptions(j, {"levels", "bins", "angle_range", "canny", "canny_low", "canny_high"},
                       where);
  PhogOptions o;
  readOption(j, "levels", o.levels, where);
  readOption(j, "bins", o.bins, where);
  readOption(j, "angle_range", o.angle_range, where);
  readOption(j, "canny", o.canny, where);
  readOption(j, "canny_low", o.canny_low, where);
  readOption(j, "canny_high", o.canny_high, where);
  o.validate();
  return o;
}

Phog::Phog(PhogOptions options) : options_(options) { options_.validate(); }

int Phog::dim() const {
  int cells = 0;
  for (int l = 0; l < options_.levels; ++l) cells += 1 << (2 * l);
  return cells * options_.bins;
}

std::vector<float> Phog::computeGray(const cv::Mat& gray) const {
  if (gray.type() != CV_8UC1) throw DataError("PHOG: expected a CV_8UC1 image");
  std::vector<float> h(dim(), 0.f);
  if (gray.rows < 3 || gray.cols < 3) return h;
  cv::Mat gx, gy, mag, ang, edges;
  cv::Sobel(gray, gx, CV_32F, 1, 0, 3, 1, 0, cv::BORDER_REPLICATE);
  cv::Sobel(gray, gy, CV_32F, 0, 1, 3, 1, 0, cv::BORDER_REPLICATE);
  cv::cartToPolar(gx, gy, mag, ang, false);  // ang ∈ [0, 2π) [rad]
  if (options_.canny) {
    cv::Mat dx16, dy16;
    cv::Sobel(gray, dx16, CV_16S, 1, 0, 3, 1, 0, cv::BORDER_REPLICATE);
    cv::Sobel(gray, dy16, CV_16S, 0, 1, 3, 1, 0, cv::BORDER_REPLICATE);
    cv::Canny(dx16, dy16, edges, options_.canny_low, options_.canny_high, true);
  }
  const int bins = options_.bins, W = gray.cols, H = gray.rows;
  const float range = static_cast<float>(options_.angle_range * CV_PI / 180.0);
  const float per_bin = bins / range;
  // Finest level's histogram per cell; coarser levels are sums of their 2×2 children.
  const int top = options_.levels - 1, n_top = 1 << top;
  std::vector<double> fine(static_cast<std::size_t>(n_top) * n_top * bins, 0.0);
  std::vector<int> cell_x(W);
  for (int x = 0; x < W; ++x) cell_x[x] = static_cast<int>(static_cast<long>(x) * n_top / W);
  for (int y = 0; y < H; ++y) {
    const int cy = static_cast<int>(static_cast<long>(y) * n_top / H);
    const float* m = mag.ptr<float>(y);
    const float* a = ang.ptr<float>(y);
    const std::uint8_t* e = options_.canny ? edges.ptr<std::uint8_t>(y) : nullptr;
    for (int x = 0; x < W; ++x) {
      if (m[x] <= 0.f || (e && !e[x])) continue;
      float t = a[x];
      if (t >= range) t -= range;  // unsigned: θ mod 180°
      // Linear split between the two nearest bin centres (b + 0.5) / per_bin.
      float f = t * per_bin - 0.5f;
      int b0 = static_cast<int>(std::floor(f));
      const float w1 = f - b0;
      int b1 = b0 + 1;
      b0 = (b0 + bins) % bins;
      b1 = b1 % bins;
      double* cell = &fine[(static_cast<std::size_t>(cy) * n_top + cell_x[x]) * bins];
      cell[b0] += m[x] * (1.f - w1);
      cell[b1] += m[x] * w1;
    }
  }
  // Concatenate levels 0..top; level l cell (i, j) sums fine cells of its block.
  double total = 0;
  std::vector<double> out(h.size(), 0.0);
  std::size_t offset = 0;
  for (int l = 0; l <= top; ++l) {
    const int n = 1 << l, f = n_top / n;
    for (int cy = 0; cy < n; ++cy)
      for (int cx = 0; cx < n; ++cx) {
        double* dst = &out[offset + (static_cast<std::size_t>(cy) * n + cx) * bins];
        for (int fy = cy * f; fy < (cy + 1) * f; ++fy)
          for (int fx = cx * f; fx < (cx + 1) * f; ++fx) {
            const double* src = &fine[(static_cast<std::size_t>(fy) * n_top + fx) * bins];
            for (int b = 0; b < bins; ++b) dst[b] += src[b];
          }
      }
    offset += static_cast<std::size_t>(n) * n * bins;
  }
  for (double v : out) total += v;
  if (!(total > 0)) return h;
  for (std::size_t i = 0; i < h.size(); ++i) h[i] = static_cast<float>(out[i] / total);
  return h;
}

std::vector<float> Phog::compute(const ObjectView& view) const {
  detail::checkColorView(view, "phog");
  // One pixel of margin so the silhouette's gradient lies inside the box.
  const detail::GrayObject g = detail::grayObject(view, 1);
  if (g.roi.empty()) return std::vector<float>(dim(), 0.f);
  return computeGray(g.gray);
}

}  // namespace mop::features
