#include "mop/io/point_cloud.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mop/core/error.hpp"

using namespace mop;

namespace {
RgbdFrame planeFrame() {
  RgbdFrame f;
  f.camera = PinholeCamera({100, 100, 31.5, 23.5, 64, 48});
  f.color = cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 20, 30));
  f.depth = cv::Mat(48, 64, CV_32FC1, cv::Scalar(1.5f));
  f.depth(cv::Rect(0, 0, 8, 8)).setTo(0.0f);  // missing corner
  return f;
}
}  // namespace

TEST(PointCloud, OrganizedRoundTrip) {
  const RgbdFrame f = planeFrame();
  const auto cloud = toOrganizedCloud(f);
  ASSERT_EQ(cloud->width, 64u);
  ASSERT_EQ(cloud->height, 48u);
  EXPECT_EQ(countFinite(*cloud), 64u * 48u - 64u);
  EXPECT_EQ(f.validDepthCount(), 64u * 48u - 64u);
  // Every point of a fronto-parallel plane has z = 1.5 and projects back onto its pixel.
  const auto& p = (*cloud)(40, 30);
  EXPECT_FLOAT_EQ(p.z, 1.5f);
  EXPECT_NEAR(p.x, (40 - 31.5) * 1.5 / 100, 1e-6);
  EXPECT_EQ(p.r, 30);
  EXPECT_EQ(p.b, 10);
  EXPECT_TRUE(std::isnan((*cloud)(2, 2).x));
  const RgbdFrame back = fromOrganizedCloud(*cloud, f.camera);
  EXPECT_EQ(cv::norm(back.depth, f.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(back.color, f.color, cv::NORM_INF), 0.0);
}

TEST(PointCloud, MaskAndInconsistentSizes) {
  RgbdFrame f = planeFrame();
  f.mask = cv::Mat::zeros(48, 64, CV_8UC1);
  f.mask(cv::Rect(20, 20, 10, 10)).setTo(255);
  EXPECT_EQ(countFinite(*toOrganizedCloud(f, true)), 100u);
  f.depth = cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.0f));
  EXPECT_THROW(toOrganizedCloud(f), DataError);
  RgbdFrame g = planeFrame();
  g.depth.convertTo(g.depth, CV_16U);
  EXPECT_THROW(g.validate("x.tiff"), DataError);
}
