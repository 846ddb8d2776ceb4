// Forward kinematics of the iCub torso + right arm and head chains (sec. 3.1, 3.3.1).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/geometry.hpp"
#include "mop/core/rng.hpp"
#include "mop/sim/icub_kinematics.hpp"
#include "test_support.hpp"

using namespace mop;
using namespace mop::sim;

namespace {
constexpr double kDeg = kRadPerDeg;  // core's π / 180

Eigen::VectorXd deg(std::initializer_list<double> v) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) q[i++] = x * kDeg;
  return q;
}
}  // namespace

TEST(IcubKinematics, DhLinkMatchesComposedPrimitives) {
  // H = Rz(q + offset) Tz(d) Tx(a) Rx(alpha), composed from Eigen primitives.
  DhLink l;
  l.a = 0.0625;
  l.d = 0.016;
  l.alpha = 0.7;
  l.offset = -1.2;
  for (double q : {0.0, 0.3, -2.0}) {
    const Eigen::Isometry3d expect =
        Eigen::Isometry3d(Eigen::AngleAxisd(q + l.offset, Eigen::Vector3d::UnitZ())) *
        Eigen::Translation3d(0, 0, l.d) * Eigen::Translation3d(l.a, 0, 0) *
        Eigen::AngleAxisd(l.alpha, Eigen::Vector3d::UnitX());
    EXPECT_TRUE(l.transform(q).isApprox(expect, 1e-12)) << "q=" << q;
  }
}

