// Local self-similarity (Shechtman & Irani 2007), sec. 2.4.1.3. See self_similarity.hpp.

#include "mop/features/self_similarity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/features/options_json.hpp"
#include "object_image.hpp"
#include "self_similarity_kernel.hpp"

namespace mop::features {

void SelfSimilarityOptions::validate() const {
  requireField(patch_size >= 1 && patch_size % 2 == 1 && patch_size <= 15, "selfsim.patch_size",
               patch_size, "must be odd and in [1, 15]");
  requireField(radius >= 2 && radius <= 100, "selfsim.radius", radius, "must be in [2, 100]");
  requireField(angular_bins >= 1 && angular_bins <= 64, "selfsim.angular_bins", angular_bins,
               "must be in [1, 64]");
  requireField(radial_bins >= 1 && radial_bins <= 32, "selfsim.radial_bins", radial_bins,
               "must be in [1, 32]");
  requireField(std::isfinite(inner_radius) && inner_radius > 0 && inner_radius < radius,
               "selfsim.inner_radius", inner_radius, "must be in (0, radius)");
  requireField(grid_step >= 1, "selfsim.grid_step", grid_step, "must be >= 1");
  requireField(std::isfinite(noise_sigma) && noise_sigma > 0, "selfsim.noise_sigma", noise_sigma,
               "must be finite and > 0");
  requireField(dense_radius >= 1, "selfsim.dense_radius", dense_radius, "must be >= 1");
  requireField(homogeneous_threshold >= 0 && homogeneous_threshold <= 1,
               "selfsim.homogeneous_threshold", homogeneous_threshold, "must be in [0, 1]");
}

Json SelfSimilarityOptions::toJson() const {
  return {{"patch_size", patch_size},
          {"radius", radius},
          {"angular_bins", angular_bins},
          {"radial_bins", radial_bins},
          {"inner_radius", inner_radius},
          {"grid_step", grid_step},
          {"noise_sigma", noise_sigma},
          {"dense_radius", dense_radius},
          {"homogeneous_threshold", homogeneous_threshold}};
}

SelfSimilarityOptions SelfSimilarityOptions::fromJson(const Json& j, const std::string& where) {
  rejectUnknownOptions(j,
                       {"patch_size", "radius", "angular_bins", "radial_bins", "inner_radius",
                        "grid_step", "noise_sigma", "dense_radius", "homogeneous_threshold"},
                       where);
  SelfSimilarityOptions o;
  readOption(j, "patch_size", o.patch_size, where);
  readOption(j, "radius", o.radius, where);
  readOption(j, "angular_bins", o.angular_bins, where);
  readOption(j, "radial_bins", o.radial_bins, where);
  readOption(j, "inner_radius", o.inner_radius, where);
  readOption(j, "grid_step", o.grid_step, where);
  readOption(j, "noise_sigma", o.noise_sigma, where);
  readOption(j, "dense_radius", o.dense_radius, where);
  readOption(j, "homogeneous_threshold", o.homogeneous_threshold, where);
  o.validate();
  return o;
}

SelfSimilarity::SelfSimilarity(SelfSimilarityOptions options) : options_(options) {
  options_.validate();
  const int R = options_.radius, nA = options_.angular_bins, nR = options_.radial_bins;
  const double log_span = std::log(R / options_.inner_radius);
  const double per_angle = 2 * CV_PI / nA;
  std::vector<int> members(options_.dim(), 0);
  auto radialBin = [&](double r) {
    const int b = static_cast<int>(std::floor(nR * std::log(r / options_.inner_radius) / log_span));
    return std::clamp(b, 0, nR - 1);
  };
  for (int dy = -R; dy <= R; ++dy) {
    const int w = static_cast<int>(std::floor(std::sqrt(static_cast<double>(R * R - dy * dy))));
    Row row{dy, w, {}, {}};
    for (int dx = -w; dx <= w; ++dx) {
      const int r2 = dx * dx + dy * dy;
      if (r2 == 0) continue;
      if (r2 > options_.dense_radius * options_.dense_radius && ((dx & 1) || (dy & 1))) continue;
      const double r = std::sqrt(static_cast<double>(r2));
      // Angle from +x towards +y (image rows down), bin 0 centred on +x.
      const double f =
          std::atan2(static_cast<double>(dy), static_cast<double>(dx)) / per_angle + 0.5;
      const double fr = std::round(f);
      int a0, a1;
      if (std::fabs(f - fr) < 1e-9) {  // on an edge: both neighbours
        a1 = ((static_cast<int>(fr) % nA) + nA) % nA;
        a0 = (a1 - 1 + nA) % nA;
      } else {
        a0 = a1 = ((static_cast<int>(std::floor(f)) % nA) + nA) % nA;
      }
      const int rb = radialBin(r);
      const Entry e{dx + w, rb * nA + a0, rb * nA + a1};
      ++members[e.bin0];
      if (e.bin1 != e.bin0) ++members[e.bin1];
      row.entries.push_back(e);
    }
    rows_.push_back(std::move(row));
  }
  // A bin with no displacement of the lattice (tiny inner bins) takes the displacement nearest
  // to its centre, so every bin is defined.
  for (int rb = 0; rb < nR; ++rb)
    for (int a = 0; a < nA; ++a) {
      if (members[rb * nA + a]) continue;
      const double rc = options_.inner_radius * std::exp((rb + 0.5) * log_span / nR);
      const double ac = a * per_angle;
      const int dx = static_cast<int>(std::lround(rc * std::cos(ac)));
      const int dy = static_cast<int>(std::lround(rc * std::sin(ac)));
      Row& row = rows_[dy + R];
      if (dx * dx + dy * dy == 0 || std::abs(dx) > row.half_width) continue;
      row.entries.push_back({dx + row.half_width, rb * nA + a, rb * nA + a});
      ++members[rb * nA + a];
    }
  for (auto& row : rows_) {
    std::sort(row.entries.begin(), row.entries.end(), [](const Entry& a, const Entry& b) {
      return a.k < b.k || (a.k == b.k && a.bin0 < b.bin0);
    });
  }
  rows_.erase(
      std::remove_if(rows_.begin(), rows_.end(), [](const Row& r) { return r.entries.empty(); }),
      rows_.end());
  for (auto& row : rows_) {  // the displacements each row needs (its entries' k)
    int lo = row.entries.front().k, hi = lo;
    bool one_parity = true;
    for (const Entry& e : row.entries) {
      lo = std::min(lo, e.k);
      hi = std::max(hi, e.k);
      one_parity = one_parity && ((e.k - row.entries.front().k) % 2 == 0);
    }
    // Rows through the auto-variance window (|dy| <= 1) keep every k of their range.
    row.stride = one_parity && std::abs(row.dy) > 1 ? 2 : 1;
    row.k0 = lo;
    row.count = (hi - lo) / row.stride + 1;
    for (Entry& e : row.entries) e.slot = (e.k - lo) / row.stride;
    // Runs of consecutive slots that count for the same bin (an entry on an angular edge is in
    // two runs, one per bin): the minimum over a run, then one update of the bin's minimum.
    std::vector<std::pair<int, int>> bin_slot;
    for (const Entry& e : row.entries) {
      bin_slot.emplace_back(e.bin0, e.slot);
      if (e.bin1 != e.bin0) bin_slot.emplace_back(e.bin1, e.slot);
    }
    std::sort(bin_slot.begin(), bin_slot.end());
    bin_slot.erase(std::unique(bin_slot.begin(), bin_slot.end()), bin_slot.end());
    for (const auto& [bin, slot] : bin_slot) {
      if (!row.runs.empty() && row.runs.back().bin == bin && row.runs.back().end == slot)
        ++row.runs.back().end;
      else
        row.runs.push_back({slot, slot + 1, bin});
    }
  }
  pad_ = R + options_.patch_size / 2 + 1;
}

SelfSimilarity::Padded SelfSimilarity::pad(const cv::Mat& padded) const {
  Padded p;
  p.all = padded;
  // Σ of squares over the patch-sized window whose top-left corner is each pixel.
  const int ps = options_.patch_size;
  cv::sqrBoxFilter(padded, p.window_sq, CV_32F, cv::Size(ps, ps), cv::Point(0, 0), false);
  const int half = (padded.cols + 1) / 2;
  p.even.create(padded.rows, half, CV_32F);
  p.odd.create(padded.rows, half, CV_32F);
  for (int y = 0; y < padded.rows; ++y) {
    const float* src = padded.ptr<float>(y);
    float* e = p.even.ptr<float>(y);
    float* o = p.odd.ptr<float>(y);
    for (int x = 0; x < half; ++x) {
      e[x] = src[2 * x];
      o[x] = 2 * x + 1 < padded.cols ? src[2 * x + 1] : 0.f;
    }
  }
  return p;
}

void SelfSimilarity::describePadded(const Padded& pi, int x, int y, float* out, bool& informative,
                                    std::vector<float>& acc) const {
  const cv::Mat& padded = pi.all;
  const int h = options_.patch_size / 2, ps = options_.patch_size, nbins = options_.dim();
  float patch[15 * 15];
  float patch_sq = 0.f;  // Σ patch²
  for (int i = 0; i < ps; ++i) {
    const float* src = padded.ptr<float>(y - h + i) + (x - h);
    for (int j = 0; j < ps; ++j) {
      patch[i * ps + j] = src[j];
      patch_sq += src[j] * src[j];
    }
  }
  std::vector<float> min_ssd(nbins, std::numeric_limits<float>::infinity());
  float var_auto = 0.f;
  const float* taps[15 * 15];
  for (const Row& row : rows_) {
    const int w = row.half_width, n = row.count;
    float* a = acc.data();
    // SSD = Σ patch² + Σ window² − 2 Σ patch·window for every needed dx of this row at once
    // (exact, see self_similarity_kernel.hpp); stride-2 rows read the even or odd columns.
    const int first = x - w - h + row.k0;  // column of k0 for j = 0
    for (int i = 0; i < ps; ++i) {
      const int r = y + row.dy - h + i;
      const float** t = taps + i * ps;
      if (row.stride == 1) {
        const float* s = padded.ptr<float>(r) + first;
        for (int j = 0; j < ps; ++j) t[j] = s + j;
      } else {  // column first + j is (first + j) / 2 of the even or odd columns
        const float* same = ((first & 1) ? pi.odd : pi.even).ptr<float>(r) + (first >> 1);
        const float* other = ((first & 1) ? pi.even : pi.odd).ptr<float>(r) + ((first + 1) >> 1);
        for (int j = 0; j < ps; ++j) t[j] = (j & 1) ? other + (j >> 1) : same + (j >> 1);
      }
    }
    detail::correlateWindows(patch, taps, ps * ps, n, a);
    const float* window_sq = pi.window_sq.ptr<float>(y + row.dy - h) + first;
    for (int k = 0; k < n; ++k) a[k] = (patch_sq + window_sq[k * row.stride]) - 2.f * a[k];
    if (row.dy >= -1 && row.dy <= 1)  // auto-variance: displacements of length <= √2
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || row.dy) var_auto = std::max(var_auto, a[w + dx - row.k0]);
    for (const Run& run : row.runs) {
      float v = a[run.begin];
      for (int k = run.begin + 1; k < run.end; ++k) v = std::min(v, a[k]);
      min_ssd[run.bin] = std::min(min_ssd[run.bin], v);  // no branch: its outcome is data
    }
  }
  const float var_noise =
      static_cast<float>(2.0 * options_.noise_sigma * options_.noise_sigma * ps * ps);
  const float inv = 1.f / std::max(var_noise, var_auto);
  float lo = 1.f, hi = 0.f;
  for (int b = 0; b < nbins; ++b) {
    out[b] = std::exp(-min_ssd[b] * inv);  // max of S over the bin = S at the min SSD
    lo = std::min(lo, out[b]);
    hi = std::max(hi, out[b]);
  }
  informative = lo <= options_.homogeneous_threshold;
  if (hi - lo < 1e-6f) {  // flat correlation surface: defined as zero
    std::fill(out, out + nbins, 0.f);
    informative = false;
    return;
  }
  const float s = 1.f / (hi - lo);
  for (int b = 0; b < nbins; ++b) out[b] = (out[b] - lo) * s;  // stretch to [0, 1]
}

