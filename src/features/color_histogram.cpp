#include "mop/features/color_histogram.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mop/core/check.hpp"
#include "mop/core/lab_tables.hpp"
#include "mop/features/options_json.hpp"
#include "object_image.hpp"

namespace mop::features {

void ColorHistogramOptions::validate() const {
  requireField(bins >= 1 && bins <= 256, "color.bins", bins, "must be in [1, 256]");
  requireField(std::isfinite(ab_min) && std::isfinite(ab_max) && ab_min < ab_max, "color.ab_min",
               ab_min, "must be finite and < ab_max (" + std::to_string(ab_max) + ")");
}

Json ColorHistogramOptions::toJson() const {
  return {{"bins", bins}, {"ab_min", ab_min}, {"ab_max", ab_max}};
}

ColorHistogramOptions ColorHistogramOptions::fromJson(const Json& j, const std::string& where) {
  rejectUnknownOptions(j, {"bins", "ab_min", "ab_max"}, where);
  ColorHistogramOptions o;
  readOption(j, "bins", o.bins, where);
  readOption(j, "ab_min", o.ab_min, where);
  readOption(j, "ab_max", o.ab_max, where);
  o.validate();
  return o;
}

ColorHistogram::ColorHistogram(ColorHistogramOptions options) : options_(options) {
  options_.validate();
}

int ColorHistogram::binOf(double a, double b) const {
  const double scale = options_.bins / (options_.ab_max - options_.ab_min);
  auto bin = [&](double v) {
    const int i = static_cast<int>(std::floor((v - options_.ab_min) * scale));
    return std::min(std::max(i, 0), options_.bins - 1);
  };
  return bin(a) * options_.bins + bin(b);
}

std::vector<float> ColorHistogram::compute(const ObjectView& view) const {
  detail::checkColorView(view, "color histogram");
  std::vector<float> h(dim(), 0.f);
  const cv::Rect roi = detail::maskBox(view);
  if (roi.empty()) return h;
  cv::Mat bgr, lab;
  view.color(roi).convertTo(bgr, CV_32FC3, 1.0 / 255.0);
  cvtBgrToLab(bgr, lab);  // float: L ∈ [0, 100], a*, b* unscaled
  const cv::Mat mask = view.mask.empty() ? cv::Mat() : view.mask(roi);
  const float scale = static_cast<float>(options_.bins / (options_.ab_max - options_.ab_min));
  const float lo = static_cast<float>(options_.ab_min);
  const int nb = options_.bins;
  std::size_t count = 0;
  std::vector<std::uint32_t> counts(dim(), 0);
  for (int y = 0; y < lab.rows; ++y) {
    const cv::Vec3f* p = lab.ptr<cv::Vec3f>(y);
    const std::uint8_t* m = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < lab.cols; ++x) {
      if (m && !m[x]) continue;
      int ia = static_cast<int>(std::floor((p[x][1] - lo) * scale));
      int ib = static_cast<int>(std::floor((p[x][2] - lo) * scale));
      ia = std::min(std::max(ia, 0), nb - 1);
      ib = std::min(std::max(ib, 0), nb - 1);
      ++counts[ia * nb + ib];
      ++count;
    }
  }
  if (count == 0) return h;
  for (int i = 0; i < dim(); ++i) h[i] = static_cast<float>(counts[i]) / static_cast<float>(count);
  return h;
}

}  // namespace mop::features
