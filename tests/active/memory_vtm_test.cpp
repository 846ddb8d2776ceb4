#include <gtest/gtest.h>

#include <fstream>

#include "mop/active/box_world.hpp"
#include "mop/active/view_estimate_map.hpp"
#include "mop/active/view_transition_map.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"

using namespace mop;
using namespace mop::active;

TEST(ObjectMemory, SaveLoadRoundTripAndErrors) {
  const BoxWorld world(3, 6, 5);
  const ObjectMemory m = world.learn(10, ViewRegion{}, 9);
  TempDir dir;
  const std::string path = dir.path() + "/memory.json";
  m.save(path);
  const ObjectMemory back = ObjectMemory::load(path);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back.keyframeCount(), 30u);
  EXPECT_TRUE(back.objects()[1].keyframes[4].feature.isApprox(m.objects()[1].keyframes[4].feature));
  std::ofstream(dir.path() + "/v9.json")
      << R"({"format": "mop-object-memory", "version": 9, "objects": []})";
  try {
    ObjectMemory::load(dir.path() + "/v9.json");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("version 9"), std::string::npos);
  }
  ObjectMemory dup;
  ObjectModel a{"a", {Keyframe{Eigen::VectorXf::Ones(3), {}, {}}}};
  dup.add(a);
  EXPECT_THROW(dup.add(a), InvalidArgument);
  ObjectModel b{"b", {Keyframe{Eigen::VectorXf::Ones(4), {}, {}}}};
  EXPECT_THROW(dup.add(b), InvalidArgument);
}

TEST(KeyframeSelector, KeepsOnlyFramesWithEnoughChange) {
  KeyframeSelector sel(0.5);
  EXPECT_TRUE(sel.offer(Eigen::Vector2f(0, 0)));
  EXPECT_FALSE(sel.offer(Eigen::Vector2f(0.3, 0)));
  EXPECT_TRUE(sel.offer(Eigen::Vector2f(0.6, 0)));
  EXPECT_FALSE(sel.offer(Eigen::Vector2f(0.9, 0)));
}

TEST(ViewTransitionMap, TransitionsEqualJointDifferences) {
  ObjectModel m{"obj", {}};
  Rng rng(4);
  for (int i = 0; i < 12; ++i) {
    Keyframe k;
    k.feature = Eigen::VectorXf::Random(4);
    k.joints = Eigen::VectorXd::Random(5);
    m.keyframes.push_back(k);
  }
  const ViewTransitionMap vtm(m);
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) {
      const Eigen::VectorXd expected = m.keyframes[j].joints - m.keyframes[i].joints;
      EXPECT_LT((vtm.transition(i, j) - expected).norm(), 1e-12) << i << "," << j;
      EXPECT_LT((vtm.transition(i, j) + vtm.transition(j, i)).norm(), 1e-12);
    }
  EXPECT_EQ(vtm.match(m.keyframes[7].feature).first, 7);
  ObjectModel bad = m;
  bad.keyframes[3].joints = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(ViewTransitionMap{bad}, InvalidArgument);
}

TEST(ViewTransitionMap, QueryRespectsJointLimits) {
  ObjectModel m{"obj", {}};
  for (int i = 0; i < 5; ++i)
    m.keyframes.push_back({Eigen::VectorXf::Constant(2, static_cast<float>(i)),
                           {},
                           Eigen::VectorXd::Constant(1, i * 0.1)});
  std::vector<ViewTransitionMap> maps{ViewTransitionMap(m)};
  JointLimits lim{Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, 0.25)};
  Rng rng(1);
  // At keyframe 1 (q = 0.1) only keyframes 0 and 2 are reachable within [0, 0.25].
  for (int trial = 0; trial < 20; ++trial) {
    const auto q = queryVtm(maps, m.keyframes[1].feature, Eigen::VectorXd::Constant(1, 0.1), lim,
                            0.5, 0.0, rng);
    ASSERT_TRUE(q.has_value());
    EXPECT_EQ(q->matched, 1);
    EXPECT_TRUE(q->target == 0 || q->target == 2);
    EXPECT_TRUE(lim.contains(Eigen::VectorXd::Constant(1, 0.1) + q->motion));
  }
  EXPECT_FALSE(queryVtm(maps, Eigen::Vector2f(100, 100), Eigen::VectorXd::Constant(1, 0.1), lim,
                        0.5, 0, rng));
  EXPECT_GT(vtmScore(0.0, 0.1, 1.0), vtmScore(0.0, 0.5, 1.0));
}

TEST(ViewEstimateMap, ReproducesKeyframesAndInterpolatesConvexly) {
  ObjectMemory mem;
  ViewEstimateOptions opt;
  ObjectModel m{"two", {}};
  const Viewpoint a{deg2rad(30), deg2rad(180)}, b{deg2rad(30), deg2rad(220)};
  m.keyframes.push_back({Eigen::Vector2f(1, 0), a, {}});
  m.keyframes.push_back({Eigen::Vector2f(0, 1), b, {}});
  mem.add(m);
  opt.k = 2;
  const ViewEstimateMap map(mem, opt);
  // Grid points coincide with keyframes (30° and 180°/220° are multiples of 5° from 160°).
  EXPECT_FLOAT_EQ(map.at(0, a)[0], 1.0f);
  EXPECT_FLOAT_EQ(map.at(0, b)[1], 1.0f);
  const float* mid = map.at(0, {deg2rad(30), deg2rad(200)});
  EXPECT_NEAR(mid[0] + mid[1], 1.0, 1e-6);
  EXPECT_NEAR(mid[0], 0.5, 0.05);  // equidistant
  const float* near_a = map.at(0, {deg2rad(30), deg2rad(190)});
  EXPECT_GT(near_a[0], near_a[1]);
}
