// classify::labelSceneFile (the library side of `mop scene FILE --out DIR`): the document, the
// annotated image and JSON written, the notes, bad input before any output.

#include <gtest/gtest.h>

#include <filesystem>

#include "mop/classify/scene_labels.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "test_support.hpp"

using namespace mop;
using namespace mop::classify;
namespace fs = std::filesystem;

namespace {
// Each test: a scratch folder with the output directory inside (not created yet).
class SceneFile : public ::testing::Test {
 protected:
  void SetUp() override {
    MOP_REQUIRE_SHARED_DATA();
    o.out_dir = dir.path() + "/out";
  }
  TempDir dir;
  SceneFileOptions o;
};
}  // namespace

TEST_F(SceneFile, SegmentsDrawsAndWritesTheDocument) {
  const std::string cloud = test::sharedData("mosd/learn/learn20.pcd");
  const SceneFileResult r = labelSceneFile(cloud, o);
  EXPECT_TRUE(r.labels.empty());  // no model
  EXPECT_TRUE(r.notes.empty());
  ASSERT_GE(r.run.scene.candidates.size(), 1u);
  EXPECT_EQ(r.document.at("candidates").size(), r.run.scene.candidates.size());
  EXPECT_EQ(r.document.at("file"), cloud);
  EXPECT_NEAR(r.segmentation_ms, r.document.at("ms").get<double>(), 1e-9);
  // The camera of the PCD cloud was fitted for the drawing.
  EXPECT_TRUE(r.input.camera.has_value());
  const std::string png = o.out_dir + "/learn20_scene.png",
                    json = o.out_dir + "/learn20_scene.json";
  EXPECT_EQ(r.document.at("image"), png);
  EXPECT_GT(fs::file_size(png), 1000u);
  EXPECT_EQ(readJsonFile(json), r.document);
}

TEST_F(SceneFile, UnorganizedCloudsGetANoteAndBadInputNoOutput) {
  const std::string cloud = test::sharedData("pcl-scenes/milk_color.pcd");
  const SceneFileResult r = labelSceneFile(cloud, o);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.back().find("unorganized"), std::string::npos) << r.notes.back();
  EXPECT_FALSE(r.document.contains("image"));
  EXPECT_FALSE(fs::exists(o.out_dir));
  // Bad options, a missing model, a missing cloud: errors before any output.
  SceneFileOptions bad = o;
  bad.segmentation.mean_shift.bandwidth = -1;
  EXPECT_THROW(labelSceneFile(cloud, bad), InvalidArgument);
  bad = o;
  bad.model = dir.path() + "/missing.mopm";
  try {
    labelSceneFile(cloud, bad);
    ADD_FAILURE() << "a missing model was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.mopm"), std::string::npos) << e.what();
  }
  EXPECT_THROW(labelSceneFile(dir.path() + "/none.pcd", o), IoError);
  EXPECT_FALSE(fs::exists(o.out_dir));
}
