// mop dataset layout: round trips for both rigs, atomic/resumable writing, validation on load.

#include "mop/io/dataset.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/rng.hpp"
#include "mop/io/image.hpp"

using namespace mop;
using namespace mop::io;
namespace fs = std::filesystem;

namespace {

Eigen::Isometry3d pose(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(angle, axis.normalized()));
  T.translation() = t;
  return T;
}

//! Turntable rig as in sec. 2.3 (scaled-down images): two colour cameras and a ToF camera.
DatasetInfo turntableInfo() {
  DatasetInfo info;
  info.name = "test turntable";
  info.rig = "turntable";
  SensorSpec left, right, tof;
  left.camera = PinholeCamera({120, 121, 39.5, 29.5, 80, 60}, {0.05, -0.01, 0.001, 0.0, 0.0},
                              pose(0.1, {1, 0, 0}, {0.0, -0.3, -0.8}));
  right.camera =
      PinholeCamera({120, 121, 39.5, 29.5, 80, 60}, {}, pose(0.1, {1, 0, 0}, {0.1, -0.3, -0.8}));
  tof.kind = SensorKind::kDepth;
  tof.depth_scale = 1e-4;
  tof.camera =
      PinholeCamera({40, 40, 16.5, 16.5, 34, 34}, {}, pose(0.1, {1, 0, 0}, {0.05, -0.32, -0.8}));
  info.sensors = {{"left", left}, {"right", right}, {"tof", tof}};
  info.fusion_color = "left";
  info.fusion_depth = "tof";
  info.categories = {{"cup", {{"cup_01", {{"height_m", 0.1}}}}}};
  return info;
}

ViewRecord turntableView(const DatasetInfo& info, const std::string& cat, const std::string& inst,
                         int index, std::uint64_t seed) {
  Rng rng(seed);
  ViewRecord v;
  v.key = {cat, inst, index};
  for (const char* s : {"left", "right"}) {
    cv::Mat c(60, 80, CV_8UC3);
    cv::randu(c, 0, 255);
    v.color[s] = c;
  }
  cv::Mat d(34, 34, CV_32FC1);
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) d.at<float>(y, x) = static_cast<float>(rng.uniform(0.3, 1.5));
  d.at<float>(0, 0) = 0.0f;  // missing
  d.at<float>(1, 0) = std::numeric_limits<float>::quiet_NaN();
  v.depth["tof"] = d;
  cv::Mat m = cv::Mat::zeros(60, 80, CV_8UC1);
  m(cv::Rect(10, 10, 30, 20)).setTo(255);
  v.mask["left"] = m;
  v.turntable_angle_deg = 10.0 * index;
  v.T_object_in_world = pose(index * 10.0 * M_PI / 180, {0, 0, 1}, {0, 0, 0});
  v.extra = {{"lighting", "lab"}};
  (void)info;
  return v;
}

std::size_t countEntries(const std::string& dir) {
  std::size_t n = 0;
  for (auto& e : fs::recursive_directory_iterator(dir)) (void)e, ++n;
  return n;
}

}  // namespace

