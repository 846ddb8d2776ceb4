// The Kinect structured-light model (kinect_model.hpp): disparity quantisation and noise
// against the analytic depth error z²/(f·b)·σ_d, the projector's shadow and the IR camera's
// occlusion against their analytic widths f·b·(1/z_near − 1/z_far), and the dropouts.

#include <gtest/gtest.h>

#include <cmath>

#include "mop/core/error.hpp"
#include "mop/sim/kinect_model.hpp"

using namespace mop;
using namespace mop::sim;

namespace {

//! A rendering of constant depth `z` (white, opaque, facing the camera), as the renderer gives it.
RenderResult flat(double z, const KinectOptions& o) {
  const cv::Size s(o.intrinsics.width, o.intrinsics.height);
  RenderResult r;
  r.color = cv::Mat(s, CV_8UC3, cv::Scalar::all(128));
  r.depth = cv::Mat(s, CV_32FC1, cv::Scalar(z));
  r.object_id = cv::Mat(s, CV_32SC1, cv::Scalar(1));
  r.surface = cv::Mat(s, CV_32FC4, cv::Scalar(0.8, 1.0, 0.0, 1.0));
  return r;
}

//! Only the effect under test: no borders, edge dropouts or colour noise.
KinectOptions plain() {
  KinectOptions o;
  o.border_top = o.border_bottom = o.border_left = o.border_right = 0;
  o.edge_dropout = 0;
  o.color_noise = 0;
  return o;
}

double depthStd(const cv::Mat& depth) {
  cv::Scalar mean, sd;
  cv::meanStdDev(depth, mean, sd, depth > 0);
  return sd[0];
}

//! A wall at depth `z` ± 2.5 % across the columns: the true disparities cover every phase of
//! the 1/8 px grid, so the quantisation error is uniform over a step.
RenderResult ramp(double z, const KinectOptions& o) {
  RenderResult r = flat(z, o);
  for (int u = 0; u < r.depth.cols; ++u)
    r.depth.col(u).setTo(z * (1 + 0.05 * (u / double(r.depth.cols) - 0.5)));
  return r;
}

}  // namespace

TEST(Kinect, DepthErrorGrowsWithTheSquareOfTheDistance) {
  KinectOptions o = plain();
  o.depth_unit_m = 0;  // the 1 mm output quantum would dominate at short range
  const KinectSensor sensor(o);
  const double fb = o.intrinsics.fx * o.baseline_m;
  // Analytic: z = f·b/d, dz/dd = −z²/(f·b); the disparity error is the noise plus the uniform
  // quantisation error of the 1/8 px steps (variance step²/12).
  const double sigma_d = std::sqrt(o.disparity_noise_px * o.disparity_noise_px +
                                   o.disparity_step_px * o.disparity_step_px / 12.0);
  std::vector<double> measured;
  for (double z : {1.0, 2.0, 4.0}) {
    const RenderResult r = ramp(z, o);
    const KinectImage k = sensor.simulate(r, 7);
    cv::Scalar mean, sdev;
    cv::meanStdDev(cv::Mat(k.depth - r.depth), mean, sdev, k.depth > 0);
    const double sd = sdev[0];
    const double expected = z * z / fb * sigma_d;
    EXPECT_NEAR(sd, expected, 0.1 * expected) << "z = " << z;
    measured.push_back(sd);
    EXPECT_EQ(cv::countNonZero(k.depth > 0), o.intrinsics.width * o.intrinsics.height)
        << "no dropout on a wall";
  }
  EXPECT_NEAR(measured[1] / measured[0], 4.0,
              0.4);  // quadratic: twice as far, four times the error
  EXPECT_NEAR(measured[2] / measured[1], 4.0, 0.4);
}

TEST(Kinect, DisparityIsReportedInEighthPixelSteps) {
  KinectOptions o = plain();
  o.depth_unit_m = 0;
  o.disparity_noise_px = 0.2;
  const KinectImage k = KinectSensor(o).simulate(flat(1.5, o), 3);
  const double fb = o.intrinsics.fx * o.baseline_m;
  for (int v = 0; v < k.depth.rows; v += 37)
    for (int u = 0; u < k.depth.cols; u += 41) {
      const double d = fb / k.depth.at<float>(v, u) / o.disparity_step_px;
      EXPECT_NEAR(d, std::round(d), 1e-3) << u << "," << v;
    }
  EXPECT_NEAR(kinectDisparity(1.0, o), std::round(fb * 8) / 8, 1e-12);
  EXPECT_NEAR(kinectDepthFromDisparity(fb, o), 1.0, 1e-12);
  // Without noise every pixel gives the depth of the nearest 1/8 px disparity, quantised to mm.
  KinectOptions q = plain();
  q.disparity_noise_px = 0;
  const KinectImage e = KinectSensor(q).simulate(flat(1.5, q), 3);
  EXPECT_NEAR(e.depth.at<float>(100, 100), std::round(fb / kinectDisparity(1.5, q) * 1000) / 1000,
              1e-6);
  EXPECT_EQ(depthStd(e.depth), 0.0);
}

