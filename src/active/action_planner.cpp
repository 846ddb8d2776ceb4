#include "mop/active/action_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mop/core/check.hpp"

namespace mop::active {

void RasterSearchOptions::validate() const {
  requireField(rows >= 1, "RasterSearchOptions.rows", rows, "must be >= 1");
  requireField(cols >= 1, "RasterSearchOptions.cols", cols, "must be >= 1");
  requireField(resolution > 0, "RasterSearchOptions.resolution", resolution, "must be > 0 [rad]");
  requireField(keep >= 1, "RasterSearchOptions.keep", keep, "must be >= 1");
}

RasterSearchResult recursiveRasterSearch(const ViewRegion& region,
                                         const RasterSearchOptions& options,
                                         const std::function<double(const Viewpoint&)>& utility) {
  region.validate();
  options.validate();
  struct Cell {
    double theta, phi, half_theta, half_phi, utility;
  };
  RasterSearchResult res;
  res.best = {0.5 * (region.theta_min + region.theta_max), 0.5 * (region.phi_min + region.phi_max)};
  auto evaluate = [&](Cell& c) {
    const Viewpoint v{c.theta, c.phi};
    const double u = utility(v);
    c.utility = std::isfinite(u) ? u : -std::numeric_limits<double>::infinity();
    if (!std::isfinite(u)) return;
    res.evaluated.emplace_back(v, u);
    if (u > res.utility) {
      res.utility = u;
      res.best = v;
    }
  };
  const double ht = 0.5 * (region.theta_max - region.theta_min) / options.rows;
  const double hp = 0.5 * (region.phi_max - region.phi_min) / options.cols;
  std::vector<Cell> level;
  for (int i = 0; i < options.rows; ++i)
    for (int j = 0; j < options.cols; ++j)
      level.push_back(
          {region.theta_min + (2 * i + 1) * ht, region.phi_min + (2 * j + 1) * hp, ht, hp, 0});
  for (auto& c : level) evaluate(c);
  while (std::max(level.front().half_theta, level.front().half_phi) > options.resolution) {
    // Keep the most promising cells (finite utility), split each 3 × 3.
    std::sort(level.begin(), level.end(),
              [](const Cell& a, const Cell& b) { return a.utility > b.utility; });
    std::vector<Cell> next;
    for (std::size_t n = 0; n < level.size() && n < static_cast<std::size_t>(options.keep); ++n) {
      const Cell& c = level[n];
      if (!std::isfinite(c.utility)) break;
      const double t3 = c.half_theta / 3, p3 = c.half_phi / 3;
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b) {
          Cell s{c.theta + 2 * a * t3, c.phi + 2 * b * p3, t3, p3, c.utility};
          if (a != 0 || b != 0) evaluate(s);  // the centre was evaluated at the level above
          next.push_back(s);
        }
    }
    if (next.empty()) break;
    level.swap(next);
  }
  return res;
}

void ActionPlannerOptions::validate() const {
  raster.validate();
  requireField(candidate_step > 0, "ActionPlannerOptions.candidate_step", candidate_step,
               "must be > 0");
  requireField(sampled_particles >= 2, "ActionPlannerOptions.sampled_particles", sampled_particles,
               "must be >= 2");
  requireField(sampled_observations >= 1, "ActionPlannerOptions.sampled_observations",
               sampled_observations, "must be >= 1");
  requireField(alpha >= 0, "ActionPlannerOptions.alpha", alpha, "must be >= 0");
  requireField(beta >= 0, "ActionPlannerOptions.beta", beta, "must be >= 0");
  requireField(mixture_prediction_max_keyframes >= 0,
               "ActionPlannerOptions.mixture_prediction_max_keyframes",
               mixture_prediction_max_keyframes, "must be >= 0");
  requireField(revisit_angle >= 0 && revisit_angle <= kPi, "ActionPlannerOptions.revisit_angle",
               revisit_angle, "must be in [0, pi]");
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
  // Accumulators only for the objects the sampled hypotheses are on (≤ M̂ of them, whatever K).
  const ViewEstimateMap& map = f.map();
  const int d = map.dim();
  Eigen::VectorXd total = Eigen::VectorXd::Zero(d);
  std::vector<std::pair<int, int>> slots;  // (object, accumulator slot), sorted by object
  Eigen::MatrixXd per_object(d, 0);
  std::vector<double> sq;
  std::vector<int> count;
  double sq_total = 0;
  for (int i : idx) {
    const Particle& p = f.particles()[i];
    const Viewpoint v = p.viewpoint.moved(dt, dp);
    // A hypothesis moved off the learned part of the sphere predicts nothing (sec. 3.5.1).
    if (!f.rates(v)) continue;
    auto it = std::lower_bound(slots.begin(), slots.end(), std::make_pair(p.object, -1));
    int slot;
    if (it != slots.end() && it->first == p.object) {
      slot = it->second;
    } else {
      slot = static_cast<int>(sq.size());
      slots.insert(it, {p.object, slot});
      per_object.conservativeResize(d, slot + 1);
      per_object.col(slot).setZero();
      sq.push_back(0);
      count.push_back(0);
    }
    const Eigen::Map<const Eigen::VectorXf> zf(map.at(p.object, v), d);
    const Eigen::VectorXd zd = zf.cast<double>();
    total += zd;
    per_object.col(slot) += zd;
    const double s = zd.squaredNorm();
    sq[static_cast<std::size_t>(slot)] += s;
    sq_total += s;
    ++count[static_cast<std::size_t>(slot)];
  }
  double n = 0;
  for (int c : count) n += c;
  const double all_pairs = 2 * n * sq_total - 2 * total.squaredNorm();
  double within = 0;
  for (std::size_t k = 0; k < count.size(); ++k)
    if (count[k] > 1)
      within +=
          2 * count[k] * sq[k] - 2 * per_object.col(static_cast<Eigen::Index>(k)).squaredNorm();
  return options_.alpha * (all_pairs - within) + options_.beta * within;
}

