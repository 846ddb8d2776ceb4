#include "mop/features/shape_index_histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "mop/core/error.hpp"
#include "mop/features/synthetic_view.hpp"

using namespace mop::features;

namespace {

//! Fraction of the histogram's mass with shape index in [lo, hi].
double massIn(const std::vector<float>& h, double lo, double hi) {
  const int bins = static_cast<int>(h.size());
  double m = 0;
  for (int b = 0; b < bins; ++b) {
    const double centre = -1.0 + 2.0 * (b + 0.5) / bins;
    if (centre >= lo && centre <= hi) m += h[b];
  }
  return m;
}

struct CurvatureStats {
  int n = 0;
  double k1 = 0, k2 = 0;  // medians
};

//! Medians of the principal curvatures over the central part of the object (away from its
//! silhouette, where the neighbourhood is one-sided).
CurvatureStats centralCurvatures(const ObjectView& v, const ShapeIndexOptions& o, int margin) {
  const cv::Mat k = principalCurvatures(v, o);
  cv::Mat inner;
  cv::erode(v.mask, inner, cv::Mat::ones(2 * margin + 1, 2 * margin + 1, CV_8U));
  std::vector<double> a, b;
  for (int r = 0; r < k.rows; ++r)
    for (int c = 0; c < k.cols; ++c) {
      const cv::Vec2f kk = k.at<cv::Vec2f>(r, c);
      if (!inner.at<uchar>(r, c) || !std::isfinite(kk[0])) continue;
      EXPECT_LE(kk[0], kk[1]);
      a.push_back(kk[0]);
      b.push_back(kk[1]);
    }
  CurvatureStats s;
  s.n = static_cast<int>(a.size());
  if (s.n == 0) return s;
  std::nth_element(a.begin(), a.begin() + s.n / 2, a.end());
  std::nth_element(b.begin(), b.begin() + s.n / 2, b.end());
  s.k1 = a[s.n / 2];
  s.k2 = b[s.n / 2];
  return s;
}

//! The 1 cm neighbourhood of the analytic tests: noise-free surfaces, small shapes (the default
//! radius, 5 cm, is chosen for 1 % ToF noise; see DefaultRadiusResolvesANoisyTofSphere).
ShapeIndexOptions fineRadius() {
  ShapeIndexOptions o;
  o.radius = 0.01;
  return o;
}

}  // namespace

TEST(ShapeIndex, Eq3Values) {
  EXPECT_FLOAT_EQ(shapeIndex(1, 1), 1.0f);     // cap
  EXPECT_FLOAT_EQ(shapeIndex(-1, -1), -1.0f);  // cup
  EXPECT_FLOAT_EQ(shapeIndex(0, 1), 0.5f);     // ridge
  EXPECT_FLOAT_EQ(shapeIndex(-1, 0), -0.5f);   // rut
  EXPECT_FLOAT_EQ(shapeIndex(-1, 1), 0.0f);    // symmetric saddle
  EXPECT_FLOAT_EQ(shapeIndex(1, 0), 0.5f);     // order of the arguments does not matter
  EXPECT_FLOAT_EQ(shapeIndex(0, 0), 0.0f);
}

TEST(ShapeIndex, SphereIsPlusOneOutsideMinusOneInside) {
  SyntheticViewOptions s;
  s.shape = SyntheticShape::kSphere;
  s.size = Eigen::Vector3d(0.08, 0.08, 0.08);
  s.T_object_in_camera = Eigen::Translation3d(0.02, -0.01, 0.5);
  const ShapeIndexOptions o = fineRadius();
  const ObjectView outside = renderSyntheticView(s);
  const CurvatureStats cs = centralCurvatures(outside, o, 20);
  ASSERT_GT(cs.n, 100);
  EXPECT_NEAR(cs.k1, 1 / 0.08, 0.05 / 0.08);  // κ = 1/R = 12.5 /m within 5%
  EXPECT_NEAR(cs.k2, 1 / 0.08, 0.05 / 0.08);
  const auto h_out = ShapeIndexHistogram(o).compute(outside);
  EXPECT_GT(massIn(h_out, 0.9, 1.0), 0.9);

  s.inside = true;  // camera inside a sphere of radius 0.8 m, looking at its far wall
  s.size = Eigen::Vector3d(0.8, 0.8, 0.8);
  s.T_object_in_camera = Eigen::Translation3d(0.05, 0.0, 0.1);
  const ObjectView inside = renderSyntheticView(s);
  const CurvatureStats ci = centralCurvatures(inside, o, 20);
  ASSERT_GT(ci.n, 100);
  EXPECT_NEAR(ci.k1, -1 / 0.8, 0.1 / 0.8);
  EXPECT_NEAR(ci.k2, -1 / 0.8, 0.1 / 0.8);
  const auto h_in = ShapeIndexHistogram(o).compute(inside);
  EXPECT_GT(massIn(h_in, -1.0, -0.9), 0.9);
}

TEST(ShapeIndex, CylinderIsPlusHalfOutsideMinusHalfInside) {
  SyntheticViewOptions s;
  s.shape = SyntheticShape::kCylinder;
  s.size = Eigen::Vector3d(0.05, 0.6, 0.05);  // long: the caps are out of view
  s.T_object_in_camera = Eigen::Translation3d(0.0, 0.0, 0.5);
  const ShapeIndexOptions o = fineRadius();
  const ObjectView outside = renderSyntheticView(s);
  const CurvatureStats cs = centralCurvatures(outside, o, 15);
  ASSERT_GT(cs.n, 100);
  EXPECT_NEAR(cs.k1, 0.0, 0.5);
  EXPECT_NEAR(cs.k2, 1 / 0.05, 0.05 / 0.05);
  const auto h_out = ShapeIndexHistogram(o).compute(outside);
  EXPECT_GT(massIn(h_out, 0.44, 0.56), 0.85);

  s.inside = true;
  s.size = Eigen::Vector3d(0.6, 3.0, 0.6);
  s.T_object_in_camera = Eigen::Translation3d(0.0, 0.0, 0.1);
  const ObjectView inside = renderSyntheticView(s);
  const auto h_in = ShapeIndexHistogram(o).compute(inside);
  EXPECT_GT(massIn(h_in, -0.56, -0.44), 0.85);
}

