// sim::writeInHandDataset and its pieces (the library side of `mop synth inhand`): area-uniform
// viewpoints on a band, the dataset written and resumed, bad options before any output.

#include "mop/sim/inhand_dataset.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/dataset.hpp"
#include "mop/sim/icub_kinematics.hpp"
#include "mop/sim/inhand_presets.hpp"

using namespace mop;
using namespace mop::sim;
namespace fs = std::filesystem;

namespace {
constexpr double kDeg = kRadPerDeg;  // core's π / 180

ObjectSet preset(const std::string& name) {
  return objectSetFromJson(inHandPresetJson(name), "preset " + name);
}

ProgressOptions quiet() {
  ProgressOptions p;
  p.quiet = true;
  return p;
}

InHandDatasetOptions smallRun() {
  InHandDatasetOptions o;
  o.objects = {"normcup", "rimcup"};
  o.viewpoints = 2;
  o.seed = 5;
  o.table_samples = 4000;
  o.rig.render_second_eye = false;
  return o;
}
}  // namespace

TEST(InHandDataset, SampledViewpointsAreAreaUniformOnTheBand) {
  const ViewBand band{20, 80, 160, 270};
  Rng rng(7);
  const int n = 40000;
  double sum_cos = 0, sum_phi = 0;
  int below_50 = 0;
  for (int i = 0; i < n; ++i) {
    const Viewpoint v = sampleViewpoint(rng, band);
    ASSERT_GE(v.thetaDeg(), band.theta_min_deg - 1e-9);
    ASSERT_LE(v.thetaDeg(), band.theta_max_deg + 1e-9);
    ASSERT_GE(v.phiDeg(), band.phi_min_deg);
    ASSERT_LT(v.phiDeg(), band.phi_max_deg);
    sum_cos += std::cos(v.thetaDeg() * kDeg);
    sum_phi += v.phiDeg();
    below_50 += v.thetaDeg() < 50;
  }
  // Area-uniform: cos θ is uniform on [cos 80°, cos 20°], so its mean is the midpoint and the
  // share of the band below 50° is its share of the area.
  const double c0 = std::cos(80 * kDeg), c1 = std::cos(20 * kDeg);
  const double sd_mean_cos = (c1 - c0) / std::sqrt(12.0 * n);
  EXPECT_NEAR(sum_cos / n, (c0 + c1) / 2, 4 * sd_mean_cos);
  EXPECT_NEAR(sum_phi / n, 215.0, 4 * 110.0 / std::sqrt(12.0 * n));
  const double area_below_50 = (c1 - std::cos(50 * kDeg)) / (c1 - c0);
  EXPECT_NEAR(static_cast<double>(below_50) / n, area_below_50,
              4 * std::sqrt(area_below_50 * (1 - area_below_50) / n));
  // A bad band names its field.
  EXPECT_THROW((ViewBand{60, 30, 160, 270}.validate()), InvalidArgument);
  EXPECT_THROW((ViewBand{0, 90, 200, 400}.validate()), InvalidArgument);
}

TEST(InHandDataset, WritesEveryObjectAtTheSameViewpointsAndResumes) {
  TempDir dir;
  const std::string out = dir.path() + "/ds";
  const ObjectSet set = preset("brown-cups");
  const InHandDatasetSummary s = writeInHandDataset(set, set.spec, out, smallRun(), quiet());
  EXPECT_EQ(s.set, "brown-cups");
  EXPECT_EQ(s.objects, 2u);
  EXPECT_EQ(s.views_written, 4u);
  EXPECT_EQ(s.views_skipped, 0u);
  EXPECT_EQ(s.viewpoints_solved, 4u);
  EXPECT_GT(s.triangles, 0u);
  EXPECT_LE(s.viewpoint_error_mean_deg, s.viewpoint_error_max_deg);
  EXPECT_LT(s.viewpoint_error_max_deg, 3.0);
  const Json j = s.toJson();
  EXPECT_EQ(j.at("views_written"), 4);
  EXPECT_TRUE(j.contains("viewpoint_error_max_deg"));

  const io::DatasetReader reader(out);
  EXPECT_EQ(reader.info().rig, "inhand");
  EXPECT_EQ(reader.info().sensors.count("right"), 0u);  // one eye
  const auto views = reader.views();
  ASSERT_EQ(views.size(), 4u);
  // Every object is shown at the same target viewpoints, reached within the reported error.
  std::map<int, std::vector<Json>> targets;
  for (const auto& key : views) {
    const io::ViewRecord v = reader.readView(key);
    EXPECT_EQ(v.joint_positions.size(), icubTorsoRightArm().size());
    const Json& t = v.extra.at("target_viewpoint");
    EXPECT_LE(t.at("error_deg").get<double>(), s.viewpoint_error_max_deg + 1e-12);
    const double theta = t.at("theta_deg"), phi = t.at("phi_deg");
    EXPECT_GE(theta, 0.0);
    EXPECT_LE(theta, 90.0);
    EXPECT_GE(phi, 160.0);
    EXPECT_LE(phi, 270.0);
    targets[key.index].push_back(t);
  }
  for (const auto& [index, ts] : targets) {
    ASSERT_EQ(ts.size(), 2u);
    EXPECT_EQ(ts[0].at("theta_deg"), ts[1].at("theta_deg"));
    EXPECT_EQ(ts[0].at("phi_deg"), ts[1].at("phi_deg"));
  }
  // A second run finds every view on disk.
  const InHandDatasetSummary again = writeInHandDataset(set, set.spec, out, smallRun(), quiet());
  EXPECT_EQ(again.views_written, 0u);
  EXPECT_EQ(again.views_skipped, 4u);

  // The contact sheet: one strip per category, and only .png / .jpg.
  const std::string sheet = dir.path() + "/sheet.png";
  writeInHandContactSheet(out, sheet);
  EXPECT_GT(fs::file_size(sheet), 1000u);
  EXPECT_THROW(writeInHandContactSheet(out, dir.path() + "/sheet.tiff"), IoError);
  EXPECT_FALSE(fs::exists(dir.path() + "/sheet.tiff"));
}

