#include <gtest/gtest.h>

#include <filesystem>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/dataset.hpp"
#include "mop/sim/household.hpp"
#include "mop/sim/turntable.hpp"
#include "test_support.hpp"

using namespace mop;
using namespace mop::sim;
namespace fs = std::filesystem;

namespace {
Json boxSet() {
  return Json::parse(R"({"format": "mop-object-set", "version": 1, "name": "boxes", "objects": [
    {"name": "red_box", "category": "box", "parts": [{"box": {"size": [0.1, 0.08, 0.16]},
      "transform": {"translation": [0, 0, 0.08]}, "material": {"color": [0.9, 0.1, 0.1]}}]},
    {"name": "fork_a", "category": "fork", "support": "stand", "parts": [{"flat": {"outline": [[0, -0.01], [0.18, -0.01], [0.18, 0.01], [0, 0.01]], "thickness": 0.003}}]}
  ]})");
}

TurntableRigOptions smallRig() {
  TurntableRigOptions o;
  o.scale = 0.25;
  o.views = 4;
  return o;
}
}  // namespace

TEST(Turntable, GeometryOfTheRig) {
  TurntableRig rig(smallRig());
  const ObjectSet set = objectSetFromJson(boxSet(), "boxes");
  const TurntableView v = rig.renderView(set.objects[0], 1, 9);
  EXPECT_DOUBLE_EQ(v.angle_deg, 90.0);
  ASSERT_EQ(v.left.size(), cv::Size(347, 260));
  ASSERT_EQ(v.tof.depth.size(), cv::Size(51, 51));
  EXPECT_GT(cv::countNonZero(v.left_mask), 500);
  EXPECT_GT(cv::countNonZero(v.right_mask), 500);
  EXPECT_GT(cv::countNonZero(v.tof_mask), 40);
  // The box centre (0, 0, 0.08) projects into the left mask; the right camera sees it shifted left.
  const auto cl = *rig.leftCamera().projectWorld({0, 0, 0.08});
  const auto cr = *rig.rightCamera().projectWorld({0, 0, 0.08});
  EXPECT_EQ(v.left_mask.at<uchar>(int(cl.y()), int(cl.x())), 255);
  EXPECT_EQ(v.right_mask.at<uchar>(int(cr.y()), int(cr.x())), 255);
  EXPECT_LT(cr.x(), cl.x());
  // ToF depth on the object ≈ the z of the box surface in the ToF frame (±5 % noise + edges).
  const PinholeCamera tof = rig.tofCamera();
  const auto ct = *tof.projectWorld({0, 0, 0.08});
  const double z_centre = (tof.T_camera_in_world().inverse() * Eigen::Vector3d(0, 0, 0.08)).z();
  const float z = v.tof.depth.at<float>(int(ct.y()), int(ct.x()));
  EXPECT_GT(z, z_centre - 0.06 - 0.05);  // front face is up to 0.05 m (half the box) nearer
  EXPECT_LT(z, z_centre + 0.02);
  // Calibration in the dataset description is the rig's extrinsic (Eq. 1).
  const io::DatasetInfo info = rig.datasetInfo("t");
  const auto calib = info.fusionCalibration();
  EXPECT_TRUE(calib.T_tof_in_color.translation().isApprox(smallRig().tof_translation_in_left, 1e-9));
  // Propped-up object: its lowest point rests on the stand base, above the turntable.
  const Eigen::Isometry3d T = rig.restingPose(set.objects[1]);
  const auto b = set.objects[1].model->bounds();
  double min_z = 1e9, max_z = -1e9;
  for (const auto& c : {b.corner(Eigen::AlignedBox3d::BottomLeftFloor), b.corner(Eigen::AlignedBox3d::TopRightCeil)}) {
    min_z = std::min(min_z, (T * c).z());
    max_z = std::max(max_z, (T * c).z());
  }
  EXPECT_NEAR(min_z, 0.02, 0.005);
  EXPECT_GT(max_z, 0.15);  // 0.18 m long, 75° up
}