TEST(Kinect, ShadowAndOcclusionBesideANearObjectHaveTheirAnalyticWidths) {
  KinectOptions o = plain();
  o.disparity_noise_px = 0;
  o.projector_x_m = -0.05;  // the device's geometry
  o.ir_camera_x_m = 0.025;
  // A board at 1 m over columns 200-399 in front of a wall at 2 m.
  RenderResult r = flat(2.0, o);
  r.depth.colRange(200, 400).setTo(1.0);
  const KinectImage k = KinectSensor(o).simulate(r, 1);
  const int v = 240;
  auto missingRun = [&](int from, int step) {
    int n = 0;
    for (int u = from; u >= 0 && u < k.depth.cols && k.depth.at<float>(v, u) == 0; u += step) ++n;
    return n;
  };
  // Projector at x = −5 cm: its shadow falls right of the board, f·|x_p|·(1/1 − 1/2) = 13.1 px;
  // the IR camera at +2.5 cm cannot see 6.6 px left of it.
  const double shadow = o.intrinsics.fx * std::abs(o.projector_x_m) * 0.5;
  const double hidden = o.intrinsics.fx * std::abs(o.ir_camera_x_m) * 0.5;
  EXPECT_NEAR(missingRun(400, +1), shadow, 1.5);  // ± a pixel of discretisation
  EXPECT_NEAR(missingRun(199, -1), hidden, 1.5);
  EXPECT_EQ(cv::countNonZero(k.depth.colRange(200, 400).row(v) == 0), 0)
      << "the board itself is seen";
  // The projector on the other side moves the shadow to the other side.
  KinectOptions m = o;
  m.projector_x_m = 0.05;
  m.ir_camera_x_m = -0.025;
  const KinectImage km = KinectSensor(m).simulate(r, 1);
  int left = 0;
  for (int u = 199; u >= 0 && km.depth.at<float>(v, u) == 0; --u) ++left;
  EXPECT_NEAR(left, shadow, 1.5);
  // occludedFrom directly: nothing hidden on a flat wall, from either side.
  EXPECT_EQ(cv::countNonZero(occludedFrom(flat(2.0, o).depth, 525, 0.05)), 0);
  EXPECT_EQ(cv::countNonZero(occludedFrom(flat(2.0, o).depth, 525, -0.05)), 0);
}

TEST(Kinect, DarkSpecularTransparentGrazingAndOutOfRangeSurfacesGiveNoDepth) {
  const KinectOptions o = plain();
  const KinectSensor sensor(o);
  RenderResult r = flat(1.2, o);
  r.surface.rowRange(0, 50).setTo(cv::Scalar(0.02, 1.0, 0.0, 1.0));     // dark
  r.surface.rowRange(50, 100).setTo(cv::Scalar(0.8, 0.7, 0.9, 1.0));    // specular, 45° off
  r.surface.rowRange(100, 150).setTo(cv::Scalar(0.8, 1.0, 0.0, 0.3));   // glass
  r.surface.rowRange(150, 200).setTo(cv::Scalar(0.8, 0.1, 0.0, 1.0));   // 84° incidence
  r.surface.rowRange(200, 250).setTo(cv::Scalar(0.8, 0.99, 0.9, 1.0));  // specular, head-on: seen
  r.depth.rowRange(300, 350).setTo(0.3);                                // nearer than 0.5 m
  const KinectImage k = sensor.simulate(r, 5);
  for (int band = 0; band < 4; ++band)
    EXPECT_EQ(cv::countNonZero(k.depth.rowRange(band * 50 + 1, band * 50 + 49)), 0)
        << "band " << band;
  EXPECT_EQ(cv::countNonZero(k.depth.rowRange(201, 249)), 48 * 640);
  EXPECT_EQ(cv::countNonZero(k.depth.rowRange(301, 349)), 0);
  EXPECT_GT(cv::countNonZero(k.depth.rowRange(400, 480)), 79 * 640);
  // Registration border of the real frames; ids and colour on the full grid.
  const KinectImage b = KinectSensor(KinectOptions{}).simulate(flat(1.2, o), 5);
  EXPECT_EQ(cv::countNonZero(b.depth.rowRange(0, 15)), 0);
  EXPECT_EQ(cv::countNonZero(b.depth.colRange(609, 640)), 0);
  EXPECT_EQ(b.color.size(), b.depth.size());
  EXPECT_EQ(cv::countNonZero(b.object_id == 1), 640 * 480);
}

TEST(Kinect, SameSeedSameImageAndOptionsNameTheField) {
  KinectOptions o;
  const KinectSensor sensor(o);
  RenderResult r = flat(1.0, o);
  r.depth.colRange(300, 340).setTo(0.8);
  const KinectImage a = sensor.simulate(r, 9), b = sensor.simulate(r, 9),
                    c = sensor.simulate(r, 10);
  EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.color, b.color, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.depth, c.depth, cv::NORM_INF), 0.0);
  auto expectField = [](KinectOptions bad, const std::string& field) {
    try {
      bad.validate();
      ADD_FAILURE() << field << ": no error";
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  KinectOptions bad = o;
  bad.baseline_m = 0;
  expectField(bad, "KinectOptions.baseline_m");
  bad = o;
  bad.projector_x_m = 0.7;
  expectField(bad, "KinectOptions.projector_x_m");
  bad = o;
  bad.edge_dropout = 2;
  expectField(bad, "KinectOptions.edge_dropout");
  bad = o;
  bad.max_range_m = 0.2;
  expectField(bad, "KinectOptions.max_range_m");
  EXPECT_THROW(sensor.simulate(RenderResult{}, 1), InvalidArgument);
}
