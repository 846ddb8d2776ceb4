// classify::sceneCandidatesJson: the mop-scene-candidates document of a hand-made pipeline
// result, checked against the scene it describes (box corners from the table pose, stage sums).

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "mop/classify/scene_labels.hpp"
#include "mop/core/error.hpp"
#include "test_support.hpp"

using namespace mop;
using namespace mop::classify;

namespace {
ScenePipelineResult handMadeRun() {
  ScenePipelineResult r;
  scene::TableTopScene& s = r.scene;
  s.plane.found = true;
  s.plane.coefficients = Eigen::Vector4d(0, -1, 0, 0.5);
  s.plane.T_table_in_camera =
      Eigen::Translation3d(0, 0.5, 1) * Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitZ());
  scene::SceneCandidate a;
  a.indices.resize(42);
  a.centroid = Eigen::Vector3d(0.1, 0.2, 1.1);
  a.box_in_table =
      Eigen::AlignedBox3d(Eigen::Vector3d(-0.1, -0.2, 0), Eigen::Vector3d(0.1, 0.2, 0.3));
  a.image_box = cv::Rect(3, 4, 5, 6);
  scene::SceneCandidate b = a;
  b.indices.resize(7);
  b.image_box = cv::Rect();
  s.candidates = {a, b};
  s.valid_points = 1000;
  s.roi_points = 60;
  s.plane_ms = 1;
  s.roi_ms = 2;
  s.cluster_ms = 3;
  s.candidates_ms = 4;
  return r;
}
}  // namespace

TEST(SceneCandidatesJson, DescribesTheSceneInCameraCoordinates) {
  const ScenePipelineResult run = handMadeRun();
  scene::TableTopOptions o;
  const Json j = sceneCandidatesJson(run, o, "cloud.pcd");
  EXPECT_EQ(j["format"], "mop-scene-candidates");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["file"], "cloud.pcd");
  EXPECT_DOUBLE_EQ(j["ms"].get<double>(), 10.0);  // the four segmentation stages
  EXPECT_EQ(j["plane"], Json::array({0.0, -1.0, 0.0, 0.5}));
  EXPECT_EQ(j["valid_points"], 1000);
  EXPECT_EQ(j["options"], scene::toJson(o));
  EXPECT_FALSE(j.contains("model"));
  ASSERT_EQ(j["candidates"].size(), 2u);
  const Json& c = j["candidates"][0];
  EXPECT_EQ(c["points"], 42);
  EXPECT_TRUE(c["label"].is_null());
  EXPECT_TRUE(c["confidence"].is_null());
  EXPECT_FALSE(c.contains("scores"));
  EXPECT_EQ(c["image_box"], Json::array({3, 4, 5, 6}));
  EXPECT_FALSE(j["candidates"][1].contains("image_box"));
  // Table x → camera y, table y → camera −x, table z → camera z; origin at (0, 0.5, 1).
  ASSERT_EQ(c["box_corners"].size(), 8u);
  int matched = 0;
  for (double tx : {-0.1, 0.1})
    for (double ty : {-0.2, 0.2})
      for (double tz : {0.0, 0.3}) {
        const Eigen::Vector3d want(-ty, 0.5 + tx, 1 + tz);
        for (const auto& q : c["box_corners"])
          if ((Eigen::Vector3d(q[0], q[1], q[2]) - want).norm() < 1e-12) ++matched;
      }
  EXPECT_EQ(matched, 8);

  ScenePipelineResult none = run;
  none.scene.plane.found = false;
  EXPECT_TRUE(sceneCandidatesJson(none, o, "x.pcd")["plane"].is_null());
}

// The document is read back by its type: toJson → fromJson → toJson is the same document (also
// through text, where the float scores come back exactly), with and without a classifier's
// fields; what the writer cannot produce is refused naming the file and the field.
TEST(SceneCandidatesJson, DocumentReadsBackThroughItsType) {
  scene::TableTopOptions o;
  o.mean_shift.bandwidth = 0.07;
  const Json plain = sceneCandidatesJson(handMadeRun(), o, "cloud.pcd");
  const SceneDocument d = SceneDocument::fromJson(plain, "cloud_scene.json");
  EXPECT_EQ(d.toJson(), plain);
  EXPECT_EQ(d.candidates.size(), 2u);
  EXPECT_FALSE(d.candidates[0].label.has_value());
  ASSERT_TRUE(d.candidates[0].image_box.has_value());
  EXPECT_EQ((*d.candidates[0].image_box)[3], 6);
  EXPECT_DOUBLE_EQ(d.options.mean_shift.bandwidth, 0.07);
  EXPECT_DOUBLE_EQ(d.stage_ms.at("cluster"), 3.0);

  // A labelled document (the fields a classifier adds), built through the type.
  SceneDocument l = d;
  l.model = "m.mop";
  l.mode = "2d+3d";
  l.classify_ms = 12.5;
  l.classify_stage_ms = {{"camera", 0.5}, {"views", 1}, {"descriptors", 10}, {"classify", 1}};
  l.candidates[0].label = "cups";
  l.candidates[0].confidence = 0.3f;
  l.candidates[0].scores = {{"cups", 0.3f}, {"plates", -0.7f}};
  l.candidates[0].probabilities = {{"cups", 0.8f}, {"plates", 0.2f}};
  l.candidates[1] = l.candidates[0];
  const Json lj = l.toJson();
  EXPECT_EQ(SceneDocument::fromJson(Json::parse(lj.dump()), "x").toJson().dump(), lj.dump());
  EXPECT_EQ(SceneDocument::fromJson(lj, "x").candidates[1].probabilities.at("cups"), 0.8f);

  auto refused = [](const Json& bad, const std::string& needle) {
    mop::test::expectRefusal([&] { SceneDocument::fromJson(bad, "bad_scene.json"); },
                             "bad_scene.json", needle);
  };
  Json bad = plain;
  bad.erase("format");
  refused(bad, "mop scene CLOUD --out DIR");
  bad = plain;
  bad["version"] = 2;
  refused(bad, "version");
  bad = plain;
  bad["candidates"][1]["box_corners"].erase(0);
  refused(bad, "candidates[1]");
  bad = plain;
  bad["candidates"][0]["confidence"] = 0.5;  // a confidence without a label
  refused(bad, "confidence");
  bad = lj;
  bad["candidates"][0]["probabilities"].erase("cups");  // the label has no probability
  refused(bad, "label");
  bad = lj;
  bad.erase("classify_ms");
  refused(bad, "classify_ms");
  bad = plain;
  bad["plane"] = Json::array({1, 2});
  refused(bad, "plane");
}
