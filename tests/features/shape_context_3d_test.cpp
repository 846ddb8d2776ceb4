#include "mop/features/shape_context_3d.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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
