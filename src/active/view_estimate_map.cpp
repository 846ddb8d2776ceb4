#include "mop/active/view_estimate_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"

namespace mop::active {

void ViewEstimateOptions::validate() const {
  requireField(grid_step > 0 && grid_step < kPi, "ViewEstimateOptions.grid_step", grid_step,
               "must be in (0, pi)");
  requireField(k >= 1, "ViewEstimateOptions.k", k, "must be >= 1");
  requireField(neighbourhood > 0 && neighbourhood < kPi, "ViewEstimateOptions.neighbourhood",
               neighbourhood, "must be in (0, pi) [rad]");
  region.validate();
}

namespace {

// The viewpoint of grid cell (i, j) of the region at `step`, the last row and column on the
// region's border.
Viewpoint gridCell(const ViewRegion& r, double step, int i, int j) {
  return {std::min(r.theta_min + i * step, r.theta_max), std::min(r.phi_min + j * step, r.phi_max)};
}

// The V_est rule (sec. 3.5.1): the k keyframes nearest to v in angle, weighted by inverse
// angular distance (an exact hit takes all the weight); keyframe `exclude` is left out.
// Adds the interpolated feature to out[0..dim); `dist` is scratch space.
void interpolateKeyframes(const std::vector<Keyframe>& kfs, const Viewpoint& v, int k, int exclude,
                          int dim, std::vector<std::pair<double, int>>& dist, float* out) {
  dist.clear();
  for (std::size_t n = 0; n < kfs.size(); ++n)
    if (static_cast<int>(n) != exclude)
      dist.emplace_back(angleBetween(v, kfs[n].viewpoint), static_cast<int>(n));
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

// rms, median and the distances themselves from leave-one-out squared distances.
ObservationSpread spreadOfSquaredDistances(std::vector<double> d2) {
  ObservationSpread out;
  out.samples = static_cast<int>(d2.size());
  for (double v : d2) out.distances.push_back(static_cast<float>(std::sqrt(v)));
  if (d2.empty()) return out;
  double sum = 0;
  for (double v : d2) sum += v;
  out.rms = std::sqrt(sum / d2.size());
  std::nth_element(d2.begin(), d2.begin() + d2.size() / 2, d2.end());
  out.median = std::sqrt(d2[d2.size() / 2]);
  return out;
}

}  // namespace

double ObservationSpread::scale(double nu) const {
  if (distances.empty()) return 0;
  if (nu <= 0) return rms;
  // EM for the scale of a zero-centred Student-t: w_i = (ν + 1) / (ν + d_i²/σ²),
  // σ² ← mean(w_i d_i²); started at the rms, converges monotonically.
  double s2 = std::max(rms * rms, 1e-12);
  for (int it = 0; it < 200; ++it) {
    double acc = 0;
    for (float d : distances) acc += (nu + 1) * d * d / (nu + d * d / s2);
    const double next = std::max(acc / distances.size(), 1e-12);
    const bool done = std::abs(next - s2) < 1e-10 * s2;
    s2 = next;
    if (done) break;
  }
  return std::sqrt(s2);
}

double ObservationSpread::logLikelihood(double nu, double sigma) const {
  if (!(sigma > 0)) throw InvalidArgument("ObservationSpread::logLikelihood: sigma must be > 0");
  const double n = static_cast<double>(distances.size());
  double sum = 0;
  if (nu <= 0) {
    // half-normal: 2 / (σ √(2π)) exp(−d² / 2σ²)
    for (float d : distances) sum += static_cast<double>(d) * d;
    return n * (std::log(2.0) - std::log(sigma) - 0.5 * std::log(2 * kPi)) -
           0.5 * sum / (sigma * sigma);
  }
  // half-t: 2 Γ((ν+1)/2) / (Γ(ν/2) √(νπ) σ) (1 + d² / (ν σ²))^(−(ν+1)/2)
  for (float d : distances) sum += std::log1p(static_cast<double>(d) * d / (nu * sigma * sigma));
  const double norm = std::log(2.0) + std::lgamma(0.5 * (nu + 1)) - std::lgamma(0.5 * nu) -
                      0.5 * std::log(nu * kPi) - std::log(sigma);
  return n * norm - 0.5 * (nu + 1) * sum;
}

double ObservationSpread::fitTailDof(const std::vector<double>& candidates) const {
  if (distances.empty())
    throw InvalidArgument("ObservationSpread::fitTailDof: no leave-one-out distances");
  if (candidates.empty()) throw InvalidArgument("ObservationSpread::fitTailDof: no candidates");
  double best = candidates.front(), best_ll = -std::numeric_limits<double>::infinity();
  for (double nu : candidates) {
    if (!(nu >= 0) || !std::isfinite(nu))
      throw InvalidArgument("ObservationSpread::fitTailDof: candidate nu = " + std::to_string(nu) +
                            ": must be >= 0 and finite");
    const double s = scale(nu);
    if (!(s > 0)) continue;
    const double ll = logLikelihood(nu, s);
    if (ll > best_ll) {
      best_ll = ll;
      best = nu;
    }
  }
  return best;
}

const std::vector<double>& defaultTailDofCandidates() {
  static const std::vector<double> c{0.5, 1, 1.5, 2, 3, 5, 10, 30};
  return c;
}

ObservationSpread estimateObservationSpread(const ObjectMemory& memory, int k) {
  if (k < 1)
    throw InvalidArgument("estimateObservationSpread: k = " + std::to_string(k) + ": must be >= 1");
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
  return spreadOfSquaredDistances(std::move(d2));
}

ObservationSpread estimateMixtureSpread(const ObjectMemory& memory, double neighbourhood) {
  if (!(neighbourhood > 0))
    throw InvalidArgument("estimateMixtureSpread: neighbourhood must be > 0");
  std::vector<double> d2;
  for (const auto& obj : memory.objects()) {
    const auto& kfs = obj.keyframes;
    if (kfs.size() < 2) continue;
    for (std::size_t i = 0; i < kfs.size(); ++i) {
      double best = 1e300, nearest_angle = 1e300, nearest_d2 = 0;
      for (std::size_t j = 0; j < kfs.size(); ++j) {
        if (j == i) continue;
        const double a = angleBetween(kfs[i].viewpoint, kfs[j].viewpoint);
        const double dd = static_cast<double>((kfs[i].feature - kfs[j].feature).squaredNorm());
        if (a <= neighbourhood) best = std::min(best, dd);
        if (a < nearest_angle) {
          nearest_angle = a;
          nearest_d2 = dd;
        }
      }
      d2.push_back(best < 1e300 ? best : nearest_d2);
    }
  }
  return spreadOfSquaredDistances(std::move(d2));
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
        const Viewpoint v = gridCell(r, options_.grid_step, i, j);
        float* out = &data_[((static_cast<std::size_t>(o) * nt_ + i) * np_ + j) * dim_];
        interpolateKeyframes(kfs, v, options_.k, -1, dim_, dist, out);
      }
  }
  spread_ = estimateObservationSpread(memory, options_.k);

