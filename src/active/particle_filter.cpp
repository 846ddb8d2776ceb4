#include "mop/active/particle_filter.hpp"

#include <algorithm>
#include <cmath>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"

namespace mop::active {

void ParticleFilterOptions::validate() const {
  requireField(particles >= 1, "ParticleFilterOptions.particles", particles, "must be >= 1");
  requireField(motion_noise >= 0, "ParticleFilterOptions.motion_noise", motion_noise, "must be >= 0");
  requireField(likelihood_sigma > 0, "ParticleFilterOptions.likelihood_sigma", likelihood_sigma,
               "must be > 0");
  requireField(likelihood_floor >= 0 && likelihood_floor < 1, "ParticleFilterOptions.likelihood_floor",
               likelihood_floor, "must be in [0, 1)");
  requireField(outside_likelihood >= 0 && outside_likelihood < 1,
               "ParticleFilterOptions.outside_likelihood", outside_likelihood, "must be in [0, 1)");
}

double entropyOf(const Eigen::VectorXd& p) {
  double h = 0;
  for (int k = 0; k < p.size(); ++k)
    if (p[k] > 0) h -= p[k] * std::log(p[k]);
  return h;
}

ParticleFilter::ParticleFilter(const ViewEstimateMap& map, const ParticleFilterOptions& options)
    : map_(map), options_(options), rng_(options.seed) {
  options_.validate();
}

double ParticleFilter::likelihood(int o, const Viewpoint& v, const Eigen::VectorXf& z) const {
  if (!map_.inRegion(v)) return options_.outside_likelihood;
  const double d2 = map_.squaredDistance(o, v, z);
  const double s = options_.likelihood_sigma;
  return std::max(std::exp(-d2 / (2 * s * s)), options_.likelihood_floor);
}

void ParticleFilter::initialize(const Eigen::VectorXf& z0) {
  if (z0.size() != map_.dim())
    throw DataError("ParticleFilter: observation has dimension " + std::to_string(z0.size()) +
                    ", the object memory " + std::to_string(map_.dim()));
  const int K = map_.objectCount();
  const int per = std::max(1, options_.particles / K);
  particles_.clear();
  particles_.reserve(static_cast<std::size_t>(per) * K);
  for (int k = 0; k < K; ++k)
    for (int n = 0; n < per; ++n) {
      Particle p;
      p.object = k;
      p.viewpoint = map_.region().sample(rng_);
      p.weight = likelihood(k, p.viewpoint, z0);
      particles_.push_back(p);
    }
  normalise();
}

void ParticleFilter::normalise() {
  double s = 0;
  for (const auto& p : particles_) s += p.weight;
  if (!(s > 0) || !std::isfinite(s)) {
    for (auto& p : particles_) p.weight = 1.0 / particles_.size();
    return;
  }
  for (auto& p : particles_) p.weight /= s;
}

void ParticleFilter::update(double dtheta, double dphi, const Eigen::VectorXf& z) {
  if (particles_.empty()) throw DataError("ParticleFilter::update before initialize");
  if (z.size() != map_.dim())
    throw DataError("ParticleFilter: observation has dimension " + std::to_string(z.size()) +
                    ", the object memory " + std::to_string(map_.dim()));
  const std::size_t N = particles_.size();
  scratch_.resize(N);
  // Prediction, Eq. (20), and weighting, Eq. (21)-(22).
  for (std::size_t i = 0; i < N; ++i) {
    Particle& p = particles_[i];
    p.viewpoint.theta += dtheta + rng_.normal(0, options_.motion_noise);
    p.viewpoint.phi += dphi + rng_.normal(0, options_.motion_noise);
    if (p.viewpoint.theta < 0) {  // over the pole: reflect
      p.viewpoint.theta = -p.viewpoint.theta;
      p.viewpoint.phi += kPi;
    }
    const double l = likelihood(p.object, p.viewpoint, z);
    scratch_[i] = l;
    p.weight *= l;
  }
  normalise();
  // Resampling proportional to the current likelihood only (sec. 3.5.1), systematic scheme.
  double lsum = 0;
  for (double l : scratch_) lsum += l;
  std::vector<Particle> next;
  next.reserve(N);
  const double step = lsum / N;
  double u = rng_.uniform(0, step), c = scratch_[0];
  std::size_t j = 0;
  for (std::size_t i = 0; i < N; ++i) {
    while (u > c && j + 1 < N) c += scratch_[++j];
    next.push_back(particles_[j]);
    u += step;
  }
  particles_.swap(next);
  normalise();
}

void ParticleFilter::reweightObjects(const Eigen::VectorXd& factor) {
  if (factor.size() != map_.objectCount())
    throw InvalidArgument("reweightObjects: factor has " + std::to_string(factor.size()) +
                          " entries for " + std::to_string(map_.objectCount()) + " objects");
  for (auto& p : particles_) p.weight *= std::max(factor[p.object], 0.0);
  normalise();
}

Eigen::VectorXd ParticleFilter::objectProbabilities() const {
  Eigen::VectorXd P = Eigen::VectorXd::Zero(map_.objectCount());
  double s = 0;
  for (const auto& p : particles_) {
    P[p.object] += p.weight;
    s += p.weight;
  }
  if (s > 0) P /= s;
  return P;
}

double ParticleFilter::entropy() const { return entropyOf(objectProbabilities()); }

int ParticleFilter::mostProbableObject() const {
  Eigen::Index k = 0;
  objectProbabilities().maxCoeff(&k);
  return static_cast<int>(k);
}

}  // namespace mop::active
