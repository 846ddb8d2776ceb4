#include "mop/features/shape_context_3d.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <tuple>
#include <vector>

#include "../../src/features/shape_context_bins.hpp"
#include "mop/core/error.hpp"
#include "mop/features/synthetic_view.hpp"

using namespace mop::features;

TEST(ShapeContext3D, Has165Dimensions) {
  EXPECT_EQ(ShapeContext3D().localDim(), 165);
  EXPECT_EQ(ShapeContext3D().name(), "sc3d");
}

TEST(ShapeContext3D, PlanePutsAllMassInThe90DegreeElevationBin) {
  SyntheticViewOptions s;
  s.shape = SyntheticShape::kHeightField;
  s.size = Eigen::Vector3d(0.2, 0.2, 1);
  s.slope_x = 0.5;  // a tilted plane
  s.slope_y = 0.2;
  const ObjectView v = renderSyntheticView(s);
  const ShapeContext3D sc;
  const cv::Mat d = sc.computeLocal(v);
  ASSERT_GT(d.rows, 50);
  ASSERT_EQ(d.cols, 165);
  const int R = sc.options().radial_bins, mid = sc.options().elevation_bins / 2;  // 90° bin
  for (int k = 0; k < d.rows; ++k) {
    double in_mid = 0, total = 0;
    for (int e = 0; e < sc.options().elevation_bins; ++e)
      for (int r = 0; r < R; ++r) {
        const float x = d.at<float>(k, e * R + r);
        ASSERT_TRUE(std::isfinite(x));
        total += x;
        if (e == mid) in_mid += x;
      }
    EXPECT_NEAR(total, 1.0, 1e-4);
    EXPECT_NEAR(in_mid, 1.0, 1e-4) << "keypoint " << k;
  }
}

TEST(ShapeContext3D, ConvexSurfaceLiesBelowTheTangentPlane) {
  // Seen from outside, a sphere bends away from the (camera-facing) normal: elevations > 90°.
  SyntheticViewOptions s;
  s.shape = SyntheticShape::kSphere;
  s.size = Eigen::Vector3d(0.1, 0.1, 0.1);
  const ShapeContext3D sc;
  const cv::Mat d = sc.computeLocal(renderSyntheticView(s));
  ASSERT_GT(d.rows, 20);
  const int R = sc.options().radial_bins, mid = sc.options().elevation_bins / 2;
  double above = 0, below = 0;
  for (int k = 0; k < d.rows; ++k)
    for (int e = 0; e < sc.options().elevation_bins; ++e)
      for (int r = 0; r < R; ++r) {
        if (e < mid) above += d.at<float>(k, e * R + r);
        if (e > mid) below += d.at<float>(k, e * R + r);
      }
  EXPECT_GT(below, 5 * above);
}

TEST(ShapeContext3D, DefaultsKeepANoisyTofPlaneNearTheTangentPlane) {
  // A tilted 40 × 40 cm plane 1 m in front of a 204 × 204 ToF-like camera (f = 280 px) with
  // σ = 1 cm depth noise (1 % of the distance, sim::TofOptions::relative_noise). With the
  // defaults (3 cm normals, 16 cm support, 2 cm inner bin edge) the neighbours stay near the
  // tangent plane (elevation bins 4-6, 65°-115°); with the former 1.5 cm normals, 5 cm support
  // and 5 mm inner edge the noise spreads them.
  SyntheticViewOptions s;
  s.shape = SyntheticShape::kHeightField;
  s.size = Eigen::Vector3d(0.2, 0.2, 1);
  s.slope_x = 0.3;
  s.slope_y = -0.2;
  const ObjectView v = renderSyntheticView(onTofGrid(s, 1.0, 3));
  auto nearTangent = [&](const ShapeContext3DOptions& o) {
    ShapeContext3DOptions q = o;
    q.support_step = 1;  // the 204-px grid is 3x coarser than the fused 612-px one
    q.keypoint_step = 4;
    const cv::Mat d = ShapeContext3D(q).computeLocal(v);
    EXPECT_GT(d.rows, 50);
    const int R = q.radial_bins;
    double near = 0;
    for (int k = 0; k < d.rows; ++k)
      for (int e = 4; e <= 6; ++e)
        for (int r = 0; r < R; ++r) near += d.at<float>(k, e * R + r);
    return d.rows > 0 ? near / d.rows : 0.0;
  };
  const ShapeContext3DOptions defaults;
  ASSERT_DOUBLE_EQ(defaults.radius, 0.16);
  ShapeContext3DOptions former;
  former.radius = 0.05;
  former.min_radius = 0.005;
  former.normal_radius = 0.015;
  const double near_default = nearTangent(defaults), near_former = nearTangent(former);
  // Measured 0.89 and 0.59 for this seed.
  EXPECT_GT(near_default, 0.8);
  EXPECT_LT(near_former, near_default - 0.2);
}

