// The shared geometric vocabulary (mop/core/geometry.hpp): conversions and lookAt.

#include "mop/core/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mop/core/rng.hpp"
#include "mop/core/viewpoint.hpp"

namespace {

// A proper rotation (orthonormal, determinant +1) within 1e-12.
void expectRotation(const Eigen::Matrix3d& R) {
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

}  // namespace

TEST(Geometry, ConversionsAreInverseAndMatchTheConstants) {
  EXPECT_DOUBLE_EQ(mop::kPi, std::acos(-1.0));
  EXPECT_DOUBLE_EQ(mop::deg2rad(180.0), mop::kPi);
  EXPECT_DOUBLE_EQ(mop::rad2deg(mop::kPi / 2), 90.0);
  for (double d : {-720.0, -30.0, 0.0, 1.0, 45.0, 359.5})
    EXPECT_NEAR(mop::rad2deg(mop::deg2rad(d)), d, 1e-12 * std::max(1.0, std::abs(d)));
  EXPECT_NEAR(37.0 * mop::kRadPerDeg, mop::deg2rad(37.0), 1e-15);
  EXPECT_NEAR(mop::kRadPerDeg * mop::kDegPerRad, 1.0, 1e-15);
}

TEST(Geometry, LookAtPointsTheOpticalAxisAtTheTargetWithTheImageUpright) {
  mop::Rng rng(7);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d eye(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    const Eigen::Vector3d target(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    if ((target - eye).norm() < 0.1) continue;
    const Eigen::Isometry3d T = mop::lookAt(eye, target);
    expectRotation(T.linear());
    EXPECT_LT((T.translation() - eye).norm(), 1e-15);
    // The target lies on the camera's +z axis.
    const Eigen::Vector3d t_cam = T.inverse() * target;
    EXPECT_NEAR(t_cam.x(), 0, 1e-12);
    EXPECT_NEAR(t_cam.y(), 0, 1e-12);
    EXPECT_NEAR(t_cam.z(), (target - eye).norm(), 1e-12);
    // Image x is horizontal and image y (down) points against world up.
    EXPECT_NEAR(T.linear().col(0).z(), 0, 1e-12);
    EXPECT_LE(T.linear().col(1).z(), 1e-12);
  }
}

TEST(Geometry, LookAtAlongTheUpAxisStillGivesARotation) {
  // Straight down and straight up: the image's up direction is undefined, the pose is not.
  for (const double dz : {-1.0, 1.0}) {
    const Eigen::Vector3d eye(0.3, -0.2, 1.0), target = eye + Eigen::Vector3d(0, 0, dz);
    const Eigen::Isometry3d T = mop::lookAt(eye, target);
    expectRotation(T.linear());
    EXPECT_LT((T.linear().col(2) - Eigen::Vector3d(0, 0, dz)).norm(), 1e-12);
    EXPECT_TRUE(T.matrix().allFinite());
  }
  // Another up axis.
  const Eigen::Isometry3d T =
      mop::lookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::UnitY());
  expectRotation(T.linear());
  EXPECT_LT((T.linear().col(1) - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);
}

// The one viewpoint type: degrees in and out are the radians scaled, the direction is the unit
// gaze of Eq. (11)-(12) and inverts through fromDirection, and the band sampler is area-uniform
// (E[cos θ] = the band's mean of cos θ, the share below an elevation its area share).
TEST(Viewpoint, UnitsDirectionAndBandSampling) {
  const mop::Viewpoint v = mop::Viewpoint::fromDegrees(60, 200);
  EXPECT_NEAR(v.theta, mop::kPi / 3, 1e-15);
  EXPECT_NEAR(v.thetaDeg(), 60, 1e-12);
  EXPECT_NEAR(v.phiDeg(), 200, 1e-12);
  const Eigen::Vector3d d = v.direction();
  EXPECT_NEAR(d.norm(), 1, 1e-15);
  EXPECT_NEAR(d.z(), 0.5, 1e-15);  // cos 60°
  EXPECT_NEAR(std::atan2(d.y(), d.x()), (200 - 360) * mop::kRadPerDeg, 1e-12);
  const mop::Viewpoint back = mop::Viewpoint::fromDirection(3.0 * d);
  EXPECT_NEAR(back.theta, v.theta, 1e-12);
  EXPECT_LT(mop::angleBetween(back, v), 1e-12);
  EXPECT_NEAR(
      mop::angleBetween(mop::Viewpoint::fromDegrees(0, 0), mop::Viewpoint::fromDegrees(90, 123)),
      mop::kPi / 2, 1e-12);
  mop::Rng rng(4);
  const double t0 = 20 * mop::kRadPerDeg, t1 = 90 * mop::kRadPerDeg;
  const double p0 = 160 * mop::kRadPerDeg, p1 = 270 * mop::kRadPerDeg;
  const int n = 40000;
  double sum_cos = 0;
  int below_60 = 0;
  for (int i = 0; i < n; ++i) {
    const mop::Viewpoint s = mop::sampleViewBand(rng, t0, t1, p0, p1);
    ASSERT_GE(s.theta, t0 - 1e-12);
    ASSERT_LE(s.theta, t1 + 1e-12);
    ASSERT_GE(s.phi, p0);
    ASSERT_LE(s.phi, p1);
    sum_cos += std::cos(s.theta);
    below_60 += s.theta < mop::kPi / 3;
  }
  const double c0 = std::cos(t1), c1 = std::cos(t0);
  EXPECT_NEAR(sum_cos / n, (c0 + c1) / 2, 0.005);
  EXPECT_NEAR(double(below_60) / n, (c1 - 0.5) / (c1 - c0), 0.01);
}
