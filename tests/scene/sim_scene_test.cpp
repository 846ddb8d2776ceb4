// The table-top pipeline (sec. 2.6.4) on a simulated scene: mop::sim renders a table with four
// household-library objects standing apart on it, seen by a Kinect-like camera; the rendered
// per-pixel object ids are the independent ground truth.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mop/core/camera.hpp"
#include "mop/core/geometry.hpp"
#include "mop/core/rgbd_frame.hpp"
#include "mop/io/pcd.hpp"
#include "mop/io/point_cloud.hpp"
#include "mop/scene/segmentation_eval.hpp"
#include "mop/scene/table_top.hpp"
#include "mop/sim/household.hpp"
#include "mop/sim/mesh.hpp"
#include "mop/sim/model.hpp"
#include "mop/sim/object_set.hpp"
#include "mop/sim/renderer.hpp"
#include "mop/sim/tabletop.hpp"

using namespace mop;

namespace {

constexpr std::int32_t kTableId = 100;  // render id of the table (not an object)

struct SimScene {
  RgbdFrame frame;
  cv::Mat object_id;               // CV_32SC1 rendered ids
  std::vector<std::string> names;  // object k has render id k + 1
};

//! A 1.4 × 1.2 m table (top at world z = 0), four library objects (instance 0 of four
//! categories, seeded) standing 30 cm apart around the table centre, each turned about z, and a
//! 640×480 camera with fx = fy = 525 px 1 m from the table centre looking down at 45°.
SimScene renderTableScene(sim::Renderer& renderer, std::uint64_t seed) {
  SimScene out;
  sim::Scene scene;
  scene.background.color = sim::Rgb(0.5f, 0.5f, 0.5f);
  sim::Light key;
  key.vector = Eigen::Vector3d(0.4, 0.6, -0.7);
  key.intensity = 0.65f;
  sim::Light fill;
  fill.vector = Eigen::Vector3d(-0.6, 0.3, -0.4);
  fill.intensity = 0.3f;
  scene.lights = {key, fill};

  auto table = std::make_shared<sim::Model>();
  table->name = "table";
  sim::Part top;
  top.name = "table";
  top.mesh = std::make_shared<sim::Mesh>(sim::makeBox({1.4f, 1.2f, 0.04f}));
  top.material.diffuse = sim::Rgb(0.75f, 0.62f, 0.45f);
  top.T_part_in_model = Eigen::Translation3d(0, 0, -0.02);  // top face at z = 0
  table->parts.push_back(top);
  scene.objects.push_back({table, Eigen::Isometry3d::Identity(), kTableId});

  const std::vector<std::string> categories = {"cans", "drink_cartons", "coffee_pots", "books"};
  const std::vector<Eigen::Vector2d> spots = {{-0.3, 0.0}, {0.0, 0.15}, {0.3, 0.0}, {0.0, -0.18}};
  for (std::size_t k = 0; k < categories.size(); ++k) {
    const sim::ObjectEntry e = sim::objectFromJson(sim::householdObject(categories[k], 0, seed),
                                                   "household " + categories[k]);
    const Eigen::AlignedBox3d b = e.model->bounds();
    // Centre the footprint on the spot, base on the table, turned by 40° per object.
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(spots[k].x(), spots[k].y(), 0.0);
    T.rotate(Eigen::AngleAxisd(0.7 * static_cast<double>(k), Eigen::Vector3d::UnitZ()));
    T.translate(Eigen::Vector3d(-b.center().x(), -b.center().y(), -b.min().z()));
    scene.objects.push_back({e.model, T, static_cast<std::int32_t>(k + 1)});
    out.names.push_back(e.name);
  }

  const double d = 1.0, elevation = M_PI / 4;  // [m], [rad]
  const Eigen::Isometry3d T_camera_in_world =
      lookAt(Eigen::Vector3d(0, -d * std::cos(elevation), d * std::sin(elevation)),
             Eigen::Vector3d::Zero());
  const PinholeCamera camera(Intrinsics{}, Distortion{}, T_camera_in_world);  // 640×480, f = 525 px
  const sim::RenderResult r = renderer.render(scene, camera);
  out.frame.color = r.color;
  out.frame.depth = r.depth;
  out.frame.camera = camera;
  out.object_id = r.object_id;
  return out;
}

TEST(SimulatedTableTop, EveryLibraryObjectIsFoundWithIouAboveHalf) {
  sim::Renderer renderer;
  const SimScene s = renderTableScene(renderer, 7);
  const CloudXYZRGBA::Ptr cloud = toOrganizedCloud(s.frame);
  ASSERT_EQ(cloud->width, 640u);
  ASSERT_EQ(cloud->height, 480u);

  // Ground truth per point: the rendered id for objects, 0 for the table, -1 without depth.
  std::vector<int> ids(cloud->size(), -1);
  std::map<int, int> pixels;
  for (int v = 0; v < s.object_id.rows; ++v)
    for (int u = 0; u < s.object_id.cols; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * cloud->width + u;
      if (!std::isfinite((*cloud)[i].z)) continue;
      const int id = s.object_id.at<std::int32_t>(v, u);
      ids[i] = id == kTableId ? 0 : id;
      if (ids[i] > 0) ++pixels[ids[i]];
    }
  ASSERT_EQ(pixels.size(), s.names.size()) << "every object must be visible";
  for (const auto& [id, n] : pixels) EXPECT_GT(n, 1000) << s.names[id - 1] << " too small in view";

  const scene::TableTopScene result = scene::segmentTableTop(*cloud);
  std::vector<std::vector<int>> candidates;
  for (const auto& c : result.candidates) candidates.push_back(c.indices);
  const std::vector<scene::ObjectMatch> matches = scene::matchObjects(ids, candidates);
  ASSERT_EQ(matches.size(), s.names.size());
  for (const auto& m : matches) {
    std::cout << "[ sim scene ] " << s.names[m.id - 1] << ": " << m.points << " points, best IoU "
              << m.best_iou << " (" << m.verdict << ")\n";
    EXPECT_GE(m.best_iou, 0.5) << s.names[m.id - 1] << ": " << m.verdict;
  }
  const scene::SegmentationScore score = scene::scoreSegmentation(ids, candidates);
  std::cout << "[ sim scene ] found " << score.found << "/" << score.objects << ", candidates "
            << score.candidates << ", precision " << score.precision() << ", mean IoU "
            << score.meanIou() << "\n";
  EXPECT_EQ(score.found, static_cast<int>(s.names.size()));
  EXPECT_EQ(score.correct_candidates, score.candidates)
      << "no spurious candidates on a clean table";
  const Eigen::Vector3d up_in_camera =
      s.frame.camera.T_camera_in_world().linear().transpose() * Eigen::Vector3d::UnitZ();
  // The table is the supporting plane: normal = world z seen from the camera (oriented towards
  // it), distance = the camera's height above the table top, d sin 45° [m].
  ASSERT_TRUE(result.plane.found) << result.plane.message;
  EXPECT_GT(result.plane.coefficients.head<3>().dot(up_in_camera), 0.999);
  EXPECT_NEAR(result.plane.coefficients[3], std::sqrt(0.5), 0.005);
}

TEST(SimulatedTableTop, SameSeedGivesTheSameCandidates) {
  sim::Renderer renderer;
  const SimScene a = renderTableScene(renderer, 7);
  const SimScene b = renderTableScene(renderer, 7);
  const scene::TableTopScene ra = scene::segmentTableTop(*toOrganizedCloud(a.frame));
  const scene::TableTopScene rb = scene::segmentTableTop(*toOrganizedCloud(b.frame));
  ASSERT_EQ(ra.candidates.size(), rb.candidates.size());
  for (std::size_t k = 0; k < ra.candidates.size(); ++k)
    EXPECT_EQ(ra.candidates[k].indices, rb.candidates[k].indices);
}

}  // namespace

