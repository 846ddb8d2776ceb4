#pragma once
//! \file action_planner.hpp
//! Next-best-view planning (sec. 3.5.2): among candidate target viewpoints reachable by the
//! arm, pick the one whose action a = target − current maximises the expected information gain
//! (Eq. 25–29), or its fast surrogate, the variance of the expected observations across
//! hypotheses (Eq. 30–32). Random exploration is the baseline of sec. 3.6.

#include <vector>

#include "mop/active/particle_filter.hpp"

namespace mop::active {

enum class PlanningCriterion {
  kExpectedEntropy,  //!< Eq. (29), sampled observations
  kVariance,         //!< Eq. (30)-(31)
  kRandom,           //!< a random reachable viewpoint (the dissertation's baseline)
};

struct ActionPlannerOptions {
  PlanningCriterion criterion = PlanningCriterion::kVariance;
  double candidate_step = deg2rad(10.0);  //!< spacing of candidate target viewpoints [rad]
  int sampled_particles = 200;  //!< M̂: particles drawn ∝ w to evaluate a candidate
  int sampled_observations = 16;  //!< M of Eq. (27) for the entropy criterion
  double alpha = 1.0;  //!< κ for pairs of hypotheses on different objects (Eq. 31)
  double beta = 0.1;   //!< κ for pairs on the same object (Eq. 31)
  double min_move = deg2rad(5.0);  //!< candidates closer than this to the current view are skipped
  std::uint64_t seed = 7;
  void validate() const;
};

struct PlannedAction {
  Viewpoint target;    //!< measured (hand-frame) viewpoint to go to
  double dtheta = 0;   //!< action a: target − current
  double dphi = 0;
  double utility = 0;  //!< expected information gain (entropy) or spread (variance)
  //! utility of every candidate, for heat maps like Fig. 40/41
  std::vector<std::pair<Viewpoint, double>> candidates;
};

class ActionPlanner {
 public:
  explicit ActionPlanner(const ActionPlannerOptions& options = {});
  //! Plans from the robot's current measured viewpoint within the reachable region.
  PlannedAction plan(const ParticleFilter& filter, const Viewpoint& current,
                     const ViewRegion& reachable);

 private:
  double varianceUtility(const ParticleFilter& f, const std::vector<int>& idx, double dt,
                         double dp) const;
  double entropyUtility(const ParticleFilter& f, const std::vector<int>& idx, double dt,
                        double dp);
  ActionPlannerOptions options_;
  Rng rng_;
};

}  // namespace mop::active