double ActionPlanner::mixtureEntropyUtility(const ParticleFilter& f, const std::vector<int>& idx,
                                            double dt, double dp) {
  // Eq. (27)-(29) with the filter's own observation model: each sampled observation z_m is a
  // keyframe drawn from the mixture of a moved hypothesis, and every hypothesis rates it by its
  // mixture likelihood Σ_e w_e f(‖F_e − z_m‖), from the precomputed keyframe distances.
  const ViewEstimateMap& map = f.map();
  const int K = map.objectCount();
  const int M = static_cast<int>(draws_.size());
  const std::vector<float>& D = map.keyframePairDistances();
  const auto n_kf = static_cast<std::size_t>(map.keyframeCount());
  std::vector<int> cell(idx.size(), -1), inside;
  for (std::size_t r = 0; r < idx.size(); ++r) {
    const Particle& p = f.particles()[static_cast<std::size_t>(idx[r])];
    const Viewpoint v = p.viewpoint.moved(dt, dp);
    if (!f.rates(v)) continue;
    cell[r] = map.cellOf(p.object, v);
    inside.push_back(static_cast<int>(r));
  }
  if (inside.empty()) return 0.0;
  const double outside = f.likelihoodOfDistance(f.options().outside_distance);
  double expected = 0;
  Eigen::VectorXd P(K);
  for (int m = 0; m < M; ++m) {
    const auto pick =
        std::min(static_cast<std::size_t>(draws_[static_cast<std::size_t>(m)] * inside.size()),
                 inside.size() - 1);
    const int c = cell[static_cast<std::size_t>(inside[pick])];
    // The keyframe of that cell's mixture at the second uniform number.
    double u = draws2_[static_cast<std::size_t>(m)], acc = 0;
    int k = map.entryKeyframe(map.cellBegin(c));
    for (int e = map.cellBegin(c); e < map.cellEnd(c); ++e) {
      acc += map.entryWeight(e);
      k = map.entryKeyframe(e);
      if (u <= acc) break;
    }
    const float* dk = &D[static_cast<std::size_t>(k) * n_kf];
    P.setZero();
    for (std::size_t r = 0; r < idx.size(); ++r) {
      const int obj = f.particles()[static_cast<std::size_t>(idx[r])].object;
      if (cell[r] < 0) {
        P[obj] += outside;
        continue;
      }
      double l = 0;
      for (int e = map.cellBegin(cell[r]); e < map.cellEnd(cell[r]); ++e)
        l += map.entryWeight(e) *
             f.likelihoodOfDistance(dk[static_cast<std::size_t>(map.entryKeyframe(e))]);
      P[obj] += l;
    }
    const double s = P.sum();
    if (s > 0) P /= s;
    expected += entropyOf(P) / M;
  }
  return current_entropy_ - expected;
}

