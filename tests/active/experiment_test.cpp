#include "mop/active/experiment.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mop/active/box_world.hpp"
#include "mop/active/recognizer_settings.hpp"
#include "mop/active/world.hpp"
#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"

using namespace mop;
using namespace mop::active;

namespace {
struct Learned {
  BoxWorld world{10, 6, 17};
  std::vector<std::string> names;
  ObjectMemory memory;
  EnvironmentFactory factory(double offset = 0.0) const {
    return [this, offset]() {
      return std::make_unique<BoxWorldEnvironment>(world, ViewRegion{}, 0.01, offset);
    };
  }
  Learned() {
    for (int o = 0; o < world.objectCount(); ++o) names.push_back("box" + std::to_string(o));
    LearningOptions lo;
    lo.views = 80;
    ProgressOptions quiet;
    quiet.quiet = true;
    memory = learnObjects(factory(), names, lo, quiet);
  }
};
}  // namespace

TEST(ActiveExperiment, ExplorationLearnsKeyframesSpreadOverTheSphere) {
  const Learned l;
  ASSERT_EQ(l.memory.size(), 10u);
  for (const auto& m : l.memory.objects()) {
    EXPECT_GE(m.keyframes.size(), 10u) << m.name;
    EXPECT_LE(m.keyframes.size(), 80u);
    // Keyframes differ from their predecessor by more than the selection threshold.
    for (std::size_t i = 1; i < m.keyframes.size(); ++i)
      EXPECT_GT((m.keyframes[i].feature - m.keyframes[i - 1].feature).norm(), 0.05);
    double spread = 0;
    for (const auto& k : m.keyframes)
      spread = std::max(spread, angleBetween(k.viewpoint, m.keyframes[0].viewpoint));
    EXPECT_GT(rad2deg(spread), 60.0);
  }
}

TEST(ActiveExperiment, ConditionsReportCurvesAndConfusion) {
  const Learned l;
  const RecognitionModel model(l.memory, {}, {});
  RecognitionExperimentOptions eo;
  eo.trials_per_object = 2;
  ProgressOptions quiet;
  quiet.quiet = true;
  auto conds = dissertationConditions(6, {}, {});
  ASSERT_EQ(conds.size(), 8u);
  const auto rs = runRecognitionExperiment(model, l.factory(), conds, eo, quiet);
  ASSERT_EQ(rs.size(), 8u);
  for (const auto& r : rs) {
    EXPECT_EQ(r.trials, 20);
    EXPECT_EQ(r.accuracy.size(), 7u);
    EXPECT_EQ(r.confusion.sum(), 20);
    EXPECT_NEAR(r.confusion.diagonal().sum() / 20.0, r.accuracy.back(), 1e-12);
    ASSERT_EQ(r.log_loss.size(), 7u);
    for (double v : r.log_loss) {
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, -std::log(kLogLossFloor) + 1e-12);
    }
  }
  // The particle filter with planning identifies (nearly) every box after six actions, and
  // gives the true object far more than the uniform prior's 1/10 (log loss ln 10 = 2.3 nats).
  EXPECT_GE(rs[0].accuracy.back(), 0.9) << rs[0].name;
  EXPECT_LT(rs[0].log_loss.back(), 0.5 * std::log(10.0)) << rs[0].name;
  const Json j = toJson(rs[0], l.names);
  EXPECT_EQ(j["confusion"].size(), 10u);
  EXPECT_EQ(j["log_loss"].size(), 7u);
}

TEST(ActiveExperiment, GraspRotationHurtsRecognition) {
  // The dissertation's finding (Fig. 34, 45): objects rotated in the hand after learning are
  // recognised less reliably. Compare the mean probability of the true object.
  const Learned l;
  const RecognitionModel model(l.memory, {}, {});
  RecognitionExperimentOptions eo;
  eo.trials_per_object = 2;
  ProgressOptions quiet;
  quiet.quiet = true;
  std::vector<Condition> conds{dissertationConditions(4, {}, {})[2]};  // pf+random
  const double acc0 =
      runRecognitionExperiment(model, l.factory(0.0), conds, eo, quiet)[0].accuracy.back();
  const double acc60 =
      runRecognitionExperiment(model, l.factory(deg2rad(60)), conds, eo, quiet)[0].accuracy.back();
  EXPECT_GT(acc0, acc60);
}

TEST(ActiveExperiment, VtmRecognisesLearnedBoxesAndSuffersFromLargeRotation) {
  const Learned l;
  std::vector<ViewTransitionMap> maps;
  for (const auto& m : l.memory.objects()) maps.emplace_back(m);
  auto accuracy = [&](double offset) {
    BoxWorldEnvironment env(l.world, ViewRegion{}, 0.01, offset);
    int correct = 0;
    for (int o = 0; o < 10; ++o)
      for (int t = 0; t < 3; ++t)
        if (runVtmTrial(maps, env, o, {}, 100 * o + t).decision == o) ++correct;
    return correct / 30.0;
  };
  // A 90° turn in the hand leaves only 20° of the learned 110° azimuth range visible.
  const double a0 = accuracy(0.0), a90 = accuracy(deg2rad(90));
  EXPECT_GE(a0, 0.6);
  EXPECT_GT(a0, a90);
  VtmOptions bad;
  bad.verifications = 0;
  EXPECT_THROW(bad.validate(), InvalidArgument);
}

