// Viewpoint of the held object, Eq. (11)-(12), sec. 3.3.1, and the in-hand rig geometry.

#include "mop/sim/inhand_viewpoint.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"
#include "mop/sim/inhand_geometry.hpp"

using namespace mop;
using namespace mop::sim;

namespace {
constexpr double kDeg = kRadPerDeg;  // core's π / 180

Eigen::Matrix3d randomRotation(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized().toRotationMatrix();
}

double wrapDiff(double a, double b) {
  double d = std::fmod(a - b + 540.0, 360.0) - 180.0;
  return std::abs(d);
}
}  // namespace

TEST(InHandViewpoint, ConstructedFrames) {
  struct Case {
    Eigen::Vector3d G;
    double theta, phi;
  };
  const double s = std::sqrt(0.5);
  for (const Case& c : std::vector<Case>{{{0, 0, 1}, 0, 0},
                                         {{1, 0, 0}, 90, 0},
                                         {{0, 1, 0}, 90, 90},
                                         {{-1, 0, 0}, 90, 180},
                                         {{0, -1, 0}, 90, 270},
                                         {{s, 0, s}, 45, 0},
                                         {{-0.5, -0.5, s}, 45, 225},
                                         {{0, 0, -1}, 180, 0},
                                         {{0, -s, -s}, 135, 270}}) {
    const Viewpoint v = viewpointFromGaze(c.G);
    EXPECT_NEAR(v.thetaDeg(), c.theta, 1e-9) << c.G.transpose();
    EXPECT_NEAR(v.phiDeg(), c.phi, 1e-9) << c.G.transpose();
  }
  EXPECT_THROW(viewpointFromGaze(Eigen::Vector3d::Zero()), InvalidArgument);
}

TEST(InHandViewpoint, TiltedAxisGivesAzimuth) {
  // N'_x: unit, G·N'_x = cos φ with φ the azimuth of G about N_z (atan2), and N'_x ⟂ N_x × N_z
  // component is unchanged (the tilt axis lies in the N_x-N_y plane, perpendicular to G's
  // projection).
  Rng rng(3);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d G =
        Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
    const Eigen::Vector3d Nx2 = tiltedHandX(G);
    EXPECT_NEAR(Nx2.norm(), 1.0, 1e-12);
    const double az = std::atan2(G.y(), G.x());
    EXPECT_NEAR(G.dot(Nx2), std::cos(az), 1e-12);
    // Eq. (11): θ = acos(G · N_z) directly.
    const Viewpoint v = viewpointFromGaze(G);
    EXPECT_NEAR(v.thetaDeg(), std::acos(G.z()) / kDeg, 1e-9);
    double az_deg = az / kDeg;
    if (az_deg < 0) az_deg += 360;
    EXPECT_LT(wrapDiff(v.phiDeg(), az_deg), 1e-7);
    EXPECT_GE(v.phiDeg(), 0.0);
    EXPECT_LT(v.phiDeg(), 360.0);
    // Inverse mapping.
    EXPECT_LT((gazeFromViewpoint(v) - G).norm(), 1e-9);
  }
}

TEST(InHandViewpoint, PoseInvariance) {
  // The viewpoint depends only on the eye relative to N: moving both by a common rigid motion
  // changes nothing; rotating the hand about N_z by α lowers φ by α.
  Rng rng(5);
  for (int i = 0; i < 50; ++i) {
    Eigen::Isometry3d T_N = Eigen::Isometry3d::Identity();
    T_N.linear() = randomRotation(rng);
    T_N.translation() = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    const Eigen::Vector3d eye(rng.normal(), rng.normal(), rng.normal());
    const Viewpoint v = viewpointOf(T_N, eye);
    Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
    M.linear() = randomRotation(rng);
    M.translation() = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    const Viewpoint w = viewpointOf(M * T_N, M * eye);
    EXPECT_NEAR(v.thetaDeg(), w.thetaDeg(), 1e-8);
    EXPECT_LT(wrapDiff(v.phiDeg(), w.phiDeg()), 1e-7);
    const double alpha = 25.0;
    Eigen::Isometry3d T_rot = T_N;
    T_rot.linear() =
        T_N.linear() * Eigen::AngleAxisd(alpha * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Viewpoint r = viewpointOf(T_rot, eye);
    EXPECT_NEAR(r.thetaDeg(), v.thetaDeg(), 1e-8);
    EXPECT_LT(wrapDiff(r.phiDeg(), v.phiDeg() - alpha), 1e-7);
  }
  EXPECT_NEAR(viewpointAngleDeg(Viewpoint::fromDegrees(0, 0), Viewpoint::fromDegrees(90, 123)),
              90.0, 1e-9);
  EXPECT_NEAR(viewpointAngleDeg(Viewpoint::fromDegrees(90, 170), Viewpoint::fromDegrees(90, 200)),
              30.0, 1e-9);
}

TEST(InHandGeometry, HomePoseShowsThePalm) {
  const InHandGeometry geo;
  const InHandState s = geo.evaluate(geo.homePose());
  EXPECT_TRUE(s.visible) << "distance " << s.view_distance_m << " gaze offset " << s.gaze_offset_deg
                         << " clearance " << s.front_clearance_m;
  EXPECT_LT(s.viewpoint.thetaDeg(), 60.0);
  // The main camera looks at the object: its centre projects to the principal point.
  const auto px = s.main_camera.projectWorld(s.T_N_in_root.translation());
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->x(), geo.options().intrinsics.cx, 1e-6);
  EXPECT_NEAR(px->y(), geo.options().intrinsics.cy, 1e-6);
  // The viewpoint is Eq. (11)-(12) with the eye as seen from N.
  const Viewpoint v = viewpointOf(s.T_N_in_root, s.eye_in_root);
  EXPECT_NEAR(v.thetaDeg(), s.viewpoint.thetaDeg(), 1e-12);
  // Stereo partner: same orientation, shifted by the baseline along x; disparity = f B / Z.
  EXPECT_TRUE(s.second_camera.T_camera_in_world().linear().isApprox(
      s.main_camera.T_camera_in_world().linear(), 1e-12));
  const Eigen::Vector3d p = s.T_N_in_root.translation() + Eigen::Vector3d(0.01, -0.02, 0.015);
  const auto a = s.main_camera.projectWorld(p), b = s.second_camera.projectWorld(p);
  ASSERT_TRUE(a && b);
  const double z = (s.main_camera.T_camera_in_world().inverse() * p).z();
  EXPECT_NEAR(a->x() - b->x(), geo.options().intrinsics.fx * 0.068 / z, 1e-6);
  EXPECT_NEAR(a->y(), b->y(), 1e-9);
  // Camera image "up" follows the head: camera y (down) has a negative root-z component.
  EXPECT_LT(s.main_camera.T_camera_in_world().linear().col(1).z(), 0.0);
}