double ActionPlanner::entropyUtility(const ParticleFilter& f, const std::vector<int>& idx,
                                     double dt, double dp) {
  // Eq. (27)-(29): expected entropy after the action, observations z_m sampled from V_est at the
  // propagated positions of particles drawn ∝ w; p(z_m|a) = 1/M. Utility = H_t − E[H_{t+1}].
  // The same uniform numbers pick the sampled hypotheses for every candidate of one plan
  // (common random numbers), so candidates differ by their action, not by the draw.
  const ViewEstimateMap& map = f.map();
  const int K = map.objectCount(), d = map.dim();
  const int M = static_cast<int>(draws_.size());
  const int n = static_cast<int>(idx.size());
  // Expected views of the moved hypotheses (rows); those off the learned sphere predict nothing.
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> X(n, d);
  std::vector<int> inside, object(static_cast<std::size_t>(n));
  std::vector<char> in(static_cast<std::size_t>(n), 0);
  for (int r = 0; r < n; ++r) {
    const Particle& p = f.particles()[static_cast<std::size_t>(idx[static_cast<std::size_t>(r)])];
    const Viewpoint v = p.viewpoint.moved(dt, dp);
    object[static_cast<std::size_t>(r)] = p.object;
    if (!f.rates(v)) {
      X.row(r).setZero();
      continue;
    }
    X.row(r) = Eigen::Map<const Eigen::RowVectorXf>(map.at(p.object, v), d);
    in[static_cast<std::size_t>(r)] = 1;
    inside.push_back(r);
  }
  if (inside.empty()) return 0.0;
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Z(M, d);
  for (int m = 0; m < M; ++m) {
    const auto pick =
        std::min(static_cast<std::size_t>(draws_[static_cast<std::size_t>(m)] * inside.size()),
                 inside.size() - 1);
    Z.row(m) = X.row(inside[pick]);
  }
  // Squared distances of every sampled observation to every hypothesis: one matrix product
  // (lazy: a product this small must not start Eigen's OpenMP-parallel GEMM, whose thread
  // start-up costs more than the product).
  const Eigen::VectorXf xn = X.rowwise().squaredNorm(), zn = Z.rowwise().squaredNorm();
  const Eigen::MatrixXf ZX = Z.lazyProduct(X.transpose());
  const Eigen::MatrixXf D2 = ((-2.0f * ZX).colwise() + zn).rowwise() + xn.transpose();
  const double outside = f.likelihoodOfDistance(f.options().outside_distance);
  double expected = 0;
  Eigen::VectorXd P(K);
  for (int m = 0; m < M; ++m) {
    P.setZero();
    for (int r = 0; r < n; ++r)
      P[object[static_cast<std::size_t>(r)]] +=
          in[static_cast<std::size_t>(r)]
              ? f.likelihoodOfDistance(std::sqrt(std::max(D2(m, r), 0.0f)))
              : outside;
    const double s = P.sum();
    if (s > 0) P /= s;
    expected += entropyOf(P) / M;
  }
  return current_entropy_ - expected;
}

PlannedAction ActionPlanner::plan(const ParticleFilter& filter, const Viewpoint& current,
                                  const ViewRegion& reachable,
                                  const std::vector<Viewpoint>& visited) {
  reachable.validate();
  PlannedAction best;
  if (options_.criterion == PlanningCriterion::kRandom || filter.particles().empty()) {
    Viewpoint t = reachable.sample(rng_);
    for (int tries = 0; tries < 100 && angleBetween(t, current) < options_.min_move; ++tries)
      t = reachable.sample(rng_);
    best.target = t;
  } else {
    const std::vector<int> idx =
        sampleByWeight(filter.particles(), options_.sampled_particles, rng_);
    current_entropy_ = filter.entropy();  // H_t of Eq. (25), once per plan
    draws_.resize(static_cast<std::size_t>(options_.sampled_observations));
    for (double& u : draws_) u = rng_.uniform(0, 1);
    draws2_.resize(draws_.size());
    for (double& u : draws2_) u = rng_.uniform(0, 1);
    const bool mixture = filter.options().observation == ObservationModel::kKeyframeMixture &&
                         filter.map().keyframeCount() <= options_.mixture_prediction_max_keyframes;
    auto utility = [&](const Viewpoint& t) {
      if (angleBetween(t, current) < options_.min_move)
        return -std::numeric_limits<double>::infinity();
      if (options_.revisit_angle > 0)
        for (const Viewpoint& s : visited)
          if (angleBetween(t, s) < options_.revisit_angle)
            return -std::numeric_limits<double>::infinity();
      const double dt = t.theta - current.theta, dp = wrapAngle(t.phi - current.phi);
      if (options_.criterion == PlanningCriterion::kVariance)
        return varianceUtility(filter, idx, dt, dp);
      return mixture ? mixtureEntropyUtility(filter, idx, dt, dp)
                     : entropyUtility(filter, idx, dt, dp);
    };
    if (options_.search == CandidateSearch::kRecursiveRaster) {
      RasterSearchResult r = recursiveRasterSearch(reachable, options_.raster, utility);
      best.candidates = std::move(r.evaluated);
      best.target = r.best;
      best.utility = r.utility;
    } else {
      best.utility = -1e300;
      for (const Viewpoint& t : reachable.grid(options_.candidate_step)) {
        const double u = utility(t);
        if (!std::isfinite(u)) continue;
        best.candidates.emplace_back(t, u);
        if (u > best.utility) {
          best.utility = u;
          best.target = t;
        }
      }
    }
    if (best.candidates.empty()) best.target = reachable.sample(rng_);
  }
  best.dtheta = best.target.theta - current.theta;
  best.dphi = wrapAngle(best.target.phi - current.phi);
  return best;
}

}  // namespace mop::active
