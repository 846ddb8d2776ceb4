#include <gtest/gtest.h>

#include <filesystem>

#include "mop/core/json.hpp"
#include "mop/segment/inhand_segmenter.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using mop::test::runMop;

namespace {
std::string tmpDir(const std::string& name) {
  const char* base = std::getenv("MOP_TEST_TMP");
  const fs::path p = fs::path(base ? base : fs::temp_directory_path().string()) / name;
  fs::remove_all(p);
  return p.string();
}
}  // namespace

TEST(CliExperimentSegmentation, HelpExitsZero) {
  const auto r = runMop("experiment segmentation --help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("--views"), std::string::npos);
}

TEST(CliExperimentSegmentation, RunsAndWritesJson) {
  const std::string out = tmpDir("seg_cli_run");
  const auto r = runMop("--quiet experiment segmentation --views 2 --json --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const mop::Json j = mop::Json::parse(r.out);
  ASSERT_TRUE(j.contains("inhand"));
  EXPECT_EQ(j["inhand"]["views"].get<int>(), 6);  // 3 groups × 2 views
  const double iou = j["inhand"]["mean_iou"].get<double>();
  EXPECT_GE(iou, 0.0);
  EXPECT_LE(iou, 1.0);
  // The file carries the same document.
  const mop::Json f = mop::readJsonFile(out + "/segmentation_inhand.json");
  EXPECT_EQ(f["inhand"]["views"], j["inhand"]["views"]);
  EXPECT_TRUE(fs::exists(out + "/segmentation_inhand_examples.png"));
  EXPECT_TRUE(r.err.empty()) << "--quiet must silence progress: " << r.err;
}

TEST(CliExperimentSegmentation, BadUsageExitsTwoWithoutOutput) {
  const std::string out = tmpDir("seg_cli_bad");
  auto r = runMop("experiment segmentation --views 0 --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--views"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "/segmentation_inhand.json"));
  r = runMop("experiment segmentation --views 2");  // no --out
  EXPECT_EQ(r.exit_code, 2);
  r = runMop("experiment segmentation --source nowhere --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  r = runMop("experiment segmentation --box-size -1 --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(out + "/segmentation_inhand.json"));
}

// --extended and --worst: the options are recorded, the worst views drawn (5 per page).
TEST(CliExperimentSegmentation, ExtendedOptionsAndWorstPages) {
  const std::string out = tmpDir("seg_cli_ext");
  const auto r = runMop(
      "--quiet experiment segmentation --views 2 --extended --iterations 1 "
      "--worst 6 --json --out " +
      out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const mop::Json j = mop::Json::parse(r.out);
  const mop::Json& sg = j["inhand"]["segmenter"];
  EXPECT_EQ(sg["extended"], true);
  EXPECT_EQ(sg["object_model_near_only"], true);
  EXPECT_EQ(sg["reestimate_iterations"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(sg["inner_box_scale"].get<double>(),
                   mop::segment::extendedOptions().inner_box_scale);
  EXPECT_EQ(sg["background_from_far"], true);
  EXPECT_TRUE(fs::exists(out + "/segmentation_inhand_worst_00.png"));  // views 1-5 of 6
  EXPECT_TRUE(fs::exists(out + "/segmentation_inhand_worst_01.png"));  // view 6
  EXPECT_FALSE(fs::exists(out + "/segmentation_inhand_worst_02.png"));
}

TEST(CliExperimentSegmentation, BadExtendedOptionsExitTwoWithoutOutput) {
  const std::string out = tmpDir("seg_cli_ext_bad");
  for (const std::string bad : {"--worst -1", "--worst 101", "--matcher foo", "--iterations 11",
                                "--disparity-scale 0.1", "--object-prior 30"}) {
    const auto r = runMop("experiment segmentation --views 1 " + bad + " --out " + out);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(out + "/segmentation_inhand.json")) << bad;
  }
}

// --source sim: the rendered iCub rig (mop::sim::InHandRig) with the presets' objects in hand;
// the truth is the renderer's own object mask, independent of the segmenter.
TEST(CliExperimentSegmentation, SimSourceSegmentsRenderedRigViews) {
  const std::string out = tmpDir("seg_cli_sim");
  const auto r = runMop(
      "--quiet experiment segmentation --source sim --sets boxes24,cups-dots --views 3 "
      "--table-samples 3000 --self-model --inner-scale 0.35 --json --out " +
      out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const mop::Json j = mop::Json::parse(r.out);
  const mop::Json& in = j["inhand"];
  EXPECT_EQ(in["source"], "sim");
  EXPECT_EQ(in["views"].get<int>(), 6);  // 2 sets × 3 views
  ASSERT_TRUE(in["groups"].contains("sim-boxes24"));
  ASSERT_TRUE(in["groups"].contains("sim-cups-dots"));
  ASSERT_EQ(in["views_detail"].size(), 6u);
  for (const auto& v : in["views_detail"]) {
    EXPECT_GT(v["truth_pixels"].get<int>(), 100) << v.dump();  // the object is in view
    EXPECT_GE(v["theta_deg"].get<double>(), -1.0);
  }
  // The segmenter finds the held object on these views (measured 0.90 / 0.86 on 12 views of
  // each set, docs/segment.md); the hand-free IoU is reported beside it.
  EXPECT_GT(in["mean_iou"].get<double>(), 0.6);
  EXPECT_TRUE(in.contains("mean_iou_ignoring_robot"));
  EXPECT_EQ(in["self_model"], true);
  EXPECT_TRUE(fs::exists(out + "/segmentation_inhand.json"));
}

TEST(CliExperimentSegmentation, SimSourceUnknownSetIsUsageError) {
  const std::string out = tmpDir("seg_cli_sim_bad");
  const auto r = runMop("experiment segmentation --source sim --sets nosuchset --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("nosuchset"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}
