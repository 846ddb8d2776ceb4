// ToF → colour registration (sec. 2.3.1, Eq. 1-2): synthetic scenes with known geometry, a
// cross-check against OpenCV's cv::rgbd::registerDepth and cv::projectPoints, bad input.

#include "mop/fusion/tof_to_color.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd.hpp>

#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"

using namespace mop;
using namespace mop::fusion;

namespace {

Eigen::Isometry3d pose(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(angle, axis.normalized()));
  T.translation() = t;
  return T;
}

//! A scaled-down turntable rig: colour 400×300 with lens distortion, ToF 68×68 (→ 204×204).
io::TofColorCalibration rig(bool tof_distortion) {
  io::TofColorCalibration c;
  c.color = PinholeCamera({480, 482, 201.3, 148.7, 400, 300}, {-0.12, 0.03, 0.0008, -0.0005, 0.0});
  Distortion td;
  if (tof_distortion) td = {0.04, -0.01, 0, 0, 0};
  c.tof = PinholeCamera({110, 110, 33.8, 33.2, 68, 68}, td);
  // ToF camera 6 cm to the right of and 1 cm below the colour camera, slightly rotated.
  c.T_tof_in_color = pose(0.03, {0.2, 1, 0.1}, {0.06, 0.01, 0.005});
  return c;
}

//! Plane n·x = d given in the colour frame.
struct Plane {
  Eigen::Vector3d n;
  double d;
};

//! z-depth image of the ToF camera looking at the plane (exact ray intersection).
cv::Mat tofDepthOfPlane(const io::TofColorCalibration& c, const Plane& p) {
  cv::Mat depth(c.tof.height(), c.tof.width(), CV_32FC1);
  const Eigen::Isometry3d& T = c.T_tof_in_color;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const Eigen::Vector3d ray = c.tof.backProject({u, v}, 1.0);  // z = 1
      // n·(R (z ray) + t) = d  →  z = (d − n·t) / (n·R ray)
      const double z = (p.d - p.n.dot(T.translation())) / p.n.dot(T.linear() * ray);
      depth.at<float>(v, u) = static_cast<float>(z);
    }
  return depth;
}

cv::Mat projectWithOpenCv(const io::TofColorCalibration& c, const Eigen::Vector3d& x_col) {
  const Intrinsics& k = c.color.intrinsics();
  const Distortion& d = c.color.distortion();
  const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  const std::vector<double> D{d.k1, d.k2, d.p1, d.p2, d.k3};
  std::vector<cv::Point3d> pts{{x_col.x(), x_col.y(), x_col.z()}};
  std::vector<cv::Point2d> out;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, out);
  return (cv::Mat_<double>(1, 2) << out[0].x, out[0].y);
}

}  // namespace

TEST(TofToColor, UpsamplingIsBilinearAndDropsMixedPixels) {
  const auto cal = rig(false);
  const TofToColorRegistration reg(cal);
  cv::Mat d(68, 68, CV_32FC1);
  Rng rng(3);
  for (int y = 0; y < 68; ++y)
    for (int x = 0; x < 68; ++x) d.at<float>(y, x) = static_cast<float>(rng.uniform(0.5, 2.0));
  const cv::Mat up = reg.upsampleDepth(d);
  ASSERT_EQ(up.size(), cv::Size(204, 204));  // ×3 as in sec. 2.3.1
  cv::Mat peer;
  cv::resize(d, peer, up.size(), 0, 0, cv::INTER_LINEAR);
  EXPECT_LT(cv::norm(up, peer, cv::NORM_INF), 1e-6);
  // Native pixel (i, j) is the centre of upsampled pixel (3i+1, 3j+1).
  EXPECT_FLOAT_EQ(up.at<float>(3 * 20 + 1, 3 * 30 + 1), d.at<float>(20, 30));
  // One missing interior pixel i takes out exactly the upsampled pixels x with nonzero weight on
  // it: source position (x + 0.5) / 3 − 0.5 in (i − 1, i + 1), i.e. x = 3i − 1 … 3i + 3 (5×5).
  d.at<float>(20, 30) = std::numeric_limits<float>::quiet_NaN();
  const cv::Mat up2 = reg.upsampleDepth(d);
  EXPECT_EQ(up2.total() - cv::countNonZero(up2), 25u);
  for (int y = 59; y <= 63; ++y)
    for (int x = 89; x <= 93; ++x) EXPECT_EQ(up2.at<float>(y, x), 0.0f) << x << "," << y;
}

