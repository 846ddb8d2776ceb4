// `mop fuse`: a synthetic ToF/colour pair through the CLI; bad input gives exit 1 naming the
// file and leaves no output directory behind.

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "mop/core/files.hpp"
#include "mop/core/json.hpp"
#include "mop/io/calibration.hpp"
#include "mop/io/image.hpp"
#include "mop/io/pcd.hpp"
#include "test_support.hpp"

using namespace mop;
namespace fs = std::filesystem;
using test::runMop;

namespace {

struct Inputs {
  std::string color, depth, calib;
};

Inputs writeInputs(const std::string& dir) {
  io::TofColorCalibration c;
  c.color = PinholeCamera({300, 300, 99.5, 74.5, 200, 150}, {-0.05, 0.01, 0, 0, 0});
  c.tof = PinholeCamera({60, 60, 16.5, 16.5, 34, 34});
  c.T_tof_in_color = Eigen::Isometry3d::Identity();
  c.T_tof_in_color.translation() = Eigen::Vector3d(0.04, 0.0, 0.0);
  Inputs in{dir + "/color.png", dir + "/depth.png", dir + "/calib.json"};
  io::writeTofColorCalibration(in.calib, c);
  cv::Mat color(150, 200, CV_8UC3);
  for (int v = 0; v < 150; ++v)
    for (int u = 0; u < 200; ++u) color.at<cv::Vec3b>(v, u) = cv::Vec3b(u, v, 128);
  cv::imwrite(in.color, color);
  cv::Mat depth(34, 34, CV_16UC1, cv::Scalar(900));  // 0.9 m in mm
  depth(cv::Rect(0, 0, 5, 5)).setTo(0);
  cv::imwrite(in.depth, depth);
  return in;
}

std::string args(const Inputs& in, const std::string& out) {
  return "fuse --color " + in.color + " --depth " + in.depth + " --calibration " + in.calib +
         " --out " + out;
}

void expectFailure(const std::string& a, const std::string& out, const std::string& needle) {
  const auto r = runMop(a);
  EXPECT_EQ(r.exit_code, 1) << a << "\n" << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "partial output left behind";
  for (const auto& e : fs::directory_iterator(fs::path(out).parent_path()))
    EXPECT_EQ(e.path().filename().string().rfind(".tmp.", 0), std::string::npos)
        << "temporary left behind: " << e.path();
}

}  // namespace

TEST(CliFuse, WritesTheFusedView) {
  TempDir dir;
  const Inputs in = writeInputs(dir.path());
  const std::string out = dir.path() + "/fused";
  const auto r = runMop("-q " + args(in, out) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_EQ(j.at("width"), 102);  // 34 × 3
  EXPECT_EQ(j.at("height"), 102);
  const cv::Mat color = io::readColorImage(out + "/fused_color.png");
  const cv::Mat valid = io::readMask(out + "/fused_valid.png");
  EXPECT_EQ(color.size(), cv::Size(102, 102));
  EXPECT_EQ(cv::countNonZero(valid), j.at("valid").get<int>());
  const io::LabelledCloud cloud = io::readPcd(out + "/fused_cloud.pcd");
  EXPECT_EQ(cloud.cloud->width, 102u);
  EXPECT_EQ(countFinite(*cloud.cloud), j.at("valid").get<std::size_t>());
  // Fronto-parallel plane at 0.9 m, shifted by the 4 cm baseline of Eq. (1).
  const auto& p = (*cloud.cloud)(60, 60);
  EXPECT_NEAR(p.z, 0.9, 1e-5);
  EXPECT_NEAR(p.x, (60 - 50.5) * 0.9 / 180.0 + 0.04, 1e-5);  // ×3: fx 180, cx (16.5+0.5)·3−0.5
  EXPECT_EQ(readJsonFile(out + "/fused.json").at("format"), "mop-fused-view");
  // Existing output: usage error without --force, replaced with it.
  EXPECT_EQ(runMop("-q " + args(in, out)).exit_code, 2);
  EXPECT_EQ(runMop("-q " + args(in, out) + " --force").exit_code, 0);
  EXPECT_EQ(runMop("fuse --help").exit_code, 0);
}

TEST(CliFuse, BadInputNamesTheFileAndLeavesNoOutput) {
  TempDir dir;
  const Inputs in = writeInputs(dir.path());
  const std::string out = dir.path() + "/fused";
  // 8-bit where 16-bit depth is expected.
  cv::imwrite(in.depth, cv::Mat(34, 34, CV_8UC1, cv::Scalar(90)));
  expectFailure(args(in, out), out, in.depth + ": expected 16-bit");
  // All-zero depth.
  cv::imwrite(in.depth, cv::Mat(34, 34, CV_16UC1, cv::Scalar(0)));
  expectFailure(args(in, out), out, "no valid pixel");
  // Depth and calibration of inconsistent sizes.
  cv::imwrite(in.depth, cv::Mat(30, 34, CV_16UC1, cv::Scalar(900)));
  expectFailure(args(in, out), out, in.depth + ": depth is 34x30");
  cv::imwrite(in.depth, cv::Mat(34, 34, CV_16UC1, cv::Scalar(900)));
  cv::imwrite(in.color, cv::Mat(100, 200, CV_8UC3, cv::Scalar(1, 2, 3)));
  expectFailure(args(in, out), out, in.color + ": image is 200x100");
  // Truncated colour image.
  writeInputs(dir.path());
  const std::string bytes = readTextFile(in.color);
  writeTextAtomic(in.color, bytes.substr(0, bytes.size() / 2));
  expectFailure(args(in, out), out, in.color);
  // Calibration with a missing field.
  writeInputs(dir.path());
  Json c = readJsonFile(in.calib);
  c["tof"]["intrinsics"].erase("fx");
  writeJsonFile(in.calib, c);
  expectFailure(args(in, out), out, in.calib + " (tof): missing field 'fx'");
  writeInputs(dir.path());
  c = readJsonFile(in.calib);
  c.erase("T_tof_in_color");
  writeJsonFile(in.calib, c);
  expectFailure(args(in, out), out, "T_tof_in_color");
  // Missing file.
  writeInputs(dir.path());
  fs::remove(in.depth);
  expectFailure(args(in, out), out, in.depth + ": no such file");
  // Usage errors.
  EXPECT_EQ(runMop("fuse --color x.png").exit_code, 2);
  EXPECT_EQ(runMop(args(in, out) + " --upsample 0").exit_code, 2);
}
