#pragma once
//! \file action_planner.hpp
//! Next-best-view planning (sec. 3.5.2): among candidate target viewpoints reachable by the
//! arm, pick the one whose action a = target − current maximises the expected information gain
//! (Eq. 25–29), or its fast surrogate, the variance of the expected observations across
//! hypotheses (Eq. 30–32). Random exploration is the baseline of sec. 3.6.

#include <functional>
#include <vector>

#include "mop/active/particle_filter.hpp"

namespace mop::active {

enum class PlanningCriterion {
  kExpectedEntropy,  //!< Eq. (29), sampled observations
  kVariance,         //!< Eq. (30)-(31)
  kRandom,           //!< a random reachable viewpoint (the dissertation's baseline)
};

//! How the candidate target viewpoints are searched.
enum class CandidateSearch {
  //! Sec. 3.6: a raster of rows × cols (elevation × azimuth) cells over the reachable region,
  //! the most promising cells split 3 × 3 recursively until actions are distinguished to
  //! ±resolution.
  kRecursiveRaster,
  kGrid,  //!< a flat grid with spacing candidate_step
};

struct RasterSearchOptions {
  int rows = 9;                      //!< elevation cells of the first raster (sec. 3.6: 9)
  int cols = 14;                     //!< azimuth cells of the first raster (sec. 3.6: 14)
  double resolution = deg2rad(1.0);  //!< stop when a cell's half-size is ≤ this (±1°) [rad]
  int keep = 4;                      //!< cells refined at every level
  void validate() const;
};

struct RasterSearchResult {
  Viewpoint best;
  double utility = -1e300;
  //! every evaluated cell centre with its utility (coarse raster first)
  std::vector<std::pair<Viewpoint, double>> evaluated;
};

//! Maximises `utility` over `region` by the recursive raster of sec. 3.6. Candidates for which
//! `utility` returns −∞ (or NaN) are skipped; with none left, `best` is the region's centre and
//! utility −1e300.
RasterSearchResult recursiveRasterSearch(const ViewRegion& region,
                                         const RasterSearchOptions& options,
                                         const std::function<double(const Viewpoint&)>& utility);

struct ActionPlannerOptions {
  //! Expected information gain (Eq. 25-29), the objective of sec. 3.5.2; the dissertation ran its
  //! evaluation with the faster variance surrogate (Eq. 30), which plans worse on the rendered
  //! rig (docs/active.md).
  PlanningCriterion criterion = PlanningCriterion::kExpectedEntropy;
  CandidateSearch search = CandidateSearch::kRecursiveRaster;
  RasterSearchOptions raster;
  double candidate_step = deg2rad(10.0);  //!< kGrid: spacing of candidate target viewpoints [rad]
  int sampled_particles = 300;  //!< M̂: particles drawn ∝ w to evaluate a candidate (sec. 3.6: 300)
  int sampled_observations = 16;  //!< M of Eq. (27) for the entropy criterion
  //! Expected-entropy predictions from the keyframe mixture (sampled observations are keyframes
  //! drawn from the mixture at the moved hypotheses, rated with the filter's mixture likelihood)
  //! instead of the interpolated views; used while the memory has at most this many keyframes
  //! (it keeps their n × n distances), 0 = never.
  int mixture_prediction_max_keyframes = 0;
  double alpha = 1.0;              //!< κ for pairs of hypotheses on different objects (Eq. 31)
  double beta = 0.1;               //!< κ for pairs on the same object (Eq. 31)
  double min_move = deg2rad(5.0);  //!< candidates closer than this to the current view are skipped
  //! Candidates closer than this [rad] to a viewpoint already visited in the trial are skipped:
  //! the filter takes every view's feature noise as independent, so a view seen again would be
  //! counted as new evidence although it repeats the same segmentation and appearance (docs/
  //! active.md, "Round 13: revisits"); 0 = off. 20° chosen over {0, 20°} on boxes24, cups-dots
  //! and mesh8 (seed 1; better or equal on each) and confirmed on seed 2.
  double revisit_angle = deg2rad(20.0);
  std::uint64_t seed = 7;
  void validate() const;
};

struct PlannedAction {
  Viewpoint target;   //!< measured (hand-frame) viewpoint to go to
  double dtheta = 0;  //!< action a: target − current
  double dphi = 0;
  double utility = 0;  //!< expected information gain (entropy) or spread (variance)
  //! utility of every candidate, for heat maps like Fig. 40/41
  std::vector<std::pair<Viewpoint, double>> candidates;
};

class ActionPlanner {
 public:
  explicit ActionPlanner(const ActionPlannerOptions& options = {});
  //! Plans from the robot's current measured viewpoint within the reachable region; `visited`
  //! are the measured viewpoints of the trial's earlier views (for revisit_angle).
  PlannedAction plan(const ParticleFilter& filter, const Viewpoint& current,
                     const ViewRegion& reachable, const std::vector<Viewpoint>& visited = {});

 private:
  double varianceUtility(const ParticleFilter& f, const std::vector<int>& idx, double dt,
                         double dp) const;
  double entropyUtility(const ParticleFilter& f, const std::vector<int>& idx, double dt, double dp);
  double mixtureEntropyUtility(const ParticleFilter& f, const std::vector<int>& idx, double dt,
                               double dp);
  ActionPlannerOptions options_;
  Rng rng_;
  std::vector<double> draws_;  // uniform numbers picking the sampled observations of one plan
  std::vector<double> draws2_;  // … and the keyframe of a hypothesis' mixture (mixture predictions)
  double current_entropy_ = 0;  // H_t of the plan under way
};

}  // namespace mop::active
