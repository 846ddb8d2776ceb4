#include "mop/active/action_planner.hpp"

#include <algorithm>
#include <cmath>

#include "mop/core/check.hpp"

namespace mop::active {

void ActionPlannerOptions::validate() const {
  requireField(candidate_step > 0, "ActionPlannerOptions.candidate_step", candidate_step, "must be > 0");
  requireField(sampled_particles >= 2, "ActionPlannerOptions.sampled_particles", sampled_particles,
               "must be >= 2");
  requireField(sampled_observations >= 1, "ActionPlannerOptions.sampled_observations",
               sampled_observations, "must be >= 1");
  requireField(alpha >= 0, "ActionPlannerOptions.alpha", alpha, "must be >= 0");
  requireField(beta >= 0, "ActionPlannerOptions.beta", beta, "must be >= 0");
}

ActionPlanner::ActionPlanner(const ActionPlannerOptions& options)
    : options_(options), rng_(options.seed) {
  options_.validate();
}

namespace {
// Draws n particle indices with probability ∝ weight (systematic sampling).
std::vector<int> sampleByWeight(const std::vector<Particle>& ps, int n, Rng& rng) {
  std::vector<int> idx;
  idx.reserve(n);
  const double step = 1.0 / n;
  double u = rng.uniform(0, step), c = ps[0].weight;
  std::size_t j = 0;
  for (int i = 0; i < n; ++i) {
    while (u > c && j + 1 < ps.size()) c += ps[++j].weight;
    idx.push_back(static_cast<int>(j));
    u += step;
  }
  return idx;
}
}  // namespace

double ActionPlanner::varianceUtility(const ParticleFilter& f, const std::vector<int>& idx,
                                      double dt, double dp) const {
  // Eq. (30)-(32): D = Σ_i Σ_j ‖z̃_i − z̃_j‖² κ_ij, with κ = α across objects and β within one.
  // Σ over all pairs of ‖z_i − z_j‖² = 2 n Σ‖z_i‖² − 2 ‖Σ z_i‖², per group and overall.
  const ViewEstimateMap& map = f.map();
  const int d = map.dim(), K = map.objectCount();
  Eigen::VectorXd total = Eigen::VectorXd::Zero(d);
  Eigen::MatrixXd per_object = Eigen::MatrixXd::Zero(d, K);
  Eigen::VectorXd sq = Eigen::VectorXd::Zero(K);
  Eigen::VectorXi count = Eigen::VectorXi::Zero(K);
  double sq_total = 0;
  for (int i : idx) {
    const Particle& p = f.particles()[i];
    const Viewpoint v = p.viewpoint.moved(dt, dp);
    // A hypothesis moved off the learned part of the sphere predicts nothing (sec. 3.5.1).
    if (!map.inRegion(v)) continue;
    const float* z = map.at(p.object, v);
    const Eigen::Map<const Eigen::VectorXf> zf(z, d);
    const Eigen::VectorXd zd = zf.cast<double>();
    total += zd;
    per_object.col(p.object) += zd;
    const double s = zd.squaredNorm();
    sq[p.object] += s;
    sq_total += s;
    ++count[p.object];
  }
  const double n = static_cast<double>(count.sum());
  const double all_pairs = 2 * n * sq_total - 2 * total.squaredNorm();
  double within = 0;
  for (int k = 0; k < K; ++k)
    if (count[k] > 1) within += 2 * count[k] * sq[k] - 2 * per_object.col(k).squaredNorm();
  return options_.alpha * (all_pairs - within) + options_.beta * within;
}

double ActionPlanner::entropyUtility(const ParticleFilter& f, const std::vector<int>& idx,
                                     double dt, double dp) {
  // Eq. (27)-(29): expected entropy after the action, observations z_m sampled from V_est at the
  // propagated positions of particles drawn ∝ w; p(z_m|a) = 1/M. Utility = H_t − E[H_{t+1}].
  const ViewEstimateMap& map = f.map();
  const int K = map.objectCount(), d = map.dim();
  const int M = options_.sampled_observations;
  // Observations can only be predicted by hypotheses that stay on the learned sphere.
  std::vector<int> inside;
  for (int i : idx)
    if (map.inRegion(f.particles()[i].viewpoint.moved(dt, dp))) inside.push_back(i);
  if (inside.empty()) return 0.0;
  std::vector<int> obs(M);
  for (int m = 0; m < M; ++m) obs[m] = inside[rng_.uniformInt(0, static_cast<int>(inside.size()) - 1)];
  double expected = 0;
  Eigen::VectorXd P(K);
  for (int m = 0; m < M; ++m) {
    const Particle& pm = f.particles()[obs[m]];
    const float* zp = map.at(pm.object, pm.viewpoint.moved(dt, dp));
    const Eigen::VectorXf z = Eigen::Map<const Eigen::VectorXf>(zp, d);
    P.setZero();
    for (int i : idx) {
      const Particle& p = f.particles()[i];
      P[p.object] += f.likelihood(p.object, p.viewpoint.moved(dt, dp), z);
    }
    const double s = P.sum();
    if (s > 0) P /= s;
    expected += entropyOf(P) / M;
  }
  return f.entropy() - expected;
}

PlannedAction ActionPlanner::plan(const ParticleFilter& filter, const Viewpoint& current,
                                  const ViewRegion& reachable) {
  reachable.validate();
  PlannedAction best;
  const auto grid = reachable.grid(options_.candidate_step);
  if (options_.criterion == PlanningCriterion::kRandom || filter.particles().empty()) {
    Viewpoint t = reachable.sample(rng_);
    for (int tries = 0; tries < 100 && angleBetween(t, current) < options_.min_move; ++tries)
      t = reachable.sample(rng_);
    best.target = t;
  } else {
    const std::vector<int> idx = sampleByWeight(filter.particles(), options_.sampled_particles, rng_);
    best.utility = -1e300;
    for (const Viewpoint& t : grid) {
      if (angleBetween(t, current) < options_.min_move) continue;
      const double dt = t.theta - current.theta, dp = wrapAngle(t.phi - current.phi);
      const double u = options_.criterion == PlanningCriterion::kVariance
                           ? varianceUtility(filter, idx, dt, dp)
                           : entropyUtility(filter, idx, dt, dp);
      best.candidates.emplace_back(t, u);
      if (u > best.utility) {
        best.utility = u;
        best.target = t;
      }
    }
    if (best.candidates.empty()) best.target = reachable.sample(rng_);
  }
  best.dtheta = best.target.theta - current.theta;
  best.dphi = wrapAngle(best.target.phi - current.phi);
  return best;
}

}  // namespace mop::active
