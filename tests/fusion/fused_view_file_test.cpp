// fusion::writeFusedView: the folder `mop fuse` writes, replaced as a whole.

#include "mop/fusion/fused_view_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "mop/core/files.hpp"
#include "mop/io/pcd.hpp"

using namespace mop;
using namespace mop::fusion;
namespace fs = std::filesystem;

namespace {
//! A 4 × 3 fused view with two invalid pixels.
FusedView smallView() {
  FusedView f;
  f.color = cv::Mat(3, 4, CV_8UC3, cv::Scalar(10, 20, 30));
  f.points = cv::Mat(3, 4, CV_32FC3, cv::Scalar(0.1, 0.2, 1.0));
  f.valid = cv::Mat(3, 4, CV_8UC1, cv::Scalar(255));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const cv::Point p : {cv::Point(0, 0), cv::Point(3, 2)}) {
    f.points.at<cv::Vec3f>(p) = cv::Vec3f(nan, nan, nan);
    f.valid.at<uchar>(p) = 0;
  }
  f.camera = PinholeCamera({5, 5, 2, 1.5, 4, 3});
  return f;
}
}  // namespace

TEST(FusedViewFile, WritesTheFourFilesAndReplacesAnOldFolder) {
  TempDir dir("fused_view");
  const std::string out = dir.path() + "/view";
  fs::create_directories(out);
  writeTextAtomic(out + "/stale.txt", "from an earlier run\n");
  FuseFilesOptions in;
  in.color = "c.png";
  in.depth = "d.png";
  in.calibration = "cal.json";
  in.fusion.upsample_factor = 2;
  ProgressOptions quiet;
  quiet.quiet = true;
  const Json meta = writeFusedView(smallView(), in, out, quiet);
  EXPECT_EQ(meta["format"], "mop-fused-view");
  EXPECT_EQ(meta["valid"], 10);
  EXPECT_EQ(meta["upsample_factor"], 2);
  EXPECT_EQ(meta["inputs"]["depth"], "d.png");
  EXPECT_EQ(readJsonFile(out + "/fused.json"), meta);
  EXPECT_FALSE(fs::exists(out + "/stale.txt"));  // the folder is replaced, not merged
  const cv::Mat color = cv::imread(out + "/fused_color.png");
  ASSERT_EQ(color.size(), cv::Size(4, 3));
  EXPECT_EQ(color.at<cv::Vec3b>(1, 1), cv::Vec3b(10, 20, 30));
  EXPECT_EQ(cv::countNonZero(cv::imread(out + "/fused_valid.png", cv::IMREAD_GRAYSCALE)), 10);
  const io::CloudSummary cloud = io::summarizePcd(out + "/fused_cloud.pcd");
  EXPECT_EQ(cloud.width, 4u);
  EXPECT_EQ(cloud.height, 3u);
  EXPECT_EQ(cloud.valid_points, 10u);
  for (const auto& e : fs::directory_iterator(dir.path()))  // no temporary folder is left
    EXPECT_EQ(e.path().filename().string().rfind(".tmp.", 0), std::string::npos) << e.path();
}
