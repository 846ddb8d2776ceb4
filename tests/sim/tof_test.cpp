#include <gtest/gtest.h>

#include <cmath>

#include "mop/core/error.hpp"
#include "mop/sim/tof_model.hpp"

using namespace mop;
using namespace mop::sim;

namespace {

std::shared_ptr<Model> plate(float w, float h, const Material& m) {
  auto model = std::make_shared<Model>();
  Part p;
  p.mesh = std::make_shared<Mesh>(makeRect(w, h));
  p.material = m;
  model->parts.push_back(p);
  return model;
}

// Rect facing the camera at distance z (rect normal +z rotated to face -z).
Eigen::Isometry3d facing(double z, double tilt_deg = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(tilt_deg * M_PI / 180, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(0, 0, z);
  return T;
}

Material white() {
  Material m;
  m.diffuse = Rgb(1, 1, 1);
  return m;
}

const PinholeCamera kTof(Intrinsics{80, 80, 31.5, 31.5, 64, 64});

struct Stats {
  double mean = 0, stddev = 0;
  int valid = 0;
};
Stats relativeError(const cv::Mat& depth, double z_true) {
  Stats s;
  double sum = 0, sum2 = 0;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      if (!(z > 0)) continue;
      const double e = z / z_true - 1;
      sum += e;
      sum2 += e * e;
      ++s.valid;
    }
  s.mean = sum / s.valid;
  s.stddev = std::sqrt(sum2 / s.valid - s.mean * s.mean);
  return s;
}

}  // namespace

TEST(Tof, DistanceNoiseMatchesItsParameter) {
  Renderer renderer;
  Scene scene;
  scene.objects.push_back({plate(4, 4, white()), facing(1.0), 1});
  for (double sigma : {0.01, 0.03}) {
    TofOptions o;
    o.relative_noise = sigma;
    const TofImage t = renderTof(renderer, scene, kTof, o, 42);
    const Stats s = relativeError(t.depth, 1.0);
    ASSERT_EQ(s.valid, 64 * 64);
    // z = r · cos(ray angle): the relative error of z is that of the radial distance.
    EXPECT_NEAR(s.stddev, sigma, 0.06 * sigma) << "sigma " << sigma;
    EXPECT_NEAR(s.mean, 0.0, 4 * sigma / 64);
  }
}

TEST(Tof, NoiselessPlaneGivesExactDepthAndInverseSquareAmplitude) {
  Renderer renderer;
  TofOptions o;
  o.relative_noise = 0;
  o.amplitude_jitter = 0;
  for (double z : {0.8, 2.0}) {
    Scene scene;
    scene.objects.push_back({plate(8, 8, white()), facing(z), 1});
    const TofImage t = renderTof(renderer, scene, kTof, o, 1);
    // The pixel integrates 3x3 sub-rays whose radial distances differ slightly across its
    // footprint (1e-5 relative at the centre, more off-axis): z is exact to that.
    EXPECT_NEAR(t.depth.at<float>(31, 31), z, 2e-5 * z);
    EXPECT_NEAR(t.depth.at<float>(3, 60), z, 1e-4 * z);
    // centre pixel: white, normal incidence -> amplitude (1 m / r)^2
    const double r = z * kTof.ray({31, 31}).norm() / kTof.ray({31, 31}).z();
    EXPECT_NEAR(t.amplitude.at<float>(31, 31), 1.0 / (r * r), 2e-3);
  }
}

