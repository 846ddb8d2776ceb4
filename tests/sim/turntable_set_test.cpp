// sim::turntableSet, capInstancesPerCategory, writeTurntableContactSheet: what
// `mop synth turntable` renders and draws.

#include "mop/sim/turntable_set.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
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
