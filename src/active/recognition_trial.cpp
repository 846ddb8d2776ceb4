#include "mop/active/recognition_trial.hpp"

#include "mop/core/error.hpp"

namespace mop::active {

RecognitionModel::RecognitionModel(const ObjectMemory& mem, const ViewEstimateOptions& vo,
                                   const AppearanceClusterOptions& co)
    : memory(mem), map(mem, vo), clusters(mem, co) {}

RecognitionSession::RecognitionSession(const RecognitionModel& model, const TrialOptions& options,
                                       std::uint64_t seed)
    : model_(model), options_(options), seed_(seed) {
  reset();
}

void RecognitionSession::reset() {
  ParticleFilterOptions fo = options_.filter;
  fo.seed = deriveSeed(seed_, 2);
  ActionPlannerOptions po = options_.planner;
  po.seed = deriveSeed(seed_, 3);
  if (!options_.planned) po.criterion = PlanningCriterion::kRandom;
  filter_ = std::make_unique<ParticleFilter>(model_.map, fo);
  knn_ = std::make_unique<KnnRecognizer>(model_.memory, options_.knn_k);
  planner_ = std::make_unique<ActionPlanner>(po);
  knn_boost_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model_.memory.size()));
  views_ = 0;
  last_ = TrialStep{};
  visited_.clear();
}

bool RecognitionSession::boostsThisView() const {
  return options_.boosting && (options_.boost_views <= 0 || views_ < options_.boost_views);
}

bool RecognitionSession::needsPlanningObservation() const {
  return options_.planned && options_.recognizer == Recognizer::kKnn;
}

const TrialStep& RecognitionSession::last() const {
  if (views_ == 0) throw DataError("RecognitionSession: no view observed yet");
  return last_;
}

TrialStep RecognitionSession::observe(const Eigen::VectorXf& z, const Viewpoint& v,
                                      const Eigen::VectorXf* planning_z) {
  const bool first = views_ == 0;
  const double dt = first ? 0.0 : v.theta - last_.viewpoint.theta;
  const double dp = first ? 0.0 : wrapAngle(v.phi - last_.viewpoint.phi);
  TrialStep s;
  s.viewpoint = v;
  if (options_.recognizer == Recognizer::kParticleFilter) {
    if (first)
      filter_->initialize(z);
    else
      filter_->update(dt, dp, z);
    if (boostsThisView() && !isEmptyObservation(z))
      filter_->reweightObjects(model_.clusters.objectProbabilities(z));
    s.probabilities = filter_->objectProbabilities();
  } else {
    // Planning needs a belief over viewpoints: a kNN session that plans keeps a particle filter
    // in the background for that alone, so kNN and PF sessions differ only in the recogniser.
    if (options_.planned) {
      const Eigen::VectorXf& pz = planning_z ? *planning_z : z;
      if (first)
        filter_->initialize(pz);
      else
        filter_->update(dt, dp, pz);
    }
    if (!isEmptyObservation(z)) {
      knn_->observe(z);
      if (boostsThisView()) knn_boost_ += knn_->k() * model_.clusters.objectProbabilities(z);
    }
    Eigen::VectorXd p =
        knn_->objectProbabilities() * static_cast<double>(knn_->votesCast() + knn_->objects());
    p += knn_boost_;
    s.probabilities = p / p.sum();
  }
  s.entropy = entropyOf(s.probabilities);
  s.probabilities.maxCoeff(&s.decision);
  ++views_;
  last_ = s;
  visited_.push_back(v);
  return s;
}

PlannedAction RecognitionSession::plan(const ViewRegion& reachable) {
  if (views_ == 0) throw DataError("RecognitionSession::plan: observe a view first");
  return planner_->plan(*filter_, last_.viewpoint, reachable, visited_);
}

TrialResult runTrial(const RecognitionModel& model, InHandEnvironment& env, int object,
                     const TrialOptions& options, std::uint64_t seed) {
  if (env.objectCount() != static_cast<int>(model.memory.size()))
    throw InvalidArgument("runTrial: the environment has " + std::to_string(env.objectCount()) +
                          " objects, the memory " + std::to_string(model.memory.size()));
  env.reset(object, deriveSeed(seed, 1));
  RecognitionSession session(model, options, seed);
  TrialResult result;
  result.true_object = object;
  // One view: the recogniser's observation (a planned kNN trial takes a second image for its
  // background filter: before the recogniser's at the first view, after it at later ones).
  auto observe = [&](bool first) {
    Eigen::VectorXf z, pz;
    if (session.needsPlanningObservation() && !first) pz = env.observe();
    z = env.observe();
    const cv::Mat image = options.record_views ? env.lastImage() : cv::Mat();
    if (session.needsPlanningObservation() && first) pz = env.observe();
    TrialStep s = session.observe(z, env.measuredViewpoint(),
                                  session.needsPlanningObservation() ? &pz : nullptr);
    s.image = image;
    result.steps.push_back(s);
  };

  observe(true);
  result.views = 1;
  for (int it = 0; it < options.iterations; ++it) {
    if (options.stop_entropy > 0 && result.steps.back().entropy < options.stop_entropy) {
      // Stopped (Algorithm 1, H_t < H_des): the decision is final.
      TrialStep s = result.steps.back();
      result.steps.push_back(s);
      continue;
    }
    PlannedAction plan = session.plan(env.reachable());
    if (options.record_views) {
      result.steps.back().utility = std::move(plan.candidates);
      result.steps.back().target = plan.target;
    }
    env.moveTo(plan.target);
    observe(false);
    ++result.views;
  }
  return result;
}

}  // namespace mop::active
