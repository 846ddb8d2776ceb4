// Real-data and CLI tests: mOSD clouds and PCL scenes from ../shared/data (skipped when absent).

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>

#include <filesystem>
#include <fstream>

#include "mop/core/files.hpp"
#include "mop/core/json.hpp"
#include "mop/core/rng.hpp"
#include "mop/io/point_cloud.hpp"
#include "mop/scene/candidate_view.hpp"
#include "mop/scene/peers.hpp"
#include "mop/scene/segmentation_eval.hpp"
#include "mop/scene/table_top.hpp"
#include "test_support.hpp"

using namespace mop;
using namespace mop::scene;
namespace fs = std::filesystem;

namespace {
struct Labelled {
  CloudXYZRGBA cloud;
  std::vector<int> ids;
};
Labelled loadMosd(const std::string& name) {
  Labelled l;
  pcl::PointCloud<pcl::PointXYZRGBL> raw;
  const std::string path = test::sharedData("mosd/learn/" + name);
  EXPECT_EQ(pcl::io::loadPCDFile(path, raw), 0) << path;
  pcl::copyPointCloud(raw, l.cloud);
  std::vector<std::uint32_t> labels;
  for (const auto& p : raw.points) labels.push_back(p.label);
  l.ids = mosdObjectIds(labels);
  return l;
}
}  // namespace

TEST(SceneData, MosdPlaneIsTheLabelledTable) {
  MOP_REQUIRE_SHARED_DATA();
  for (const char* name : {"learn0.pcd", "learn20.pcd", "learn40.pcd"}) {
    const Labelled l = loadMosd(name);
    ASSERT_EQ(l.cloud.height, 480u);
    const TableTopScene s = segmentTableTop(l.cloud);
    ASSERT_TRUE(s.plane.found) << name << ": " << s.plane.message;
    // Independent check: the RANSAC inliers are the points annotated as table.
    std::size_t table = 0;
    for (int i : s.plane.inliers) table += l.ids[i] == 0;
    EXPECT_GT(double(table) / s.plane.inliers.size(), 0.95) << name;
    // The candidates' points are annotated object points.
    std::size_t obj = 0, total = 0;
    for (const auto& c : s.candidates) {
      total += c.indices.size();
      for (int i : c.indices) obj += l.ids[i] >= 1;
    }
    ASSERT_GT(total, 0u) << name;
    EXPECT_GT(double(obj) / total, 0.9) << name;
    const SegmentationScore score = scoreSegmentation(l.ids, [&] {
      std::vector<std::vector<int>> v;
      for (const auto& c : s.candidates) v.push_back(c.indices);
      return v;
    }());
    EXPECT_GE(score.found, 1) << name;
  }
}

TEST(SceneData, CandidateViewsAndCamera) {
  MOP_REQUIRE_SHARED_DATA();
  const Labelled l = loadMosd("learn33.pcd");
  const PinholeCamera cam = estimateCamera(l.cloud);
  EXPECT_NEAR(cam.intrinsics().fx, 525, 30);  // a Kinect
  EXPECT_NEAR(cam.intrinsics().cx, 320, 20);
  const TableTopScene s = segmentTableTop(l.cloud);
  ASSERT_FALSE(s.candidates.empty());
  for (const auto& c : s.candidates) {
    const CandidateView v = makeCandidateView(l.cloud, cam, c);
    v.frame.validate("candidate view");
    EXPECT_EQ(static_cast<std::size_t>(cv::countNonZero(v.frame.mask)), c.indices.size());
    EXPECT_EQ(v.points.size(), v.frame.color.size());
    // The crop's camera projects the candidate's centroid inside the crop.
    const auto px = v.frame.camera.project(c.centroid);
    ASSERT_TRUE(px);
    EXPECT_TRUE(v.frame.camera.inImage(*px));
  }
  const cv::Mat img = drawCandidates(cloudColorImage(l.cloud), cam, s);
  EXPECT_EQ(img.size(), cv::Size(640, 480));
  EXPECT_GT(cv::norm(img, cloudColorImage(l.cloud), cv::NORM_L1), 0.0);
}

