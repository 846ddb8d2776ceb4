#include "mop/active/experiment.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"

namespace mop::active {

void LearningOptions::validate() const {
  requireField(views >= 1, "LearningOptions.views", views, "must be >= 1");
  requireField(keyframe_threshold >= 0, "LearningOptions.keyframe_threshold", keyframe_threshold,
               "must be >= 0");
  exploration.validate();
}

void RecognitionExperimentOptions::validate() const {
  requireField(trials_per_object >= 1, "RecognitionExperimentOptions.trials_per_object",
               trials_per_object, "must be >= 1");
}

void VtmOptions::validate() const {
  requireField(match_threshold > 0, "VtmOptions.match_threshold", match_threshold, "must be > 0");
  requireField(verify_threshold > 0, "VtmOptions.verify_threshold", verify_threshold,
               "must be > 0");
  requireField(verifications >= 1, "VtmOptions.verifications", verifications, "must be >= 1");
  requireField(max_steps >= verifications, "VtmOptions.max_steps", max_steps,
               "must be >= verifications");
}

void parallelWithEnvironments(const EnvironmentFactory& make_env, long n, Progress& bar,
                              const std::function<void(InHandEnvironment&, long)>& fn) {
  std::exception_ptr failure;
#pragma omp parallel
  {
    std::unique_ptr<InHandEnvironment> env;
    try {
      env = make_env();
    } catch (...) {
#pragma omp critical
      failure = std::current_exception();
    }
#pragma omp for schedule(dynamic)
    for (long i = 0; i < n; ++i) {
      if (!env) continue;
      try {
        fn(*env, i);
      } catch (...) {
#pragma omp critical
        failure = std::current_exception();
      }
      bar.advance();
    }
  }
  if (failure) std::rethrow_exception(failure);
}

namespace {

cv::Mat thumbnailOf(const cv::Mat& image, int size) {
  if (size <= 0 || image.empty() || image.type() != CV_8UC3) return {};
  const double s = static_cast<double>(size) / std::max(image.cols, image.rows);
  if (s >= 1) return image.clone();
  cv::Mat t;
  cv::resize(image, t, cv::Size(), s, s, cv::INTER_AREA);
  return t;
}

ObjectModel exploreObject(InHandEnvironment& env, const std::string& name, long o,
                          const LearningOptions& options) {
  env.reset(static_cast<int>(o), deriveSeed(options.seed, static_cast<std::uint64_t>(o)));
  ViewSphereExplorer explorer(options.exploration);
  KeyframeSelector selector(options.keyframe_threshold);
  ObjectModel m;
  m.name = name;
  for (int v = 0; v < options.views; ++v) {
    const Viewpoint at = env.measuredViewpoint();
    explorer.visit(at);
    const Eigen::VectorXf f = env.observe();
    // A view in which nothing was segmented describes nothing (sec. 3.2.1 keeps views).
    const Eigen::VectorXf change = env.lastKeyframeFeature();
    if (!isEmptyObservation(f) && selector.offer(change.size() > 0 ? change : f))
      m.keyframes.push_back(
          {f, at, env.joints(), thumbnailOf(env.lastImage(), options.thumbnail_size)});
    env.moveTo(explorer.next(at));
  }
  return m;
}

}  // namespace

ObjectMemory learnObjects(const EnvironmentFactory& make_env, const std::vector<std::string>& names,
                          const LearningOptions& options, const ProgressOptions& progress) {
  options.validate();
  const int K = static_cast<int>(names.size());
  std::vector<ObjectModel> models(K);
  Progress bar("learning objects", K, progress);
  parallelWithEnvironments(make_env, K, bar, [&](InHandEnvironment& env, long o) {
    models[o] = exploreObject(env, names[o], o, options);
  });
  ObjectMemory memory;
  for (auto& m : models) memory.add(std::move(m));
  return memory;
}

void learnObjectsInOrder(const EnvironmentFactory& make_env, const std::vector<std::string>& names,
                         const std::vector<int>& todo, const LearningOptions& options,
                         const std::function<void(int, ObjectModel&&)>& commit,
                         const ProgressOptions& progress) {
  options.validate();
  for (int o : todo)
    if (o < 0 || o >= static_cast<int>(names.size()))
      throw InvalidArgument("learnObjectsInOrder: object index " + std::to_string(o) +
                            " out of range");
  const long n = static_cast<long>(todo.size());
  std::vector<std::optional<ObjectModel>> done(static_cast<std::size_t>(n));
  long next = 0;  // the first of `todo` not yet committed
  bool failed = false;
  std::mutex mutex;
  Progress bar("learning objects", n, progress);
  parallelWithEnvironments(make_env, n, bar, [&](InHandEnvironment& env, long i) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (failed) return;
    }
    const int o = todo[static_cast<std::size_t>(i)];
    ObjectModel m = exploreObject(env, names[static_cast<std::size_t>(o)], o, options);
    std::lock_guard<std::mutex> lock(mutex);
    done[static_cast<std::size_t>(i)] = std::move(m);
    try {
      while (!failed && next < n && done[static_cast<std::size_t>(next)]) {
        commit(todo[static_cast<std::size_t>(next)],
               std::move(*done[static_cast<std::size_t>(next)]));
        done[static_cast<std::size_t>(next)].reset();
        ++next;
      }
    } catch (...) {
      failed = true;
      throw;
    }
  });
}

