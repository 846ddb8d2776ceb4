#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "mop/active/box_world.hpp"
#include "mop/active/recognition_trial.hpp"
#include "mop/core/error.hpp"

using namespace mop;
using namespace mop::active;

namespace {
// Mean probability of the true object after `steps` views, over all objects of the world.
double meanTruthProbability(const RecognitionModel& model, const BoxWorld& world,
                            const TrialOptions& opt, int step, std::uint64_t seed) {
  BoxWorldEnvironment env(world, ViewRegion{}, 0.01);
  double sum = 0;
  for (int o = 0; o < world.objectCount(); ++o) {
    const TrialResult r = runTrial(model, env, o, opt, deriveSeed(seed, o));
    EXPECT_EQ(r.steps.size(), static_cast<std::size_t>(opt.iterations + 1));
    sum += r.steps[step].probabilities[o];
  }
  return sum / world.objectCount();
}

// Two boxes identical except for the +x side, learned over a region that covers it.
struct TwoBoxWorld {
  static std::vector<BoxWorldObject> objects() {
    std::vector<BoxWorldObject> objs(2);
    objs[0].side_colors = {1, 0, 0, 0, 0, 0};
    objs[1].side_colors = {2, 0, 0, 0, 0, 0};
    return objs;
  }
  static ViewRegion wideRegion() {
    ViewRegion r;
    r.phi_min = deg2rad(-90);
    r.phi_max = deg2rad(180);
    return r;
  }
  static ViewEstimateOptions mapOptions() {
    ViewEstimateOptions vo;
    vo.region = wideRegion();
    return vo;
  }
  BoxWorld world{objects(), 3};
  ViewRegion region = wideRegion();
  ObjectMemory memory = world.learn(150, region, 2);
  ViewEstimateMap map{memory, mapOptions()};
};
}  // namespace

TEST(ActionPlanner, PlannedViewsIdentifyFasterThanRandomViews) {
  const BoxWorld world(24, 6, 99);
  const ObjectMemory memory = world.learn(80, ViewRegion{}, 5);
  const RecognitionModel model(memory, {}, {});
  TrialOptions planned;
  planned.iterations = 2;
  planned.filter.particles_per_object = 62;
  TrialOptions random = planned;
  random.planned = false;
  const double p_planned = meanTruthProbability(model, world, planned, 1, 11);
  const double p_random = meanTruthProbability(model, world, random, 1, 11);
  std::printf("mean P(true object) after the first action: planned %.3f, random %.3f\n", p_planned,
              p_random);
  EXPECT_GT(p_planned, p_random);
}

TEST(ActionPlanner, EntropyCriterionPrefersTheDiscriminatingView) {
  // Two boxes identical except for the +x side; the planner must send the camera towards +x
  // (φ = 0 in the hand frame, reachable region covering it).
  const TwoBoxWorld t;
  const BoxWorld& world = t.world;
  const ViewRegion& region = t.region;
  const ViewEstimateMap& map = t.map;
  for (auto criterion : {PlanningCriterion::kExpectedEntropy, PlanningCriterion::kVariance}) {
    ParticleFilter pf(map);
    const Viewpoint start{deg2rad(60), deg2rad(150)};  // sees -x, +y, +z: both look alike
    pf.initialize(world.observe(0, start));
    ActionPlannerOptions po;
    po.criterion = criterion;
    ActionPlanner planner(po);
    const PlannedAction a = planner.plan(pf, start, region);
    const double x_component = a.target.direction().x();
    // From x = −0.75 at the start; the learned, heavy-tailed likelihood spreads the hypotheses
    // wider than the former fixed width, so the best action is rated over more start positions
    // (measured: x = 0.68 for the variance criterion).
    EXPECT_GT(x_component, 0.6) << "criterion " << static_cast<int>(criterion) << " target "
                                << rad2deg(a.target.theta) << ", " << rad2deg(a.target.phi);
    EXPECT_FALSE(a.candidates.empty());
  }
}

// revisit_angle: the planner never returns within the angle of a view already seen; the
// discriminating +x view of the two-box world, once visited, is not chosen again, and every
// rated candidate keeps the distance.
TEST(ActionPlanner, RevisitAngleSkipsViewsAlreadySeen) {
  const TwoBoxWorld t;
  const BoxWorld& world = t.world;
  const ViewRegion& region = t.region;
  ParticleFilter pf(t.map);
  const Viewpoint start{deg2rad(60), deg2rad(150)};
  pf.initialize(world.observe(0, start));
  ActionPlannerOptions po;
  const PlannedAction free_choice = ActionPlanner(po).plan(pf, start, region);
  po.revisit_angle = deg2rad(30);
  const std::vector<Viewpoint> visited = {start, free_choice.target};
  const PlannedAction a = ActionPlanner(po).plan(pf, start, region, visited);
  for (const Viewpoint& s : visited) EXPECT_GE(angleBetween(a.target, s), po.revisit_angle);
  for (const auto& [c, u] : a.candidates)
    for (const Viewpoint& s : visited) EXPECT_GE(angleBetween(c, s), po.revisit_angle);
  // Without a visited list the option changes nothing.
  const PlannedAction same = ActionPlanner(po).plan(pf, start, region);
  EXPECT_NEAR(angleBetween(same.target, free_choice.target), 0.0, 1e-9);
  po.revisit_angle = -0.1;
  EXPECT_THROW(po.validate(), InvalidArgument);
}

