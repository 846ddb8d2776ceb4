// The rendered in-hand rig (sec. 3.1, 3.3.1): eye images, mask, depth, joint state, noise.

#include "mop/sim/inhand_rig.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "mop/core/error.hpp"
#include "mop/sim/inhand_presets.hpp"
#include "mop/sim/object_set.hpp"
#include "sim_test_util.hpp"

using namespace mop;
using namespace mop::sim;

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::shared_ptr<const Model> boxModel(const Eigen::Vector3d& size) {
  const Json obj = {
      {"name", "testbox"},
      {"parts", Json::array({{{"box", {{"size", Json::array({size.x(), size.y(), size.z()})}}},
                              {"transform", {{"translation", Json::array({0, 0, size.z() / 2})}}},
                              {"material", {{"color", Json::array({0.9, 0.2, 0.2})}}}}})}};
  return objectFromJson(obj, "test").model;
}
}  // namespace

TEST(InHandRig, BoxRendersWithExpectedDepthAndSilhouette) {
  InHandRigOptions o;
  o.pixel_noise_sigma = 0;
  o.blur_sigma_px = 0;
  o.render_second_eye = false;
  InHandRig rig(o);
  const Eigen::Vector3d size(0.06, 0.045, 0.09);
  rig.setObject(boxModel(size));
  // Offset = gap + half the box extent along N_z (the model's y axis under the default mount).
  EXPECT_NEAR(rig.objectOffset(), o.palm_gap_m + size.y() / 2, 1e-9);
  const InHandView v = rig.render(rig.geometry().homePose(), 1);
  ASSERT_EQ(v.color.cols, 320);
  ASSERT_EQ(v.color.rows, 240);
  ASSERT_GT(v.object_pixels, 200u);
  // Analytic ray cast against the posed box for every pixel: the mask (where the fingers do not
  // cover it) lies inside the analytic silhouette, and depth agrees there.
  const PinholeCamera& cam = v.state.main_camera;
  Eigen::Isometry3d T_box_in_root = v.T_model_in_root * Eigen::Translation3d(0, 0, size.z() / 2);
  const Eigen::Isometry3d T_box_in_cam = cam.T_camera_in_world().inverse() * T_box_in_root;
  std::size_t inside = 0, silhouette = 0, depth_ok = 0;
  for (int y = 0; y < v.mask.rows; ++y)
    for (int x = 0; x < v.mask.cols; ++x) {
      const auto z = test::boxDepth(cam, T_box_in_cam, size, x, y);
      if (z) ++silhouette;
      if (!v.mask.at<std::uint8_t>(y, x)) continue;
      if (z) {
        ++inside;
        if (std::abs(v.depth.at<float>(y, x) - *z) < 2e-3) ++depth_ok;
      }
    }
  // Pixels on the silhouette edge may differ by rasterisation; the rest must agree.
  EXPECT_GT(static_cast<double>(inside), 0.97 * static_cast<double>(v.object_pixels));
  EXPECT_GT(static_cast<double>(depth_ok), 0.97 * static_cast<double>(inside));
  EXPECT_LE(v.object_pixels, silhouette + silhouette / 20);
  // The gaze tracks the object: its centre is at the principal point, inside the mask.
  EXPECT_EQ(v.mask.at<std::uint8_t>(120, 160), 255);
}

TEST(InHandRig, DeterministicAndSeededNoise) {
  InHandRigOptions o;
  o.encoder_noise_deg = 0.5;
  InHandRig rig(o);
  rig.setObject(loadInHandPreset("cups-dots").objects[1].model);
  const Eigen::VectorXd q = rig.geometry().homePose();
  const InHandView a = rig.render(q, 42), b = rig.render(q, 42), c = rig.render(q, 43);
  EXPECT_EQ(cv::norm(a.color, b.color, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.second_color, b.second_color, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.mask, b.mask, cv::NORM_INF), 0.0);
  EXPECT_TRUE(a.q_reported.isApprox(b.q_reported, 0));
  EXPECT_GT(cv::norm(a.color, c.color, cv::NORM_L1), 0.0);
  // Noise statistics: colour difference of two seeds ≈ N(0, 2σ²) per channel (before clipping),
  // the encoder error is small and non-zero.
  cv::Mat d;
  cv::subtract(a.color, c.color, d, cv::noArray(), CV_32F);
  cv::Scalar mean, sd;
  cv::meanStdDev(d.reshape(1), mean, sd);
  EXPECT_NEAR(sd[0], std::sqrt(2.0) * o.pixel_noise_sigma, 0.6);
  const double enc = (a.q_reported - a.q).cwiseAbs().maxCoeff() / kDeg;
  EXPECT_GT(enc, 0.0);
  EXPECT_LT(enc, 5 * o.encoder_noise_deg);
  EXPECT_TRUE(a.q.isApprox(q, 0));
}

TEST(InHandRig, StereoPartnerShowsDisparity) {
  InHandRigOptions o;
  o.pixel_noise_sigma = 0;
  InHandRig rig(o);
  rig.setObject(boxModel({0.06, 0.045, 0.09}));
  const InHandView v = rig.render(rig.geometry().homePose(), 3);
  ASSERT_FALSE(v.second_color.empty());
  // Rectified pair: a left pixel of depth Z shows up in the right image f·B/Z to the left, with
  // the same colour (no noise here).
  const double fB = rig.options().geometry.intrinsics.fx * rig.options().geometry.baseline_m;
  std::size_t tested = 0, agree = 0;
  for (int y = 0; y < v.mask.rows; ++y)
    for (int x = 0; x < v.mask.cols; ++x) {
      if (!v.mask.at<std::uint8_t>(y, x)) continue;
      const double xr = x - fB / v.depth.at<float>(y, x);
      const int xi = static_cast<int>(std::lround(xr));
      if (xi < 1 || xi >= v.mask.cols - 1) continue;
      ++tested;
      const cv::Vec3b a = v.color.at<cv::Vec3b>(y, x), b = v.second_color.at<cv::Vec3b>(y, xi);
      if (std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) < 30) ++agree;
    }
  ASSERT_GT(tested, 100u);
  EXPECT_GT(static_cast<double>(agree), 0.9 * static_cast<double>(tested));
}

TEST(InHandRig, BadInputIsReported) {
  InHandRig rig;
  EXPECT_THROW(rig.render(rig.geometry().homePose(), 1), DataError);
  rig.setObject(boxModel({0.05, 0.05, 0.05}));
  Eigen::VectorXd q = rig.geometry().homePose();
  q[8] = 30 * kDeg;  // wrist_pitch limit [-90, 0]
  try {
    rig.render(q, 1);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("wrist_pitch"), std::string::npos) << e.what();
  }
  InHandRigOptions bad;
  bad.pixel_noise_sigma = -1;
  EXPECT_THROW(InHandRig{bad}, InvalidArgument);
}