TEST(SceneData, EstimateCameraRecoversIntrinsics) {
  RgbdFrame f;
  f.camera = PinholeCamera({500, 510, 160.5, 118.0, 320, 240});
  f.color = cv::Mat(240, 320, CV_8UC3, cv::Scalar(1, 2, 3));
  f.depth = cv::Mat(240, 320, CV_32FC1);
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) f.depth.at<float>(v, u) = 1.0f + 0.002f * u;
  const PinholeCamera c = estimateCamera(*toOrganizedCloud(f));
  EXPECT_NEAR(c.intrinsics().fx, 500, 0.05);
  EXPECT_NEAR(c.intrinsics().fy, 510, 0.05);
  EXPECT_NEAR(c.intrinsics().cx, 160.5, 0.02);
  EXPECT_NEAR(c.intrinsics().cy, 118.0, 0.02);
  CloudXYZRGBA flat(100, 1);
  EXPECT_THROW(estimateCamera(flat), DataError);
}

TEST(SceneData, PeersRunOnMosd) {
  MOP_REQUIRE_SHARED_DATA();
  const Labelled l = loadMosd("learn1.pcd");
  for (const auto& cands : {pclEuclideanSegmentation(l.cloud), pclLccpSegmentation(l.cloud)}) {
    ASSERT_FALSE(cands.empty());
    const SegmentationScore s = scoreSegmentation(l.ids, cands);
    EXPECT_GE(s.found, 1);
  }
  EXPECT_TRUE(pclEuclideanSegmentation(CloudXYZRGBA()).empty());
  EXPECT_TRUE(pclLccpSegmentation(CloudXYZRGBA()).empty());
}

