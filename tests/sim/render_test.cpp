#include <gtest/gtest.h>

#include <cstdlib>
#include <opencv2/core.hpp>

#include "mop/core/error.hpp"
#include "mop/sim/renderer.hpp"
#include "sim_test_util.hpp"
#include "test_support.hpp"

using namespace mop;
using namespace mop::sim;

namespace {

std::shared_ptr<Model> boxModel(const Eigen::Vector3f& size,
                                const Rgb& color = Rgb(0.8f, 0.2f, 0.1f)) {
  auto m = std::make_shared<Model>();
  m->name = "box";
  Part p;
  p.name = "box";
  p.mesh = std::make_shared<Mesh>(makeBox(size));
  p.material.diffuse = color;
  m->parts.push_back(p);
  return m;
}

Eigen::Isometry3d pose(double rx_deg, double ry_deg, double rz_deg, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(rz_deg * M_PI / 180, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(ry_deg * M_PI / 180, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rx_deg * M_PI / 180, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = t;
  return T;
}

// Compares a rendering of a box against analytic ray casting. Pixels whose classification
// changes within ±margin pixels are ambiguous (on the silhouette) and skipped.
struct BoxCheck {
  int compared = 0, hits = 0, silhouette_mismatch = 0;
  double max_depth_err = 0;
};

BoxCheck checkBox(const RenderResult& r, const PinholeCamera& cam,
                  const Eigen::Isometry3d& T_box_in_camera, const Eigen::Vector3d& size,
                  double margin, int id) {
  BoxCheck c;
  for (int v = 0; v < cam.height(); ++v)
    for (int u = 0; u < cam.width(); ++u) {
      const auto z = test::boxDepth(cam, T_box_in_camera, size, u, v);
      bool robust = true;
      for (double du : {-margin, margin})
        for (double dv : {-margin, margin})
          if (test::boxDepth(cam, T_box_in_camera, size, u + du, v + dv).has_value() !=
              z.has_value())
            robust = false;
      if (!robust) continue;
      ++c.compared;
      const bool rendered = r.object_id.at<int>(v, u) == id;
      if (rendered != z.has_value()) ++c.silhouette_mismatch;
      if (z && rendered) {
        ++c.hits;
        c.max_depth_err = std::max(c.max_depth_err, std::abs(r.depth.at<float>(v, u) - *z));
      }
      if (!z) {
        EXPECT_EQ(r.depth.at<float>(v, u), 0.0f);
        EXPECT_EQ(r.object_id.at<int>(v, u), 0);
      }
    }
  return c;
}

}  // namespace

TEST(Projection, MatchesPinholeModelIncludingPrincipalPoint) {
  const Intrinsics k{300, 310, 150.3, 90.7, 320, 240};
  const Eigen::Matrix4d P = projectionMatrix(k, 0.01, 10);
  const PinholeCamera cam(k);
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.1, -0.2, 1.5), Eigen::Vector3d(-0.3, 0.25, 0.7)}) {
    const Eigen::Vector4d c = P * p.homogeneous();
    const double xn = c.x() / c.w(), yn = c.y() / c.w(), zn = c.z() / c.w();
    // window coordinates -> pixel-centre coordinates (row 0 at the top, no flip)
    const double u = (xn + 1) / 2 * k.width - 0.5, v = (yn + 1) / 2 * k.height - 0.5;
    const Eigen::Vector2d expect = *cam.project(p);
    EXPECT_NEAR(u, expect.x(), 1e-9);
    EXPECT_NEAR(v, expect.y(), 1e-9);
    EXPECT_GT(zn, -1);
    EXPECT_LT(zn, 1);
  }
}

