#pragma once
//! \file experiment.hpp
//! The evaluations of chapter 3, run against any InHandEnvironment: learning objects by
//! exploration (sec. 3.4), recognition trials under the dissertation's conditions (sec. 3.6:
//! particle filter or kNN, planned or random views, with or without boosting), View-Transition-
//! Map recognition (sec. 3.2.4.1), and the grasp-change study (sec. 3.6.1.2).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mop/active/exploration.hpp"
#include "mop/active/recognition_trial.hpp"
#include "mop/active/view_transition_map.hpp"
#include "mop/core/json.hpp"
#include "mop/core/progress.hpp"

namespace mop::active {

//! Makes a fresh environment (one per worker thread; rendering contexts are not shareable).
using EnvironmentFactory = std::function<std::unique_ptr<InHandEnvironment>()>;

//! Runs fn(env, i) for i in [0, n) on OpenMP threads, each with its own environment from
//! make_env, advancing `bar` per item; the first exception from any thread is rethrown after
//! the loop.
void parallelWithEnvironments(const EnvironmentFactory& make_env, long n, Progress& bar,
                              const std::function<void(InHandEnvironment&, long)>& fn);

struct LearningOptions {
  int views = 120;  //!< exploration steps per object
  //! Distance of the keyframe feature (the environment's lastKeyframeFeature(), else the
  //! observation) to the last keyframe above which a view becomes a keyframe (sec. 3.2.1). On
  //! the rig's unit-norm Fourier features the median step between exploration views is
  //! 0.12–0.40 (office8, boxes24, cups-dots; docs/active.md): 0.05 keeps ~90 % of them.
  double keyframe_threshold = 0.05;
  ExplorationOptions exploration;
  //! Longest side of the thumbnail kept with each keyframe [px] (the environment's
  //! lastImage(), scaled down); 0: no thumbnails.
  int thumbnail_size = 0;
  std::uint64_t seed = 3;
  void validate() const;
};

//! Explores every object of the environment (Eq. 15–17) and keeps keyframes (sec. 3.2.1) with
//! their measured viewpoints and joint states, in exploration order (usable for VTMs too).
ObjectMemory learnObjects(const EnvironmentFactory& make_env, const std::vector<std::string>& names,
                          const LearningOptions& options, const ProgressOptions& progress = {});

//! Learns the objects `todo` (indices into `names`; object o is explored with the same seed as in
//! learnObjects, so the result does not depend on which others are learned) and hands each one
//! to `commit` in the order of `todo`, as soon as it and all before it are learned. `commit` is
//! called from one thread at a time; when it throws, learning stops and the error is rethrown.
void learnObjectsInOrder(const EnvironmentFactory& make_env, const std::vector<std::string>& names,
                         const std::vector<int>& todo, const LearningOptions& options,
                         const std::function<void(int, ObjectModel&&)>& commit,
                         const ProgressOptions& progress = {});

struct Condition {
  std::string name;  //!< e.g. "pf+planned+boost"
  TrialOptions trial;
};
//! The eight conditions: {pf, knn} × {planned, random} × {boosting off, on}.
std::vector<Condition> dissertationConditions(int iterations, const ParticleFilterOptions& filter,
                                              const ActionPlannerOptions& planner);

//! Reliability of the final decisions: trials grouped by the probability the recogniser gave
//! its decided object, with the share of them that were right.
struct ReliabilityBin {
  double lo = 0, hi = 0;  //!< probability range [lo, hi)
  int trials = 0;
  double mean_probability = 0;  //!< mean probability of the decided object in the bin
  double accuracy = 0;          //!< share of the bin's trials decided right
};

//! Calibration of a condition (docs/active.md): how often a confident decision is right.
struct Calibration {
  double entropy_threshold = 0.1;  //!< a trial is confident when its final H_t is below this [nats]
  int confident_trials = 0;
  double confident_accuracy = 0;  //!< share right among the confident trials (0 when none)
  std::vector<ReliabilityBin> reliability;
};

//! Builds the calibration of final decisions: `probability` of the decided object, its
//! `entropy` and whether it was `correct`, one entry per trial.
Calibration calibrationOf(const std::vector<double>& probability,
                          const std::vector<double>& entropy, const std::vector<bool>& correct,
                          double entropy_threshold = 0.1);

//! Probability floor of ConditionResult::log_loss: a trial that gives the true object no
//! probability at all costs -ln(1e-4) = 9.2 nats, not infinity.
inline constexpr double kLogLossFloor = 1e-4;
//! -ln max(p_true, kLogLossFloor).
double trueObjectLogLoss(double p_true);

struct ConditionResult {
  std::string name;
  int trials = 0;
  Calibration calibration;           //!< of the decisions after the last iteration
  std::vector<double> accuracy;      //!< per iteration (index 0 = first view)
  std::vector<double> mean_entropy;  //!< per iteration [nats]
  //! per iteration: mean of -ln max(P(true object), kLogLossFloor), the log loss (a proper
  //! scoring rule: it rewards being right and penalises being sure of the wrong object) [nats]
  std::vector<double> log_loss;
  Eigen::MatrixXi confusion;  //!< true object × decision after the last iteration
  std::vector<std::vector<Viewpoint>> viewpoints;  //!< visited viewpoints of each trial
};

struct RecognitionExperimentOptions {
  int trials_per_object = 10;  //!< per condition (the dissertation: 10)
  std::uint64_t seed = 5;
  void validate() const;
};

std::vector<ConditionResult> runRecognitionExperiment(const RecognitionModel& model,
                                                      const EnvironmentFactory& make_env,
                                                      const std::vector<Condition>& conditions,
                                                      const RecognitionExperimentOptions& options,
                                                      const ProgressOptions& progress = {});

struct VtmOptions {
  double match_threshold = 0.25;   //!< max distance (Eq. 7) for a keyframe match
  double verify_threshold = 0.15;  //!< max distance between reached and expected keyframe
  double alpha = 5.0;              //!< normalisation of Eq. (10)
  double min_motion = 0.2;         //!< minimum transition length (joint-space norm) [rad]
  int verifications = 15;          //!< successful verifications per trial (sec. 3.2.4.1)
  int max_steps = 60;              //!< give up after this many motions
  void validate() const;
};

struct VtmTrialResult {
  int decision = -1;       //!< object with the highest accumulated score (-1: none)
  Eigen::VectorXd scores;  //!< Σ V per object (Eq. 10)
  int verified = 0, failed = 0, steps = 0;
};

VtmTrialResult runVtmTrial(const std::vector<ViewTransitionMap>& maps, InHandEnvironment& env,
                           int object, const VtmOptions& options, std::uint64_t seed);

//! Results as JSON (curves and confusion matrices with object names).
Json toJson(const ConditionResult& r, const std::vector<std::string>& names);
Json toJson(const Calibration& c);
//! The inverse of toJson(ConditionResult): a condition of `objects` objects (a square confusion
//! matrix, per-iteration curves of one length, [θ, φ] viewpoints in degrees); IoError naming
//! `where` and the field otherwise.
ConditionResult conditionResultFromJson(const Json& j, std::size_t objects,
                                        const std::string& where);
Calibration calibrationFromJson(const Json& j, const std::string& where);

}  // namespace mop::active
