// `mop demo --quick` (the README's main job) runs every step and leaves each step's output.

#include <gtest/gtest.h>

#include <filesystem>

#include "mop/core/files.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

TEST(DemoCli, QuickDemoRunsEveryStep) {
  MOP_REQUIRE_SHARED_DATA();
  mop::TempDir dir;
  const std::string out = dir.path() + "/demo";
  const auto r = mop::test::runMop("demo --quick --data " + mop::test::sharedData("") + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("steps done"), std::string::npos) << r.err;
  for (const char* sub : {"scene-learn33", "scene-mug", "turntable", "inhand", "segmentation", "active"})
    EXPECT_TRUE(fs::exists(out + "/" + sub)) << sub;
  EXPECT_TRUE(fs::exists(out + "/active/active.json"));
}

TEST(DemoCli, BadUsageExitsTwo) {
  EXPECT_EQ(mop::test::runMop("demo --no-such-flag").exit_code, 2);
  EXPECT_EQ(mop::test::runMop("experiment active --objects 1 --out /tmp/x").exit_code, 2);
}

TEST(FeaturesCli, FusesTheSimulatedTurntableDataset) {
  // The turntable rig's depth comes from a separate ToF camera: `mop features` must fuse it
  // (sec. 2.3.1) and compute every descriptor for every view.
  mop::TempDir dir;
  const std::string ds = dir.path() + "/tt", out = dir.path() + "/tt.mopf";
  ASSERT_EQ(mop::test::runMop("-q synth turntable --preset mpi-ipa --instances 1 --views 1 --scale 0.5 --out " + ds).exit_code, 0);
  const auto r = mop::test::runMop("features " + ds + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("18 views (18 computed"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out));
}
