#include "mop/features/depth_buffer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mop/core/error.hpp"
#include "mop/features/synthetic_view.hpp"

using namespace mop::features;

namespace {

//! The view with every image shifted by (dx, dy) pixels (the object moves within the image;
//! its 3D points stay the same).
ObjectView shifted(const ObjectView& v, int dx, int dy) {
  ObjectView w = v;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  w.points = cv::Mat(v.points.size(), CV_32FC3, cv::Scalar::all(nan));
  // New buffers (assigning cv::Mat::zeros would write into the buffers shared with v).
  w.mask = cv::Mat(v.mask.size(), CV_8UC1, cv::Scalar(0));
  w.color = cv::Mat(v.color.size(), CV_8UC3, cv::Scalar::all(0));
  const cv::Rect src(std::max(0, -dx), std::max(0, -dy), v.points.cols - std::abs(dx),
                     v.points.rows - std::abs(dy));
  const cv::Rect dst(std::max(0, dx), std::max(0, dy), src.width, src.height);
  v.points(src).copyTo(w.points(dst));
  v.mask(src).copyTo(w.mask(dst));
  v.color(src).copyTo(w.color(dst));
  return w;
}

}  // namespace

TEST(DepthBuffer, Has256NormalisedFiniteDimensions) {
  const DepthBuffer db;
  EXPECT_EQ(db.dim(), 256);
  const auto f = db.compute(renderSyntheticView(householdObjectViewOptions(1)));
  ASSERT_EQ(f.size(), 256u);
  double sum = 0;
  for (float x : f) {
    ASSERT_TRUE(std::isfinite(x));
    EXPECT_GE(x, 0.0f);
    sum += x;
  }
  EXPECT_NEAR(sum, 1.0, 1e-4);
  // The zero frequency sits at the window's centre (row 8, column 8) and is the largest.
  const float dc = f[8 * 16 + 8];
  for (float x : f) EXPECT_LE(x, dc);
}

TEST(DepthBuffer, UnchangedByShiftingTheObjectWithinTheImage) {
  const ObjectView v = renderSyntheticView(householdObjectViewOptions(1));
  const DepthBuffer db;
  const auto a = db.compute(v);
  const auto b = db.compute(shifted(v, 57, -31));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_FLOAT_EQ(a[i], b[i]);
}

TEST(DepthBuffer, SpectrumIsSymmetric) {
  // The image is real, so |F(k)| = |F(−k)|: window entry (i, j) equals (16 − i, 16 − j).
  const auto f = DepthBuffer().compute(renderSyntheticView(householdObjectViewOptions(5)));
  for (int i = 1; i < 16; ++i)
    for (int j = 1; j < 16; ++j) EXPECT_NEAR(f[i * 16 + j], f[(16 - i) * 16 + (16 - j)], 1e-6);
}

TEST(DepthBuffer, RenderingFillsTheSquareAndKeepsDepthOrder) {
  SyntheticViewOptions s;
  s.shape = SyntheticShape::kSphere;
  s.size = Eigen::Vector3d(0.1, 0.1, 0.1);
  DepthBufferOptions fit;
  fit.extent = 0;  // the object fills the square
  const cv::Mat img = renderDepthBuffer(renderSyntheticView(s), fit);
  ASSERT_EQ(img.rows, 64);
  // The sphere's centre (nearest) is brightest; its rim is half a radius deeper in 2L units.
  const float centre = img.at<float>(32, 32);
  EXPECT_NEAR(centre, 1.0f, 0.02f);
  EXPECT_EQ(img.at<float>(0, 0), 0.0f);  // square corner: outside the disc
  EXPECT_GT(img.at<float>(32, 1), 0.5f);
  EXPECT_LT(img.at<float>(32, 1), 0.9f);
}

TEST(DepthBuffer, MetricExtentKeepsSizeFitExtentDoesNot) {
  // Two spheres of radius 5 and 10 cm: scale-normalised renderings match, metric ones do not;
  // with a 30 cm square the 10 cm ball covers 4x the pixels of the 5 cm one.
  SyntheticViewOptions s;
  s.shape = SyntheticShape::kSphere;
  s.size = Eigen::Vector3d(0.05, 0.05, 0.05);
  const ObjectView small = renderSyntheticView(s);
  s.size = Eigen::Vector3d(0.1, 0.1, 0.1);
  const ObjectView large = renderSyntheticView(s);
  DepthBufferOptions fit, metric;
  fit.extent = 0;
  metric.extent = 0.3;
  const auto covered = [](const cv::Mat& img) { return cv::countNonZero(img > 0); };
  const cv::Mat fs = renderDepthBuffer(small, fit), fl = renderDepthBuffer(large, fit);
  EXPECT_NEAR(covered(fs), covered(fl), 0.03 * covered(fl));
  const cv::Mat ms = renderDepthBuffer(small, metric), ml = renderDepthBuffer(large, metric);
  EXPECT_NEAR(static_cast<double>(covered(ml)) / covered(ms), 4.0, 0.4);
  const auto a = DepthBuffer(metric).compute(small), b = DepthBuffer(metric).compute(large);
  double l1 = 0;
  for (std::size_t i = 0; i < a.size(); ++i) l1 += std::abs(a[i] - b[i]);
  EXPECT_GT(l1, 0.1);
  // A square smaller than the object: the outside is left out, not piled up on the border.
  metric.extent = 0.1;
  const cv::Mat cut = renderDepthBuffer(large, metric);
  EXPECT_GT(covered(cut), 0.9 * cut.total());
  EXPECT_THROW(DepthBuffer(DepthBufferOptions{64, 16, -0.1}), mop::InvalidArgument);
}

TEST(DepthBuffer, DegenerateInputIsDefined) {
  const DepthBuffer db;
  ObjectView v;
  v.points = cv::Mat(20, 20, CV_32FC3, cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
  for (float x : db.compute(v)) EXPECT_EQ(x, 0.0f);
  v.points.at<cv::Vec3f>(1, 1) = cv::Vec3f(0, 0, 1);
  v.points.at<cv::Vec3f>(1, 2) = cv::Vec3f(0, 0, 1);
  v.points.at<cv::Vec3f>(1, 3) = cv::Vec3f(0, 0, 1);  // 3 identical points: zero extent
  for (float x : db.compute(v)) EXPECT_EQ(x, 0.0f);
  v.points.at<cv::Vec3f>(1, 3) = cv::Vec3f(0.01f, 0, 1);  // tiny object: still finite
  for (float x : db.compute(v)) EXPECT_TRUE(std::isfinite(x));
  v.mask = cv::Mat(20, 21, CV_8UC1);
  EXPECT_THROW(db.compute(v), mop::DataError);
  DepthBufferOptions o;
  o.window = 128;
  EXPECT_THROW(DepthBuffer{o}, mop::InvalidArgument);
}
