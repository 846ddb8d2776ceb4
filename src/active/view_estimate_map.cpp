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
    const int k = std::min<int>(options_.k, static_cast<int>(kfs.size()));
    std::vector<std::pair<double, int>> dist(kfs.size());
    for (int i = 0; i < nt_; ++i)
      for (int j = 0; j < np_; ++j) {
        const Viewpoint v{std::min(r.theta_min + i * options_.grid_step, r.theta_max),
                          std::min(r.phi_min + j * options_.grid_step, r.phi_max)};
        for (std::size_t n = 0; n < kfs.size(); ++n) dist[n] = {angleBetween(v, kfs[n].viewpoint), static_cast<int>(n)};
        std::partial_sort(dist.begin(), dist.begin() + k, dist.end());
        // Inverse-distance weights; an exact keyframe hit takes all the weight.
        float* out = &data_[((static_cast<std::size_t>(o) * nt_ + i) * np_ + j) * dim_];
        if (dist[0].first < 1e-9) {
          const auto& f = kfs[dist[0].second].feature;
          std::copy(f.data(), f.data() + dim_, out);
          continue;
        }
        double wsum = 0;
        for (int n = 0; n < k; ++n) wsum += 1.0 / dist[n].first;
        for (int n = 0; n < k; ++n) {
          const float w = static_cast<float>((1.0 / dist[n].first) / wsum);
          const auto& f = kfs[dist[n].second].feature;
          for (int d = 0; d < dim_; ++d) out[d] += w * f[d];
        }
      }
  }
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
