// scene::evaluateSegmentation (the protocol of `mop eval-seg`) on labelled clouds written with
// mop's PCD writer, and the CLI's handling of files that are not PCD clouds.

#include "mop/scene/evaluate_segmentation.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/json.hpp"
#include "mop/io/pcd.hpp"
#include "test_support.hpp"

using namespace mop;
using namespace mop::scene;
namespace fs = std::filesystem;

namespace {

//! A 0.8 × 0.8 m table seen from above at 1 m (camera z down onto it, tilted by 30°) with two
//! 6 cm cubes 40 cm apart, labelled as mOSD labels them: table 1, first cube 20, second 30
//! (its top face 31: parts of one object).
void writeTwoCubes(const std::string& path) {
  CloudXYZRGBA cloud;
  std::vector<std::uint32_t> labels;
  const Eigen::Isometry3d T(Eigen::Translation3d(0, 0, 1.0) *
                            Eigen::AngleAxisd(M_PI - 0.5, Eigen::Vector3d::UnitX()));
  auto add = [&](double x, double y, double z, std::uint32_t label) {
    const Eigen::Vector3d p = T * Eigen::Vector3d(x, y, z);
    PointXYZRGBA q;
    q.x = static_cast<float>(p.x());
    q.y = static_cast<float>(p.y());
    q.z = static_cast<float>(p.z());
    q.r = q.g = q.b = 200;
    q.a = 255;
    cloud.push_back(q);
    labels.push_back(label);
  };
  const double step = 0.004, a = 0.06;
  for (double x = -0.4; x < 0.4; x += step)
    for (double y = -0.4; y < 0.4; y += step) add(x, y, 0, 1);
  for (int k = 0; k < 2; ++k) {
    const double cx = k == 0 ? -0.2 : 0.2;
    const std::uint32_t side = k == 0 ? 20 : 30, top = k == 0 ? 20 : 31;
    for (double u = 0; u < a; u += step)
      for (double v = step; v < a; v += step) {
        add(cx - a / 2 + u, -a / 2, v, side);
        add(cx - a / 2 + u, a / 2, v, side);
        add(cx - a / 2, -a / 2 + u, v, side);
        add(cx + a / 2, -a / 2 + u, v, side);
        add(cx - a / 2 + u, -a / 2 + v, a, top);
      }
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  io::writePcd(path, cloud, labels);
}

}  // namespace

TEST(EvaluateSegmentation, TwoSeparateCubesAreFoundAndSubsetsComeFromNames) {
  TempDir tmp("mop_evaluate_seg");
  writeTwoCubes(tmp.path() + "/boxes3.pcd");
  writeTwoCubes(tmp.path() + "/learn20.pcd");
  writeTwoCubes(tmp.path() + "/scene.pcd");
  const std::vector<std::string> files = listSceneClouds(tmp.path());
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(fs::path(files[0]).filename(), "scene.pcd");  // numeric order: none < 3 < 20
  EXPECT_EQ(fs::path(files[1]).filename(), "boxes3.pcd");
  EXPECT_EQ(fs::path(files[2]).filename(), "learn20.pcd");

  EvaluateSegmentationOptions o;
  o.details = true;
  const SegmentationEvaluation e = evaluateSegmentation(files, o);
  ASSERT_EQ(e.ours.clouds.size(), 3u);
  EXPECT_EQ(e.ours.clouds[0].subset, "other");
  EXPECT_EQ(e.ours.clouds[1].subset, "boxes");
  EXPECT_EQ(e.ours.clouds[2].subset, "stacked");
  for (const auto& c : e.ours.clouds) {
    EXPECT_EQ(c.score.objects, 2) << c.file;  // labels 30 and 31 are one object
    EXPECT_EQ(c.score.found, 2) << c.file;
    ASSERT_TRUE(c.details.has_value());
    EXPECT_EQ(c.details->size(), 2u);
  }
  EXPECT_EQ(e.ours.summary.at("all").objects, 6);
  EXPECT_EQ(e.ours.summary.at("all").clouds, 3);
  ASSERT_EQ(e.peers.size(), 2u);
  EXPECT_EQ(e.peers.at("pcl_euclidean").clouds.size(), 3u);

  const Json j = e.toJson();
  EXPECT_EQ(j["clouds"][1]["file"], "boxes3.pcd");
  EXPECT_EQ(j["clouds"][0]["object_details"].size(), 2u);
  EXPECT_TRUE(j["summary"].contains("other"));
  EXPECT_TRUE(j["peers"].contains("pcl_lccp"));
  EXPECT_EQ(j["options"]["bandwidth"], o.segmentation.mean_shift.bandwidth);

  o.peers = false;
  o.details = false;
  const SegmentationEvaluation q = evaluateSegmentation({files[1]}, o);
  EXPECT_TRUE(q.peers.empty());
  EXPECT_FALSE(q.ours.clouds[0].details.has_value());
  EXPECT_FALSE(q.toJson()["clouds"][0].contains("object_details"));
}

// The document names its format and is read back by the type that writes it: toJson → fromJson
// → toJson is the same document (through text, too), and what cannot be the writer's output is
// refused with the file and the field named.
TEST(EvaluateSegmentation, DocumentNamesItsFormatAndReadsBack) {
  TempDir tmp("mop_evaluate_seg_json");
  writeTwoCubes(tmp.path() + "/boxes3.pcd");
  writeTwoCubes(tmp.path() + "/learn40.pcd");
  EvaluateSegmentationOptions o;
  o.details = true;
  o.segmentation.footprint_split.enabled = false;  // a non-default option must survive
  o.segmentation.mean_shift.kernel = MeanShiftKernel::kGaussian;
  const SegmentationEvaluation e = evaluateSegmentation(listSceneClouds(tmp.path()), o);
  const Json j = e.toJson();
  EXPECT_EQ(j["format"], kSegmentationEvaluationFormat);
  EXPECT_EQ(j["version"], 1);
  const SegmentationEvaluation r = SegmentationEvaluation::fromJson(j, "e.json");
  EXPECT_EQ(r.toJson(), j);
  EXPECT_EQ(SegmentationEvaluation::fromJson(Json::parse(j.dump()), "e.json").toJson().dump(),
            j.dump());
  // The typed values, not only the document: counts, sums, times and options.
  const SegmentationScore& all = r.ours.summary.at("all");
  EXPECT_EQ(all.clouds, 2);
  EXPECT_EQ(all.objects, e.ours.summary.at("all").objects);
  EXPECT_EQ(all.correct_candidates, e.ours.summary.at("all").correct_candidates);
  EXPECT_DOUBLE_EQ(all.sum_iou, e.ours.summary.at("all").sum_iou);
  EXPECT_NEAR(all.ms, e.ours.summary.at("all").ms, 1e-9 * (1 + all.ms));
  EXPECT_EQ(r.ours.clouds[1].subset, "cylindrical");
  ASSERT_TRUE(r.ours.clouds[0].details.has_value());
  EXPECT_EQ(r.ours.clouds[0].details->at(0).verdict, e.ours.clouds[0].details->at(0).verdict);
  EXPECT_FALSE(r.options.footprint_split.enabled);
  EXPECT_EQ(r.options.mean_shift.kernel, MeanShiftKernel::kGaussian);
  EXPECT_EQ(r.peers.size(), 2u);
  EXPECT_EQ(r.peers.at("pcl_lccp").clouds.size(), 2u);

  auto refused = [](const Json& bad, const std::string& needle) {
    mop::test::expectRefusal([&] { SegmentationEvaluation::fromJson(bad, "bad.json"); }, "bad.json",
                             needle);
  };
  Json bad = j;
  bad.erase("format");  // a file of the mop before version 1
  refused(bad, "mop eval-seg DIR --json");
  bad = j;
  bad["version"] = 2;
  refused(bad, "version");
  bad = j;
  bad["summary"]["all"]["precision"] = 0.123;  // disagrees with its counts
  refused(bad, "precision");
  bad = j;
  bad["clouds"][0].erase("sum_iou");
  refused(bad, "sum_iou");
  bad = j;
  bad["clouds"][1]["found"] = 7;  // more found than objects
  refused(bad, "found");
  bad = j;
  bad["peers"]["pcl_lccp"]["summary"]["all"]["objects"] = -1;
  refused(bad, "peers.pcl_lccp: summary.all");
  bad = j;
  bad["options"]["kernel"] = "box";
  refused(bad, "kernel");
  bad = j;
  bad["clouds"][0]["object_details"][1].erase("verdict");
  refused(bad, "object_details[1]");
}

TEST(EvaluateSegmentation, SyntheticKindsAreSubsets) {
  for (const auto& k : syntheticSceneKinds()) EXPECT_EQ(sceneSubset("/d/" + k + "12.pcd"), k);
  EXPECT_EQ(sceneSubset("learn40.pcd"), "cylindrical");
  EXPECT_EQ(sceneSubset("cylinders.pcd"), "other");
  EXPECT_EQ(sceneSubset("shelves2.pcd"), "other");
  EXPECT_EQ(sceneSubsets().back(), "other");
}

TEST(EvaluateSegmentation, BadFileFailsBeforeAnyWorkNamingIt) {
  TempDir tmp("mop_evaluate_seg_bad");
  writeTwoCubes(tmp.path() + "/boxes1.pcd");
  writeTextAtomic(tmp.path() + "/boxes2.pcd", "garbage\n");
  try {
    evaluateSegmentation(listSceneClouds(tmp.path()));
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("boxes2.pcd"), std::string::npos) << e.what();
  }
  EvaluateSegmentationOptions o;
  o.segmentation.mean_shift.bandwidth = -1;
  EXPECT_THROW(evaluateSegmentation({tmp.path() + "/boxes1.pcd"}, o), InvalidArgument);
  EXPECT_THROW(listSceneClouds(tmp.path() + "/missing"), IoError);
}

