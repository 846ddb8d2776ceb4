// The shared geometric vocabulary (mop/core/geometry.hpp): conversions and lookAt.

#include "mop/core/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mop/core/rng.hpp"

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