TEST(ShapeIndex, SaddleIsZero) {
  SyntheticViewOptions s;
  s.shape = SyntheticShape::kHeightField;
  s.size = Eigen::Vector3d(0.03, 0.03, 1);
  s.curv_x = 10.0;
  s.curv_y = -10.0;
  s.T_object_in_camera = Eigen::Translation3d(0.0, 0.0, 0.5);
  const ShapeIndexOptions o = fineRadius();
  const ObjectView v = renderSyntheticView(s);
  const CurvatureStats cs = centralCurvatures(v, o, 10);
  ASSERT_GT(cs.n, 50);
  EXPECT_NEAR(cs.k1, -10.0, 1.0);
  EXPECT_NEAR(cs.k2, 10.0, 1.0);
  const auto h = ShapeIndexHistogram(o).compute(v);
  EXPECT_GT(massIn(h, -0.1, 0.1), 0.85);
}

TEST(ShapeIndex, DefaultRadiusResolvesANoisyTofSphere) {
  // A ball of radius 10 cm 1 m in front of a 204 × 204 ToF-like camera (f = 280 px) with
  // σ = 1 cm depth noise (1 % of the distance, sim::TofOptions::relative_noise): a 1 cm
  // neighbourhood fits the noise, the default 5 cm one the sphere (cap, s = +1).
  SyntheticViewOptions s;
  s.shape = SyntheticShape::kSphere;
  s.size = Eigen::Vector3d(0.1, 0.1, 0.1);
  const ObjectView v = renderSyntheticView(onTofGrid(s, 1.0, 5));
  const ShapeIndexOptions defaults;
  ASSERT_DOUBLE_EQ(defaults.radius, 0.05);
  const auto h_default = ShapeIndexHistogram(defaults).compute(v);
  const auto h_fine = ShapeIndexHistogram(fineRadius()).compute(v);
  // Convex (s > 0) almost everywhere with the default; a coin toss with 1 cm (measured
  // 0.94 and 0.55 for this seed).
  EXPECT_GT(massIn(h_default, 0.0, 1.0), 0.85);
  EXPECT_LT(massIn(h_fine, 0.0, 1.0), 0.7);
  // Median curvatures in the central part: both positive and near 1/R = 10 /m with the default
  // (measured 3.5 and 13.0), noise-sized with 1 cm (measured −82 and 93).
  const CurvatureStats cd = centralCurvatures(v, defaults, 6);
  const CurvatureStats cf = centralCurvatures(v, fineRadius(), 6);
  ASSERT_GT(cd.n, 50);
  ASSERT_GT(cf.n, 50);
  EXPECT_GT(cd.k1, 0.0);
  EXPECT_NEAR(cd.k2, 10.0, 5.0);
  EXPECT_GT(cf.k2 - cf.k1, 50.0);
}

TEST(ShapeIndex, TiltedPlaneIsPlanar) {
  SyntheticViewOptions s;
  s.shape = SyntheticShape::kHeightField;
  s.size = Eigen::Vector3d(0.1, 0.1, 1);
  s.slope_x = 0.8;
  s.slope_y = -0.3;
  const ObjectView v = renderSyntheticView(s);
  const auto h = ShapeIndexHistogram().compute(v);
  double sum = 0;
  for (float x : h) sum += x;
  EXPECT_LT(sum, 0.02);  // (almost) every point is planar: no shape index
}

TEST(ShapeIndex, HistogramSumsToAtMostOneAndIsFinite) {
  const ObjectView v = renderSyntheticView(householdObjectViewOptions(3));
  const auto h = ShapeIndexHistogram().compute(v);
  ASSERT_EQ(h.size(), 50u);
  double sum = 0;
  for (float x : h) {
    EXPECT_TRUE(std::isfinite(x));
    EXPECT_GE(x, 0.0f);
    sum += x;
  }
  EXPECT_LE(sum, 1.0 + 1e-5);
  EXPECT_GT(sum, 0.5);  // a can is mostly curved
}

TEST(ShapeIndex, DegenerateInputIsDefined) {
  const ShapeIndexHistogram si;
  ObjectView v;
  v.points = cv::Mat(30, 30, CV_32FC3, cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
  for (float x : si.compute(v)) EXPECT_EQ(x, 0.0f);
  v.points.at<cv::Vec3f>(3, 3) = cv::Vec3f(0, 0, 1);
  v.points.at<cv::Vec3f>(3, 4) = cv::Vec3f(0.001f, 0, 1);
  for (float x : si.compute(v)) EXPECT_EQ(x, 0.0f);
  v.points = cv::Mat(4, 4, CV_32FC1);
  EXPECT_THROW(si.compute(v), mop::DataError);
  ShapeIndexOptions o;
  o.window_samples = 4;
  EXPECT_THROW(ShapeIndexHistogram{o}, mop::InvalidArgument);
  o = {};
  o.radius = 0;
  EXPECT_THROW(o.validate(), mop::InvalidArgument);
}