TEST(SceneCli, GarbageFileIsAnErrorNamingIt) {
  TempDir tmp("mop_scene_garbage");
  const std::string bad = tmp.path() + "/x.pcd";
  writeTextAtomic(bad, "garbage");
  auto r = test::runMop("scene " + bad);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("x.pcd"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  r = test::runMop("scene " + bad + " --json --out " + tmp.path() + "/out");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(tmp.path() + "/out"));
  // A folder with a good labelled cloud and the garbage: exit 1, the file named, no output.
  writeTwoCubes(tmp.path() + "/boxes1.pcd");
  for (const char* flags : {"", " --json", " --json --no-peers"}) {
    r = test::runMop("-q eval-seg " + tmp.path() + flags);
    EXPECT_EQ(r.exit_code, 1) << flags << ": " << r.err;
    EXPECT_NE(r.err.find("x.pcd"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  fs::remove(bad);
  r = test::runMop("-q eval-seg " + tmp.path() + " --json --no-peers");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Json::parse(r.out)["clouds"][0]["found"], 2);
}

TEST(SceneCli, SynthTabletopScenesAreScoredByEvalSegWithTheirKind) {
  TempDir tmp("mop_synth_tabletop");
  const std::string dir = tmp.path() + "/scenes";
  auto r = test::runMop("-q synth tabletop --scenes 2 --kind cylinders --seed 3 --out " + dir +
                        " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json doc = Json::parse(r.out);
  EXPECT_EQ(doc["format"], "mop-tabletop-dataset");
  EXPECT_EQ(doc["kind"], "cylinders");
  EXPECT_EQ(doc["scenes"].size(), 2u);
  EXPECT_EQ(Json::parse(readTextFile(dir + "/dataset.json")), doc);
  r = test::runMop("-q eval-seg " + dir + " --json --no-peers");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json e = Json::parse(r.out);
  ASSERT_EQ(e["clouds"].size(), 2u);
  EXPECT_EQ(e["clouds"][0]["file"], "cylinders0.pcd");
  EXPECT_EQ(e["clouds"][0]["subset"], "cylinders");
  std::size_t objects = 0;
  for (const auto& s : doc["scenes"]) objects += s["objects"].size();
  EXPECT_EQ(e["summary"]["cylinders"]["objects"].get<std::size_t>(),
            objects);  // every placed object is seen
  // Bad usage: exit 2 naming the option; nothing written.
  r = test::runMop("-q synth tabletop --scenes 1 --kind shelves --out " + tmp.path() + "/bad");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("shelves"), std::string::npos) << r.err;
  r = test::runMop("-q synth tabletop --scenes 1 --sensor tof --out " + tmp.path() + "/bad");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(tmp.path() + "/bad"));
}