TEST(ActiveExperiment, LogLossIsTheNegativeLogOfTheTrueObjectsProbabilityWithAFloor) {
  EXPECT_DOUBLE_EQ(trueObjectLogLoss(1.0), 0.0);
  EXPECT_DOUBLE_EQ(trueObjectLogLoss(0.5), std::log(2.0));
  EXPECT_DOUBLE_EQ(trueObjectLogLoss(0.0), -std::log(1e-4));
  EXPECT_DOUBLE_EQ(trueObjectLogLoss(1e-9), trueObjectLogLoss(0.0));
}

TEST(ActiveExperiment, CalibrationCountsConfidentTrialsAndBinsDecisions) {
  // Four trials: two confident (one right), two unsure (both right).
  const Calibration c =
      calibrationOf({0.999, 0.995, 0.55, 0.35}, {0.01, 0.05, 0.9, 1.2}, {true, false, true, true});
  EXPECT_EQ(c.confident_trials, 2);
  EXPECT_DOUBLE_EQ(c.confident_accuracy, 0.5);
  int total = 0;
  for (const auto& b : c.reliability) {
    total += b.trials;
    if (b.trials > 0) {
      EXPECT_GE(b.mean_probability, b.lo);
      EXPECT_LE(b.mean_probability, b.hi);
    }
  }
  EXPECT_EQ(total, 4);
  EXPECT_DOUBLE_EQ(c.reliability.back().hi, 1.0);
  EXPECT_EQ(c.reliability.back().trials, 2);  // 0.995 and 0.999 fall in [0.99, 1]
  EXPECT_DOUBLE_EQ(c.reliability.back().accuracy, 0.5);
  EXPECT_THROW(calibrationOf({0.5}, {}, {true}), InvalidArgument);
  const Json j = toJson(c);
  EXPECT_EQ(j.at("confident_trials").get<int>(), 2);
}

// VTM thresholds carried over by the memory's own spread: on a box-world memory they stay near the
// box world's (they were set there), and a memory whose feature distances are all doubled gets
// exactly twice the thresholds.
TEST(ActiveExperiment, VtmThresholdsScaleWithTheMemorysSpread) {
  const Learned l;
  const VtmOptions base;
  const VtmOptions box = vtmThresholdsFromMemory(base, l.memory);
  EXPECT_NEAR(box.match_threshold / base.match_threshold, 1.0, 0.3);
  EXPECT_DOUBLE_EQ(box.match_threshold / base.match_threshold,
                   box.verify_threshold / base.verify_threshold);
  ObjectMemory doubled;
  for (ObjectModel m : l.memory.objects()) {
    for (Keyframe& k : m.keyframes) k.feature *= 2.0f;
    doubled.add(std::move(m));
  }
  const VtmOptions twice = vtmThresholdsFromMemory(base, doubled);
  EXPECT_NEAR(twice.match_threshold, 2 * box.match_threshold, 1e-6);
  EXPECT_NEAR(twice.verify_threshold, 2 * box.verify_threshold, 1e-6);
  EXPECT_EQ(twice.verifications, base.verifications);  // the rest unchanged
}

TEST(ActiveExperiment, BoostViewsLimitsTheClusterEvidenceToTheFirstViews) {
  const Learned l;
  const RecognitionModel model(l.memory, {}, {});
  const int n = static_cast<int>(l.memory.size());
  TrialOptions plain;
  plain.recognizer = Recognizer::kKnn;
  plain.planned = false;
  plain.knn_k = 3;
  TrialOptions every = plain, first = plain;
  every.boosting = first.boosting = true;
  first.boost_views = 1;
  RecognitionSession a(model, plain, 7), b(model, every, 7), c(model, first, 7);
  BoxWorldEnvironment env(l.world, ViewRegion{}, 0.01, 0.0);
  env.reset(4, 3);
  Eigen::VectorXd cluster_sum = Eigen::VectorXd::Zero(n), cluster_first;
  const int views = 4;
  Rng rng(5);
  for (int t = 0; t < views; ++t) {
    if (t > 0) env.moveTo(env.reachable().sample(rng));
    const Eigen::VectorXf z = env.observe();
    const Eigen::VectorXd pz = model.clusters.objectProbabilities(z);
    cluster_sum += pz;
    if (t == 0) cluster_first = pz;
    a.observe(z, env.measuredViewpoint());
    b.observe(z, env.measuredViewpoint());
    c.observe(z, env.measuredViewpoint());
  }
  // kNN with boosting adds k · P(o|z) per boosted view to the vote counts (one prior vote per
  // object, k votes per view): every view with boost_views = 0, the first one only with 1.
  const double votes = views * plain.knn_k + n;
  const Eigen::VectorXd base = a.last().probabilities * votes;
  const Eigen::VectorXd want_every =
      (base + plain.knn_k * cluster_sum) / (votes + plain.knn_k * views);
  const Eigen::VectorXd want_first = (base + plain.knn_k * cluster_first) / (votes + plain.knn_k);
  EXPECT_LT((b.last().probabilities - want_every).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((c.last().probabilities - want_first).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT((b.last().probabilities - c.last().probabilities).cwiseAbs().maxCoeff(), 1e-6);
  // A negative count is refused where the settings are read.
  RecognizerSettings s;
  s.boost_views = -1;
  EXPECT_THROW(s.trial("pf", true, true, 5), InvalidArgument);
}
