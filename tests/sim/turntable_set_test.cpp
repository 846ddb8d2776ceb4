// sim::turntableSet, capInstancesPerCategory, writeTurntableContactSheet: what
// `mop synth turntable` renders and draws.

#include "mop/sim/turntable_set.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/sim/model.hpp"
#include "mop/sim/object_set.hpp"
#include "mop/sim/turntable.hpp"
#include "test_support.hpp"

using namespace mop;
using namespace mop::sim;
namespace fs = std::filesystem;

namespace {
Json threeBoxes() {
  const std::string box = R"("parts": [{"box": {"size": [0.1, 0.08, 0.16]},
      "transform": {"translation": [0, 0, 0.08]}, "material": {"color": [0.9, 0.1, 0.1]}}])";
  return Json::parse(R"({"format": "mop-object-set", "version": 1, "name": "boxes", "objects": [
    {"name": "a1", "category": "a", )" +
                     box + R"(},
    {"name": "a2", "category": "a", )" +
                     box + R"(},
    {"name": "b1", "category": "b", )" +
                     box + R"(}]})");
}

TurntableSetOptions setOptions(const std::string& preset, const std::string& file) {
  TurntableSetOptions o;
  o.preset = preset;
  o.set_file = file;
  return o;
}
}  // namespace

TEST(TurntableSet, CapsInstancesPerCategoryInDocumentOrder) {
  const Json capped = capInstancesPerCategory(threeBoxes(), 1);
  ASSERT_EQ(capped["objects"].size(), 2u);
  EXPECT_EQ(capped["objects"][0]["name"], "a1");
  EXPECT_EQ(capped["objects"][1]["name"], "b1");
  EXPECT_EQ(capInstancesPerCategory(threeBoxes(), 0), threeBoxes());  // 0 = all
  const Json broken = Json{{"objects", 3}};
  EXPECT_EQ(capInstancesPerCategory(broken, 1), broken);  // left to objectSetFromJson
}

TEST(TurntableSet, PresetOrFileCategoriesAndTheirCounts) {
  TurntableSetOptions o;
  o.preset = "mpi-ipa";
  o.instances = 1;
  o.categories = "cans,books";
  const TurntableSet s = turntableSet(o, 1);
  ASSERT_EQ(s.doc["objects"].size(), 2u);
  const Json counts = s.categoryCounts();
  EXPECT_EQ(counts["categories"], (Json{"books", "cans"}));  // document order, not the list's
  EXPECT_EQ(counts["instances_per_category"]["cans"], 1);

  TempDir dir("turntable_set");
  const std::string file = dir.path() + "/set.json";
  writeJsonFile(file, threeBoxes());
  TurntableSetOptions f;
  f.set_file = file;
  f.instances = 1;
  const TurntableSet fs_set = turntableSet(f, 1);
  EXPECT_EQ(fs_set.doc["objects"].size(), 2u);
  EXPECT_EQ(fs_set.base_dir, dir.path());

  for (const TurntableSetOptions& bad :
       {setOptions("", ""), setOptions("mpi-ipa", file), setOptions("nope", "")})
    EXPECT_THROW(turntableSet(bad, 1), InvalidArgument) << bad.preset << "|" << bad.set_file;
  o.categories = "cans,unicorns";
  try {
    turntableSet(o, 1);
    FAIL() << "an unknown category passed";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("'unicorns'"), std::string::npos) << e.what();
  }
  TurntableSetOptions missing;
  missing.set_file = dir.path() + "/missing.json";
  EXPECT_THROW(turntableSet(missing, 1), IoError);
}

TEST(TurntableSet, ContactSheetHasARowPerCategory) {
  TempDir dir("turntable_sheet");
  TurntableRigOptions rig;
  rig.scale = 0.1;
  rig.views = 1;
  ProgressOptions quiet;
  quiet.quiet = true;
  writeTurntableDataset(threeBoxes(), "", dir.path() + "/ds", rig, 1, quiet);
  const std::string png = dir.path() + "/sheet.png";
  writeTurntableContactSheet(dir.path() + "/ds", png, 2);
  const cv::Mat sheet = cv::imread(png);
  ASSERT_FALSE(sheet.empty());
  EXPECT_EQ(sheet.rows, 2 * 128);            // categories a and b
  EXPECT_EQ(sheet.cols, 150 + 2 * 2 * 128);  // label + (colour, depth) × 2 instances
  EXPECT_THROW(writeTurntableContactSheet(dir.path() + "/none", png, 1), Error);
}