TEST(Tof, MissingReturnsOnDarkTransparentAndObliqueSpecularSurfaces) {
  Renderer renderer;
  TofOptions o;
  auto validCount = [&](const Material& m, double tilt) {
    Scene scene;
    scene.objects.push_back({plate(4, 4, m), facing(1.0, tilt), 1});
    const TofImage t = renderTof(renderer, scene, kTof, o, 3);
    return cv::countNonZero(t.depth > 0);
  };
  Material dark = white();
  dark.diffuse = Rgb(0.02f, 0.02f, 0.02f);
  EXPECT_EQ(validCount(dark, 0), 0);
  Material glass = white();
  glass.opacity = 0.3f;
  EXPECT_EQ(validCount(glass, 0), 0);
  Material mirror = white();
  mirror.tof_specularity = 0.98f;
  EXPECT_EQ(validCount(mirror, 40), 0);   // oblique: the mirror sends the light away
  EXPECT_GT(validCount(mirror, 0), 500);  // within the 12° lobe around normal incidence (~900 px)
  Material ir_dark = white();             // visible white, infrared black
  ir_dark.tof_reflectance = 0.01f;
  EXPECT_EQ(validCount(ir_dark, 0), 0);
  EXPECT_EQ(validCount(white(), 0), 64 * 64);
}

TEST(Tof, FlyingPixelsOnlyAtDepthEdges) {
  Renderer renderer;
  TofOptions o;
  o.relative_noise = 0;
  o.amplitude_jitter = 0;
  Scene scene;
  scene.objects.push_back({plate(6, 6, white()), facing(1.2), 2});  // wall
  auto box = std::make_shared<Model>();
  Part p;
  p.mesh = std::make_shared<Mesh>(makeBox({0.2f, 0.2f, 0.1f}));
  p.material = white();
  box->parts.push_back(p);
  scene.objects.push_back(
      {box, Eigen::Isometry3d(Eigen::Translation3d(0.013, 0.007, 0.65)), 1});  // front at 0.6 m
  const TofImage t = renderTof(renderer, scene, kTof, o, 5);
  int mixed = 0, far_from_edge = 0;
  // Box front face x in [-0.087, 0.113] m at z = 0.6 -> u = 80 x / 0.6 + 31.5
  const double u0 = 80 * (0.013 - 0.1) / 0.6 + 31.5, u1 = 80 * (0.013 + 0.1) / 0.6 + 31.5;
  const double v0 = 80 * (0.007 - 0.1) / 0.6 + 31.5, v1 = 80 * (0.007 + 0.1) / 0.6 + 31.5;
  for (int v = 0; v < 64; ++v)
    for (int u = 0; u < 64; ++u) {
      const float z = t.depth.at<float>(v, u);
      if (z > 0.61f && z < 1.19f) {
        ++mixed;
        const double du = std::min(std::abs(u - u0), std::abs(u - u1)),
                     dv = std::min(std::abs(v - v0), std::abs(v - v1));
        const bool near_edge =
            (du < 1.0 && v > v0 - 1 && v < v1 + 1) || (dv < 1.0 && u > u0 - 1 && u < u1 + 1);
        if (!near_edge) ++far_from_edge;
      }
    }
  EXPECT_GT(mixed, 20);  // the silhouette has ~4 * 27 edge pixels, most partly covered
  EXPECT_EQ(far_from_edge, 0);
  EXPECT_NEAR(t.depth.at<float>(31, 32), 0.6f, 1e-4f);
  EXPECT_NEAR(t.depth.at<float>(2, 2), 1.2f, 1e-4f);
  EXPECT_EQ(t.object_id.at<int>(31, 32), 1);
}

TEST(Tof, SeededAndDeterministic) {
  Renderer renderer;
  Scene scene;
  scene.objects.push_back({plate(4, 4, white()), facing(1.0, 20), 1});
  const TofImage a = renderTof(renderer, scene, kTof, {}, 7),
                 b = renderTof(renderer, scene, kTof, {}, 7),
                 c = renderTof(renderer, scene, kTof, {}, 8);
  EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a.depth, c.depth, cv::NORM_INF), 0);
}

TEST(Tof, BadOptionsAndInput) {
  TofOptions o;
  o.supersample = 2;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.relative_noise = -0.1;
  EXPECT_THROW(o.validate(), InvalidArgument);
  RenderResult r;  // no surface output
  r.depth = cv::Mat::zeros(192, 192, CV_32FC1);
  EXPECT_THROW(simulateTof(r, kTof, TofOptions{}, 1), DataError);
}