TEST(ShapeContext3D, InvariantToRotationAndTranslationOfTheCloud) {
  const ObjectView v = renderSyntheticView(householdObjectViewOptions(2));
  const Eigen::Isometry3f T =
      Eigen::Translation3f(0.3f, -0.2f, 0.4f) *
      Eigen::AngleAxisf(0.7f, Eigen::Vector3f(0.3f, 1.0f, -0.2f).normalized());
  // Rigid motion of the whole cloud, camera included (the camera sits at the origin of the
  // point frame, so it moves to T·0 and normals keep facing it): express the cloud in a frame
  // where the camera is still the origin by rotating about the origin only.
  const Eigen::Matrix3f Rm = T.linear();
  ObjectView w = v;
  w.points = v.points.clone();
  for (int r = 0; r < w.points.rows; ++r)
    for (int c = 0; c < w.points.cols; ++c) {
      cv::Vec3f& p = w.points.at<cv::Vec3f>(r, c);
      if (!std::isfinite(p[0])) continue;
      const Eigen::Vector3f q = Rm * Eigen::Vector3f(p[0], p[1], p[2]);
      p = cv::Vec3f(q.x(), q.y(), q.z());
    }
  const ShapeContext3D sc;
  const cv::Mat a = sc.computeLocal(v), b = sc.computeLocal(w);
  ASSERT_GT(a.rows, 50);
  ASSERT_EQ(a.rows, b.rows);
  const double mean_l1 = cv::norm(a, b, cv::NORM_L1) / a.rows;
  EXPECT_LT(mean_l1, 0.01);
}

