#include "mop/active/view_estimate_map.hpp"

#include <algorithm>
#include <cmath>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"

namespace mop::active {

void ViewEstimateOptions::validate() const {
  requireField(grid_step > 0 && grid_step < kPi, "ViewEstimateOptions.grid_step", grid_step,
               "must be in (0, pi)");
  requireField(k >= 1, "ViewEstimateOptions.k", k, "must be >= 1");
  region.validate();
}

namespace {

// The V_est rule (sec. 3.5.1): the k keyframes nearest to v in angle, weighted by inverse
// angular distance (an exact hit takes all the weight); keyframe `exclude` is left out.
// Adds the interpolated feature to out[0..dim); `dist` is scratch space.
void interpolateKeyframes(const std::vector<Keyframe>& kfs, const Viewpoint& v, int k, int exclude,
                          int dim, std::vector<std::pair<double, int>>& dist, float* out) {
  dist.clear();
  for (std::size_t n = 0; n < kfs.size(); ++n)
    if (static_cast<int>(n) != exclude) dist.emplace_back(angleBetween(v, kfs[n].viewpoint), static_cast<int>(n));
  k = std::min<int>(k, static_cast<int>(dist.size()));
  if (k == 0) return;
  std::partial_sort(dist.begin(), dist.begin() + k, dist.end());
  if (dist[0].first < 1e-9) {
    const auto& f = kfs[dist[0].second].feature;
    for (int d = 0; d < dim; ++d) out[d] += f[d];
    return;
  }
  double wsum = 0;
  for (int n = 0; n < k; ++n) wsum += 1.0 / dist[n].first;
  for (int n = 0; n < k; ++n) {
    const float w = static_cast<float>((1.0 / dist[n].first) / wsum);
    const auto& f = kfs[dist[n].second].feature;
    for (int d = 0; d < dim; ++d) out[d] += w * f[d];
  }
}

}  // namespace

ObservationSpread estimateObservationSpread(const ObjectMemory& memory, int k) {
  if (k < 1) throw InvalidArgument("estimateObservationSpread: k = " + std::to_string(k) + ": must be >= 1");
  const int dim = memory.featureDim();
  std::vector<double> d2;
  std::vector<std::pair<double, int>> dist;
  std::vector<float> est(static_cast<std::size_t>(std::max(dim, 0)));
  for (const auto& obj : memory.objects()) {
    if (obj.keyframes.size() < 2) continue;
    for (std::size_t i = 0; i < obj.keyframes.size(); ++i) {
      std::fill(est.begin(), est.end(), 0.0f);
      interpolateKeyframes(obj.keyframes, obj.keyframes[i].viewpoint, k, static_cast<int>(i), dim,
                           dist, est.data());
      double s = 0;
      for (int d = 0; d < dim; ++d) {
        const double t = est[d] - obj.keyframes[i].feature[d];
        s += t * t;
      }
      d2.push_back(s);
    }
  }
  ObservationSpread out;
  out.samples = static_cast<int>(d2.size());
  if (d2.empty()) return out;
  double sum = 0;
  for (double v : d2) sum += v;
  out.rms = std::sqrt(sum / d2.size());
  std::nth_element(d2.begin(), d2.begin() + d2.size() / 2, d2.end());
  out.median = std::sqrt(d2[d2.size() / 2]);
  return out;
}

ViewEstimateMap::ViewEstimateMap(const ObjectMemory& memory, const ViewEstimateOptions& options)
    : options_(options) {
  options_.validate();
  if (memory.size() == 0) throw InvalidArgument("ViewEstimateMap: the object memory is empty");
  objects_ = static_cast<int>(memory.size());
  dim_ = memory.featureDim();
  const ViewRegion& r = options_.region;
  nt_ = static_cast<int>(std::ceil((r.theta_max - r.theta_min) / options_.grid_step)) + 1;
  np_ = static_cast<int>(std::ceil((r.phi_max - r.phi_min) / options_.grid_step)) + 1;
  data_.assign(static_cast<std::size_t>(objects_) * nt_ * np_ * dim_, 0.0f);
#pragma omp parallel for schedule(dynamic)
  for (int o = 0; o < objects_; ++o) {
    const auto& kfs = memory.objects()[o].keyframes;
    std::vector<std::pair<double, int>> dist;
    for (int i = 0; i < nt_; ++i)
      for (int j = 0; j < np_; ++j) {
        const Viewpoint v{std::min(r.theta_min + i * options_.grid_step, r.theta_max),
                          std::min(r.phi_min + j * options_.grid_step, r.phi_max)};
        float* out = &data_[((static_cast<std::size_t>(o) * nt_ + i) * np_ + j) * dim_];
        interpolateKeyframes(kfs, v, options_.k, -1, dim_, dist, out);
      }
  }
  spread_ = estimateObservationSpread(memory, options_.k);
}

int ViewEstimateMap::cellIndex(const Viewpoint& v) const {
  const Viewpoint c = options_.region.clamp(v);
  const ViewRegion& r = options_.region;
  const int i = std::clamp(static_cast<int>(std::lround((c.theta - r.theta_min) / options_.grid_step)), 0, nt_ - 1);
  const int j = std::clamp(static_cast<int>(std::lround((c.phi - r.phi_min) / options_.grid_step)), 0, np_ - 1);
  return i * np_ + j;
}

const float* ViewEstimateMap::at(int o, const Viewpoint& v) const {
  return &data_[(static_cast<std::size_t>(o) * nt_ * np_ + cellIndex(v)) * dim_];
}

float ViewEstimateMap::squaredDistance(int o, const Viewpoint& v, const Eigen::VectorXf& z) const {
  const float* e = at(o, v);
  float s = 0;
  for (int d = 0; d < dim_; ++d) {
    const float t = e[d] - z[d];
    s += t * t;
  }
  return s;
}

}  // namespace mop::active
