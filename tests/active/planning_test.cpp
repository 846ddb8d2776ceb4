#include <gtest/gtest.h>

#include <cstdio>

#include "mop/active/box_world.hpp"
#include "mop/active/recognition_trial.hpp"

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
}  // namespace

TEST(ActionPlanner, PlannedViewsIdentifyFasterThanRandomViews) {
  const BoxWorld world(24, 6, 99);
  const ObjectMemory memory = world.learn(80, ViewRegion{}, 5);
  const RecognitionModel model(memory, {}, {});
  TrialOptions planned;
  planned.iterations = 2;
  planned.filter.particles = 1500;
  TrialOptions random = planned;
  random.planned = false;
  const double p_planned = meanTruthProbability(model, world, planned, 1, 11);
  const double p_random = meanTruthProbability(model, world, random, 1, 11);
  std::printf("mean P(true object) after the first action: planned %.3f, random %.3f\n", p_planned, p_random);
  EXPECT_GT(p_planned, p_random);
}

TEST(ActionPlanner, EntropyCriterionPrefersTheDiscriminatingView) {
  // Two boxes identical except for the +x side; the planner must send the camera towards +x
  // (φ = 0 in the hand frame, reachable region covering it).
  std::vector<BoxWorldObject> objs(2);
  objs[0].side_colors = {1, 0, 0, 0, 0, 0};
  objs[1].side_colors = {2, 0, 0, 0, 0, 0};
  const BoxWorld world(objs, 3);
  ViewRegion region;
  region.phi_min = deg2rad(-90);
  region.phi_max = deg2rad(180);
  ViewEstimateOptions vo;
  vo.region = region;
  const ObjectMemory memory = world.learn(150, region, 2);
  const ViewEstimateMap map(memory, vo);
  for (auto criterion : {PlanningCriterion::kExpectedEntropy, PlanningCriterion::kVariance}) {
    ParticleFilter pf(map);
    const Viewpoint start{deg2rad(60), deg2rad(150)};  // sees -x, +y, +z: both look alike
    pf.initialize(world.observe(0, start));
    ActionPlannerOptions po;
    po.criterion = criterion;
    ActionPlanner planner(po);
    const PlannedAction a = planner.plan(pf, start, region);
    const double x_component = a.target.direction().x();
    EXPECT_GT(x_component, 0.7) << "target " << rad2deg(a.target.theta) << ", "
                                << rad2deg(a.target.phi);
    EXPECT_FALSE(a.candidates.empty());
  }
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
      o.filter.particles = 800;
      int correct = 0;
      BoxWorldEnvironment env(world, ViewRegion{}, 0.01);
      for (int obj = 0; obj < 8; ++obj) {
        const TrialResult r = runTrial(model, env, obj, o, 100 + obj);
        for (const auto& s : r.steps) EXPECT_NEAR(s.probabilities.sum(), 1.0, 1e-9);
        if (r.steps.back().decision == obj) ++correct;
      }
      EXPECT_GE(correct, 5) << "recogniser " << static_cast<int>(rec) << " boosting " << boost;
    }
}
