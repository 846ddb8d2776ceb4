#include "mop/features/d2_shape_distribution.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "mop/core/check.hpp"
#include "mop/core/rng.hpp"
#include "mop/features/options_json.hpp"
#include "surface_points.hpp"

namespace mop::features {

void D2Options::validate() const {
  requireField(bins >= 1, "D2Options.bins", bins, "must be >= 1");
  requireField(std::isfinite(max_distance) && max_distance > 0, "D2Options.max_distance",
               max_distance, "must be a finite distance > 0 [m]");
  requireField(num_pairs >= 1, "D2Options.num_pairs", num_pairs, "must be >= 1");
}

Json D2Options::toJson() const {
  return {{"bins", bins}, {"max_distance", max_distance}, {"num_pairs", num_pairs}};
}

D2Options D2Options::fromJson(const Json& j, const std::string& where) {
  rejectUnknownOptions(j, {"bins", "max_distance", "num_pairs"}, where);
  D2Options o;
  readOption(j, "bins", o.bins, where);
  readOption(j, "max_distance", o.max_distance, where);
  readOption(j, "num_pairs", o.num_pairs, where);
  o.validate();
  return o;
}

D2ShapeDistribution::D2ShapeDistribution(D2Options options) : options_(options) {
  options_.validate();
}

std::vector<float> D2ShapeDistribution::compute(const ObjectView& view) const {
  detail::checkPointView(view, "d2");
  const std::vector<Eigen::Vector3f> pts = detail::collectObjectPoints(view, 1);
  const int bins = options_.bins;
  std::vector<float> hist(static_cast<std::size_t>(bins), 0.0f);
  if (pts.size() < 2) return hist;

  // Pair s is drawn from the counter-based SplitMix64 stream of the view's seed: its 64 random
  // bits are mixSeed(key + s·γ) (the SplitMix64 output for state key + s·γ), so the histogram does
  // not depend on how pairs are spread over threads, and a pair costs one hash instead of a
  // Mersenne-Twister step (whose state refills were 5 % of the scene pipeline's time).
  constexpr std::uint64_t kGamma = 0x9e3779b97f4a7c15ULL;
  const std::uint64_t key = deriveSeed(view.seed, 0);
  const int num_pairs = options_.num_pairs;
  const std::uint64_t n = pts.size();
  const float scale = static_cast<float>(bins / options_.max_distance);  // [bins / m]
  std::vector<std::int64_t> counts(static_cast<std::size_t>(bins), 0);

#pragma omp parallel
  {
    std::vector<std::int64_t> local(static_cast<std::size_t>(bins), 0);
#pragma omp for schedule(static)
    for (int s = 0; s < num_pairs; ++s) {
      const std::uint64_t r = mixSeed(key + static_cast<std::uint64_t>(s) * kGamma);
      // Two indices in [0, n) from the two 32-bit halves (multiply-shift; bias < n / 2^32).
      const std::size_t i = static_cast<std::size_t>(((r & 0xffffffffULL) * n) >> 32);
      const std::size_t j = static_cast<std::size_t>(((r >> 32) * n) >> 32);
      if (i == j) continue;
      const float d = (pts[i] - pts[j]).norm();  // [m]
      const int b = std::min(static_cast<int>(d * scale), bins - 1);
      ++local[static_cast<std::size_t>(b)];
    }
#pragma omp critical
    for (int b = 0; b < bins; ++b)
      counts[static_cast<std::size_t>(b)] += local[static_cast<std::size_t>(b)];
  }

  std::int64_t total = 0;
  for (auto c : counts) total += c;
  if (total == 0) return hist;
  for (int b = 0; b < bins; ++b)
    hist[static_cast<std::size_t>(b)] =
        static_cast<float>(static_cast<double>(counts[static_cast<std::size_t>(b)]) / total);
  return hist;
}

}  // namespace mop::features
