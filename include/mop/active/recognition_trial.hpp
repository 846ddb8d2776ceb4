#pragma once
//! \file recognition_trial.hpp
//! The recognition loop of sec. 3.5–3.6 against an abstract in-hand environment: observe, plan
//! (or pick a random view), turn the object, update the belief, repeat. The conditions of the
//! dissertation's evaluation — particle filter vs kNN, planned vs random, with and without
//! boosting — are options of one trial.

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "mop/active/action_planner.hpp"
#include "mop/active/appearance_clusters.hpp"
#include "mop/active/knn_recognizer.hpp"
#include "mop/active/particle_filter.hpp"

namespace mop::active {

//! A robot holding one object in front of its eye. Implemented by the analytic BoxWorld
//! environment and by the rendered in-hand simulator.
class InHandEnvironment {
 public:
  virtual ~InHandEnvironment() = default;
  virtual int objectCount() const = 0;
  //! Puts object `object` into the hand at a random reachable viewpoint (seeded).
  virtual void reset(int object, std::uint64_t seed) = 0;
  //! The viewpoint the robot measures through proprioception (Eq. 11–12) [rad].
  virtual Viewpoint measuredViewpoint() const = 0;
  //! Appearance feature of the current view.
  virtual Eigen::VectorXf observe() = 0;
  //! Turns the object so that the measured viewpoint becomes `target` (as near as the arm can).
  virtual void moveTo(const Viewpoint& target) = 0;
  virtual ViewRegion reachable() const = 0;
  //! Joint state (for View-Transition-Maps, which act in joint space) and its limits [rad].
  virtual Eigen::VectorXd joints() const = 0;
  //! Moves the arm to a joint configuration within limits(); the measured viewpoint follows.
  virtual void moveJoints(const Eigen::VectorXd& q) = 0;
  virtual Eigen::VectorXd jointMin() const = 0;
  virtual Eigen::VectorXd jointMax() const = 0;
  //! The image behind the last observation (BGR), for figures; empty where there is none.
  virtual cv::Mat lastImage() const { return {}; }
  //! The keyframe feature of the last observation (sec. 3.2.1: Fourier amplitudes of the
  //! L*a*b* planes); empty where the environment has none (the observation then decides).
  virtual Eigen::VectorXf lastKeyframeFeature() const { return {}; }
};

enum class Recognizer { kParticleFilter, kKnn };

struct TrialOptions {
  Recognizer recognizer = Recognizer::kParticleFilter;
  bool planned = true;    //!< next-best-view planning; false = random reachable viewpoints
  bool boosting = false;  //!< global appearance clusters (sec. 3.5.3)
  //! Boost only the first `boost_views` views (0 = every view, as sec. 3.5.3 reads). The
  //! clusters' P(o|z) comes from the same view as the filter's likelihood, so boosting every
  //! view counts each view twice (docs/active.md, "Boosting counts each view twice").
  int boost_views = 0;
  int iterations = 15;  //!< views after the first one
  //! Algorithm 1's stop "until H_t < H_des" [nats]: the trial ends once the entropy falls below
  //! it (the remaining steps repeat the final belief); 0 = always run all iterations.
  double stop_entropy = 0;
  int knn_k = 3;  //!< neighbours of the kNN baseline (sec. 3.6: 3)
  //! Keep every view's image and the planner's rated candidates in the steps (for figures).
  bool record_views = false;
  ParticleFilterOptions filter;
  ActionPlannerOptions planner;
};

struct TrialStep {
  Viewpoint viewpoint;            //!< measured viewpoint of the observation
  Eigen::VectorXd probabilities;  //!< object probabilities after it
  double entropy = 0;             //!< [nats]
  int decision = -1;              //!< most probable object
  // With TrialOptions::record_views:
  cv::Mat image;  //!< the eye's view (BGR)
  //! the planner's candidates after this view (target viewpoint, utility) and its choice
  std::vector<std::pair<Viewpoint, double>> utility;
  Viewpoint target;
};

struct TrialResult {
  int true_object = -1;
  std::vector<TrialStep> steps;  //!< iterations + 1 entries (the first view included)
  int views = 0;                 //!< views taken (fewer than steps with the entropy stop)
};

//! Shared per-memory state: the view estimate map and (when boosting) the appearance clusters.
struct RecognitionModel {
  RecognitionModel(const ObjectMemory& memory, const ViewEstimateOptions& view_options,
                   const AppearanceClusterOptions& cluster_options);
  const ObjectMemory& memory;
  ViewEstimateMap map;
  AppearanceClusters clusters;
};

//! One recognition in steps (sec. 3.5, Algorithm 1), driven by the caller (runTrial, a robot, the
//! ROS node): observe() each view with the viewpoint the robot measured there, plan() the next
//! one. The recogniser, boosting and the planner are those of TrialOptions; the filter and the
//! planner are seeded from `seed` as runTrial seeds them (deriveSeed(seed, 2) and (seed, 3)), so
//! a session fed a trial's observations reproduces the trial. The model must outlive it.
class RecognitionSession {
 public:
  RecognitionSession(const RecognitionModel& model, const TrialOptions& options,
                     std::uint64_t seed);
  //! Starts a new object: the next observe() initialises the belief (seeds restart).
  void reset();
  //! One view: the feature z observed at the measured viewpoint v. The first view after
  //! construction or reset() initialises the belief (Eq. 19); every later one moves it by the
  //! measured change of viewpoint since the previous view and weights it by z (Eq. 20-22).
  //! `planning_z`: what a planned kNN session's background filter sees of the view (runTrial
  //! takes a second image; null = z). Returns the step (viewpoint, probabilities, entropy,
  //! decision).
  TrialStep observe(const Eigen::VectorXf& z, const Viewpoint& v,
                    const Eigen::VectorXf* planning_z = nullptr);
  //! The next viewpoint to turn the object to, from the last observed one, within `reachable`
  //! (a random reachable one with TrialOptions::planned = false). DataError before observe().
  PlannedAction plan(const ViewRegion& reachable);
  //! Views observed since the start or reset().
  int views() const { return views_; }
  const TrialStep& last() const;
  const TrialOptions& options() const { return options_; }
  //! True when planned kNN: runTrial gives its background filter an image of its own.
  bool needsPlanningObservation() const;

 private:
  bool boostsThisView() const;  // boosting on and within TrialOptions::boost_views
  const RecognitionModel& model_;
  TrialOptions options_;
  std::uint64_t seed_;
  std::unique_ptr<ParticleFilter> filter_;
  std::unique_ptr<KnnRecognizer> knn_;
  std::unique_ptr<ActionPlanner> planner_;
  // kNN boosting: the cluster estimate P(o|z) of every view adds soft votes (k per view, the
  // weight of the view's k nearest-keyframe votes).
  Eigen::VectorXd knn_boost_;
  int views_ = 0;
  TrialStep last_;
  std::vector<Viewpoint> visited_;  // measured viewpoints of the views so far
};

TrialResult runTrial(const RecognitionModel& model, InHandEnvironment& env, int object,
                     const TrialOptions& options, std::uint64_t seed);

}  // namespace mop::active
