// fusedBenchView: the benchmark's fused view (ToF depth registered to colour by mop::fusion,
// object mask carried over, a window around the object). Checked against geometry: every point
// of the window re-projects onto its own pixel through the window's camera, the object's pixels
// are exactly those whose colour pixel is in the colour mask, and bad input is refused.

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mop/bench/feature_benchmark.hpp"
#include "mop/core/error.hpp"
#include "mop/io/calibration.hpp"

using namespace mop;

namespace {

//! Colour 320×240, ToF 80×80 (→ 240×240 fused), ToF 3 cm right of the colour camera.
io::TofColorCalibration smallRig() {
  io::TofColorCalibration c;
  c.color = PinholeCamera({300, 300, 160.2, 119.7, 320, 240});
  c.tof = PinholeCamera({90, 90, 39.5, 40.1, 80, 80});
  c.T_tof_in_color = Eigen::Isometry3d::Identity();
  c.T_tof_in_color.translation() = Eigen::Vector3d(0.03, 0.0, 0.0);
  return c;
}

//! Colour image with a colour ramp; mask = a disc right of the centre; ToF depth: a plane 1 m away.
struct Capture {
  cv::Mat color, mask, depth;
};
Capture capture() {
  Capture c;
  c.color.create(240, 320, CV_8UC3);
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) c.color.at<cv::Vec3b>(y, x) = cv::Vec3b(x % 256, y, 90);
  c.mask = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::circle(c.mask, {230, 130}, 30, cv::Scalar(255), cv::FILLED);
  c.depth = cv::Mat(80, 80, CV_32FC1, cv::Scalar(1.0f));
  return c;
}

}  // namespace

TEST(FusedBenchView, WindowPointsReprojectOntoTheirPixelsAndMaskFollowsColourMask) {
  const Capture c = capture();
  const io::TofColorCalibration rig = smallRig();
  const features::ObjectView v = features::fusedBenchView(c.color, c.mask, c.depth, rig, 128, 7);
  ASSERT_EQ(v.color.size(), cv::Size(128, 128));
  ASSERT_EQ(v.points.size(), cv::Size(128, 128));
  ASSERT_EQ(v.mask.size(), cv::Size(128, 128));
  EXPECT_EQ(v.camera.width(), 128);
  EXPECT_EQ(v.seed, 7u);
  int object = 0, checked = 0;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      const cv::Vec3f p = v.points.at<cv::Vec3f>(y, x);
      if (!std::isfinite(p[2])) {
        EXPECT_EQ(v.mask.at<std::uint8_t>(y, x), 0);
        continue;
      }
      const auto uv = v.camera.projectWorld(Eigen::Vector3d(p[0], p[1], p[2]));
      ASSERT_TRUE(uv.has_value());
      EXPECT_NEAR(uv->x(), x, 1e-3);
      EXPECT_NEAR(uv->y(), y, 1e-3);
      ++checked;
      // The colour pixel this point lands on decides membership (Eq. 2 with the colour camera).
      const auto uc = rig.color.project(Eigen::Vector3d(p[0], p[1], p[2]));
      ASSERT_TRUE(uc.has_value());
      const int ux = static_cast<int>(std::lround(uc->x())),
                uy = static_cast<int>(std::lround(uc->y()));
      const bool in = ux >= 0 && uy >= 0 && ux < 320 && uy < 240 && c.mask.at<std::uint8_t>(uy, ux);
      EXPECT_EQ(v.mask.at<std::uint8_t>(y, x) != 0, in) << x << "," << y;
      object += in ? 1 : 0;
    }
  EXPECT_GT(checked, 128 * 100);
  // The disc (r = 30 colour px at 1 m ≈ 30 fused px) is inside the window, centred.
  EXPECT_GT(object, 2000);
  const cv::Rect box = cv::boundingRect(v.mask);
  EXPECT_NEAR(box.x + box.width / 2.0, 64, 2.0);
  EXPECT_NEAR(box.y + box.height / 2.0, 64, 2.0);
}

TEST(FusedBenchView, BadInputIsRefused) {
  const Capture c = capture();
  const io::TofColorCalibration rig = smallRig();
  // The fused grid (240×240) is smaller than the window.
  EXPECT_THROW(features::fusedBenchView(c.color, c.mask, c.depth, rig, 612), DataError);
  // Mask of the wrong type / size.
  cv::Mat m16;
  c.mask.convertTo(m16, CV_16UC1);
  EXPECT_THROW(features::fusedBenchView(c.color, m16, c.depth, rig, 128), DataError);
  EXPECT_THROW(features::fusedBenchView(c.color, c.mask(cv::Rect(0, 0, 100, 100)).clone(), c.depth,
                                        rig, 128),
               DataError);
  // No object pixel.
  EXPECT_THROW(
      features::fusedBenchView(c.color, cv::Mat::zeros(240, 320, CV_8UC1), c.depth, rig, 128),
      DataError);
  // Window size below the minimum.
  EXPECT_THROW(features::fusedBenchView(c.color, c.mask, c.depth, rig, 4), InvalidArgument);
}