  // Keyframe mixture.
  const int n = static_cast<int>(memory.keyframeCount());
  kf_features_.resize(n, dim_);
  kf_object_.resize(static_cast<std::size_t>(n));
  std::vector<int> first(static_cast<std::size_t>(objects_) + 1, 0);
  int row = 0;
  for (int o = 0; o < objects_; ++o) {
    first[static_cast<std::size_t>(o)] = row;
    for (const auto& kf : memory.objects()[o].keyframes) {
      kf_features_.row(row) = kf.feature.transpose();
      kf_object_[static_cast<std::size_t>(row)] = o;
      ++row;
    }
  }
  first[static_cast<std::size_t>(objects_)] = row;
  kf_sqnorm_ = kf_features_.rowwise().squaredNorm();
  const double sa = options_.neighbourhood / 2;
  cell_start_.assign(1, 0);
  for (int o = 0; o < objects_; ++o) {
    const auto& kfs = memory.objects()[o].keyframes;
    std::vector<std::pair<double, int>> dist;
    for (int i = 0; i < nt_; ++i)
      for (int j = 0; j < np_; ++j) {
        const Viewpoint v = gridCell(r, options_.grid_step, i, j);
        dist.clear();
        for (std::size_t m = 0; m < kfs.size(); ++m)
          dist.emplace_back(angleBetween(v, kfs[m].viewpoint), static_cast<int>(m));
        std::sort(dist.begin(), dist.end());
        std::size_t take = 0;
        while (take < dist.size() && dist[take].first <= options_.neighbourhood) ++take;
        take = std::max(take,
                        std::min<std::size_t>(static_cast<std::size_t>(options_.k), dist.size()));
        double wsum = 0;
        const std::size_t begin = cell_kf_.size();
        for (std::size_t m = 0; m < take; ++m) {
          const double w = std::exp(-0.5 * dist[m].first * dist[m].first / (sa * sa)) + 1e-12;
          cell_kf_.push_back(first[static_cast<std::size_t>(o)] + dist[m].second);
          cell_w_.push_back(static_cast<float>(w));
          wsum += w;
        }
        for (std::size_t m = begin; m < cell_w_.size(); ++m)
          cell_w_[m] = static_cast<float>(cell_w_[m] / wsum);
        cell_start_.push_back(static_cast<int>(cell_kf_.size()));
      }
  }
  mixture_spread_ = estimateMixtureSpread(memory, options_.neighbourhood);
}