// `--preset shapes-varied`: a box class that takes turns through closed boxes, open boxes,
// stacked pairs and lidded boxes, and a round class through closed cylinders, open cups or mugs,
// open bowls and stacked pairs; every object builds, sits on z = 0 and has the size its kind was
// drawn in. `--preset shapes` is the set of closed boxes and cylinders.
TEST(TurntableSet, ShapesPresetsRoundClassKinds) {
  TurntableSetOptions o;
  o.preset = "shapes-varied";
  o.instances = 8;
  const TurntableSet s = turntableSet(o, 3);
  EXPECT_EQ(s.doc["name"], "shapes-varied");
  EXPECT_EQ(turntableSet(o, 3).doc, s.doc);  // seeded
  const ObjectSet set = objectSetFromJson(s.doc, "shapes");
  ASSERT_EQ(set.objects.size(), 16u);
  int k = 0, kb = 0;
  for (std::size_t i = 0; i < set.objects.size(); ++i) {
    const ObjectEntry& e = set.objects[i];
    const Eigen::AlignedBox3d b = e.model->bounds();
    EXPECT_NEAR(b.min().z(), 0.0, 1e-6) << e.name;
    const Json& parts = s.doc["objects"][i]["parts"];
    for (const Json& p : parts)
      EXPECT_TRUE(p.contains(e.category == "box" ? "box" : "cylinder") || p.contains("revolve") ||
                  p.contains("tube"))
          << e.name;
    if (e.category == "box") {
      auto size = [&](std::size_t p, int axis) {
        return parts[p]["box"]["size"][axis].get<double>();
      };
      switch (kb++ % 4) {
        case 0:  // closed box
          EXPECT_EQ(parts.size(), 1u) << e.name;
          break;
        case 1:  // open box: a bottom and four walls, as high as the object
          ASSERT_EQ(parts.size(), 5u) << e.name;
          EXPECT_NEAR(size(1, 2), b.sizes().z(), 1e-6) << e.name;
          break;
        case 2:  // two boxes, the second on the first
          ASSERT_EQ(parts.size(), 2u) << e.name;
          EXPECT_NEAR(b.sizes().z(), size(0, 2) + size(1, 2), 1e-6) << e.name;
          break;
        case 3:  // a box with a wider lid
          ASSERT_EQ(parts.size(), 2u) << e.name;
          EXPECT_GT(size(1, 0), size(0, 0)) << e.name;
          EXPECT_GT(size(1, 1), size(0, 1)) << e.name;
          break;
      }
      continue;
    }
    ASSERT_EQ(e.category, "cylinder");
    const double radius = b.sizes().x() / 2, height = b.sizes().z();
    switch (k++ % 4) {
      case 0:  // closed cylinder
        ASSERT_EQ(parts.size(), 1u) << e.name;
        EXPECT_TRUE(parts[0].contains("cylinder")) << e.name;
        EXPECT_GE(radius, 0.025 - 1e-6);
        EXPECT_LE(radius, 0.12 + 1e-6);
        break;
      case 1:  // cup or mug: an open revolved body, a handle (tube) or not
        EXPECT_TRUE(parts[0].contains("revolve")) << e.name;
        EXPECT_LE(parts.size(), 2u);
        if (parts.size() == 2) {
          EXPECT_TRUE(parts[1].contains("tube")) << e.name;
        }
        EXPECT_GE(height, 0.06 - 1e-6);
        EXPECT_LE(height, 0.14 + 1e-6);
        break;
      case 2:  // bowl: wider than high
        ASSERT_EQ(parts.size(), 1u) << e.name;
        EXPECT_TRUE(parts[0].contains("revolve")) << e.name;
        EXPECT_GT(radius, height) << e.name;
        break;
      case 3:  // two cylinders, the second on the first
        ASSERT_EQ(parts.size(), 2u) << e.name;
        EXPECT_TRUE(parts[0].contains("cylinder") && parts[1].contains("cylinder")) << e.name;
        EXPECT_NEAR(height,
                    parts[0]["cylinder"]["height"].get<double>() +
                        parts[1]["cylinder"]["height"].get<double>(),
                    1e-6)
            << e.name;
        break;
    }
  }
  EXPECT_EQ(k, 8);
  EXPECT_EQ(kb, 8);

  o.preset = "shapes";
  const TurntableSet solid = turntableSet(o, 3);
  EXPECT_EQ(solid.doc["name"], "shapes");
  for (const Json& obj : solid.doc["objects"]) {
    if (obj["category"] != "cylinder") continue;
    ASSERT_EQ(obj["parts"].size(), 1u);
    const Json& c = obj["parts"][0]["cylinder"];
    EXPECT_GE(c["radius"].get<double>(), 0.025);
    EXPECT_LE(c["height"].get<double>(), 0.25);
  }
  o.preset = "spheres";
  try {
    turntableSet(o, 3);
    ADD_FAILURE() << "unknown preset accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("shapes-varied"), std::string::npos) << e.what();
  }
}