std::vector<Condition> dissertationConditions(int iterations, const ParticleFilterOptions& filter,
                                              const ActionPlannerOptions& planner) {
  std::vector<Condition> c;
  for (auto rec : {Recognizer::kParticleFilter, Recognizer::kKnn})
    for (bool planned : {true, false})
      for (bool boost : {false, true}) {
        Condition k;
        k.name = std::string(rec == Recognizer::kParticleFilter ? "pf" : "knn") +
                 (planned ? "+planned" : "+random") + (boost ? "+boost" : "");
        k.trial.recognizer = rec;
        k.trial.planned = planned;
        k.trial.boosting = boost;
        k.trial.iterations = iterations;
        k.trial.filter = filter;
        k.trial.planner = planner;
        c.push_back(k);
      }
  return c;
}

double trueObjectLogLoss(double p_true) { return -std::log(std::max(p_true, kLogLossFloor)); }

Calibration calibrationOf(const std::vector<double>& probability,
                          const std::vector<double>& entropy, const std::vector<bool>& correct,
                          double entropy_threshold) {
  if (probability.size() != entropy.size() || probability.size() != correct.size())
    throw InvalidArgument("calibrationOf: probability, entropy and correct differ in length");
  Calibration c;
  c.entropy_threshold = entropy_threshold;
  int right = 0;
  static const double edges[] = {0.0, 0.2, 0.4, 0.6, 0.8, 0.9, 0.95, 0.99, 1.0 + 1e-12};
  for (std::size_t b = 0; b + 1 < std::size(edges); ++b)
    c.reliability.push_back({edges[b], edges[b + 1], 0, 0, 0});
  for (std::size_t i = 0; i < probability.size(); ++i) {
    if (entropy[i] < entropy_threshold) {
      ++c.confident_trials;
      right += correct[i] ? 1 : 0;
    }
    for (auto& bin : c.reliability)
      if (probability[i] >= bin.lo && probability[i] < bin.hi) {
        ++bin.trials;
        bin.mean_probability += probability[i];
        bin.accuracy += correct[i] ? 1.0 : 0.0;
        break;
      }
  }
  c.confident_accuracy =
      c.confident_trials > 0 ? static_cast<double>(right) / c.confident_trials : 0.0;
  for (auto& bin : c.reliability)
    if (bin.trials > 0) {
      bin.mean_probability /= bin.trials;
      bin.accuracy /= bin.trials;
    }
  c.reliability.back().hi = 1.0;
  return c;
}

