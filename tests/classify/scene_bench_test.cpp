// classify::benchScene (the library side of `mop bench scene`): what it times, the JSON it
// writes, and bad input reported before any work.

#include "mop/classify/scene_bench.hpp"

#include <gtest/gtest.h>

#include "mop/core/error.hpp"
#include "test_support.hpp"

using namespace mop;
using namespace mop::classify;

TEST(SceneBench, TimesOursAndBothPeersOnEveryCloud) {
  MOP_REQUIRE_SHARED_DATA();
  SceneBenchOptions o;
  o.clouds = {test::sharedData("mosd/learn/learn0.pcd"),
              test::sharedData("mosd/learn/learn20.pcd")};
  o.repetitions = 1;
  const SceneBenchResult r = benchScene(o);
  EXPECT_EQ(r.files, o.clouds);
  EXPECT_EQ(r.repetitions, 1);
  EXPECT_FALSE(r.has_pipeline);
  ASSERT_EQ(r.peers.size(), 2u);
  for (const CloudTiming* t : {&r.ours, &r.peers.at("pcl_euclidean"), &r.peers.at("pcl_lccp")}) {
    ASSERT_EQ(t->cpu_ms_each.size(), 2u);
    EXPECT_GT(t->cpu_ms, 0.0);
    EXPECT_GT(t->wall_ms, 0.0);
    // The mean over clouds of the per-cloud medians.
    EXPECT_NEAR(t->cpu_ms, (t->cpu_ms_each[0] + t->cpu_ms_each[1]) / 2, 1e-9);
  }
  const Json j = r.toJson();
  EXPECT_EQ(j.at("clouds"), 2);
  EXPECT_EQ(j.at("ours").at("ms_per_cloud").get<double>(), r.ours.cpu_ms);
  EXPECT_EQ(j.at("peers").at("pcl_lccp").at("ms_per_cloud_each").size(), 2u);
  EXPECT_TRUE(j.at("options").is_object());
  EXPECT_FALSE(j.contains("pipeline"));
  // The defaults are the four mOSD clouds and the Kinect frame of the data folder.
  const auto d = defaultBenchClouds("DATA");
  ASSERT_EQ(d.size(), 5u);
  EXPECT_EQ(d[0], "DATA/mosd/learn/learn0.pcd");
  EXPECT_EQ(d[4].rfind("DATA/kinect-frames/", 0), 0u);
}

TEST(SceneBench, BadInputIsNamedBeforeAnyTiming) {
  MOP_REQUIRE_SHARED_DATA();
  SceneBenchOptions o;
  o.repetitions = 0;
  EXPECT_THROW(benchScene(o), InvalidArgument);
  // A missing model is reported before the clouds are read (the cloud is missing too).
  o.repetitions = 1;
  o.clouds = {"/nonexistent/cloud.pcd"};
  o.model = "/nonexistent/model.mop";
  try {
    benchScene(o);
    ADD_FAILURE() << "a missing model was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("model.mop"), std::string::npos) << e.what();
  }
  // A cloud that is not an organized 640 x 480 frame.
  o.model.clear();
  o.clouds = {test::sharedData("pcl-scenes/milk_color.pcd")};
  try {
    benchScene(o);
    ADD_FAILURE() << "an unorganized cloud was accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("milk_color.pcd"), std::string::npos) << e.what();
  }
}