TEST(Renderer, BoxOfKnownSizeHasAnalyticDepthAndSilhouette) {
  Renderer renderer;
  const Intrinsics k{300, 310, 150.3, 110.7, 320, 240};
  const Eigen::Vector3d size(0.10, 0.20, 0.30);
  for (const auto& T_box_in_camera :
       {pose(0, 0, 0, {0.0, 0.0, 1.0}), pose(25, -35, 10, {0.05, -0.03, 0.9}),
        pose(-60, 15, 80, {-0.1, 0.05, 1.3})}) {
    Scene scene;
    scene.objects.push_back({boxModel(size.cast<float>()), T_box_in_camera, 7});
    // Put the camera somewhere in the world: the result must only depend on the relative pose.
    const Eigen::Isometry3d T_camera_in_world = pose(10, 20, 30, {1, 2, 3});
    scene.objects[0].T_model_in_world = T_camera_in_world * T_box_in_camera;
    const PinholeCamera cam(k, {}, T_camera_in_world);
    const RenderResult r = renderer.render(scene, cam);
    ASSERT_EQ(r.depth.type(), CV_32FC1);
    ASSERT_EQ(r.object_id.type(), CV_32SC1);
    ASSERT_EQ(r.color.type(), CV_8UC3);
    const BoxCheck c = checkBox(r, cam, T_box_in_camera, size, 0.01, 7);
    EXPECT_GT(c.hits, 2000);
    EXPECT_EQ(c.silhouette_mismatch, 0);
    EXPECT_LT(c.max_depth_err, 1e-4) << "depth error [m]";
  }
}

TEST(Renderer, FrontFaceDepthIsExactlyTheFaceDistance) {
  Renderer renderer;
  const Intrinsics k{500, 500, 159.5, 119.5, 320, 240};
  Scene scene;
  scene.objects.push_back({boxModel({0.1f, 0.1f, 0.2f}), pose(0, 0, 0, {0, 0, 1.0}), 1});
  const RenderResult r = renderer.render(scene, PinholeCamera(k));
  // Front face at z = 1 - 0.1 = 0.9 m; it spans 500 * 0.05 / 0.9 = 27.8 px either side of the
  // centre.
  EXPECT_NEAR(r.depth.at<float>(120, 160), 0.9f, 1e-5f);
  int count = 0;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u)
      if (r.object_id.at<int>(v, u) == 1) ++count;
  // Pixel centres within ±27.78 px of 159.5 and 119.5: u = 132..187 -> 56 columns, same rows.
  EXPECT_EQ(count, 56 * 56);
  EXPECT_EQ(r.object_id.at<int>(120, 131), 0);
  EXPECT_EQ(r.object_id.at<int>(120, 132), 1);
  EXPECT_EQ(r.object_id.at<int>(120, 187), 1);
  EXPECT_EQ(r.object_id.at<int>(120, 188), 0);
}

TEST(Renderer, LensDistortionFollowsTheCameraModel) {
  Renderer renderer;
  const Intrinsics k{300, 300, 160, 120, 320, 240};
  Distortion d;
  d.k1 = -0.25;
  d.k2 = 0.05;
  d.p1 = 0.001;
  const PinholeCamera cam(k, d);
  const Eigen::Vector3d size(0.3, 0.2, 0.1);
  const Eigen::Isometry3d T = pose(20, 30, 5, {0.05, 0.0, 0.8});
  Scene scene;
  scene.objects.push_back({boxModel(size.cast<float>()), T, 3});
  const RenderResult r = renderer.render(scene, cam);
  // Distortion is applied by nearest-neighbour resampling of an ideal view: ±1 px at edges.
  const BoxCheck c = checkBox(r, cam, T, size, 1.0, 3);
  EXPECT_GT(c.hits, 2000);
  EXPECT_EQ(c.silhouette_mismatch, 0);
  EXPECT_LT(c.max_depth_err, 0.01);
}