std::size_t ViewEstimateMap::memoryBytes() const {
  return data_.size() * sizeof(float) +
         static_cast<std::size_t>(kf_features_.size()) * sizeof(float) +
         static_cast<std::size_t>(kf_sqnorm_.size()) * sizeof(float) +
         kf_object_.size() * sizeof(int) + cell_start_.size() * sizeof(int) +
         cell_kf_.size() * sizeof(int) + cell_w_.size() * sizeof(float);
}

void ViewEstimateMap::keyframeDistances(const Eigen::VectorXf& z, std::vector<float>& out) const {
  out.resize(kf_object_.size());
  // ‖F‖² − 2 F z + ‖z‖², clamped at 0 against rounding.
  const Eigen::VectorXf d2 = (kf_sqnorm_ - 2.0f * (kf_features_ * z)).array() + z.squaredNorm();
  for (Eigen::Index k = 0; k < d2.size(); ++k)
    out[static_cast<std::size_t>(k)] = std::sqrt(std::max(d2[k], 0.0f));
}

double ViewEstimateMap::mixtureOfCell(int c, const std::vector<double>& f) const {
  double s = 0;
  for (int e = cell_start_[static_cast<std::size_t>(c)];
       e < cell_start_[static_cast<std::size_t>(c) + 1]; ++e)
    s += cell_w_[static_cast<std::size_t>(e)] *
         f[static_cast<std::size_t>(cell_kf_[static_cast<std::size_t>(e)])];
  return s;
}

const std::vector<float>& ViewEstimateMap::keyframePairDistances() const {
  std::call_once(pair_once_, [this] {
    const Eigen::Index n = kf_features_.rows();
    const Eigen::MatrixXf G = kf_features_ * kf_features_.transpose();
    pair_distances_.resize(static_cast<std::size_t>(n * n));
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j)
        pair_distances_[static_cast<std::size_t>(i * n + j)] =
            std::sqrt(std::max(kf_sqnorm_[i] + kf_sqnorm_[j] - 2 * G(i, j), 0.0f));
  });
  return pair_distances_;
}

int ViewEstimateMap::cellIndex(const Viewpoint& v) const {
  const Viewpoint c = options_.region.clamp(v);
  const ViewRegion& r = options_.region;
  const int i = std::clamp(
      static_cast<int>(std::lround((c.theta - r.theta_min) / options_.grid_step)), 0, nt_ - 1);
  const int j = std::clamp(static_cast<int>(std::lround((c.phi - r.phi_min) / options_.grid_step)),
                           0, np_ - 1);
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
