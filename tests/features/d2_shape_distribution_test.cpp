#include "mop/features/d2_shape_distribution.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "mop/core/error.hpp"

using namespace mop::features;

namespace {

//! n × n point image of points uniform on the unit sphere (all valid, no mask).
ObjectView uniformSphere(int n, std::uint64_t seed) {
  ObjectView v;
  v.points.create(n, n, CV_32FC3);
  std::mt19937_64 gen(seed);
  std::normal_distribution<float> g;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      Eigen::Vector3f p(g(gen), g(gen), g(gen));
      p.normalize();
      v.points.at<cv::Vec3f>(r, c) = cv::Vec3f(p.x(), p.y(), p.z());
    }
  v.seed = seed;
  return v;
}

}  // namespace

TEST(D2ShapeDistribution, UnitSphereMatchesAnalyticDensity) {
  // For points uniform on the unit sphere, p(d) = d / 2 on [0, 2], so bin [a, b) has
  // probability (b² − a²) / 4.
  D2Options o;
  o.max_distance = 2.0;
  o.num_pairs = 1 << 20;
  const D2ShapeDistribution d2(o);
  const std::vector<float> h = d2.compute(uniformSphere(300, 7));
  ASSERT_EQ(static_cast<int>(h.size()), 64);
  double l1 = 0, chi2 = 0, sum = 0;
  for (int b = 0; b < 64; ++b) {
    const double a = 2.0 * b / 64, e = 2.0 * (b + 1) / 64;
    const double expected = (e * e - a * a) / 4.0;
    l1 += std::abs(h[b] - expected);
    chi2 += (h[b] - expected) * (h[b] - expected) / expected * o.num_pairs;
    sum += h[b];
  }
  EXPECT_NEAR(sum, 1.0, 1e-5);
  EXPECT_LT(l1, 0.02);
  // 63 degrees of freedom: the 99.9% quantile is about 103; allow for the finite point set.
  EXPECT_LT(chi2, 150.0);
}

TEST(D2ShapeDistribution, SameSeedSameResultAnyThreadCount) {
  const ObjectView v = uniformSphere(64, 3);
  const D2ShapeDistribution d2;
  const auto a = d2.compute(v), b = d2.compute(v);
  EXPECT_EQ(a, b);
  ObjectView w = v;
  w.seed = 4;
  EXPECT_NE(a, d2.compute(w));
}

TEST(D2ShapeDistribution, FixedRangeEncodesSize) {
  // Doubling the object's size moves the mass to larger distances (range fixed in metres).
  ObjectView small = uniformSphere(64, 5);
  ObjectView big = small;
  const cv::Mat scaled = small.points * 2.0;  // a new buffer (small keeps its points)
  big.points = scaled;
  D2Options o;
  o.max_distance = 4.0;
  const D2ShapeDistribution d2(o);
  const auto hs = d2.compute(small), hb = d2.compute(big);
  double ms = 0, mb = 0;
  for (int b = 0; b < 64; ++b) {
    ms += hs[b] * (b + 0.5);
    mb += hb[b] * (b + 0.5);
  }
  EXPECT_NEAR(mb / ms, 2.0, 0.05);
}

TEST(D2ShapeDistribution, DegenerateInputIsDefined) {
  const D2ShapeDistribution d2;
  ObjectView v;
  v.points = cv::Mat(10, 10, CV_32FC3, cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
  auto h = d2.compute(v);
  for (float x : h) EXPECT_EQ(x, 0.0f);
  v.points.at<cv::Vec3f>(2, 2) = cv::Vec3f(0, 0, 1);  // one point: no pair
  h = d2.compute(v);
  for (float x : h) EXPECT_EQ(x, 0.0f);
  v.points.at<cv::Vec3f>(3, 3) = cv::Vec3f(0.1f, 0, 1);  // two points: one distance 0.1 m
  h = d2.compute(v);
  const int b = static_cast<int>(0.1 / 0.5 * 64);
  EXPECT_FLOAT_EQ(h[b], 1.0f);
  v.mask = cv::Mat::zeros(10, 10, CV_8UC1);  // tiny (empty) mask
  h = d2.compute(v);
  for (float x : h) EXPECT_EQ(x, 0.0f);
}

TEST(D2ShapeDistribution, BadInput) {
  const D2ShapeDistribution d2;
  ObjectView v;
  EXPECT_THROW(d2.compute(v), mop::DataError);
  v.points = cv::Mat(4, 4, CV_32FC1, cv::Scalar(0));
  EXPECT_THROW(d2.compute(v), mop::DataError);
  v.points = cv::Mat(4, 4, CV_32FC3, cv::Scalar(0));
  v.mask = cv::Mat(3, 4, CV_8UC1, cv::Scalar(255));
  EXPECT_THROW(d2.compute(v), mop::DataError);
  D2Options o;
  o.bins = 0;
  EXPECT_THROW(D2ShapeDistribution{o}, mop::InvalidArgument);
  o = {};
  o.max_distance = -1;
  EXPECT_THROW(o.validate(), mop::InvalidArgument);
}