TEST(Renderer, TextureIsUprightAndNotMirrored) {
  Renderer renderer;
  auto tex = std::make_shared<Texture>();
  tex->image = cv::Mat(64, 64, CV_8UC3, cv::Scalar(0, 0, 0));
  tex->image(cv::Rect(0, 0, 32, 32)).setTo(cv::Scalar(0, 0, 255));   // top-left red
  tex->image(cv::Rect(32, 0, 32, 32)).setTo(cv::Scalar(0, 255, 0));  // top-right green
  tex->image(cv::Rect(0, 32, 32, 32)).setTo(cv::Scalar(255, 0, 0));  // bottom-left blue
  tex->image(cv::Rect(32, 32, 32, 32)).setTo(cv::Scalar(255, 255, 255));
  auto m = std::make_shared<Model>();
  Part p;
  p.mesh = std::make_shared<Mesh>(makeRect(0.2f, 0.2f));
  p.material.diffuse = Rgb(1, 1, 1);
  p.material.specular = Rgb(0, 0, 0);
  p.material.texture = tex;
  m->parts.push_back(p);
  Scene scene;
  scene.lights.clear();
  scene.ambient = Rgb(1, 1, 1);
  // Rx(180°): the rect's normal +z faces the camera and its +y points up in the image.
  scene.objects.push_back({m, pose(180, 0, 0, {0, 0, 1}), 1});
  const RenderResult r =
      renderer.render(scene, PinholeCamera(Intrinsics{400, 400, 159.5, 119.5, 320, 240}));
  auto at = [&](int u, int v) { return r.color.at<cv::Vec3b>(v, u); };
  EXPECT_EQ(at(140, 100), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(at(180, 100), cv::Vec3b(0, 255, 0));
  EXPECT_EQ(at(140, 140), cv::Vec3b(255, 0, 0));
  EXPECT_EQ(at(180, 140), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(at(5, 5), cv::Vec3b(0, 0, 0));  // background
}

TEST(Renderer, MarkersFollowTheSurfaceAndDoNotShowThroughWalls) {
  Renderer renderer;
  auto m = std::make_shared<Model>();
  Part p;
  p.mesh = std::make_shared<Mesh>(makeBox({0.2f, 0.2f, 0.2f}));
  p.material.diffuse = Rgb(1, 1, 1);
  p.material.specular = Rgb(0, 0, 0);
  Marker front;  // on the -z face, which faces the camera
  front.position = Eigen::Vector3f(0.04f, 0, -0.1f);
  front.normal = -Eigen::Vector3f::UnitZ();
  front.radius = 0.02f;
  front.color = Rgb(1, 0, 0);
  Marker back = front;  // on the +z face, hidden
  back.position = Eigen::Vector3f(-0.04f, 0, 0.1f);
  back.normal = Eigen::Vector3f::UnitZ();
  back.color = Rgb(0, 0, 1);
  p.markers = {front, back};
  m->parts.push_back(p);
  Scene scene;
  scene.lights.clear();
  scene.ambient = Rgb(1, 1, 1);
  scene.objects.push_back({m, Eigen::Isometry3d(Eigen::Translation3d(0, 0, 1)), 1});
  const PinholeCamera cam(Intrinsics{400, 400, 159.5, 119.5, 320, 240});
  const RenderResult r = renderer.render(scene, cam);
  const Eigen::Vector2d c = *cam.project(Eigen::Vector3d(0.04, 0, 0.9));
  EXPECT_EQ(r.color.at<cv::Vec3b>(static_cast<int>(c.y()), static_cast<int>(c.x())),
            cv::Vec3b(0, 0, 255));
  const Eigen::Vector2d o = *cam.project(Eigen::Vector3d(-0.04, 0, 0.9));
  EXPECT_EQ(r.color.at<cv::Vec3b>(static_cast<int>(o.y()), static_cast<int>(o.x())),
            cv::Vec3b(255, 255, 255));
  // Footprint: radius 0.02 m at 0.9 m -> 8.9 px; count red pixels ~ pi r^2 = 248
  int red = 0;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u)
      if (r.color.at<cv::Vec3b>(v, u) == cv::Vec3b(0, 0, 255)) ++red;
  EXPECT_NEAR(red, M_PI * std::pow(400 * 0.02 / 0.9, 2), 30);
}

TEST(Renderer, SameInputGivesBitIdenticalImages) {
  const Intrinsics k{300, 300, 160, 120, 320, 240};
  Scene scene;
  scene.objects.push_back({boxModel({0.1f, 0.15f, 0.2f}), pose(30, 40, 50, {0, 0, 0.8}), 1});
  scene.objects.push_back(
      {boxModel({0.05f, 0.05f, 0.05f}, Rgb(0.1f, 0.9f, 0.3f)), pose(5, 6, 7, {0.1, 0.05, 0.6}), 2});
  RenderResult a, b;
  {
    Renderer r1;
    a = r1.render(scene, PinholeCamera(k));
  }
  {
    Renderer r2;
    r2.render(scene, PinholeCamera(Intrinsics{100, 100, 50, 50, 101, 99}));  // different size first
    b = r2.render(scene, PinholeCamera(k));
  }
  EXPECT_EQ(cv::norm(a.color, b.color, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(a.object_id, b.object_id, cv::NORM_INF), 0);
}

TEST(Renderer, OcclusionAndTransparency) {
  Renderer renderer;
  Scene scene;
  auto glass = boxModel({0.1f, 0.1f, 0.02f}, Rgb(0.2f, 0.2f, 1.0f));
  std::const_pointer_cast<Model>(glass)->parts[0].material.opacity = 0.3f;
  scene.background.color = Rgb(1, 1, 0);
  scene.objects.push_back(
      {boxModel({0.3f, 0.3f, 0.02f}), pose(0, 0, 0, {0, 0, 1.0}), 1});  // back wall
  scene.objects.push_back({glass, pose(0, 0, 0, {0, 0, 0.8}), 2});      // glass in front
  const RenderResult r =
      renderer.render(scene, PinholeCamera(Intrinsics{300, 300, 159.5, 119.5, 320, 240}),
                      RenderOutputs{true, true, true, true});
  EXPECT_EQ(r.object_id.at<int>(120, 160), 2);
  EXPECT_NEAR(r.depth.at<float>(120, 160), 0.79f, 1e-5f);
  EXPECT_NEAR(r.surface.at<cv::Vec4f>(120, 160)[3], 0.3f, 1e-3f);  // opacity seen by the ToF model
  EXPECT_NEAR(r.surface.at<cv::Vec4f>(120, 10)[3], 0.0f, 1e-6f);   // background
  // The wall behind shows through: colour differs from rendering the glass alone over background.
  Scene alone = scene;
  alone.objects.erase(alone.objects.begin());
  const RenderResult g =
      renderer.render(alone, PinholeCamera(Intrinsics{300, 300, 159.5, 119.5, 320, 240}));
  EXPECT_GT(cv::norm(r.color.at<cv::Vec3b>(120, 160), g.color.at<cv::Vec3b>(120, 160)), 20);
  EXPECT_EQ(r.object_id.at<int>(120, 130), 1);
}

TEST(Renderer, BackgroundImageIsUpright) {
  Renderer renderer;
  Scene scene;
  scene.background.image = cv::Mat(10, 10, CV_8UC3, cv::Scalar(0, 0, 0));
  scene.background.image(cv::Rect(0, 0, 10, 5)).setTo(cv::Scalar(0, 0, 255));  // top half red
  const RenderResult r =
      renderer.render(scene, PinholeCamera(Intrinsics{100, 100, 49.5, 49.5, 100, 100}));
  EXPECT_EQ(r.color.at<cv::Vec3b>(5, 50), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(r.color.at<cv::Vec3b>(95, 50), cv::Vec3b(0, 0, 0));
}

TEST(Renderer, BadInput) {
  Renderer renderer;
  Scene scene;
  scene.objects.push_back({boxModel({0.1f, 0.1f, 0.1f}), pose(0, 0, 0, {0, 0, 1}), 0});
  EXPECT_THROW(renderer.render(scene, PinholeCamera(Intrinsics{})), InvalidArgument);  // id 0
  scene.objects[0].id = 1;
  Intrinsics bad;
  bad.fx = -3;
  EXPECT_THROW(renderer.render(scene, PinholeCamera(bad)), InvalidArgument);
  scene.objects[0].model = nullptr;
  EXPECT_THROW(renderer.render(scene, PinholeCamera(Intrinsics{})), InvalidArgument);
  RendererOptions o;
  o.far_m = 0.001;
  EXPECT_THROW(Renderer{o}, InvalidArgument);
}

TEST(Renderer, MissingEglDeviceIsUnavailableError) {
  RendererOptions o;
  o.device = 57;
  try {
    Renderer r(o);
    FAIL() << "no exception";
  } catch (const UnavailableError& e) {
    EXPECT_NE(std::string(e.what()).find("EGL device 57"), std::string::npos) << e.what();
  }
}