TEST(InHandDataset, BadOptionsFailBeforeAnyOutput) {
  TempDir dir;
  const std::string out = dir.path() + "/ds";
  const ObjectSet set = preset("brown-cups");
  InHandDatasetOptions o = smallRun();
  o.viewpoints = 0;
  EXPECT_THROW(writeInHandDataset(set, set.spec, out, o), InvalidArgument);
  o = smallRun();
  o.objects = {"normcup", "no-such-cup"};
  EXPECT_THROW(writeInHandDataset(set, set.spec, out, o), InvalidArgument);
  o = smallRun();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(icubTorsoRightArm().size()));
  q[0] = 3.0;  // 172°: beyond the torso's limits
  o.joints = {q};
  EXPECT_THROW(writeInHandDataset(set, set.spec, out, o), InvalidArgument);
  o.joints = {Eigen::VectorXd::Zero(3)};
  EXPECT_THROW(writeInHandDataset(set, set.spec, out, o), InvalidArgument);
  EXPECT_FALSE(fs::exists(out));
}

TEST(InHandDataset, JointFilesAreReadInDegreesAndCheckedRowByRow) {
  TempDir dir;
  const std::string good = dir.path() + "/good.json", bare = dir.path() + "/bare.json",
                    short_row = dir.path() + "/short.json", text = dir.path() + "/text.json";
  writeTextAtomic(good, R"({"joints_deg": [[0, 90, -45], [10, 20, 30]]})");
  writeTextAtomic(bare, R"([[0, 90, -45]])");
  writeTextAtomic(short_row, R"({"joints_deg": [[0, 90, -45], [10, 20]]})");
  writeTextAtomic(text, R"({"joints_deg": [[0, "a", 1]]})");
  const auto qs = readJointConfigurations(good, 3);
  ASSERT_EQ(qs.size(), 2u);
  EXPECT_NEAR(qs[0][1], kPi / 2, 1e-12);
  EXPECT_NEAR(qs[0][2], -kPi / 4, 1e-12);
  EXPECT_NEAR(qs[1][2], kPi / 6, 1e-12);
  EXPECT_EQ(readJointConfigurations(bare, 3).size(), 1u);
  for (const auto& bad : {short_row, text}) {
    try {
      readJointConfigurations(bad, 3);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(graspInstanceName(Eigen::Vector3d(0, -15.4, 30)), "grasp_x0_y-15_z30");
}

// `mop synth inhand` as a call (runInHand): what it needs, the reachability alone, a dump alone.
TEST(InHandRun, RefusesWithoutSetOrOutputAndDumpsWithoutRendering) {
  TempDir dir;
  InHandRun run;
  run.out = dir.path() + "/out";
  EXPECT_THROW(runInHand(run), InvalidArgument);  // no set
  run.set = "boxes24";
  run.out.clear();
  EXPECT_THROW(runInHand(run), InvalidArgument);  // nowhere to write
  run.set = "boxes25";
  run.dump_set = dir.path() + "/set.json";
  try {
    runInHand(run);
    ADD_FAILURE() << "unknown set accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("boxes24"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(run.dump_set));

  run.set = "boxes24";
  const InHandRunResult dumped = runInHand(run);
  EXPECT_FALSE(dumped.reachability.has_value());
  EXPECT_EQ(dumped.summary["objects"], 24);
  EXPECT_EQ(loadInHandSet(run.dump_set).objects.size(), 24u);

  InHandRun reach;
  reach.reachability = 200;
  const InHandRunResult r = runInHand(reach);  // no set needed for the reachability alone
  ASSERT_TRUE(r.reachability.has_value());
  EXPECT_TRUE(r.summary.is_null());
  EXPECT_EQ(r.reachability->toJson(),
            measureReachability(InHandGeometry(InHandGeometryOptions{}), 200, reach.options.seed)
                .toJson());
}
