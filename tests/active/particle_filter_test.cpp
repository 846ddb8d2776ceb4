#include <gtest/gtest.h>

#include "mop/active/box_world.hpp"
#include "mop/active/particle_filter.hpp"
#include "mop/core/error.hpp"

using namespace mop;
using namespace mop::active;

namespace {
struct World {
  BoxWorld world{24, 6, 2024};
  ViewRegion region;
  ObjectMemory memory = world.learn(80, region, 1);
};
}  // namespace

TEST(ParticleFilter, ConvergesToTheTrueObjectWithRandomActions) {
  World w;
  const ViewEstimateMap map(w.memory);
  int correct = 0, entropy_dropped = 0;
  const int trials = 24;
  for (int t = 0; t < trials; ++t) {
    BoxWorldEnvironment env(w.world, w.region, 0.01);
    env.reset(t, deriveSeed(77, t));
    ParticleFilterOptions o;
    o.seed = deriveSeed(78, t);
    ParticleFilter pf(map, o);
    pf.initialize(env.observe());
    const double h0 = pf.entropy();
    Rng rng(deriveSeed(79, t));
    for (int i = 0; i < 12; ++i) {
      const Viewpoint before = env.measuredViewpoint();
      env.moveTo(w.region.sample(rng));
      const Viewpoint after = env.measuredViewpoint();
      pf.update(after.theta - before.theta, wrapAngle(after.phi - before.phi), env.observe());
    }
    const Eigen::VectorXd p = pf.objectProbabilities();
    EXPECT_NEAR(p.sum(), 1.0, 1e-9);
    if (pf.mostProbableObject() == t) ++correct;
    if (pf.entropy() < h0) ++entropy_dropped;
  }
  EXPECT_GE(correct, trials * 0.85) << correct << "/" << trials;
  EXPECT_GE(entropy_dropped, trials * 0.9);
}

TEST(ParticleFilter, RejectsWrongDimensionsAndKeepsWeightsNormalised) {
  World w;
  const ViewEstimateMap map(w.memory);
  ParticleFilter pf(map);
  EXPECT_THROW(pf.initialize(Eigen::VectorXf::Zero(3)), DataError);
  pf.initialize(w.world.observe(0, {0.5, 3.5}));
  EXPECT_EQ(pf.particles().size(), static_cast<std::size_t>(3000 / 24 * 24));
  pf.update(0.1, 0.0, w.world.observe(0, {0.6, 3.5}));
  double s = 0;
  for (const auto& p : pf.particles()) s += p.weight;
  EXPECT_NEAR(s, 1.0, 1e-9);
  ParticleFilterOptions bad;
  bad.likelihood_sigma = 0;
  EXPECT_THROW(ParticleFilter(map, bad), InvalidArgument);
  EXPECT_DOUBLE_EQ(entropyOf(Eigen::Vector2d(0.5, 0.5)), std::log(2.0));
  EXPECT_DOUBLE_EQ(entropyOf(Eigen::Vector2d(1.0, 0.0)), 0.0);
}

TEST(AppearanceClusters, FavourObjectsThatShowTheObservedColours) {
  // Two objects of one colour each and one mixed: an observation of pure colour 0 must favour
  // the single-colour object 0.
  std::vector<BoxWorldObject> objs(3);
  objs[0].side_colors = {0, 0, 0, 0, 0, 0};
  objs[1].side_colors = {1, 1, 1, 1, 1, 1};
  objs[2].side_colors = {0, 1, 2, 3, 2, 1};
  const BoxWorld world(objs, 4);
  const ObjectMemory mem = world.learn(40, ViewRegion{}, 3);
  AppearanceClusterOptions o;
  o.clusters = 6;
  const AppearanceClusters clusters(mem, o);
  const Eigen::VectorXd p = clusters.objectProbabilities(world.observe(0, {0.7, 3.6}));
  EXPECT_NEAR(p.sum(), 1.0, 1e-12);
  EXPECT_GT(p[0], p[1]);
  EXPECT_GT(p[0], p[2]);
}

TEST(KnnRecognizer, VotesForTheObjectWhoseKeyframesAreSeen) {
  World w;
  KnnRecognizer knn(w.memory, 3);
  for (int i = 0; i < 5; ++i) knn.observe(w.memory.objects()[7].keyframes[i].feature);
  EXPECT_EQ(knn.mostProbableObject(), 7);
  const Eigen::VectorXd p = knn.objectProbabilities();
  EXPECT_NEAR(p.sum(), 1.0, 1e-12);
  EXPECT_GT(p.minCoeff(), 0.0);
}