// Issue 16: the default segmentation separates a cube standing on a box and two cylinders
// touching side by side, on scenes rendered through the Kinect model (tabletop.hpp); the
// rendered labels are the ground truth.
namespace {

sim::ArrangedObject primitive(const std::string& json, double x, double y, double z,
                              double yaw = 0) {
  sim::ArrangedObject a;
  a.object = Json::parse(json);
  a.T_model_in_world =
      Eigen::Translation3d(x, y, z) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  return a;
}

std::vector<scene::ObjectMatch> segmentArrangement(const sim::TableTopArrangement& a,
                                                   std::uint64_t seed,
                                                   const scene::TableTopOptions& options = {}) {
  sim::Renderer renderer;
  const sim::TableTopRig rig;
  const sim::TableTopSample s = rig.render(renderer, a, seed);
  if (const char* dump = std::getenv("MOP_DUMP_PCD")) mop::io::writePcd(dump, *s.cloud, s.labels);
  std::vector<std::vector<int>> candidates;
  for (const auto& c : scene::segmentTableTop(*s.cloud, options).candidates)
    candidates.push_back(c.indices);
  return scene::matchObjects(scene::mosdObjectIds(s.labels), candidates);
}

}  // namespace

void expectEachObjectFound(const sim::TableTopArrangement& a, const std::string& what,
                           const scene::TableTopOptions& options = {}) {
  const std::vector<scene::ObjectMatch> m = segmentArrangement(a, 5, options);
  ASSERT_EQ(m.size(), a.objects.size()) << what;
  for (const auto& o : m) {
    std::cout << "[ sim scene ] " << what << " object " << o.id << ": best IoU " << o.best_iou
              << " (" << o.verdict << ")\n";
    EXPECT_GE(o.best_iou, 0.5) << what << ": " << o.verdict;
  }
}