TEST(RecognitionTrial, BoostingAndKnnConditionsRun) {
  const BoxWorld world(8, 5, 3);
  const ObjectMemory memory = world.learn(60, ViewRegion{}, 5);
  const RecognitionModel model(memory, {}, {});
  for (auto rec : {Recognizer::kParticleFilter, Recognizer::kKnn})
    for (bool boost : {false, true}) {
      TrialOptions o;
      o.recognizer = rec;
      o.boosting = boost;
      o.iterations = 8;
      o.filter.particles_per_object = 100;
      o.planner.criterion =
          PlanningCriterion::kVariance;  // the fast planner: this checks the conditions
      int correct = 0;
      BoxWorldEnvironment env(world, ViewRegion{}, 0.01);
      for (int obj = 0; obj < 8; ++obj)
        for (int t = 0; t < 3; ++t) {
          const TrialResult r = runTrial(model, env, obj, o, 100 + 10 * obj + t);
          for (const auto& s : r.steps) EXPECT_NEAR(s.probabilities.sum(), 1.0, 1e-9);
          if (r.steps.back().decision == obj) ++correct;
        }
      // Far above chance (3 of 24).
      std::printf("recogniser %d boosting %d: %d/24 right\n", static_cast<int>(rec), boost,
                  correct);
      EXPECT_GE(correct, 14) << "recogniser " << static_cast<int>(rec) << " boosting " << boost;
    }
}

TEST(RecursiveRasterSearch, FindsTheOptimumOfAKnownUtilityToOneDegree) {
  // Smooth utilities with a single maximum at a random reachable viewpoint (off the coarse
  // raster): the search must land within ±1° of it, with far fewer evaluations than a 1° grid.
  const ViewRegion region;
  Rng rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    const Viewpoint peak = region.sample(rng);
    auto u = [&](const Viewpoint& v) {
      return -std::hypot(v.theta - peak.theta, wrapAngle(v.phi - peak.phi));
    };
    const RasterSearchResult r = recursiveRasterSearch(region, {}, u);
    EXPECT_LE(std::abs(r.best.theta - peak.theta), deg2rad(1.0) + 1e-9) << "trial " << trial;
    EXPECT_LE(std::abs(wrapAngle(r.best.phi - peak.phi)), deg2rad(1.0) + 1e-9) << "trial " << trial;
    EXPECT_LT(r.evaluated.size(), 250u);
    EXPECT_GE(r.evaluated.size(), 9u * 14u);
  }
  // Excluded candidates (−∞) are never chosen.
  auto masked = [](const Viewpoint& v) {
    return v.theta < deg2rad(45) ? -std::numeric_limits<double>::infinity() : -v.theta;
  };
  const RasterSearchResult m = recursiveRasterSearch(region, {}, masked);
  EXPECT_GE(m.best.theta, deg2rad(45));
  EXPECT_LE(m.best.theta, deg2rad(47));
  RasterSearchOptions bad;
  bad.rows = 0;
  EXPECT_THROW(recursiveRasterSearch(region, bad, masked), InvalidArgument);
}

TEST(RecognitionTrial, EntropyStopEndsTheTrialAndKeepsTheDecision) {
  const BoxWorld world(8, 5, 3);
  const ObjectMemory memory = world.learn(60, ViewRegion{}, 5);
  const RecognitionModel model(memory, {}, {});
  TrialOptions o;
  o.iterations = 12;
  o.stop_entropy = 0.5;
  BoxWorldEnvironment env(world, ViewRegion{}, 0.01);
  int stopped = 0;
  for (int obj = 0; obj < 8; ++obj) {
    const TrialResult r = runTrial(model, env, obj, o, 300 + obj);
    ASSERT_EQ(r.steps.size(), 13u);
    if (r.views < 13) {
      ++stopped;
      const auto& at_stop = r.steps[static_cast<std::size_t>(r.views - 1)];
      EXPECT_LT(at_stop.entropy, 0.5);
      for (std::size_t s = static_cast<std::size_t>(r.views); s < r.steps.size(); ++s)
        EXPECT_EQ(r.steps[s].decision, at_stop.decision);
    }
  }
  EXPECT_GT(stopped, 0);
}