TEST(TofToColor, SyntheticPlaneLandsOnTheRightColourPixel) {
  for (bool tof_distortion : {false, true}) {
    SCOPED_TRACE(tof_distortion ? "distorted ToF" : "ideal ToF");
    const auto cal = rig(tof_distortion);
    const Plane plane{Eigen::Vector3d(0.1, -0.2, 1.0).normalized(), 0.9};
    const cv::Mat depth = tofDepthOfPlane(cal, plane);
    cv::Mat color(300, 400, CV_8UC3, cv::Scalar(0, 0, 0));
    // A marker: the plane point seen by native ToF pixel (40, 30), drawn where OpenCV projects it.
    const Eigen::Vector3d ray = cal.tof.backProject({40, 30}, 1.0);
    const Eigen::Vector3d x_col = cal.T_tof_in_color * (ray * depth.at<float>(30, 40));
    const cv::Mat uv = projectWithOpenCv(cal, x_col);
    const cv::Point marker(static_cast<int>(std::lround(uv.at<double>(0))),
                           static_cast<int>(std::lround(uv.at<double>(1))));
    cv::rectangle(color, marker - cv::Point(1, 1), marker + cv::Point(1, 1),
                  cv::Scalar(255, 255, 255), cv::FILLED);

    const TofToColorRegistration reg(cal);
    const FusedView f = reg.fuse(color, depth);
    ASSERT_EQ(f.color.size(), cv::Size(204, 204));
    ASSERT_EQ(f.points.type(), CV_32FC3);
    const cv::Point at(3 * 40 + 1, 3 * 30 + 1);
    const cv::Vec3f P = f.points.at<cv::Vec3f>(at);
    EXPECT_NEAR(P[0], x_col.x(), 1e-5);
    EXPECT_NEAR(P[1], x_col.y(), 1e-5);
    EXPECT_NEAR(P[2], x_col.z(), 1e-5);
    const cv::Vec2f c = f.color_coords.at<cv::Vec2f>(at);
    EXPECT_NEAR(c[0], uv.at<double>(0), 1e-3);  // sub-pixel agreement with cv::projectPoints
    EXPECT_NEAR(c[1], uv.at<double>(1), 1e-3);
    EXPECT_EQ(f.color.at<cv::Vec3b>(at), cv::Vec3b(255, 255, 255));
    EXPECT_EQ(f.color.at<cv::Vec3b>(at + cv::Point(12, 0)), cv::Vec3b(0, 0, 0));

    // Every native-pixel centre: fused point on the plane, projection equal to OpenCV's.
    double worst_px = 0, worst_plane = 0;
    for (int j = 2; j < 68; j += 5)
      for (int i = 2; i < 68; i += 5) {
        const cv::Point q(3 * i + 1, 3 * j + 1);
        if (!f.valid.at<uchar>(q)) continue;
        const cv::Vec3f p = f.points.at<cv::Vec3f>(q);
        const Eigen::Vector3d X(p[0], p[1], p[2]);
        worst_plane = std::max(worst_plane, std::abs(plane.n.dot(X) - plane.d));
        const cv::Mat o = projectWithOpenCv(cal, X);
        const cv::Vec2f cc = f.color_coords.at<cv::Vec2f>(q);
        worst_px = std::max(
            {worst_px, std::abs(cc[0] - o.at<double>(0)), std::abs(cc[1] - o.at<double>(1))});
      }
    EXPECT_LT(worst_plane, 1e-5);
    EXPECT_LT(worst_px, 1e-3);
    EXPECT_GT(f.validCount(), 204u * 204u * 9 / 10);
    // The fused camera describes the grid: its rays through the pixels hit the fused points.
    const Eigen::Vector3d p_tof =
        f.camera.T_camera_in_world().inverse() * Eigen::Vector3d(P[0], P[1], P[2]);
    const auto px = f.camera.project(p_tof);
    ASSERT_TRUE(px.has_value());
    EXPECT_NEAR(px->x(), at.x, 1e-3);
    EXPECT_NEAR(px->y(), at.y, 1e-3);
  }
}