std::vector<ConditionResult> runRecognitionExperiment(const RecognitionModel& model,
                                                      const EnvironmentFactory& make_env,
                                                      const std::vector<Condition>& conditions,
                                                      const RecognitionExperimentOptions& options,
                                                      const ProgressOptions& progress) {
  options.validate();
  const int K = static_cast<int>(model.memory.size());
  const int C = static_cast<int>(conditions.size());
  const int T = options.trials_per_object;
  // All trials of all conditions, each identified by (condition, object, repetition).
  std::vector<TrialResult> results(static_cast<std::size_t>(C) * K * T);
  Progress bar("recognition trials", results.size(), progress);
  parallelWithEnvironments(
      make_env, static_cast<long>(results.size()), bar, [&](InHandEnvironment& env, long n) {
        const int c = static_cast<int>(n / (K * T)), o = static_cast<int>((n / T) % K),
                  r = static_cast<int>(n % T);
        // The same seed for every condition: conditions start from the same random view.
        results[n] =
            runTrial(model, env, o, conditions[c].trial,
                     deriveSeed(options.seed, static_cast<std::uint64_t>(o) * 1000003 + r));
      });
  std::vector<ConditionResult> out;
  for (int c = 0; c < C; ++c) {
    ConditionResult cr;
    cr.name = conditions[c].name;
    const int steps = conditions[c].trial.iterations + 1;
    cr.accuracy.assign(steps, 0.0);
    cr.mean_entropy.assign(steps, 0.0);
    cr.log_loss.assign(steps, 0.0);
    cr.confusion = Eigen::MatrixXi::Zero(K, K);
    std::vector<double> final_p, final_h;
    std::vector<bool> final_ok;
    for (int o = 0; o < K; ++o)
      for (int r = 0; r < T; ++r) {
        const TrialResult& tr = results[(static_cast<std::size_t>(c) * K + o) * T + r];
        std::vector<Viewpoint> vps;
        for (int s = 0; s < steps; ++s) {
          cr.accuracy[s] += tr.steps[s].decision == o ? 1.0 : 0.0;
          cr.mean_entropy[s] += tr.steps[s].entropy;
          cr.log_loss[s] += trueObjectLogLoss(tr.steps[s].probabilities[o]);
          vps.push_back(tr.steps[s].viewpoint);
        }
        const TrialStep& last = tr.steps.back();
        cr.confusion(o, last.decision) += 1;
        final_p.push_back(last.probabilities[last.decision]);
        final_h.push_back(last.entropy);
        final_ok.push_back(last.decision == o);
        cr.viewpoints.push_back(std::move(vps));
        ++cr.trials;
      }
    for (int s = 0; s < steps; ++s) {
      cr.accuracy[s] /= cr.trials;
      cr.mean_entropy[s] /= cr.trials;
      cr.log_loss[s] /= cr.trials;
    }
    cr.calibration = calibrationOf(final_p, final_h, final_ok);
    out.push_back(std::move(cr));
  }
  return out;
}

VtmTrialResult runVtmTrial(const std::vector<ViewTransitionMap>& maps, InHandEnvironment& env,
                           int object, const VtmOptions& options, std::uint64_t seed) {
  options.validate();
  env.reset(object, deriveSeed(seed, 1));
  Rng rng(deriveSeed(seed, 2));
  const JointLimits limits{env.jointMin(), env.jointMax()};
  VtmTrialResult res;
  res.scores = Eigen::VectorXd::Zero(maps.size());
  int exclude = -1;  // after a failed verification: look for another object (sec. 3.2.4.1)
  while (res.verified < options.verifications && res.steps < options.max_steps) {
    const Eigen::VectorXf z = env.observe();
    auto q = queryVtm(maps, z, env.joints(), limits, options.match_threshold, options.min_motion,
                      rng, exclude);
    ++res.steps;
    if (!q) {
      // No candidate: continue the exploration sequence (a random reachable view).
      env.moveTo(env.reachable().sample(rng));
      exclude = -1;
      continue;
    }
    env.moveJoints(env.joints() + q->motion);  // Eq. (9)
    const Eigen::VectorXf reached = env.observe();
    const double d_t = (reached - maps[q->object].keyframe(q->target).feature).norm();
    if (d_t <= options.verify_threshold) {
      res.scores[q->object] += vtmScore(q->match_distance, d_t, options.alpha);
      ++res.verified;
      exclude = -1;
    } else {
      ++res.failed;
      exclude = q->object;
    }
  }
  if (res.scores.maxCoeff() > 0) {
    Eigen::Index k = 0;
    res.scores.maxCoeff(&k);
    res.decision = static_cast<int>(k);
  }
  return res;
}