TEST(IcubKinematics, ForwardKinematicsMatchesIndependentComputation) {
  // Expected link origins [m] from an independent implementation (plain-Python matrix products
  // of the DH table in spec/icub_right_arm_dh.json), for three joint vectors [deg].
  const DhChain arm = icubTorsoRightArm();
  ASSERT_EQ(arm.size(), 10u);
  struct Case {
    Eigen::VectorXd q;
    std::vector<Eigen::Vector3d> origins;  // link frames 3 (neck base side), 6 (elbow), 10 (palm)
    Eigen::Matrix3d R_palm;
  };
  std::vector<Case> cases;
  {
    Case c;
    c.q = deg({0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
    c.origins = {{0.017069, 0.006047, 0.175300},
                 {-0.025817, 0.110116, 0.023020},
                 {-0.010817, 0.094116, -0.176780}};
    c.R_palm << 0, 1, 0, 0, 0, -1, -1, 0, 0;
    cases.push_back(c);
  }
  {
    Case c;
    c.q = deg({0, 0, 0, -40, 30, 20, 80, 0, -30, 0});
    c.origins = {{0.017069, 0.006047, 0.175300},
                 {-0.123574, 0.157557, 0.083380},
                 {-0.300464, 0.136124, 0.175841}};
    c.R_palm << -0.724669, -0.527670, -0.443191, 0.263607, 0.381954, -0.885789, 0.636683, -0.758733,
        -0.137693;
    cases.push_back(c);
  }
  {
    Case c;
    c.q = deg({10, -5, 20, -30, 40, 10, 50, 20, -10, 10});
    c.origins = {{-0.012871, 0.010461, 0.175361},
                 {-0.045375, 0.213577, 0.056968},
                 {-0.198599, 0.329974, -0.006110}};
    c.R_palm << -0.666734, 0.660690, -0.344897, 0.726390, 0.472485, -0.499114, -0.166802, -0.583306,
        -0.794941;
    cases.push_back(c);
  }
  for (const Case& c : cases) {
    const auto P = arm.linkPosesUnchecked(c.q);  // case 1 has the elbow at 0 < its 5.5° limit
    ASSERT_EQ(P.size(), 11u);
    EXPECT_LT((P[3].translation() - c.origins[0]).norm(), 2e-6);
    EXPECT_LT((P[6].translation() - c.origins[1]).norm(), 2e-6);
    EXPECT_LT((P[10].translation() - c.origins[2]).norm(), 2e-6);
    EXPECT_LT((P[10].linear() - c.R_palm).cwiseAbs().maxCoeff(), 2e-6);
    if (arm.withinLimits(c.q)) {
      EXPECT_TRUE(arm.endPose(c.q).isApprox(P[10], 1e-12));
    }
  }
}

TEST(IcubKinematics, ZeroPoseGeometry) {
  // Arm hanging down at q = 0: shoulder on the robot's right (+y), elbow below it by the upper
  // arm, palm below the wrist, fingers (palm x) pointing down, palm facing the body (-y).
  const auto P = icubTorsoRightArm().linkPosesUnchecked(Eigen::VectorXd::Zero(10));
  const Eigen::Vector3d shoulder = P[4].translation(), elbow = P[6].translation(),
                        wrist = P[8].translation(), palm = P[10].translation();
  EXPECT_GT(shoulder.y(), 0.1);
  EXPECT_NEAR((shoulder - elbow).norm(), std::hypot(0.015, 0.15228), 1e-9);
  EXPECT_LT(elbow.z(), shoulder.z() - 0.15);
  EXPECT_LT(wrist.z(), elbow.z() - 0.13);
  EXPECT_LT(palm.z(), wrist.z());
  EXPECT_TRUE(P[10].linear().col(0).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  EXPECT_TRUE(P[10].linear().col(2).isApprox(Eigen::Vector3d(0, -1, 0), 1e-12));
}

TEST(IcubKinematics, LinkLengthsAreInvariant) {
  // Distances between consecutive frame origins are sqrt(a^2 + d^2) whatever the joints.
  const DhChain arm = icubTorsoRightArm();
  Rng rng(7);
  for (int t = 0; t < 50; ++t) {
    const auto P = arm.linkPoses(arm.sampleUniform(rng));
    for (std::size_t i = 0; i < arm.size(); ++i) {
      const DhLink& l = arm.links()[i];
      EXPECT_NEAR((P[i + 1].translation() - P[i].translation()).norm(), std::hypot(l.a, l.d), 1e-12)
          << l.name;
      EXPECT_NEAR(P[i + 1].linear().determinant(), 1.0, 1e-12);
    }
  }
}

TEST(IcubKinematics, JointRotatesDistalLinksAboutItsAxis) {
  // Changing joint i by δ rotates every frame after it about axis z_i of frame i (its DH axis).
  const DhChain arm = icubTorsoRightArm();
  Rng rng(11);
  for (std::size_t j = 0; j < arm.size(); ++j) {
    Eigen::VectorXd q = arm.midRange();
    const double delta = 0.2 * (arm.links()[j].max_rad - arm.links()[j].min_rad);
    Eigen::VectorXd q2 = q;
    q2[static_cast<Eigen::Index>(j)] += delta * 0.5;
    const auto A = arm.linkPoses(q), B = arm.linkPoses(q2);
    const Eigen::Isometry3d& Fj = A[j];  // frame j holds joint j's axis (its z)
    const Eigen::Isometry3d R = Eigen::Translation3d(Fj.translation()) *
                                Eigen::AngleAxisd(delta * 0.5, Fj.linear().col(2)) *
                                Eigen::Translation3d(-Fj.translation());
    for (std::size_t i = 0; i <= j; ++i) EXPECT_TRUE(B[i].isApprox(A[i], 1e-12));
    for (std::size_t i = j + 1; i <= arm.size(); ++i)
      EXPECT_TRUE(B[i].isApprox(R * A[i], 1e-9)) << arm.links()[j].name << " frame " << i;
  }
}

TEST(IcubKinematics, TorsoPitchLeansForward) {
  // The torso pitch axis is -y of the root frame, so positive pitch moves the shoulders forward
  // (-x) about the root origin.
  const DhChain arm = icubTorsoRightArm();
  const Eigen::Vector3d s0 = arm.linkPosesUnchecked(Eigen::VectorXd::Zero(10))[4].translation();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(10);
  q[0] = 30 * kDeg;
  const Eigen::Vector3d s1 = arm.linkPosesUnchecked(q)[4].translation();
  EXPECT_TRUE(s1.isApprox(Eigen::AngleAxisd(30 * kDeg, -Eigen::Vector3d::UnitY()) * s0, 1e-9));
  EXPECT_LT(s1.x(), s0.x());
}

TEST(IcubKinematics, EyeChainMatchesIndependentComputation) {
  // Left eye at zero joints: 62.8 mm in front of the root, 34 mm to the left, 340.8 mm up; its
  // frame is a camera frame (x right = +y root, y down, z forward = -x root).
  const auto P = icubTorsoEye(Eye::kLeft).linkPoses(Eigen::VectorXd::Zero(8));
  EXPECT_LT((P.back().translation() - Eigen::Vector3d(-0.06281, -0.034, 0.3408)).norm(), 1e-6);
  Eigen::Matrix3d R;
  R << 0, 0, -1, 1, 0, 0, 0, -1, 0;
  EXPECT_LT((P.back().linear() - R).cwiseAbs().maxCoeff(), 1e-9);
  const auto Pr = icubTorsoEye(Eye::kRight).linkPoses(Eigen::VectorXd::Zero(8));
  EXPECT_NEAR((Pr.back().translation() - P.back().translation()).norm(), 0.068, 1e-9);
}

TEST(IcubKinematics, LimitsNameTheJointAndValue) {
  const DhChain arm = icubTorsoRightArm();
  Eigen::VectorXd q = arm.midRange();
  EXPECT_NO_THROW(arm.checkLimits(q));
  q[6] = 120 * kDeg;  // elbow limit 5.5 .. 106
  try {
    arm.linkPoses(q);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("elbow"), std::string::npos) << m;
    EXPECT_NE(m.find("120"), std::string::npos) << m;
    EXPECT_NE(m.find("106"), std::string::npos) << m;
  }
  EXPECT_FALSE(arm.withinLimits(q));
  EXPECT_TRUE(arm.withinLimits(arm.clampToLimits(q)));
  q = arm.midRange();
  q[0] = std::nan("");
  EXPECT_THROW(arm.checkLimits(q), InvalidArgument);
  EXPECT_THROW(arm.checkLimits(Eigen::VectorXd::Zero(7)), InvalidArgument);
  // Limits are inclusive.
  EXPECT_NO_THROW(arm.checkLimits(arm.lowerLimits()));
  EXPECT_NO_THROW(arm.checkLimits(arm.upperLimits()));
  EXPECT_EQ(arm.jointIndex("wrist_yaw"), 9u);
  EXPECT_THROW(arm.jointIndex("knee"), InvalidArgument);
}

TEST(IcubKinematics, BuiltInChainEqualsSpecFile) {
  const std::string path = test::sharedDir() + "/spec/icub_right_arm_dh.json";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
  const DhChain file = DhChain::fromJsonFile(path), built = icubTorsoRightArm();
  ASSERT_EQ(file.size(), built.size());
  EXPECT_TRUE(file.T_base_in_root().isApprox(built.T_base_in_root(), 1e-12));
  for (std::size_t i = 0; i < file.size(); ++i) {
    const DhLink &a = file.links()[i], &b = built.links()[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_NEAR(a.a, b.a, 1e-9);
    EXPECT_NEAR(a.d, b.d, 1e-9);
    EXPECT_NEAR(a.alpha, b.alpha, 1e-9);
    EXPECT_NEAR(a.offset, b.offset, 1e-9);
    EXPECT_NEAR(a.min_rad, b.min_rad, 1e-9);
    EXPECT_NEAR(a.max_rad, b.max_rad, 1e-9);
  }
}

TEST(IcubKinematics, JsonRoundTripAndBadFiles) {
  TempDir dir;
  const DhChain arm = icubTorsoRightArm();
  const std::string good = dir.path() + "/arm.json";
  writeJsonFile(good, arm.toJson());
  const DhChain back = DhChain::fromJsonFile(good);
  const Eigen::VectorXd q = arm.midRange();
  EXPECT_TRUE(back.endPose(q).isApprox(arm.endPose(q), 1e-12));

  auto expectIoError = [&](const Json& j, const std::string& needle) {
    const std::string p = dir.path() + "/bad.json";
    writeJsonFile(p, j);
    try {
      DhChain::fromJsonFile(p);
      FAIL() << "expected IoError for " << needle;
    } catch (const IoError& e) {
      EXPECT_EQ(e.path().substr(0, p.size()), p);
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  Json j = arm.toJson();
  j.erase("links");
  expectIoError(j, "links");
  j = arm.toJson();
  j["links"][3].erase("d");
  expectIoError(j, "'d'");
  j = arm.toJson();
  j["links"][2]["alpha"] = "pi/2";
  expectIoError(j, "alpha");
  j = arm.toJson();
  j["links"][1]["lenght"] = 1;
  expectIoError(j, "lenght");
  j = arm.toJson();
  j["links"][4]["min_deg"] = 200;
  expectIoError(j, "min_deg");
  // Truncated file.
  const std::string trunc = dir.path() + "/trunc.json";
  const std::string text = arm.toJson().dump();
  writeTextAtomic(trunc, text.substr(0, text.size() / 2));
  EXPECT_THROW(DhChain::fromJsonFile(trunc), IoError);
  EXPECT_THROW(DhChain::fromJsonFile(dir.path() + "/missing.json"), IoError);
}