TEST(TofToColor, RadialDepthIsConvertedAlongTheRay) {
  const auto cal = rig(true);
  const Plane plane{Eigen::Vector3d(0, 0, 1), 1.0};
  const cv::Mat z = tofDepthOfPlane(cal, plane);
  cv::Mat r = z.clone();
  for (int v = 0; v < r.rows; ++v)
    for (int u = 0; u < r.cols; ++u)
      r.at<float>(v, u) =
          static_cast<float>(z.at<float>(v, u) * cal.tof.backProject({u, v}, 1.0).norm());
  TofToColorOptions o;
  o.radial_depth = true;
  o.upsample_factor = 1;
  const cv::Mat color(300, 400, CV_8UC3, cv::Scalar(9, 9, 9));
  const FusedView a = TofToColorRegistration(cal, o).fuse(color, r);
  o.radial_depth = false;
  const FusedView b = TofToColorRegistration(cal, o).fuse(color, z);
  cv::Mat diff;
  cv::absdiff(a.points, b.points, diff);
  cv::patchNaNs(diff, 0);
  EXPECT_LT(cv::norm(diff, cv::NORM_INF), 1e-5);
}

TEST(TofToColor, AgreesWithOpenCvRegisterDepth) {
  // registerDepth does not undistort the depth camera: use an ideal ToF lens here.
  const auto cal = rig(false);
  // Scene: a slanted plane with a sphere in front (depth discontinuities, occlusion).
  cv::Mat depth = tofDepthOfPlane(cal, {Eigen::Vector3d(0.1, -0.2, 1.0).normalized(), 1.1});
  const Eigen::Vector3d centre_col(0.02, 0.0, 0.8);
  const double radius = 0.12;
  const Eigen::Isometry3d T_col_in_tof = cal.T_tof_in_color.inverse();
  const Eigen::Vector3d c = T_col_in_tof * centre_col;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const Eigen::Vector3d ray = cal.tof.backProject({u, v}, 1.0);
      const Eigen::Vector3d dir = ray.normalized();
      const double b = dir.dot(c), disc = b * b - (c.squaredNorm() - radius * radius);
      if (disc > 0) depth.at<float>(v, u) = static_cast<float>((b - std::sqrt(disc)) * dir.z());
    }
  depth.at<float>(10, 10) = 0.0f;  // a missing pixel
  const cv::Mat color(300, 400, CV_8UC3, cv::Scalar(50, 100, 150));
  for (int factor : {1, 3}) {
    SCOPED_TRACE("upsample factor " + std::to_string(factor));
    TofToColorOptions o;
    o.upsample_factor = factor;
    const TofToColorRegistration reg(cal, o);
    const FusedView f = reg.fuse(color, depth);
    // OpenCV on the same (upsampled) depth and the same cameras.
    const Intrinsics kt = reg.upsampledTofCamera().intrinsics();
    const Intrinsics kc = cal.color.intrinsics();
    const Distortion& dc = cal.color.distortion();
    const cv::Matx33f Kt(kt.fx, 0, kt.cx, 0, kt.fy, kt.cy, 0, 0, 1);
    const cv::Matx33f Kc(kc.fx, 0, kc.cx, 0, kc.fy, kc.cy, 0, 0, 1);
    const cv::Mat D = (cv::Mat_<float>(1, 5) << dc.k1, dc.k2, dc.p1, dc.p2, dc.k3);
    cv::Matx44f Rt;
    const Eigen::Matrix4d M = cal.T_tof_in_color.matrix();
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k) Rt(r, k) = static_cast<float>(M(r, k));
    cv::Mat registered;
    cv::rgbd::registerDepth(Kt, Kc, D, Rt, reg.upsampleDepth(depth), cv::Size(400, 300),
                            registered);
    ASSERT_EQ(registered.type(), CV_32FC1);
    // Where OpenCV's z-buffer holds the nearest surface, it is our point's z (the sphere hides
    // part of the plane, so occluded plane points find the sphere's z there instead).
    std::size_t checked = 0, agree = 0, occluded = 0;
    for (int v = 0; v < f.valid.rows; ++v)
      for (int u = 0; u < f.valid.cols; ++u) {
        if (!f.valid.at<uchar>(v, u)) continue;
        const cv::Vec2f cc = f.color_coords.at<cv::Vec2f>(v, u);
        const int x = cvRound(cc[0]), y = cvRound(cc[1]);
        if (x < 0 || y < 0 || x >= 400 || y >= 300) continue;
        const float z = f.points.at<cv::Vec3f>(v, u)[2];
        const float zr = registered.at<float>(y, x);
        ++checked;
        if (std::abs(zr - z) < 2e-3f)
          ++agree;
        else if (zr > 0 && zr < z)
          ++occluded;
      }
    EXPECT_GT(checked, f.validCount() * 99 / 100);
    EXPECT_GT(agree, checked * 97 / 100)
        << "agree " << agree << " occluded " << occluded << " of " << checked;
    // Pixels where OpenCV holds a farther surface: only where float rounding of a projection at
    // a half-pixel boundary sends the two implementations to neighbouring colour pixels on the
    // sphere's silhouette.
    EXPECT_LE(checked - agree - occluded, checked / 5000)
        << "agree " << agree << " occluded " << occluded << " of " << checked;
  }
}