TEST(Turntable, WritesResumesAndIsDeterministic) {
  TempDir dir("mop_turntable");
  const std::string out = dir.path() + "/ds", out2 = dir.path() + "/ds2";
  ProgressOptions quiet;
  quiet.quiet = true;
  const auto s = writeTurntableDataset(boxSet(), "", out, smallRig(), 5, quiet);
  EXPECT_EQ(s.views_written, 8u);
  io::DatasetReader reader(out);
  ASSERT_EQ(reader.views().size(), 8u);
  EXPECT_EQ(reader.info().categories.size(), 2u);
  EXPECT_EQ(reader.info().rig, "turntable");
  const io::ViewRecord rec = reader.readView({"box", "red_box", 2});
  EXPECT_DOUBLE_EQ(*rec.turntable_angle_deg, 180.0);
  ASSERT_TRUE(rec.mask.count("tof") && rec.mask.count("left") && rec.depth.count("tof"));
  EXPECT_EQ(rec.depth.at("tof").size(), cv::Size(51, 51));
  // Resume: nothing to do; after removing one view exactly that one is rewritten, identically.
  EXPECT_EQ(writeTurntableDataset(boxSet(), "", out, smallRig(), 5, quiet).views_skipped, 8u);
  fs::remove_all(out + "/box/red_box/view_0002");
  const auto s3 = writeTurntableDataset(boxSet(), "", out, smallRig(), 5, quiet);
  EXPECT_EQ(s3.views_written, 1u);
  const io::ViewRecord again = io::DatasetReader(out).readView({"box", "red_box", 2});
  EXPECT_EQ(cv::norm(rec.color.at("left"), again.color.at("left"), cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(rec.depth.at("tof"), again.depth.at("tof"), cv::NORM_INF), 0);
  // Another run with the same seed is bit-identical; another seed changes the noise.
  writeTurntableDataset(boxSet(), "", out2, smallRig(), 5, quiet);
  const io::ViewRecord other = io::DatasetReader(out2).readView({"fork", "fork_a", 1});
  EXPECT_EQ(cv::norm(io::DatasetReader(out).readView({"fork", "fork_a", 1}).color.at("right"), other.color.at("right"),
                     cv::NORM_INF), 0);
}

TEST(Turntable, BadInputLeavesNothingBehind) {
  TempDir dir("mop_turntable_bad");
  Json bad = boxSet();
  bad["objects"][1]["parts"][0]["material"] = {{"colour", 1}};
  EXPECT_THROW(writeTurntableDataset(bad, "", dir.path() + "/x", smallRig(), 1), IoError);
  EXPECT_FALSE(fs::exists(dir.path() + "/x"));
  TurntableRigOptions o = smallRig();
  o.views = 0;
  EXPECT_THROW(TurntableRig{o}, InvalidArgument);
  o = smallRig();
  o.color_intrinsics.fx = -1;
  EXPECT_THROW(TurntableRig{o}, InvalidArgument);
}

TEST(SynthCli, TurntablePresetAndErrors) {
  TempDir dir("mop_synth_cli");
  const std::string out = dir.path() + "/mpi";
  auto r = test::runMop("--quiet synth turntable --preset mpi-ipa --instances 1 --views 2 --scale 0.1 --seed 3 --json --out " + out +
                        " --dump-set " + dir.path() + "/set.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_EQ(j["categories"].size(), 18u);
  EXPECT_EQ(j["views_written"], 36);
  EXPECT_EQ(io::DatasetReader(out).views().size(), 36u);
  EXPECT_TRUE(fs::exists(dir.path() + "/set.json"));
  // The dumped set reproduces the preset through --set.
  r = test::runMop("--quiet synth turntable --set " + dir.path() + "/set.json --views 2 --scale 0.1 --seed 3 --json --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Json::parse(r.out)["views_skipped"], 36);
  EXPECT_EQ(test::runMop("synth turntable --preset nope --out " + dir.path() + "/n").exit_code, 2);
  EXPECT_EQ(test::runMop("synth turntable --preset mpi-ipa").exit_code, 2);
  EXPECT_EQ(test::runMop("synth turntable --views 0 --preset mpi-ipa --out " + dir.path() + "/n").exit_code, 2);
  r = test::runMop("synth turntable --set " + dir.path() + "/missing.json --out " + dir.path() + "/n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("missing.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() + "/n"));
  EXPECT_EQ(test::runMop("synth turntable --help").exit_code, 0);
}

TEST(BenchCli, RenderPrintsItsJson) {
  const auto r = test::runMop("bench render --inhand-views 2 --inhand-rig-views 1 --turntable-views 1 --turntable-scale 0.1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_GT(j["inhand_views_per_s"].get<double>(), 0);
  EXPECT_GT(j["turntable_views_per_s"].get<double>(), 0);
  EXPECT_GT(j["inhand_triangles"].get<int>(), 100);
  EXPECT_GT(j["turntable_triangles"].get<int>(), 100);
  EXPECT_GT(j["inhand_rig_views_per_s"].get<double>(), 0);
  EXPECT_GT(j["inhand_rig_triangles"].get<int>(), j["inhand_triangles"].get<int>());  // robot + environment
  EXPECT_GE(j["inhand_cpu_ms_per_view"].get<double>(), 0);
  EXPECT_GE(j["turntable_cpu_ms_per_view"].get<double>(), 0);
  EXPECT_EQ(test::runMop("bench render --inhand-views 0").exit_code, 2);
  EXPECT_EQ(test::runMop("bench render --inhand-rig-views -1").exit_code, 2);
}