TEST(Dataset, TurntableRoundTrip) {
  TempDir dir;
  const DatasetInfo info = turntableInfo();
  std::vector<ViewRecord> written;
  {
    DatasetWriter w(dir.path(), info);
    for (int i = 0; i < 3; ++i) {
      written.push_back(turntableView(info, "cup", "cup_01", i, 7 + i));
      w.writeView(written.back());
    }
    written.push_back(turntableView(info, "box", "box_03", 0, 99));
    w.writeView(written.back());  // declares a new category and instance
  }
  DatasetReader r(dir.path());
  ASSERT_EQ(r.info().categories.size(), 2u);
  EXPECT_EQ(r.info().categories[0].name, "cup");
  EXPECT_DOUBLE_EQ(r.info().categories[0].instances[0].extra.at("height_m").get<double>(), 0.1);
  EXPECT_EQ(r.info().categories[1].name, "box");
  EXPECT_EQ(r.info().instanceCount(), 2u);
  const auto keys = r.views();
  ASSERT_EQ(keys.size(), 4u);
  EXPECT_EQ(keys[0].category, "box");  // sorted
  for (const auto& w : written) {
    const ViewRecord v = r.readView(w.key);
    EXPECT_EQ(cv::norm(v.color.at("left"), w.color.at("left"), cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(v.color.at("right"), w.color.at("right"), cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(v.mask.at("left"), w.mask.at("left"), cv::NORM_INF), 0.0);
    // Depth quantised to 0.1 mm: error at most half a count; missing stays missing (0).
    const cv::Mat& a = v.depth.at("tof");
    const cv::Mat& b = w.depth.at("tof");
    ASSERT_EQ(a.type(), CV_32FC1);
    for (int y = 0; y < a.rows; ++y)
      for (int x = 0; x < a.cols; ++x) {
        const float z = b.at<float>(y, x);
        if (z > 0)
          EXPECT_NEAR(a.at<float>(y, x), z, 0.5e-4 + 1e-6);
        else
          EXPECT_EQ(a.at<float>(y, x), 0.0f);
      }
    EXPECT_DOUBLE_EQ(*v.turntable_angle_deg, *w.turntable_angle_deg);
    EXPECT_TRUE(v.T_object_in_world->isApprox(*w.T_object_in_world, 1e-12));
    EXPECT_EQ(v.extra.at("lighting"), "lab");
  }
  // Eq. (1) extrinsic from the sensor poses: a point seen by the ToF camera maps consistently.
  const TofColorCalibration cal = r.info().fusionCalibration();
  const Eigen::Vector3d p_tof(0.02, -0.01, 0.9);
  const Eigen::Vector3d p_world = info.sensors.at("tof").camera.T_camera_in_world() * p_tof;
  const Eigen::Vector3d p_col =
      info.sensors.at("left").camera.T_camera_in_world().inverse() * p_world;
  EXPECT_LT((cal.T_tof_in_color * p_tof - p_col).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(cal.color.distortion().k1, 0.05);
}

TEST(Dataset, InHandViewsWithJointStateAndCameraPose) {
  TempDir dir;
  DatasetInfo info;
  info.name = "in-hand";
  info.rig = "inhand";
  SensorSpec eye;
  eye.camera = PinholeCamera({100, 100, 31.5, 23.5, 64, 48});
  info.sensors["eye"] = eye;
  DatasetWriter w(dir.path(), info);
  ViewRecord v;
  v.key = {"obj", "duck", 12};
  v.color["eye"] = cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3));
  v.joint_positions = {0.1, -0.2, 0.3, 0.4, 0.5, -0.6, 0.7};
  v.T_camera_in_world["eye"] = pose(0.4, {0, 1, 1}, {0.1, 0.2, 0.3});
  v.extra = {{"gaze", {1.0, 2.0}}, {"keyframe", true}};
  w.writeView(v);
  DatasetReader r(dir.path());
  EXPECT_FALSE(r.info().fusion_color.size());
  EXPECT_THROW(r.info().fusionCalibration(), DataError);
  const ViewRecord b = r.readView(r.views().at(0));
  EXPECT_EQ(b.key.index, 12);
  EXPECT_EQ(b.joint_positions, v.joint_positions);
  EXPECT_TRUE(
      b.camera(r.info(), "eye").T_camera_in_world().isApprox(v.T_camera_in_world["eye"], 1e-12));
  EXPECT_EQ(b.extra, v.extra);
  EXPECT_TRUE(b.depth.empty());
}

TEST(Dataset, ResumeSkipsCompleteViewsAndCleansStaleTemporaries) {
  TempDir dir;
  const DatasetInfo info = turntableInfo();
  {
    DatasetWriter w(dir.path(), info);
    w.writeView(turntableView(info, "cup", "cup_01", 0, 1));
  }
  // A run that died while writing view 1: its temporary directory (pid that cannot exist).
  const fs::path stale = fs::path(dir.path()) / "cup/cup_01/.tmp.view_0001.2147483646.0";
  fs::create_directories(stale);
  std::ofstream(stale / "left_color.png") << "partial";
  DatasetReader before(dir.path());
  EXPECT_EQ(before.views().size(), 1u) << "an incomplete view must be invisible";

  DatasetWriter w(dir.path(), info);  // resume
  EXPECT_FALSE(fs::exists(stale)) << "stale temporary directory not removed";
  EXPECT_TRUE(w.hasView({"cup", "cup_01", 0}));
  EXPECT_FALSE(w.hasView({"cup", "cup_01", 1}));
  EXPECT_THROW(w.writeView(turntableView(info, "cup", "cup_01", 0, 1)), IoError);  // no overwrite
  w.writeView(turntableView(info, "cup", "cup_01", 1, 2));
  EXPECT_EQ(DatasetReader(dir.path()).views().size(), 2u);

  DatasetInfo other = info;
  other.sensors.at("tof").depth_scale = 1e-3;
  EXPECT_THROW(DatasetWriter(dir.path(), other), IoError);  // different sensors: refuse

  DatasetWriterOptions o;
  o.overwrite_views = true;
  DatasetWriter ow(dir.path(), info, o);
  ViewRecord again = turntableView(info, "cup", "cup_01", 0, 5);
  ow.writeView(again);
  const ViewRecord back = DatasetReader(dir.path()).readView({"cup", "cup_01", 0});
  EXPECT_EQ(cv::norm(back.color.at("left"), again.color.at("left"), cv::NORM_INF), 0.0);
}

TEST(Dataset, BadViewsLeaveNothingOnDisk) {
  TempDir dir;
  const DatasetInfo info = turntableInfo();
  DatasetWriter w(dir.path(), info);
  const std::size_t before = countEntries(dir.path());
  ViewRecord v = turntableView(info, "cup", "cup_01", 0, 1);
  v.depth["tof"].at<float>(5, 5) = 7.0f;  // beyond 65535 × 0.1 mm
  EXPECT_THROW(w.writeView(v), DataError);
  v = turntableView(info, "cup", "cup_01", 0, 1);
  v.color["left"] = cv::Mat(61, 80, CV_8UC3, cv::Scalar(0));  // wrong size
  EXPECT_THROW(w.writeView(v), DataError);
  v = turntableView(info, "cup", "cup_01", 0, 1);
  v.color["tof"] = cv::Mat(34, 34, CV_8UC3, cv::Scalar(0));  // colour for the depth sensor
  EXPECT_THROW(w.writeView(v), DataError);
  v = turntableView(info, "cup", "cup_01", 0, 1);
  v.key.category = "../evil";
  EXPECT_THROW(w.writeView(v), InvalidArgument);
  EXPECT_EQ(countEntries(dir.path()), before) << "a rejected view left files behind";
  EXPECT_TRUE(DatasetReader(dir.path()).views().empty());
}

TEST(Dataset, LoadValidationNamesFileAndProblem) {
  TempDir dir;
  const DatasetInfo info = turntableInfo();
  {
    DatasetWriter w(dir.path(), info);
    w.writeView(turntableView(info, "cup", "cup_01", 0, 1));
  }
  const std::string index = dir.path() + "/dataset.json";
  const Json good = readJsonFile(index);
  auto expectIoError = [&](const Json& j, const std::string& needle) {
    writeJsonFile(index, j);
    try {
      DatasetReader r(dir.path());
      ADD_FAILURE() << "accepted an index with " << needle;
    } catch (const IoError& e) {
      EXPECT_EQ(e.path().rfind(index, 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  Json j = good;
  j["version"] = 99;
  expectIoError(j, "version 99");
  j = good;
  j.erase("categories");
  expectIoError(j, "'categories'");
  j = good;
  j["sensors"]["tof"].erase("depth_scale");
  expectIoError(j, "'depth_scale'");
  j = good;
  j["sensors"]["left"]["camera"]["intrinsics"].erase("cx");
  expectIoError(j, "'cx'");
  j = good;
  j["fusion"]["T_tof_in_color"][0][3] = 5.0;
  expectIoError(j, "disagrees");
  j = good;
  j["format"] = "something-else";
  expectIoError(j, "format");
  writeJsonFile(index, good);

  // Corrupt images of a complete view: each read names the image file.
  const fs::path vdir = fs::path(dir.path()) / "cup/cup_01/view_0000";
  const ViewKey key{"cup", "cup_01", 0};
  auto expectViewError = [&](const std::string& file, const std::string& needle) {
    try {
      DatasetReader(dir.path()).readView(key);
      ADD_FAILURE() << "accepted " << needle;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const std::string depth = (vdir / "tof_depth.png").string();
  const std::string saved = readTextFile(depth);
  writeTextAtomic(depth, saved.substr(0, saved.size() / 2));  // truncated PNG
  expectViewError(depth, "truncated");
  cv::imwrite(depth, cv::Mat(34, 34, CV_8UC1, cv::Scalar(3)));  // 8-bit where 16-bit expected
  expectViewError(depth, "16-bit");
  cv::imwrite(depth, cv::Mat(30, 34, CV_16UC1, cv::Scalar(3)));  // wrong size
  expectViewError(depth, "34x34");
  fs::remove(depth);
  expectViewError(depth, "no such file");
  writeTextAtomic(depth, saved);
  EXPECT_NO_THROW(DatasetReader(dir.path()).readView(key));
  Json vj = readJsonFile((vdir / "view.json").string());
  vj["index"] = 3;
  writeJsonFile((vdir / "view.json").string(), vj);
  expectViewError("view.json", "lies in");

  // Not a dataset at all.
  TempDir empty;
  EXPECT_THROW(DatasetReader r(empty.path()), IoError);
  EXPECT_FALSE(DatasetReader::looksLikeDataset(empty.path()));
  EXPECT_TRUE(DatasetReader::looksLikeDataset(dir.path()));
  EXPECT_THROW(DatasetReader r("/nonexistent/dataset"), IoError);
}
