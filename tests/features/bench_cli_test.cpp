// `mop bench features`: usage errors and the JSON layout of issue 4 (no timing assertions).

#include <gtest/gtest.h>

#include "mop/core/json.hpp"
#include "test_support.hpp"

TEST(BenchFeaturesCli, HelpAndUsageErrors) {
  auto r = mop::test::runMop("bench features --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--json"), std::string::npos);
  EXPECT_EQ(mop::test::runMop("bench").exit_code, 2);  // a benchmark must be named
  EXPECT_EQ(mop::test::runMop("bench nosuchbench").exit_code, 2);
  r = mop::test::runMop("bench features --repetitions 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
}

TEST(BenchFeaturesCli, JsonLayout) {
  const auto r = mop::test::runMop("--quiet bench features --json --repetitions 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // --quiet: no progress
  const mop::Json j = mop::Json::parse(r.out);
  for (const char* name : {"d2", "shape_index", "sc3d", "depth_buffer"}) {
    ASSERT_TRUE(j["descriptors"].contains(name)) << name;
    EXPECT_GT(j["descriptors"][name]["ms_1core"].get<double>(), 0.0);
    EXPECT_GT(j["descriptors"][name]["ms_2core"].get<double>(), 0.0);
  }
  double sum = 0;
  for (const auto& [name, t] : j["descriptors"].items()) sum += t["ms_1core"].get<double>();
  EXPECT_NEAR(j["total_ms_1core"].get<double>(), sum, 1e-9 * (1 + sum));
  EXPECT_GT(j["total_ms_2core"].get<double>(), 0.0);
  for (const char* peer : {"opencv_sift", "pcl_3dsc", "pcl_esf", "opencv_hog"}) {
    ASSERT_TRUE(j["peers"].contains(peer)) << peer;
    EXPECT_GT(j["peers"][peer]["ms"].get<double>(), 0.0);
  }
  EXPECT_EQ(j["view"]["width"].get<int>(), 612);
  EXPECT_EQ(j["view"]["height"].get<int>(), 612);
  // The input is a simulated household object, fused (issue 4: the dissertation's setting).
  EXPECT_GT(j["view"]["object_points"].get<int>(), 2000);
  EXPECT_NE(j["view"]["source"].get<std::string>().find("turntable"), std::string::npos);
  EXPECT_EQ(j["repetitions"].get<int>(), 1);
}

TEST(BenchFeaturesCli, UnknownCategoryIsBadUsage) {
  const auto r =
      mop::test::runMop("--quiet bench features --json --repetitions 1 --category nosuchclass");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("nosuchclass"), std::string::npos) << r.err;
}
