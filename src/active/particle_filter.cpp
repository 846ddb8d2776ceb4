#include "mop/active/particle_filter.hpp"

#include <algorithm>
#include <cmath>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"

namespace mop::active {

void ParticleFilterOptions::validate() const {
  requireField(particles_per_object >= 1, "ParticleFilterOptions.particles_per_object",
               particles_per_object, "must be >= 1");
  requireField(motion_noise >= 0, "ParticleFilterOptions.motion_noise", motion_noise,
               "must be >= 0");
  requireField(likelihood_sigma >= 0 && std::isfinite(likelihood_sigma),
               "ParticleFilterOptions.likelihood_sigma", likelihood_sigma,
               "must be >= 0 (0 = learned from the object memory)");
  requireField((tail_dof >= 0 && std::isfinite(tail_dof)) || tail_dof == kLearnedTailDof,
               "ParticleFilterOptions.tail_dof", tail_dof,
               "must be >= 0 (0 = Gaussian) or kLearnedTailDof (-1)");
  requireField(learned_tail_scale > 0 && std::isfinite(learned_tail_scale),
               "ParticleFilterOptions.learned_tail_scale", learned_tail_scale, "must be > 0");
  requireField(outside_distance >= 0 && std::isfinite(outside_distance),
               "ParticleFilterOptions.outside_distance", outside_distance, "must be >= 0");
  requireField(outside_margin >= 0 && outside_margin <= kPi, "ParticleFilterOptions.outside_margin",
               outside_margin, "must be in [0, pi]");
  requireField(redraw_fraction >= 0 && redraw_fraction < 1, "ParticleFilterOptions.redraw_fraction",
               redraw_fraction, "must be in [0, 1)");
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
  rated_ = map_.region().grown(options_.outside_margin);
  const ObservationSpread& learned = options_.observation == ObservationModel::kKeyframeMixture
                                         ? map_.mixtureSpread()
                                         : map_.observationSpread();
  nu_ = options_.tail_dof;
  if (nu_ == ParticleFilterOptions::kLearnedTailDof) {
    if (learned.distances.empty())
      throw InvalidArgument(
          "ParticleFilter: the observation tail cannot be learned (the object memory has no two "
          "distinct keyframes of one object); set ParticleFilterOptions.tail_dof >= 0");
    nu_ = options_.learned_tail_scale * learned.fitTailDof(defaultTailDofCandidates());
  }
  sigma_ = options_.likelihood_sigma > 0 ? options_.likelihood_sigma : learned.scale(nu_);
  if (!(sigma_ > 0))
    throw InvalidArgument(
        "ParticleFilter: the observation width cannot be learned (the object memory has no two "
        "distinct keyframes of one object); set ParticleFilterOptions.likelihood_sigma");
}

double ParticleFilter::likelihoodOfDistance(double d) const {
  const double r2 = d * d / (sigma_ * sigma_);
  if (nu_ <= 0) return std::exp(-0.5 * r2);
  const double nu = nu_;
  const double x = 1.0 + r2 / nu;
  // x^(−(ν+1)/2) without pow() for the tails the planner's inner loop meets most: the learned
  // tails of the presets (ν = 1.5, 2.5, 5: exponents 1.25, 1.75, 3; 15, the box world's), Cauchy
  // ν = 1 and ν = 3.
  if (nu == 1.5) return 1.0 / (x * std::sqrt(std::sqrt(x)));
  if (nu == 2.5) return 1.0 / (x * std::sqrt(x) * std::sqrt(std::sqrt(x)));
  if (nu == 5.0) return 1.0 / (x * x * x);
  if (nu == 15.0) {  // half the lightest fitted tail (30): exponent 8
    const double x2 = x * x, x4 = x2 * x2;
    return 1.0 / (x4 * x4);
  }
  if (nu == 1.0) return 1.0 / x;
  if (nu == 3.0) return 1.0 / (x * x);
  return std::pow(x, -0.5 * (nu + 1.0));
}

double ParticleFilter::interpolatedLikelihood(int o, const Viewpoint& v,
                                              const Eigen::VectorXf& z) const {
  if (!rates(v)) return likelihoodOfDistance(options_.outside_distance);
  return likelihoodOfDistance(std::sqrt(static_cast<double>(map_.squaredDistance(o, v, z))));
}

ParticleFilter::Evaluator ParticleFilter::evaluator(const Eigen::VectorXf& z) const {
  checkDimension(z);
  Evaluator e;
  e.f_ = this;
  e.z_ = &z;
  if (options_.observation == ObservationModel::kKeyframeMixture) {
    std::vector<float> d;
    map_.keyframeDistances(z, d);
    e.per_keyframe_.resize(d.size());
    for (std::size_t k = 0; k < d.size(); ++k) e.per_keyframe_[k] = likelihoodOfDistance(d[k]);
    // Particles share cells (the more so as the filter converges): each cell's mixture once.
    e.per_cell_.assign(static_cast<std::size_t>(map_.cells()), -1.0f);
  }
  return e;
}

double ParticleFilter::Evaluator::operator()(int o, const Viewpoint& v) const {
  if (!f_->rates(v)) return f_->likelihoodOfDistance(f_->options_.outside_distance);
  if (f_->options_.observation == ObservationModel::kKeyframeMixture) {
    const auto c = static_cast<std::size_t>(f_->map_.cellOf(o, v));
    if (per_cell_[c] < 0)
      per_cell_[c] = static_cast<float>(f_->map_.mixtureOfCell(static_cast<int>(c), per_keyframe_));
    return per_cell_[c];
  }
  return f_->interpolatedLikelihood(o, v, *z_);
}

double ParticleFilter::likelihood(int o, const Viewpoint& v, const Eigen::VectorXf& z) const {
  return evaluator(z)(o, v);
}

void ParticleFilter::checkDimension(const Eigen::VectorXf& z) const {
  if (z.size() != map_.dim())
    throw DataError("ParticleFilter: observation has dimension " + std::to_string(z.size()) +
                    ", the object memory " + std::to_string(map_.dim()));
}

bool isEmptyObservation(const Eigen::VectorXf& z) { return !(z.cwiseAbs().sum() > 0); }

void ParticleFilter::initialize(const Eigen::VectorXf& z0) {
  const Evaluator like = evaluator(z0);
  const bool empty = isEmptyObservation(z0);
  const int K = map_.objectCount();
  const int per = options_.particles_per_object;
  particles_.clear();
  particles_.reserve(static_cast<std::size_t>(per) * K);
  for (int k = 0; k < K; ++k)
    for (int n = 0; n < per; ++n) {
      Particle p;
      p.object = k;
      p.viewpoint = map_.region().sample(rng_);
      p.weight = empty ? 1.0 : like(k, p.viewpoint);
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

void ParticleFilter::redraw() {
  // The belief becomes (1 − ρ) · belief + ρ · uniform over (object, viewpoint): m particles,
  // picked at random, are replaced by uniform draws carrying ρ/m each; the others keep their
  // relative weights and share 1 − ρ.
  const double rho = options_.redraw_fraction;
  const std::size_t N = particles_.size();
  const auto m = static_cast<std::size_t>(std::lround(rho * static_cast<double>(N)));
  if (rho <= 0 || m == 0 || m >= N) return;
  const int K = map_.objectCount();
  std::vector<char> fresh(N, 0);
  for (std::size_t n = 0; n < m; ++n) {
    std::size_t i;
    do i = static_cast<std::size_t>(rng_.uniformInt(0, static_cast<std::int64_t>(N) - 1));
    while (fresh[i]);
    fresh[i] = 1;
  }
  double kept = 0;
  for (std::size_t i = 0; i < N; ++i)
    if (!fresh[i]) kept += particles_[i].weight;
  for (std::size_t i = 0; i < N; ++i) {
    Particle& p = particles_[i];
    if (fresh[i]) {
      p.object = static_cast<int>(rng_.uniformInt(0, K - 1));
      p.viewpoint = map_.region().sample(rng_);
      p.weight = rho / static_cast<double>(m);
    } else {
      p.weight = kept > 0 ? p.weight * (1 - rho) / kept : (1 - rho) / static_cast<double>(N - m);
    }
  }
}

void ParticleFilter::update(double dtheta, double dphi, const Eigen::VectorXf& z) {
  if (particles_.empty()) throw DataError("ParticleFilter::update before initialize");
  const Evaluator like = evaluator(z);
  const std::size_t N = particles_.size();
  // Prediction, Eq. (20).
  for (Particle& p : particles_) {
    p.viewpoint.theta += dtheta + options_.motion_noise * normal_(rng_);
    p.viewpoint.phi += dphi + options_.motion_noise * normal_(rng_);
    if (p.viewpoint.theta < 0) {  // over the pole: reflect
      p.viewpoint.theta = -p.viewpoint.theta;
      p.viewpoint.phi += kPi;
    }
  }
  redraw();
  if (isEmptyObservation(z)) {  // nothing was seen (segmentation found no object): predict only
    normalise();
    return;
  }
  // Weighting, Eq. (21)-(22): w̃ = w_{t-1} · p(z_t | x̃).
  scratch_.resize(N);
  std::vector<double> prior(N);
  for (std::size_t i = 0; i < N; ++i) {
    Particle& p = particles_[i];
    prior[i] = p.weight;
    scratch_[i] = like(p.object, p.viewpoint);
    p.weight *= scratch_[i];
  }
  normalise();
  // Resampling (systematic scheme): indices ∝ the current likelihood (sec. 3.5.1) or ∝ the
  // posterior weight (textbook SIR).
  const bool by_posterior = options_.resampling == ResamplingScheme::kPosterior;
  double total = 0;
  for (std::size_t i = 0; i < N; ++i) total += by_posterior ? particles_[i].weight : scratch_[i];
  if (!(total > 0)) return;  // no usable likelihood: keep the weighted set as it is
  std::vector<Particle> next;
  next.reserve(N);
  const double step = total / N;
  double u = rng_.uniform(0, step);
  double c = by_posterior ? particles_[0].weight : scratch_[0];
  std::size_t j = 0;
  for (std::size_t i = 0; i < N; ++i) {
    while (u > c && j + 1 < N) {
      ++j;
      c += by_posterior ? particles_[j].weight : scratch_[j];
    }
    Particle p = particles_[j];
    switch (options_.resampling) {
      case ResamplingScheme::kCurrentLikelihood:
        p.weight = prior[j];  // w̃_j / p(z|x̃_j): drawn ∝ p(z|x̃), so Σ w per object is the posterior
        break;
      case ResamplingScheme::kAsPrinted:
        break;  // keeps w̃_j: the current view is counted by the draw and by the weight
      case ResamplingScheme::kPosterior:
        p.weight = 1.0;
        break;
    }
    next.push_back(p);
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
