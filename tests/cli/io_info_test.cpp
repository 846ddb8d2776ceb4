// `mop info`: counts on every real recording cross-checked against PCL's and OpenCV's own
// readers; datasets; bad input gives exit 1 with the file named, bad usage exit 2.

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "cli_fixtures.hpp"
#include "mop/core/files.hpp"
#include "mop/core/json.hpp"
#include "mop/io/dataset.hpp"
#include "test_support.hpp"

using namespace mop;
namespace fs = std::filesystem;
using test::runMop;

namespace {

Json infoJson(const std::string& path) {
  const auto r = runMop("info --json '" + path + "'");
  EXPECT_EQ(r.exit_code, 0) << path << ": " << r.err;
  try {
    return Json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << path << ": stdout is not JSON: " << r.out;
    return Json::object();
  }
}

void expectFails(const std::string& args, int code, const std::string& needle) {
  const auto r = runMop(args);
  EXPECT_EQ(r.exit_code, code) << args << "\nstderr: " << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\nstderr: " << r.err;
  EXPECT_TRUE(r.out.empty()) << "no output on stdout expected for a failure: " << r.out;
}

}  // namespace

//! One `mop info --json` run over several paths (start-up of the binary dominates otherwise).
std::vector<Json> infoJsonMany(const std::vector<std::string>& paths) {
  std::string args = "info --json";
  for (const auto& p : paths) args += " '" + p + "'";
  const auto r = runMop(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  try {
    const Json j = Json::parse(r.out);
    EXPECT_TRUE(j.is_array());
    EXPECT_EQ(j.size(), paths.size());
    return j.get<std::vector<Json>>();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "stdout is not a JSON array: " << r.out.substr(0, 200);
    return std::vector<Json>(paths.size(), Json::object());
  }
}

TEST(CliInfo, EveryRealCloudMatchesPcl) {
  MOP_REQUIRE_SHARED_DATA();
  std::vector<std::string> files;
  for (const char* sub : {"mosd/learn", "pcl-scenes"})
    for (const auto& e : fs::directory_iterator(test::sharedData(sub)))
      if (e.path().extension() == ".pcd") files.push_back(e.path().string());
  const std::vector<Json> infos = infoJsonMany(files);
  ASSERT_EQ(infos.size(), files.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string& f = files[i];
    SCOPED_TRACE(f);
    const Json& j = infos[i];
    pcl::PointCloud<pcl::PointXYZRGBL> peer;
    ASSERT_EQ(pcl::io::loadPCDFile(f, peer), 0);
    std::size_t finite = 0;
    std::map<std::string, std::size_t> labels;
    for (const auto& p : peer.points) {
      finite += std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
      ++labels[std::to_string(p.label)];
    }
    EXPECT_EQ(j.at("kind"), "cloud");
    EXPECT_EQ(j.at("points").get<std::size_t>(), peer.size());
    EXPECT_EQ(j.at("valid_points").get<std::size_t>(), finite);
    EXPECT_EQ(j.at("width").get<std::uint32_t>(), peer.width);
    EXPECT_EQ(j.at("height").get<std::uint32_t>(), peer.height);
    EXPECT_TRUE(j.at("fields").is_array());
    const bool labelled = f.find("mosd") != std::string::npos;
    ASSERT_EQ(j.contains("labels"), labelled);
    if (labelled) {
      EXPECT_EQ(j.at("labels").get<decltype(labels)>(), labels);
    }
    ++n;
  }
  EXPECT_EQ(n, 48u);
  const Json dir = infoJson(test::sharedData("mosd/learn"));
  EXPECT_EQ(dir.at("kind"), "cloud_directory");
  EXPECT_EQ(dir.at("clouds"), 45);
  EXPECT_EQ(dir.at("labelled_clouds"), 45);
}

TEST(CliInfo, EveryKinectFileMatchesOpenCv) {
  MOP_REQUIRE_SHARED_DATA();
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(test::sharedData("kinect-frames")))
    if (e.path().filename().string().rfind("frame_", 0) == 0) files.push_back(e.path().string());
  // _depth.tiff, _rgb.tiff and .xml all describe the frame.
  const std::vector<Json> infos = infoJsonMany(files);
  ASSERT_EQ(infos.size(), files.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string& f = files[i];
    SCOPED_TRACE(f);
    const Json& j = infos[i];
    std::string stem = f;
    for (const std::string suffix : {"_depth.tiff", "_rgb.tiff", ".xml"})
      if (stem.size() > suffix.size() &&
          stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0)
        stem.resize(stem.size() - suffix.size());
    const cv::Mat raw = cv::imread(stem + "_depth.tiff", cv::IMREAD_ANYDEPTH);
    ASSERT_EQ(raw.type(), CV_16UC1);
    EXPECT_EQ(j.at("kind"), "rgbd_frame");
    EXPECT_EQ(j.at("width"), raw.cols);
    EXPECT_EQ(j.at("height"), raw.rows);
    EXPECT_EQ(j.at("valid_depth").get<int>(), cv::countNonZero(raw));
    EXPECT_DOUBLE_EQ(j.at("fx").get<double>(), 525.0);
    EXPECT_DOUBLE_EQ(j.at("fy").get<double>(), 525.0);
    EXPECT_DOUBLE_EQ(j.at("cx").get<double>(), 320.0);
    EXPECT_DOUBLE_EQ(j.at("cy").get<double>(), 240.0);
    ++n;
  }
  EXPECT_EQ(n, 9u);
}

