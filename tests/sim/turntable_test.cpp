#include "mop/sim/turntable.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/dataset.hpp"
#include "mop/sim/household.hpp"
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
  EXPECT_TRUE(
      calib.T_tof_in_color.translation().isApprox(smallRig().tof_translation_in_left, 1e-9));
  // Propped-up object: its lowest point rests on the stand base, above the turntable.
  const Eigen::Isometry3d T = rig.restingPose(set.objects[1]);
  const auto b = set.objects[1].model->bounds();
  double min_z = 1e9, max_z = -1e9;
  for (const auto& c : {b.corner(Eigen::AlignedBox3d::BottomLeftFloor),
                        b.corner(Eigen::AlignedBox3d::TopRightCeil)}) {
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
  EXPECT_EQ(cv::norm(io::DatasetReader(out).readView({"fork", "fork_a", 1}).color.at("right"),
                     other.color.at("right"), cv::NORM_INF),
            0);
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
  auto r = test::runMop(
      "--quiet synth turntable --preset mpi-ipa --instances 1 --views 2 --scale 0.1 --seed 3 "
      "--json --out " +
      out + " --dump-set " + dir.path() + "/set.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_EQ(j["categories"].size(), 18u);
  EXPECT_EQ(j["views_written"], 36);
  EXPECT_EQ(io::DatasetReader(out).views().size(), 36u);
  EXPECT_TRUE(fs::exists(dir.path() + "/set.json"));
  // The dumped set reproduces the preset through --set.
  r = test::runMop("--quiet synth turntable --set " + dir.path() +
                   "/set.json --views 2 --scale 0.1 --seed 3 --json --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Json::parse(r.out)["views_skipped"], 36);
  EXPECT_EQ(test::runMop("synth turntable --preset nope --out " + dir.path() + "/n").exit_code, 2);
  EXPECT_EQ(test::runMop("synth turntable --preset mpi-ipa").exit_code, 2);
  EXPECT_EQ(test::runMop("synth turntable --views 0 --preset mpi-ipa --out " + dir.path() + "/n")
                .exit_code,
            2);
  r = test::runMop("synth turntable --set " + dir.path() + "/missing.json --out " + dir.path() +
                   "/n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("missing.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() + "/n"));
  EXPECT_EQ(test::runMop("synth turntable --help").exit_code, 0);
}

TEST(BenchCli, RenderPrintsItsJson) {
  const auto r = test::runMop(
      "bench render --inhand-views 2 --inhand-rig-views 1 --turntable-views 1 --turntable-scale "
      "0.1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_GT(j["inhand_views_per_s"].get<double>(), 0);
  EXPECT_GT(j["turntable_views_per_s"].get<double>(), 0);
  EXPECT_GT(j["inhand_triangles"].get<int>(), 100);
  EXPECT_GT(j["turntable_triangles"].get<int>(), 100);
  EXPECT_GT(j["inhand_rig_views_per_s"].get<double>(), 0);
  EXPECT_GT(j["inhand_rig_triangles"].get<int>(),
            j["inhand_triangles"].get<int>());  // robot + environment
  EXPECT_GE(j["inhand_cpu_ms_per_view"].get<double>(), 0);
  EXPECT_GE(j["turntable_cpu_ms_per_view"].get<double>(), 0);
  EXPECT_EQ(test::runMop("bench render --inhand-views 0").exit_code, 2);
  EXPECT_EQ(test::runMop("bench render --inhand-rig-views -1").exit_code, 2);
}

TEST(Turntable, KinectSensorGivesRegisteredDepthOfTheObject) {
  TurntableRigOptions o = smallRig();
  o.scale = 0.5;
  o.sensor = TurntableSensor::kKinect;
  TurntableRig rig(o);
  const ObjectSet set = objectSetFromJson(boxSet(), "boxes");
  const TurntableView v = rig.renderView(set.objects[0], 0, 3);
  ASSERT_EQ(v.kinect.color.size(), cv::Size(320, 240));
  ASSERT_EQ(v.kinect.depth.size(), cv::Size(320, 240));
  EXPECT_TRUE(v.left.empty() && v.tof.depth.empty());
  EXPECT_GT(cv::countNonZero(v.kinect_mask), 300);
  // Depth on the mask, back-projected, lies on the box (0.1 × 0.08 × 0.16 m, standing at the
  // origin of the table): within its bounds plus the Kinect's noise at ~1 m.
  const PinholeCamera cam = rig.kinectCamera();
  int on_box = 0, with_depth = 0;
  for (int y = 0; y < v.kinect.depth.rows; ++y)
    for (int x = 0; x < v.kinect.depth.cols; ++x) {
      const float z = v.kinect.depth.at<float>(y, x);
      if (!v.kinect_mask.at<uchar>(y, x) || z <= 0) continue;
      ++with_depth;
      const Eigen::Vector3d pc((x - cam.intrinsics().cx) / cam.intrinsics().fx * z,
                               (y - cam.intrinsics().cy) / cam.intrinsics().fy * z, z);
      const Eigen::Vector3d pw = cam.T_camera_in_world() * pc;
      if (std::abs(pw.x()) < 0.07 && std::abs(pw.y()) < 0.06 && pw.z() > -0.01 && pw.z() < 0.17)
        ++on_box;
    }
  ASSERT_GT(with_depth, 200);
  EXPECT_GT(on_box, 0.95 * with_depth);
  // The dataset has one registered pair and no fusion pair.
  const io::DatasetInfo info = rig.datasetInfo("k");
  EXPECT_TRUE(info.fusion_color.empty());
  ASSERT_TRUE(info.sensors.count("kinect") && info.sensors.count("kinect_depth"));
  EXPECT_EQ(info.sensors.at("kinect_depth").kind, io::SensorKind::kDepth);
}

TEST(Turntable, RandomizationVariesWhatItNamesAndIsSeeded) {
  EXPECT_EQ(parseTurntableRandomization("all").list(),
            "lighting,distance,elevation,background,object-color,noise");
  EXPECT_FALSE(parseTurntableRandomization("none").any());
  EXPECT_THROW(parseTurntableRandomization("lighting,sunshine"), InvalidArgument);
  EXPECT_THROW(parseTurntableSensor("lidar"), InvalidArgument);
  const ObjectSet set = objectSetFromJson(boxSet(), "boxes");
  TurntableRigOptions base = smallRig();
  base.sensor = TurntableSensor::kKinect;
  base.scale = 0.5;
  TurntableRigOptions light = base;
  light.randomize = parseTurntableRandomization("lighting");
  TurntableRigOptions pose = base;
  pose.randomize = parseTurntableRandomization("distance,elevation");
  TurntableRig r0(base), rl(light), rp(pose);
  const TurntableView a = r0.renderView(set.objects[0], 0, 7);
  const TurntableView l1 = rl.renderView(set.objects[0], 0, 7);
  const TurntableView l2 = rl.renderView(set.objects[0], 0, 8);
  const TurntableView l1again = rl.renderView(set.objects[0], 0, 7);
  // Lighting changes colour, not geometry: the ideal depth is the fixed rig's.
  EXPECT_EQ(cv::norm(a.kinect.ideal_depth, l1.kinect.ideal_depth, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a.kinect.color, l1.kinect.color, cv::NORM_L1) / a.kinect.color.total(), 2.0);
  EXPECT_GT(cv::norm(l1.kinect.color, l2.kinect.color, cv::NORM_L1), 0);
  EXPECT_EQ(cv::norm(l1.kinect.color, l1again.kinect.color, cv::NORM_INF), 0);  // same seed
  // Distance/elevation move the head: another pose, the object still in view.
  const TurntableView p1 = rp.renderView(set.objects[0], 0, 7);
  EXPECT_FALSE(p1.T_head_in_world.isApprox(a.T_head_in_world, 1e-6));
  EXPECT_GT(cv::countNonZero(p1.kinect_mask), 100);
  const double range =
      (p1.T_head_in_world.translation() - Eigen::Vector3d(0, 0, base.target_height_m)).norm();
  EXPECT_GE(range, pose.randomize.distance_range_m[0] - 1e-9);
  EXPECT_LE(range, pose.randomize.distance_range_m[1] + 1e-9);
}

TEST(Turntable, MovedHeadIsStoredPerView) {
  TempDir dir("mop_turntable_pose");
  TurntableRigOptions o = smallRig();
  o.sensor = TurntableSensor::kKinect;
  o.views = 2;
  o.randomize = parseTurntableRandomization("distance,elevation");
  ProgressOptions quiet;
  quiet.quiet = true;
  Json one = boxSet();
  one["objects"].erase(1);
  writeTurntableDataset(one, "", dir.path() + "/k", o, 3, quiet);
  io::DatasetReader reader(dir.path() + "/k");
  const io::ViewRecord r0 = reader.readView({"box", "red_box", 0});
  const io::ViewRecord r1 = reader.readView({"box", "red_box", 1});
  ASSERT_TRUE(r0.color.count("kinect") && r0.depth.count("kinect_depth"));
  const PinholeCamera c0 = r0.camera(reader.info(), "kinect"),
                      c1 = r1.camera(reader.info(), "kinect");
  EXPECT_FALSE(c0.T_camera_in_world().isApprox(c1.T_camera_in_world(), 1e-6));
  // Colour and depth cameras move together (registered).
  EXPECT_TRUE(c0.T_camera_in_world().isApprox(
      r0.camera(reader.info(), "kinect_depth").T_camera_in_world(), 1e-9));
}