TEST(SceneCli, SceneJsonOnMosdAndPclScenes) {
  MOP_REQUIRE_SHARED_DATA();
  TempDir tmp("mop_scene_cli");
  const auto r = test::runMop("scene " + test::sharedData("mosd/learn/learn34.pcd") +
                              " --json --out " + tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  ASSERT_TRUE(j["candidates"].is_array());
  ASSERT_FALSE(j["candidates"].empty());
  for (const auto& c : j["candidates"]) {
    EXPECT_GT(c["points"].get<int>(), 0);
    EXPECT_EQ(c["centroid"].size(), 3u);
    EXPECT_TRUE(c.contains("label"));
    EXPECT_TRUE(c.contains("confidence"));
  }
  EXPECT_TRUE(fs::exists(tmp.path() + "/learn34_scene.png"));
  EXPECT_TRUE(fs::exists(tmp.path() + "/learn34_scene.json"));
  for (const char* f :
       {"pcl-scenes/table_scene_mug_stereo_textured.pcd",
        "pcl-scenes/milk_cartoon_all_small_clorox.pcd", "pcl-scenes/milk_color.pcd"}) {
    const auto s = test::runMop("scene " + test::sharedData(f) + " --json");
    EXPECT_EQ(s.exit_code, 0) << f << ": " << s.err;
    EXPECT_TRUE(Json::parse(s.out)["candidates"].is_array()) << f;
  }
}

TEST(SceneCli, EvalSegJsonInterface) {
  MOP_REQUIRE_SHARED_DATA();
  TempDir tmp("mop_evalseg_cli");
  for (const char* n : {"learn2.pcd", "learn36.pcd"})
    fs::create_symlink(test::sharedData(std::string("mosd/learn/") + n), tmp.path() + "/" + n);
  const auto r = test::runMop("-q eval-seg " + tmp.path() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  ASSERT_EQ(j["clouds"].size(), 2u);
  EXPECT_EQ(j["clouds"][0]["file"], "learn2.pcd");
  for (const char* k : {"objects", "found", "candidates", "precision", "recall", "mean_iou", "ms"})
    EXPECT_TRUE(j["clouds"][1].contains(k)) << k;
  EXPECT_TRUE(j["summary"].contains("boxes"));
  EXPECT_TRUE(j["summary"].contains("cylindrical"));
  for (const char* p : {"pcl_euclidean", "pcl_lccp"}) {
    ASSERT_TRUE(j["peers"].contains(p)) << p;
    EXPECT_EQ(j["peers"][p]["clouds"].size(), 2u);
    EXPECT_TRUE(j["peers"][p]["clouds"][0].contains("recall"));
  }
  // --cues records the cues it turned on.
  const auto q = test::runMop("-q eval-seg " + tmp.path() + " --json --no-peers --cues");
  ASSERT_EQ(q.exit_code, 0) << q.err;
  const Json qo = Json::parse(q.out)["options"];
  for (const char* k : {"convex_merge", "support_split", "container_merge"})
    EXPECT_TRUE(qo[k].get<bool>()) << k;
  EXPECT_TRUE(j["options"]["container_merge"].get<bool>());  // the default since issue 16: on
  EXPECT_EQ(j["options"]["bandwidth"].get<double>(), 0.06);
  // --plain: the dissertation's pipeline (no cues, 8 cm).
  const auto p = test::runMop("-q eval-seg " + tmp.path() + " --json --no-peers --plain");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const Json po = Json::parse(p.out)["options"];
  for (const char* k : {"convex_merge", "support_split", "container_merge"})
    EXPECT_FALSE(po[k].get<bool>()) << k;
  EXPECT_EQ(po["bandwidth"].get<double>(), 0.08);
  const auto pc = test::runMop("-q eval-seg " + tmp.path() +
                               " --json --no-peers --plain --convex-merge --bandwidth 0.07");
  ASSERT_EQ(pc.exit_code, 0) << pc.err;
  const Json pco = Json::parse(pc.out)["options"];
  EXPECT_TRUE(pco["convex_merge"].get<bool>());
  EXPECT_FALSE(pco["support_split"].get<bool>());
  EXPECT_EQ(pco["bandwidth"].get<double>(), 0.07);
  // --details: one verdict per ground-truth object, consistent with the counts.
  const auto d = test::runMop("-q eval-seg " + tmp.path() + " --json --details --no-peers");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const Json details = Json::parse(d.out);  // the loop must not range over a temporary's member
  for (const auto& c : details["clouds"]) {
    ASSERT_EQ(c["object_details"].size(), c["objects"].get<std::size_t>());
    int found = 0;
    for (const auto& o : c["object_details"]) found += o["verdict"] == "found";
    EXPECT_EQ(found, c["found"].get<int>());
  }
}

TEST(SceneCli, BadInput) {
  TempDir tmp("mop_scene_bad");
  // Missing file, truncated file, bad option, unlabelled cloud, empty directory.
  auto r = test::runMop("scene " + tmp.path() + "/missing.pcd --json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("missing.pcd"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  const std::string bad = tmp.path() + "/truncated.pcd";
  {
    std::ofstream f(bad);
    f << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
         "WIDTH 100\nHEIGHT 1\nPOINTS 100\nDATA binary\nabc";
  }
  r = test::runMop("scene " + bad + " --out " + tmp.path() + "/out");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("truncated.pcd"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp.path() + "/out"));
  r = test::runMop("scene " + bad + " --bandwidth -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bandwidth"), std::string::npos) << r.err;
  r = test::runMop("scene " + bad + " --cues --container-gap 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("ContainerMergeOptions.bridge_radius"), std::string::npos) << r.err;
  r = test::runMop("scene " + bad + " --cues --support-min-height -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("SupportSplitOptions.min_support_height"), std::string::npos) << r.err;
  for (const char* opt : {"--flat-tolerance 95", "--normal-radius 0", "--convex-fraction 1.5"}) {
    r = test::runMop("scene " + bad + " --convex-merge " + opt);
    EXPECT_EQ(r.exit_code, 2) << opt;
    EXPECT_NE(r.err.find("ConvexMergeOptions"), std::string::npos) << opt << ": " << r.err;
  }
  r = test::runMop("eval-seg " + tmp.path() + "/empty_dir_missing");
  EXPECT_EQ(r.exit_code, 1);
  fs::create_directory(tmp.path() + "/empty");
  r = test::runMop("eval-seg " + tmp.path() + "/empty --json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no .pcd clouds"), std::string::npos) << r.err;
  if (test::haveSharedData()) {
    const std::string unl = test::sharedData("pcl-scenes/table_scene_mug_stereo_textured.pcd");
    r = test::runMop("-q eval-seg " + unl + " --json");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("table_scene_mug_stereo_textured.pcd"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("no 'label' field"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  // A valid cloud without a plane: zero candidates, a message, exit 0.
  const std::string noise = tmp.path() + "/noise.pcd";
  {
    pcl::PointCloud<pcl::PointXYZ> c;
    Rng rng(3);
    for (int i = 0; i < 5000; ++i)
      c.push_back(pcl::PointXYZ(static_cast<float>(rng.uniform(-0.5, 0.5)),
                                static_cast<float>(rng.uniform(-0.5, 0.5)),
                                static_cast<float>(rng.uniform(0.5, 1.5))));
    pcl::io::savePCDFileBinary(noise, c);
  }
  r = test::runMop("scene " + noise + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Json::parse(r.out)["candidates"].empty());
  EXPECT_FALSE(r.err.empty());
}

TEST(SceneData, BoxesProjectingOutsideTheImageAreClipped) {
  // A candidate whose box lies partly behind the camera and far outside the image: the
  // annotated image keeps its size and only the visible edges are drawn — never a crash.
  TableTopScene s;
  s.plane.T_table_in_camera = Eigen::Isometry3d::Identity();
  SceneCandidate far, behind;
  far.box_in_table = Eigen::AlignedBox3d(Eigen::Vector3d(50, 50, 1), Eigen::Vector3d(60, 70, 2));
  behind.box_in_table =
      Eigen::AlignedBox3d(Eigen::Vector3d(-0.1, -0.1, -1), Eigen::Vector3d(0.1, 0.1, 1));
  far.indices = {0};
  behind.indices = {1};
  s.candidates = {far, behind};
  const PinholeCamera cam({525, 525, 319.5, 239.5, 640, 480});
  const cv::Mat color(480, 640, CV_8UC3, cv::Scalar(10, 20, 30));
  cv::Mat img;
  ASSERT_NO_THROW(img = drawCandidates(color, cam, s, {{"cup (0.50)"}, {"book (-0.20)"}}));
  EXPECT_EQ(img.size(), color.size());
  EXPECT_THROW(drawCandidates(color, cam, s, {{"one label for two candidates"}}), InvalidArgument);
}

TEST(SceneCli, KinectFrames) {
  MOP_REQUIRE_SHARED_DATA();
  const std::string stem = test::sharedData("kinect-frames/frame_20121214T142255.814212");
  TempDir tmp("mop_scene_kinect");
  // The frame named by its stem, its colour TIFF or its XML: the same candidates.
  std::vector<std::size_t> counts;
  for (const std::string& p : {stem, stem + "_rgb.tiff", stem + ".xml"}) {
    const auto r = test::runMop("-q scene " + p + " --json --out " + tmp.path());
    ASSERT_EQ(r.exit_code, 0) << p << ": " << r.err;
    const Json j = Json::parse(r.out);
    ASSERT_TRUE(j["plane_found"].get<bool>()) << p;
    counts.push_back(j["candidates"].size());
    EXPECT_GT(j["valid_points"].get<int>(), 100000) << p;  // a 640x480 depth map
  }
  EXPECT_GT(counts[0], 0u);
  EXPECT_EQ(counts[1], counts[0]);
  EXPECT_EQ(counts[2], counts[0]);
  EXPECT_TRUE(fs::exists(tmp.path() + "/frame_20121214T142255.814212_scene.png"));
  // A truncated depth image: exit 1 naming the file, nothing written.
  const std::string bad = tmp.path() + "/bad/frame_1";
  fs::create_directories(tmp.path() + "/bad");
  fs::copy_file(stem + "_rgb.tiff", bad + "_rgb.tiff");
  fs::copy_file(stem + ".xml", bad + ".xml");
  {
    std::ifstream in(stem + "_depth.tiff", std::ios::binary);
    std::string head(2000, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    std::ofstream(bad + "_depth.tiff", std::ios::binary) << head;
  }
  const auto r = test::runMop("-q scene " + bad + " --json --out " + tmp.path() + "/bad_out");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("frame_1_depth.tiff"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_FALSE(fs::exists(tmp.path() + "/bad_out"));
}

TEST(SceneData, CuesJoinTheBowlAndSeparateTheContainerOnTheJar) {
  // Real Kinect data with mOSD's annotation as the independent answer: the dissertation's pipeline
  // splits the large bowl of learn37 into inside and outside and merges learn42's container with
  // the jar it stands on; the container merge and the support split (--cues) repair them
  // without losing any other object of these clouds.
  MOP_REQUIRE_SHARED_DATA();
  TableTopOptions cues = TableTopOptions::dissertation();  // 8 cm
  cues.convex_merge.enabled = cues.support_split.enabled = cues.container_merge.enabled = true;
  for (const char* name : {"learn37.pcd", "learn42.pcd"}) {
    const Labelled l = loadMosd(name);
    const auto candidates = [&](const TableTopOptions& o) {
      std::vector<std::vector<int>> v;
      for (const auto& c : segmentTableTop(l.cloud, o).candidates) v.push_back(c.indices);
      return v;
    };
    const SegmentationScore plain =
        scoreSegmentation(l.ids, candidates(TableTopOptions::dissertation()));
    const SegmentationScore with = scoreSegmentation(l.ids, candidates(cues));
    EXPECT_EQ(plain.found, plain.objects - 1) << name;
    EXPECT_EQ(with.found, with.objects) << name;
  }
}