TEST(TofToColor, BadInput) {
  const auto cal = rig(false);
  const TofToColorRegistration reg(cal);
  const cv::Mat color(300, 400, CV_8UC3, cv::Scalar(1, 2, 3));
  const cv::Mat depth(68, 68, CV_32FC1, cv::Scalar(1.0f));
  EXPECT_NO_THROW(reg.fuse(color, depth));
  auto expectDataError = [&](const cv::Mat& c, const cv::Mat& d, const std::string& needle) {
    try {
      reg.fuse(c, d);
      ADD_FAILURE() << "accepted input (expected '" << needle << "')";
    } catch (const DataError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectDataError(cv::Mat(301, 400, CV_8UC3), depth, "400x301");
  expectDataError(color, cv::Mat(60, 68, CV_32FC1, cv::Scalar(1.0f)), "68x60");
  cv::Mat d16;
  depth.convertTo(d16, CV_16U, 1000);
  expectDataError(color, d16, "CV_32FC1");
  expectDataError(cv::Mat(300, 400, CV_8UC1), depth, "CV_8UC3");
  expectDataError(color, cv::Mat(68, 68, CV_32FC1, cv::Scalar(0.0f)), "no valid pixel");
  expectDataError(color, cv::Mat(68, 68, CV_32FC1, cv::Scalar(std::nanf(""))), "no valid pixel");
  auto far = cal;
  far.T_tof_in_color.translation() = Eigen::Vector3d(50, 0, 0);
  try {
    TofToColorRegistration(far).fuse(color, depth);
    ADD_FAILURE();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("T_tof_in_color"), std::string::npos) << e.what();
  }
  TofToColorOptions o;
  o.upsample_factor = 0;
  EXPECT_THROW(TofToColorRegistration(cal, o), InvalidArgument);
  o = {};
  o.max_depth_m = 0.01;
  EXPECT_THROW(TofToColorRegistration(cal, o), InvalidArgument);
}
