#include "mop/core/camera.hpp"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"

using namespace mop;

TEST(Intrinsics, ValidateNamesTheField) {
  Intrinsics k;
  k.fx = -1;
  try {
    k.validate();
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("Intrinsics.fx"), std::string::npos) << e.what();
  }
  Intrinsics k2;
  k2.width = 0;
  EXPECT_THROW(k2.validate(), InvalidArgument);
}

TEST(Intrinsics, ScaledKeepsPixelCentres) {
  Intrinsics k{200, 200, 101.5, 101.5, 204, 204};
  const Intrinsics s = k.scaled(3.0);
  EXPECT_EQ(s.width, 612);
  EXPECT_EQ(s.height, 612);
  // The centre of the image (101.5 in a 204-wide image) stays the centre (305.5 in 612).
  EXPECT_DOUBLE_EQ(s.cx, 305.5);
  PinholeCamera a(k), b(s);
  const Eigen::Vector3d p(0.1, -0.05, 1.2);
  const Eigen::Vector2d pa = *a.project(p), pb = *b.project(p);
  EXPECT_NEAR((pa.x() + 0.5) * 3 - 0.5, pb.x(), 1e-9);
  EXPECT_NEAR((pa.y() + 0.5) * 3 - 0.5, pb.y(), 1e-9);
}

TEST(PinholeCamera, ProjectionMatchesOpenCvWithDistortion) {
  Intrinsics k{520.1, 515.3, 322.4, 241.7, 640, 480};
  Distortion d{-0.21, 0.09, 0.0011, -0.0007, -0.012};
  PinholeCamera cam(k, d);
  Rng rng(7);
  std::vector<cv::Point3d> pts;
  for (int i = 0; i < 200; ++i)
    pts.emplace_back(rng.uniform(-0.4, 0.4), rng.uniform(-0.3, 0.3), rng.uniform(0.5, 3.0));
  cv::Mat K = (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  cv::Mat D = (cv::Mat_<double>(1, 5) << d.k1, d.k2, d.p1, d.p2, d.k3);
  std::vector<cv::Point2d> ref;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, ref);
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto px = cam.project({pts[i].x, pts[i].y, pts[i].z});
    ASSERT_TRUE(px.has_value());
    EXPECT_NEAR(px->x(), ref[i].x, 1e-9);
    EXPECT_NEAR(px->y(), ref[i].y, 1e-9);
  }
}

TEST(PinholeCamera, BackProjectInvertsProject) {
  PinholeCamera cam({600, 610, 330, 250, 640, 480}, {-0.18, 0.05, 0.001, 0.0005, 0});
  Rng rng(3);
  for (int i = 0; i < 500; ++i) {
    // Points inside the field of view (|x/z| < 0.55, |y/z| < 0.4).
    const double z = rng.uniform(0.3, 4);
    const Eigen::Vector3d p(rng.uniform(-0.55, 0.55) * z, rng.uniform(-0.4, 0.4) * z, z);
    const Eigen::Vector2d px = *cam.project(p);
    const Eigen::Vector3d q = cam.backProject(px, p.z());
    EXPECT_LT((p - q).norm(), 1e-8);
  }
}

TEST(PinholeCamera, BehindCameraAndWorldPose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0, 0, -2);  // camera 2 m behind the world origin
  PinholeCamera cam({500, 500, 319.5, 239.5, 640, 480}, {}, T);
  EXPECT_FALSE(cam.project({0, 0, -1}).has_value());
  const auto px = cam.projectWorld({0, 0, 0});
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->x(), 319.5, 1e-12);
  EXPECT_TRUE(cam.inImage(*px));
  EXPECT_FALSE(cam.inImage({640, 10}));
}