TEST(ShapeContext3D, PrepareAndDescribeMatchComputeLocal) {
  const ObjectView v = renderSyntheticView(householdObjectViewOptions(4));
  const ShapeContext3D sc;
  const ShapeContext3DInput in = sc.prepare(v);
  ASSERT_EQ(in.keypoints.size(), in.normals.size());
  for (std::size_t k = 0; k < in.keypoints.size(); ++k) {
    EXPECT_NEAR(in.normals[k].norm(), 1.0f, 1e-4f);
    EXPECT_LT(in.normals[k].dot(in.support[static_cast<std::size_t>(in.keypoints[k])]), 0.0f);
  }
  const cv::Mat a = sc.computeLocal(v), b = sc.describe(in);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST(ShapeContext3D, DegenerateInputIsDefined) {
  const ShapeContext3D sc;
  ObjectView v;
  v.points = cv::Mat(48, 48, CV_32FC3, cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_EQ(sc.computeLocal(v).rows, 0);
  EXPECT_EQ(sc.computeLocal(v).cols, 165);
  v.points.at<cv::Vec3f>(0, 0) = cv::Vec3f(0, 0, 1);
  v.points.at<cv::Vec3f>(0, 4) = cv::Vec3f(0.01f, 0, 1);
  EXPECT_EQ(sc.computeLocal(v).rows, 0);  // 2 points: no normal
  v.points = cv::Mat(4, 4, CV_8UC3);
  EXPECT_THROW(sc.computeLocal(v), mop::DataError);
  ShapeContext3DInput bad;
  bad.support = {Eigen::Vector3f(0, 0, 1)};
  bad.keypoints = {3};
  bad.normals = {Eigen::Vector3f(0, 0, -1)};
  EXPECT_THROW(sc.describe(bad), mop::DataError);
  ShapeContext3DOptions o;
  o.keypoint_step = 6;  // not a multiple of support_step = 4
  EXPECT_THROW(ShapeContext3D{o}, mop::InvalidArgument);
  o = {};
  o.min_radius = o.radius;
  EXPECT_THROW(o.validate(), mop::InvalidArgument);
}

// The table lookup of the bins gives the direct edge counts: on seeded random values, on every
// edge and its float neighbours, and outside the ranges.
TEST(ShapeContext3D, TableBinsEqualTheDirectEdgeCounts) {
  for (const auto& [E, R, rmin, rmax] :
       {std::tuple{11, 15, 0.02, 0.16}, std::tuple{3, 4, 0.01, 0.3}, std::tuple{1, 1, 0.02, 0.16},
        std::tuple{40, 60, 0.001, 0.5}}) {
    const detail::ShapeContextBins bins(E, R, rmin, rmax);
    std::mt19937 gen(7 + E);
    std::uniform_real_distribution<float> cos_u(-1.001f, 1.001f);
    std::uniform_real_distribution<float> d2_u(0.0f, 1.2f * bins.maxR2());
    int elevation_hist[64] = {}, radial_hist[64] = {};
    for (int i = 0; i < 200000; ++i) {
      const float c = cos_u(gen), d2 = d2_u(gen);
      const int eb = bins.elevation(c), rb = bins.radial(d2);
      ASSERT_EQ(eb, bins.directElevation(c)) << "c = " << c;
      ASSERT_EQ(rb, bins.directRadial(d2)) << "d2 = " << d2;
      ASSERT_GE(eb, 0);
      ASSERT_LT(eb, E);
      ASSERT_GE(rb, 0);
      ASSERT_LT(rb, R);
      ++elevation_hist[eb];
      ++radial_hist[rb];
    }
    for (int b = 0; b < E; ++b) EXPECT_GT(elevation_hist[b], 0) << "elevation bin " << b;
    std::vector<float> values = {-1.0f, 1.0f, 0.0f, -2.0f, 2.0f, bins.maxR2(), 1e-12f};
    for (float e : bins.cosEdges())
      for (float v : {e, std::nextafter(e, 2.0f), std::nextafter(e, -2.0f)}) values.push_back(v);
    for (float e : bins.r2Edges())
      for (float v : {e, std::nextafter(e, 2.0f), std::nextafter(e, 0.0f)}) values.push_back(v);
    for (float v : values) {
      if (std::abs(v) < 1e6f) {
        EXPECT_EQ(bins.elevation(v), bins.directElevation(v)) << v;
      }
      if (v >= 0 && v < 1e6f) {
        EXPECT_EQ(bins.radial(v), bins.directRadial(v)) << v;
      }
    }
    // The direct count at a few known values: c = 1 is bin 0, c = -1 the last; d² just
    // below the first squared edge is bin 0, at the largest squared edge the last bin.
    EXPECT_EQ(bins.elevation(1.0f), 0);
    EXPECT_EQ(bins.elevation(-1.0f), E - 1);
    EXPECT_EQ(bins.radial(0.0f), 0);
    if (R > 1) {
      EXPECT_EQ(bins.radial(bins.r2Edges()[static_cast<std::size_t>(R - 2)]), R - 1);
    }
  }
}

// describe() equals the straightforward shape context: every support point against every
// keypoint, d² summed as the k-d tree sums it, bins by counting the edges — bit for bit, on
// seeded random supports (some points beyond the radius, duplicates of keypoints, which are
// skipped).
TEST(ShapeContext3D, DescribeEqualsTheStraightforwardHistograms) {
  ShapeContext3DOptions o;
  const ShapeContext3D sc(o);
  const detail::ShapeContextBins bins(o.elevation_bins, o.radial_bins, o.min_radius, o.radius);
  for (unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 gen(seed);
    std::uniform_real_distribution<float> u(-0.2f, 0.2f), z(0.8f, 1.1f), g(-1.0f, 1.0f);
    ShapeContext3DInput in;
    const int m = 300 + 200 * static_cast<int>(seed);
    for (int j = 0; j < m; ++j) in.support.emplace_back(u(gen), u(gen), z(gen));
    for (int j = 0; j < 20; ++j) in.support.push_back(in.support[static_cast<std::size_t>(j)]);
    for (int k = 0; k < 60; ++k) {
      in.keypoints.push_back(static_cast<int>(gen() % in.support.size()));
      in.normals.push_back(Eigen::Vector3f(g(gen), g(gen), g(gen)).normalized());
    }
    // A keypoint far from the others: fewer than min_neighbours neighbours, dropped.
    in.support.emplace_back(5.0f, 5.0f, 5.0f);
    in.keypoints.push_back(static_cast<int>(in.support.size() - 1));
    in.normals.emplace_back(0.0f, 0.0f, -1.0f);

    const float r2 = static_cast<float>(o.radius) * static_cast<float>(o.radius);
    cv::Mat expected(0, sc.localDim(), CV_32F);
    for (std::size_t k = 0; k < in.keypoints.size(); ++k) {
      const Eigen::Vector3f p = in.support[static_cast<std::size_t>(in.keypoints[k])];
      std::vector<float> h(static_cast<std::size_t>(sc.localDim()), 0.0f);
      int count = 0;
      for (const Eigen::Vector3f& q : in.support) {
        float d2 = 0;
        for (int d = 0; d < 3; ++d) d2 += (p[d] - q[d]) * (p[d] - q[d]);
        if (!(d2 < r2) || !(d2 > 0)) continue;
        const float c = in.normals[k].dot(q - p) / std::sqrt(d2);
        h[static_cast<std::size_t>(bins.directElevation(c) * o.radial_bins +
                                   bins.directRadial(d2))] += 1.0f;
        ++count;
      }
      if (count < o.min_neighbours) continue;
      for (float& v : h) v *= 1.0f / static_cast<float>(count);
      expected.push_back(cv::Mat(1, sc.localDim(), CV_32F, h.data()).clone());
    }
    const cv::Mat got = sc.describe(in);
    ASSERT_EQ(got.rows, static_cast<int>(in.keypoints.size()) - 1);  // the far one dropped
    ASSERT_EQ(got.rows, expected.rows);
    EXPECT_EQ(cv::norm(got, expected, cv::NORM_INF), 0.0) << "seed " << seed;
    double mass = 0;
    for (int b = 0; b < got.cols; ++b) mass += got.at<float>(0, b);
    EXPECT_NEAR(mass, 1.0, 1e-5);
  }
}
