// classify::datasetViews on a mop dataset written here: one object view per dataset view, in
// key order, with the colour sensor's image and mask and the depth sensor's pixels
// back-projected by the pinhole equations; and the dataset id and the errors for other folders.

#include "mop/classify/dataset_views.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/dataset.hpp"

using namespace mop;

namespace {

constexpr int kW = 40, kH = 30;

// Depth in whole 0.1 mm counts (the PNG's scale), 0 (missing) in the first row.
float depthAt(int x, int y) { return y == 0 ? 0.0f : float(5000 + 10 * x + y) * 1e-4f; }

Intrinsics smallCamera() {
  Intrinsics k;
  k.width = kW;
  k.height = kH;
  k.fx = k.fy = 50;
  k.cx = 19.5;
  k.cy = 14.5;
  return k;
}

void writeDataset(const std::string& dir) {
  io::DatasetInfo info;
  info.name = "tiny";
  info.rig = "turntable";
  const PinholeCamera cam(smallCamera());
  info.sensors["rgb"] = {io::SensorKind::kColor, cam, 1e-4};
  info.sensors["depth"] = {io::SensorKind::kDepth, cam, 1e-4};
  io::DatasetWriter w(dir, info);
  for (const auto& [inst, i] :
       std::vector<std::pair<std::string, int>>{{"b", 1}, {"a", 0}, {"a", 1}}) {
    io::ViewRecord v;
    v.key = {"boxes", inst, i};
    v.color["rgb"] = cv::Mat(kH, kW, CV_8UC3, cv::Scalar(10 * i, inst == "a" ? 50 : 90, 200));
    v.depth["depth"] = cv::Mat(kH, kW, CV_32F);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) v.depth["depth"].at<float>(y, x) = depthAt(x, y);
    v.mask["rgb"] = cv::Mat(kH, kW, CV_8UC1, cv::Scalar(0));
    v.mask["rgb"](cv::Rect(5 + i, 5, 10, 10)) = 255;
    w.writeView(v);
  }
}

}  // namespace

TEST(DatasetViews, MopDatasetViewsWithBackProjectedDepth) {
  TempDir d;
  const std::string ds = d.path() + "/ds";
  writeDataset(ds);
  EXPECT_FALSE(classify::isWashingtonDataset(ds));
  EXPECT_EQ(classify::datasetId(ds), std::filesystem::absolute(ds).lexically_normal().string());
  const auto views = classify::datasetViews(ds);
  ASSERT_EQ(views->size(), 3u);
  const std::vector<std::pair<std::string, int>> order = {{"a", 0}, {"a", 1}, {"b", 1}};
  const Intrinsics k = smallCamera();
  for (std::size_t i = 0; i < 3; ++i) {
    const features::ViewFeatures id = views->id(i);
    EXPECT_EQ(id.category, "boxes");
    EXPECT_EQ(id.instance, order[i].first);
    EXPECT_EQ(id.index, order[i].second);
    const features::ObjectView v = views->load(i);
    const int vi = order[i].second;
    EXPECT_EQ(v.color.at<cv::Vec3b>(3, 4),
              cv::Vec3b(uchar(10 * vi), uchar(order[i].first == "a" ? 50 : 90), 200));
    EXPECT_EQ(cv::countNonZero(v.mask), 100);
    EXPECT_NE(v.mask.at<uchar>(5, 5 + vi), 0);
    EXPECT_EQ(v.mask.at<uchar>(5, 4 + vi), 0);
    ASSERT_EQ(v.points.type(), CV_32FC3);
    for (int y = 0; y < kH; y += 7)
      for (int x = 0; x < kW; x += 9) {
        const cv::Vec3f p = v.points.at<cv::Vec3f>(y, x);
        if (y == 0) {
          EXPECT_TRUE(std::isnan(p[2])) << "missing depth gives no point";
          continue;
        }
        const double z = depthAt(x, y);
        EXPECT_NEAR(p[2], z, 1e-6);
        EXPECT_NEAR(p[0], (x - k.cx) / k.fx * z, 1e-5);
        EXPECT_NEAR(p[1], (y - k.cy) / k.fy * z, 1e-5);
      }
  }
  // Seeds follow the view key, not the position.
  EXPECT_NE(views->load(0).seed, views->load(1).seed);
  EXPECT_EQ(views->load(2).seed, classify::datasetViews(ds)->load(2).seed);
}

TEST(DatasetViews, FolderThatIsNoDatasetIsNamed) {
  TempDir d;
  try {
    classify::datasetViews(d.path());
    FAIL() << "an empty folder accepted";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(d.path()), std::string::npos) << e.what();
  }
}