Json toJson(const ConditionResult& r, const std::vector<std::string>& names) {
  const Json conf = mop::toJson(r.confusion);
  Json vps = Json::array();
  for (const auto& trial : r.viewpoints) {
    Json t = Json::array();
    for (const auto& v : trial) t.push_back({rad2deg(v.theta), rad2deg(v.phi)});
    vps.push_back(t);
  }
  return {{"name", r.name},
          {"trials", r.trials},
          {"accuracy", r.accuracy},
          {"entropy", r.mean_entropy},
          {"log_loss", r.log_loss},
          {"objects", names},
          {"confusion", conf},
          {"viewpoints_deg", vps},
          {"calibration", toJson(r.calibration)}};
}

Json toJson(const Calibration& c) {
  Json bins = Json::array();
  for (const auto& b : c.reliability)
    bins.push_back({{"lo", b.lo},
                    {"hi", b.hi},
                    {"trials", b.trials},
                    {"mean_probability", b.mean_probability},
                    {"accuracy", b.accuracy}});
  return {{"entropy_threshold", c.entropy_threshold},
          {"confident_trials", c.confident_trials},
          {"confident_accuracy", c.confident_accuracy},
          {"reliability", bins}};
}

Calibration calibrationFromJson(const Json& j, const std::string& where) {
  Calibration c;
  c.entropy_threshold = requireJson<double>(j, "entropy_threshold", where);
  c.confident_trials = requireJson<int>(j, "confident_trials", where);
  c.confident_accuracy = requireJson<double>(j, "confident_accuracy", where);
  if (!j.contains("reliability") || !j.at("reliability").is_array())
    throw IoError(where, "field 'reliability': expected an array of bins");
  const Json& bins = j.at("reliability");
  for (std::size_t i = 0; i < bins.size(); ++i) {
    const std::string w = where + ".reliability[" + std::to_string(i) + "]";
    ReliabilityBin b;
    b.lo = requireJson<double>(bins[i], "lo", w);
    b.hi = requireJson<double>(bins[i], "hi", w);
    b.trials = requireJson<int>(bins[i], "trials", w);
    b.mean_probability = requireJson<double>(bins[i], "mean_probability", w);
    b.accuracy = requireJson<double>(bins[i], "accuracy", w);
    c.reliability.push_back(b);
  }
  return c;
}

ConditionResult conditionResultFromJson(const Json& j, std::size_t objects,
                                        const std::string& where) {
  ConditionResult r;
  r.name = requireJson<std::string>(j, "name", where);
  r.trials = requireJson<int>(j, "trials", where);
  r.accuracy = requireJson<std::vector<double>>(j, "accuracy", where);
  r.mean_entropy = requireJson<std::vector<double>>(j, "entropy", where);
  r.log_loss = requireJson<std::vector<double>>(j, "log_loss", where);
  if (r.accuracy.empty() || r.mean_entropy.size() != r.accuracy.size() ||
      r.log_loss.size() != r.accuracy.size())
    throw IoError(where,
                  "accuracy, entropy and log_loss must be non-empty, one value per "
                  "iteration each");
  if (!j.contains("confusion")) throw IoError(where, "missing field 'confusion'");
  const auto k = static_cast<Eigen::Index>(objects);
  r.confusion = countMatrixFromJson(j.at("confusion"), k, k, where + ".confusion");
  if (!j.contains("viewpoints_deg") || !j.at("viewpoints_deg").is_array())
    throw IoError(where, "field 'viewpoints_deg': expected an array per trial");
  for (const Json& trial : j.at("viewpoints_deg")) {
    if (!trial.is_array()) throw IoError(where, "viewpoints_deg: expected an array per trial");
    std::vector<Viewpoint> vps;
    for (const Json& vp : trial) {
      if (!vp.is_array() || vp.size() != 2 || !vp[0].is_number() || !vp[1].is_number())
        throw IoError(where, "viewpoints_deg: expected [theta, phi] pairs [deg]");
      vps.push_back({deg2rad(vp[0].get<double>()), deg2rad(vp[1].get<double>())});
    }
    r.viewpoints.push_back(std::move(vps));
  }
  if (!j.contains("calibration")) throw IoError(where, "missing field 'calibration'");
  r.calibration = calibrationFromJson(j.at("calibration"), where + ".calibration");
  return r;
}

}  // namespace mop::active
