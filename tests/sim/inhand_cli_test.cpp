// mop synth inhand: dataset output, determinism, bad input (exit codes, nothing half-written).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mop/core/files.hpp"
#include "mop/io/dataset.hpp"
#include "mop/sim/icub_kinematics.hpp"
#include "mop/sim/inhand_presets.hpp"
#include "test_support.hpp"

using namespace mop;
namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}
}  // namespace

TEST(InHandCli, HelpAndBadUsage) {
  const auto help = test::runMop("synth inhand --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--viewpoints"), std::string::npos);
  TempDir dir;
  const std::string out = dir.path() + "/out";
  const auto unknown = test::runMop("synth inhand --set boxes25 --out " + out);
  EXPECT_EQ(unknown.exit_code, 2) << unknown.err;
  EXPECT_NE(unknown.err.find("boxes24"), std::string::npos) << unknown.err;
  EXPECT_FALSE(fs::exists(out));
  const auto no_out = test::runMop("synth inhand --set boxes24");
  EXPECT_EQ(no_out.exit_code, 2);
}

TEST(InHandCli, BadFilesNameTheProblemAndWriteNothing) {
  TempDir dir;
  const std::string out = dir.path() + "/out";
  // An object set with a typo.
  const std::string set = dir.path() + "/set.json";
  writeTextAtomic(set, R"({"format": "mop-object-set", "version": 1, "name": "x", "objects": [
      {"name": "b", "parts": [{"box": {"size": [0.05, 0.05, 0.05]}, "material": {"colour": [1, 0, 0]}}]}]})");
  auto r = test::runMop("synth inhand --set " + set + " --out " + out);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("set.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("colour"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // Joint angles outside the limits.
  const std::string joints = dir.path() + "/joints.json";
  writeTextAtomic(joints, R"({"joints_deg": [[0, 0, 0, -30, 28, -3, 150, -65, -2, 0]]})");
  r = test::runMop("synth inhand --set boxes24 --joints " + joints + " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("elbow"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // Truncated joints file.
  writeTextAtomic(joints, R"({"joints_deg": [[0, 0, 0, -30)");
  r = test::runMop("synth inhand --set boxes24 --joints " + joints + " --out " + out);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("joints.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(InHandCli, WritesDatasetDeterministically) {
  TempDir dir;
  const std::string a = dir.path() + "/a", b = dir.path() + "/b";
  const std::string args =
      "-q synth inhand --set brown-cups --objects normcup,rimcup --viewpoints 2 --seed 5 "
      "--table-samples 4000 --encoder-noise 0.3 --json --out ";
  const auto ra = test::runMop(args + a), rb = test::runMop(args + b);
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  const Json summary = Json::parse(ra.out);
  EXPECT_EQ(summary["views_written"], 4);
  EXPECT_LT(summary["viewpoint_error_max_deg"].get<double>(), 3.0);
  // Same seed → bit-identical files.
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    ++files;
    const fs::path rel = fs::relative(e.path(), a);
    EXPECT_EQ(slurp(e.path()), slurp(fs::path(b) / rel)) << rel;
  }
  EXPECT_GT(files, 4u * 4u);
  // The dataset reads back through mop::io with joint state and viewpoint per view.
  const io::DatasetReader reader(a);
  EXPECT_EQ(reader.info().rig, "inhand");
  ASSERT_EQ(reader.info().categories.size(), 2u);
  const auto views = reader.views();
  ASSERT_EQ(views.size(), 4u);
  const io::ViewRecord v = reader.readView(views[0]);
  EXPECT_EQ(v.joint_positions.size(), 10u);
  EXPECT_EQ(v.color.at("left").cols, 320);
  EXPECT_EQ(v.color.at("right").rows, 240);
  EXPECT_GT(cv::countNonZero(v.mask.at("left")), 100);
  const double theta = v.extra["viewpoint"]["theta_deg"], phi = v.extra["viewpoint"]["phi_deg"];
  EXPECT_GE(theta, 0.0);
  EXPECT_LE(theta, 95.0);
  EXPECT_GE(phi, 155.0);
  EXPECT_LE(phi, 275.0);
  // Running again resumes: nothing new to write.
  const auto again = test::runMop(args + a);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(Json::parse(again.out)["views_skipped"], 4);
}

TEST(InHandCli, RendersGivenJointConfigurations) {
  TempDir dir;
  const std::string joints = dir.path() + "/joints.json";
  writeTextAtomic(joints, R"({"joints_deg": [[0, 0, 0, -30, 28, -3, 83, -65, -2, 0],
                                               [5, 0, 10, -40, 35, 10, 70, -40, -20, 10]]})");
  const std::string out = dir.path() + "/out";
  const auto r = test::runMop("-q synth inhand --set office8 --objects duck --no-stereo --joints " +
                              joints + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::DatasetReader reader(out);
  const auto views = reader.views();
  ASSERT_EQ(views.size(), 2u);
  const io::ViewRecord v = reader.readView(views[1]);
  EXPECT_EQ(v.color.count("right"), 0u);
  ASSERT_EQ(v.joint_positions.size(), 10u);
  EXPECT_NEAR(v.joint_positions[6], 70 * 3.14159265358979323846 / 180, 1e-9);  // no encoder noise
}

TEST(InHandCli, ObjectsOfOneCategoryBecomeInstancesOfIt) {
  // A set with two objects of one category (two cups of one kind): one category, two instances.
  TempDir dir;
  Json spec = sim::inHandPresetJson("brown-cups");
  Json objects = Json::array();
  for (int i = 0; i < 2; ++i) {
    Json o = spec["objects"][static_cast<std::size_t>(i)];
    o["category"] = "cup";
    objects.push_back(o);
  }
  spec["objects"] = objects;
  spec["name"] = "two-cups";
  const std::string set = dir.path() + "/two.json";
  writeJsonFile(set, spec);
  const std::string out = dir.path() + "/out";
  const auto r = test::runMop("-q synth inhand --set " + set +
                              " --viewpoints 1 --table-samples 3000 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::DatasetReader reader(out);
  ASSERT_EQ(reader.info().categories.size(), 1u);
  EXPECT_EQ(reader.info().categories[0].name, "cup");
  EXPECT_EQ(reader.info().categories[0].instances.size(), 2u);
  EXPECT_EQ(reader.views().size(), 2u);
}