// A box of `lower` size (its base centre at the world origin, turned by `lower_yaw`) with a box
// of `upper` size standing on its top at (x, y), turned by `upper_yaw`.
sim::TableTopArrangement boxOnBox(const Eigen::Vector3d& lower, double lower_yaw,
                                  const Eigen::Vector3d& upper, double x, double y,
                                  double upper_yaw) {
  const auto box = [](const std::string& name, const Eigen::Vector3d& size,
                      const std::string& colour) {
    return Json{{"name", name},
                {"category", "box"},
                {"parts", Json::array({{{"box", {{"size", {size.x(), size.y(), size.z()}}}},
                                        {"transform", {{"translation", {0, 0, size.z() / 2}}}},
                                        {"material", {{"color", Json::parse(colour)}}}}})}}
        .dump();
  };
  const sim::TableTopRig rig;
  sim::TableTopArrangement stack;
  stack.objects.push_back(primitive(box("lower", lower, "[0.8,0.5,0.2]"), 0, 0, 0, lower_yaw));
  stack.objects.push_back(
      primitive(box("upper", upper, "[0.2,0.4,0.8]"), x, y, lower.z(), upper_yaw));
  stack.objects[1].on_top_of = 0;
  stack.T_camera_in_world =
      rig.cameraPose(Eigen::Vector3d(0.5, 0.5, 0.5), Eigen::Vector3d(0, 0, 0.05));
  return stack;
}

TEST(SimulatedTableTop, DefaultSeparatesACubeOnABox) {
  // A 30 × 24 × 10 cm box and an 8 cm cube on its top.
  expectEachObjectFound(boxOnBox({0.3, 0.24, 0.1}, 0.3, {0.08, 0.08, 0.08}, 0.02, 0.01, 0.5),
                        "cube on a box");
}

// A box standing across the middle of a long low box: the low box's top face is seen in two
// pieces, left and right of it, neither of which lies under most of the upper box; the support
// split takes the pieces of one cluster at one height as one face.
TEST(SimulatedTableTop, DefaultSeparatesABoxAcrossALongBox) {
  expectEachObjectFound(boxOnBox({0.4, 0.12, 0.08}, 0, {0.1, 0.11, 0.12}, 0.01, 0, 0),
                        "box across a long box");
}

sim::TableTopArrangement touchingCylinders() {
  const sim::TableTopRig rig;
  sim::TableTopArrangement pair;
  // Two cylinders of radius 4 cm, 8 cm apart: touching side by side, across the view.
  for (int k = 0; k < 2; ++k)
    pair.objects.push_back(primitive(
        R"({"name":"can","category":"cylinder","parts":[{"cylinder":{"radius":0.04,"height":0.13},
        "material":{"color":[0.7,0.7,0.2]}}]})",
        k == 0 ? -0.04 : 0.04, 0, 0));
  pair.objects[1].touching = 0;
  pair.T_camera_in_world =
      rig.cameraPose(Eigen::Vector3d(0.5, 0.5, 0.5), Eigen::Vector3d(0, 0, 0.05));
  return pair;
}

// Mean shift at 6-8 cm has one mode over both cylinders and no convex or colour boundary parts
// them; seen from above their footprint (two discs) narrows to a point at the contact. The
// footprint split's neck cut (FootprintSplitOptions::neck_ratio) cuts there; by default only
// where the bins across the cut meet at a concave crease and neither side is itself concave
// (neck_min_concave, neck_max_part_concave).
TEST(SimulatedTableTop, FootprintNeckSeparatesTwoTouchingCylinders) {
  scene::TableTopOptions o;
  o.footprint_split.neck_min_concave = 0;  // the neck alone
  expectEachObjectFound(touchingCylinders(), "touching cylinders, neck cut alone", o);
}

TEST(SimulatedTableTop, DefaultSeparatesTwoTouchingCylinders) {
  expectEachObjectFound(touchingCylinders(), "touching cylinders");
}

// Generated mixed scene 0 of seed 4 (a dev scene of docs/scene.md): a cup whose inside (concave)
// and outside meet at a neck of the footprint with concave pairs across it. The neck alone cuts
// the cup in two; the default's concavity test (its inside is a concave part) keeps it whole.
TEST(SimulatedTableTop, DefaultKeepsACupWhole) {
  sim::TableTopRigOptions ro;
  ro.kind = sim::TableTopKind::Mixed;
  const sim::TableTopRig rig(ro);
  sim::Renderer renderer;
  const sim::TableTopSample s = rig.render(renderer, 0, 4);
  int cup = -1;
  for (const auto& o : s.objects)
    if (o.shape == "cup") cup = static_cast<int>(o.label / 10);
  ASSERT_GE(cup, 0) << "the scene has a cup";
  const auto cupIou = [&](const scene::TableTopOptions& options) {
    std::vector<std::vector<int>> candidates;
    for (const auto& c : scene::segmentTableTop(*s.cloud, options).candidates)
      candidates.push_back(c.indices);
    for (const auto& m : scene::matchObjects(scene::mosdObjectIds(s.labels), candidates))
      if (m.id == cup) return m.best_iou;
    return 0.0;
  };
  scene::TableTopOptions neck_alone;
  neck_alone.footprint_split.neck_min_concave = 0;
  EXPECT_LT(cupIou(neck_alone), 0.5);
  EXPECT_GE(cupIou({}), 0.5);
}