bool SelfSimilarity::describeAt(const cv::Mat& gray, cv::Point p, float* out) const {
  if (gray.type() != CV_8UC1) throw DataError("self-similarity: expected a CV_8UC1 image");
  if (p.x < 0 || p.y < 0 || p.x >= gray.cols || p.y >= gray.rows)
    throw InvalidArgument("self-similarity: point outside the image");
  cv::Mat f, padded;
  gray.convertTo(f, CV_32F);
  cv::copyMakeBorder(f, padded, pad_, pad_, pad_, pad_, cv::BORDER_REFLECT_101);
  std::vector<float> acc(2 * options_.radius + 1);
  bool informative = false;
  describePadded(pad(padded), p.x + pad_, p.y + pad_, out, informative, acc);
  return informative;
}

cv::Mat SelfSimilarity::computeGray(const cv::Mat& gray, const cv::Mat& mask) const {
  if (gray.type() != CV_8UC1) throw DataError("self-similarity: expected a CV_8UC1 image");
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != gray.size()))
    throw DataError("self-similarity: mask must be CV_8UC1 of the image's size");
  cv::Mat out(0, options_.dim(), CV_32F);
  if (gray.empty()) return out;
  cv::Mat f, padded;
  gray.convertTo(f, CV_32F);
  // Beyond the image: background (0) when a mask says what the object is, else the image
  // mirrored (the whole image is the object).
  if (mask.empty())
    cv::copyMakeBorder(f, padded, pad_, pad_, pad_, pad_, cv::BORDER_REFLECT_101);
  else
    cv::copyMakeBorder(f, padded, pad_, pad_, pad_, pad_, cv::BORDER_CONSTANT, 0);
  const int step = options_.grid_step;
  std::vector<float> acc(2 * options_.radius + 1), d(options_.dim());
  const Padded pi = pad(padded);
  // Grid centred in the image: offsets so the margins left and right are equal.
  const int x0 = ((gray.cols - 1) % step) / 2, y0 = ((gray.rows - 1) % step) / 2;
  for (int y = y0; y < gray.rows; y += step)
    for (int x = x0; x < gray.cols; x += step) {
      if (!mask.empty() && !mask.at<std::uint8_t>(y, x)) continue;
      bool informative = false;
      describePadded(pi, x + pad_, y + pad_, d.data(), informative, acc);
      if (informative) out.push_back(cv::Mat(1, options_.dim(), CV_32F, d.data()));
    }
  return out;
}

cv::Mat SelfSimilarity::computeLocal(const ObjectView& view) const {
  detail::checkColorView(view, "selfsim");
  const detail::GrayObject g = detail::grayObject(view, 0);
  if (g.roi.empty()) return cv::Mat(0, options_.dim(), CV_32F);
  return computeGray(g.gray, view.mask.empty() ? cv::Mat() : g.mask);
}

}  // namespace mop::features