TEST(InHandGeometry, GraspRotationShiftsObjectAzimuth) {
  InHandGeometryOptions o;
  o.grasp_rotation_deg = Eigen::Vector3d(0, 0, 30);
  const InHandGeometry rotated(o), plain;
  const Eigen::VectorXd q = plain.homePose();
  const InHandState a = plain.evaluate(q), b = rotated.evaluate(q);
  // The robot's own viewpoint (hand frame) does not know about the grasp.
  EXPECT_NEAR(a.viewpoint.thetaDeg(), b.viewpoint.thetaDeg(), 1e-9);
  EXPECT_NEAR(a.viewpoint.phiDeg(), b.viewpoint.phiDeg(), 1e-9);
  // The object frame is rotated by +30° about N_z relative to the plain grasp.
  const Eigen::Matrix3d rel = a.T_object_in_root.linear().transpose() * b.T_object_in_root.linear();
  const Eigen::Matrix3d expect =
      plain.R_object_in_N().transpose() *
      Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      plain.R_object_in_N();
  EXPECT_TRUE(rel.isApprox(expect, 1e-9));
  InHandGeometryOptions bad;
  bad.grasp_rotation_deg = Eigen::Vector3d(0, 0, 400);
  EXPECT_THROW(InHandGeometry{bad}, InvalidArgument);
}

TEST(InHandGeometry, ViewpointTableReachesRequestedViewpoints) {
  const InHandGeometry geo;
  ViewpointTableOptions o;
  o.samples = 6000;
  o.seed = 2;
  const ViewpointJointTable table(geo, o);
  ASSERT_GT(table.size(), 100u);
  // Targets taken from visible sample viewpoints perturbed by a few degrees, so they are known
  // to be reachable; the solution must come within 3° (sec. 3.3.1) and stay within limits.
  Rng rng(9);
  int good = 0;
  const int n = 20;
  for (int i = 0; i < n; ++i) {
    const std::size_t k =
        static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(table.size()) - 1));
    Viewpoint t = table.sampleViewpoint(k);
    const double theta_deg = std::min(175.0, std::max(5.0, t.thetaDeg() + rng.uniform(-4, 4)));
    const double phi_deg = std::fmod(t.phiDeg() + rng.uniform(-4, 4) + 360.0, 360.0);
    t = Viewpoint::fromDegrees(theta_deg, phi_deg);
    const JointSolution sol = table.solve(t);
    EXPECT_TRUE(geo.arm().withinLimits(sol.q));
    EXPECT_NEAR(viewpointAngleDeg(geo.evaluate(sol.q).viewpoint, t), sol.error_deg, 1e-9);
    if (sol.error_deg < 3.0 && sol.visible) ++good;
  }
  EXPECT_GE(good, n - 2);
}

TEST(InHandGeometry, ReachabilityIsConsistentAndSeeded) {
  const InHandGeometry geo;
  const ReachabilityReport a = measureReachability(geo, 3000, 4),
                           b = measureReachability(geo, 3000, 4);
  std::size_t sum = 0;
  for (const auto& row : a.counts)
    for (std::size_t c : row) sum += c;
  EXPECT_EQ(sum, a.visible);
  EXPECT_GT(a.visible, 0u);
  EXPECT_EQ(a.toJson().dump(), b.toJson().dump());
  EXPECT_LE(a.theta_min_deg, a.theta_max_deg);
  EXPECT_GE(a.thesis_band_coverage, 0.0);
  EXPECT_LE(a.thesis_band_coverage, 1.0);
}
