#include "mop/active/recognition_trial.hpp"

#include "mop/core/error.hpp"

namespace mop::active {

RecognitionModel::RecognitionModel(const ObjectMemory& mem, const ViewEstimateOptions& vo,
                                   const AppearanceClusterOptions& co)
    : memory(mem), map(mem, vo), clusters(mem, co) {}

TrialResult runTrial(const RecognitionModel& model, InHandEnvironment& env, int object,
                     const TrialOptions& options, std::uint64_t seed) {
  if (env.objectCount() != static_cast<int>(model.memory.size()))
    throw InvalidArgument("runTrial: the environment has " + std::to_string(env.objectCount()) +
                          " objects, the memory " + std::to_string(model.memory.size()));
  env.reset(object, deriveSeed(seed, 1));
  ParticleFilterOptions fo = options.filter;
  fo.seed = deriveSeed(seed, 2);
  ActionPlannerOptions po = options.planner;
  po.seed = deriveSeed(seed, 3);
  if (!options.planned) po.criterion = PlanningCriterion::kRandom;
  ParticleFilter filter(model.map, fo);
  KnnRecognizer knn(model.memory, options.knn_k);
  ActionPlanner planner(po);
  const bool pf = options.recognizer == Recognizer::kParticleFilter;

  TrialResult result;
  result.true_object = object;
  // kNN boosting: the cluster estimate P(o|z) of every view adds soft votes (k per view, the
  // weight of the view's k nearest-keyframe votes).
  Eigen::VectorXd knn_boost = Eigen::VectorXd::Zero(model.memory.size());
  auto record = [&]() {
    TrialStep s;
    s.viewpoint = env.measuredViewpoint();
    if (pf) {
      s.probabilities = filter.objectProbabilities();
    } else {
      Eigen::VectorXd p =
          knn.objectProbabilities() * static_cast<double>(knn.votesCast() + knn.objects());
      p += knn_boost;
      s.probabilities = p / p.sum();
    }
    s.entropy = entropyOf(s.probabilities);
    s.probabilities.maxCoeff(&s.decision);
    if (options.record_views) s.image = env.lastImage();
    result.steps.push_back(s);
  };
  auto observe = [&](bool first, double dt, double dp) {
    const Eigen::VectorXf z = env.observe();
    if (pf) {
      if (first)
        filter.initialize(z);
      else
        filter.update(dt, dp, z);
      if (options.boosting && !isEmptyObservation(z))
        filter.reweightObjects(model.clusters.objectProbabilities(z));
    } else if (!isEmptyObservation(z)) {
      knn.observe(z);
      if (options.boosting) knn_boost += knn.k() * model.clusters.objectProbabilities(z);
    }
    record();
  };

  observe(true, 0, 0);
  result.views = 1;
  for (int it = 0; it < options.iterations; ++it) {
    if (options.stop_entropy > 0 && result.steps.back().entropy < options.stop_entropy) {
      // Stopped (Algorithm 1, H_t < H_des): the decision is final.
      TrialStep s = result.steps.back();
      result.steps.push_back(s);
      continue;
    }
    const Viewpoint before = env.measuredViewpoint();
    // Planning needs a belief over viewpoints: a kNN trial that plans keeps a particle filter
    // in the background for that alone, so kNN and PF trials differ only in the recogniser.
    if (options.planned && !pf && filter.particles().empty()) filter.initialize(env.observe());
    PlannedAction plan = planner.plan(filter, before, env.reachable());
    const Viewpoint target = plan.target;
    if (options.record_views) {
      result.steps.back().utility = std::move(plan.candidates);
      result.steps.back().target = target;
    }
    env.moveTo(target);
    const Viewpoint after = env.measuredViewpoint();
    const double dt = after.theta - before.theta, dp = wrapAngle(after.phi - before.phi);
    if (options.planned && !pf) filter.update(dt, dp, env.observe());
    observe(false, dt, dp);
    ++result.views;
  }
  return result;
}

}  // namespace mop::active