TEST(CliInfo, MopDatasetAndWashingtonLayout) {
  TempDir tmp;
  const io::DatasetInfo info = test::tinyEyeDatasetInfo("cli");
  {
    io::DatasetWriter w(tmp.path() + "/ds", info);
    for (int i = 0; i < 3; ++i) {
      io::ViewRecord v;
      v.key = {i < 2 ? "cup" : "box", i < 2 ? "cup_1" : "box_1", i};
      v.color["eye"] = cv::Mat(12, 16, CV_8UC3, cv::Scalar(i, 2, 3));
      w.writeView(v);
    }
    w.declareInstance("cup", {"cup_2", Json::object()});  // declared, no views yet
  }
  for (const std::string& p : {tmp.path() + "/ds", tmp.path() + "/ds/dataset.json"}) {
    const Json j = infoJson(p);
    EXPECT_EQ(j.at("kind"), "mop_dataset");
    EXPECT_EQ(j.at("categories"), Json({"cup", "box"}));
    EXPECT_EQ(j.at("views"), 3);
    EXPECT_EQ(j.at("instances"), 3);
    EXPECT_EQ(j.at("per_category").at("cup").at("views"), 2);
  }
  // Washington layout fixture.
  const fs::path inst = fs::path(tmp.path()) / "w/rgbd-dataset/food_can/food_can_2";
  fs::create_directories(inst);
  for (int frame : {1, 2}) {
    const std::string stem = (inst / ("food_can_2_1_" + std::to_string(frame))).string();
    cv::imwrite(stem + "_crop.png", cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3)));
    cv::imwrite(stem + "_depthcrop.png", cv::Mat(8, 8, CV_16UC1, cv::Scalar(700)));
    std::ofstream(stem + "_loc.txt") << "10,20";
  }
  const Json w = infoJson(tmp.path() + "/w");
  EXPECT_EQ(w.at("kind"), "washington_dataset");
  EXPECT_EQ(w.at("categories"), Json({"food_can"}));
  EXPECT_EQ(w.at("frames"), 2);
  // Text mode prints the same facts.
  const auto text = runMop("info '" + tmp.path() + "/ds'");
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("views: 3"), std::string::npos) << text.out;
}

TEST(CliInfo, BadInputExitCodes) {
  TempDir tmp;
  expectFails("info --json " + tmp.path() + "/missing.pcd", 1, tmp.path() + "/missing.pcd");
  const std::string empty = tmp.path() + "/empty.pcd";
  writeTextAtomic(empty,
                  "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\n"
                  "HEIGHT 1\nPOINTS 0\nDATA binary\n");
  expectFails("info --json " + empty, 1, "empty cloud");
  fs::create_directories(tmp.path() + "/layout/a/b");
  expectFails("info --json " + tmp.path() + "/layout", 1, "unknown dataset layout");
  writeTextAtomic(tmp.path() + "/notes.txt", "hello");
  expectFails("info --json " + tmp.path() + "/notes.txt", 1, "unknown kind of file");
  expectFails("info", 2, "PATH");
  expectFails("info --bogus x", 2, "bogus");
  writeTextAtomic(tmp.path() + "/ds/dataset.json", "{\"format\": \"mop-dataset\", \"version\": 1}");
  expectFails("info --json " + tmp.path() + "/ds", 1, "dataset.json: missing field 'name'");
  EXPECT_EQ(runMop("info --help").exit_code, 0);
  // One bad path among good ones: exit 1 and nothing on stdout.
  const std::string good = tmp.path() + "/good.pcd";
  writeTextAtomic(good,
                  "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\n"
                  "HEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  EXPECT_EQ(infoJson(good).at("valid_points"), 1);
  expectFails("info --json " + good + " " + tmp.path() + "/missing.pcd", 1, "missing.pcd");

  if (!test::haveSharedData()) GTEST_SKIP() << "../shared/data absent: real-file cases skipped";
  const std::string bytes = readTextFile(test::sharedData("mosd/learn/learn5.pcd"));
  const std::string trunc = tmp.path() + "/learn5.pcd";
  writeTextAtomic(trunc, bytes.substr(0, bytes.size() / 2));
  expectFails("info --json " + trunc, 1, trunc + ": truncated");
  // A Kinect frame whose depth is 8-bit.
  const std::string src = test::sharedData("kinect-frames/frame_20121214T142255.814212");
  const std::string stem = tmp.path() + "/frame_1";
  fs::copy_file(src + "_rgb.tiff", stem + "_rgb.tiff");
  fs::copy_file(src + ".xml", stem + ".xml");
  cv::Mat d = cv::imread(src + "_depth.tiff", cv::IMREAD_ANYDEPTH);
  d.convertTo(d, CV_8U, 1.0 / 256);
  cv::imwrite(stem + "_depth.tiff", d);
  expectFails("info --json " + stem + "_depth.tiff", 1, stem + "_depth.tiff: expected 16-bit");
}
