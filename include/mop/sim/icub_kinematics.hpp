#pragma once
//! \file icub_kinematics.hpp
//! Serial kinematic chains in the standard Denavit–Hartenberg convention and the iCub chains the
//! in-hand rig needs (sec. 3.1, 3.3.1): torso + right arm (10 joints, ending in the palm frame)
//! and torso + neck + eye (8 joints, for the eye position).
//!
//! Frames: the iCub root frame sits on the torso-pitch axis between the legs, z up, x pointing
//! behind the robot, y to the robot's right. Link frame i is the DH frame after joint i.
//! Joint angles are radians in the API; limits print in degrees (iCub's convention).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "mop/core/json.hpp"

namespace mop {
class Rng;
}

namespace mop::sim {

//! One revolute DH link: H = Rz(q + offset) · Tz(d) · Tx(a) · Rx(alpha).
struct DhLink {
  std::string name;
  double a = 0.0;        //!< link length [m]
  double d = 0.0;        //!< link offset [m]
  double alpha = 0.0;    //!< link twist [rad]
  double offset = 0.0;   //!< joint angle offset [rad]
  double min_rad = 0.0;  //!< lower joint limit [rad]
  double max_rad = 0.0;  //!< upper joint limit [rad]

  //! Homogeneous transform from link frame i to link frame i-1 for joint angle q [rad].
  Eigen::Isometry3d transform(double q) const;
};

//! A serial chain of revolute DH links after a fixed base transform.
class DhChain {
 public:
  DhChain() = default;
  //! `T_base_in_root` is the fixed transform H0 from DH frame 0 to the root frame.
  DhChain(const Eigen::Isometry3d& T_base_in_root, std::vector<DhLink> links);

  //! Reads the format of `spec/icub_right_arm_dh.json` (fields "torso_base_H0" and "links",
  //! each link with name, a, d, alpha, offset, min_deg, max_deg); IoError names file and field.
  static DhChain fromJsonFile(const std::string& path);
  static DhChain fromJson(const Json& j, const std::string& where);
  Json toJson() const;

  std::size_t size() const { return links_.size(); }
  const std::vector<DhLink>& links() const { return links_; }
  const Eigen::Isometry3d& T_base_in_root() const { return T_base_in_root_; }
  std::vector<std::string> jointNames() const;
  //! Index of the joint called `name`; InvalidArgument when there is none.
  std::size_t jointIndex(const std::string& name) const;
  Eigen::VectorXd lowerLimits() const;  //!< [rad]
  Eigen::VectorXd upperLimits() const;  //!< [rad]

  //! True when every joint lies within its limits (inclusive, with `tolerance` [rad] slack).
  bool withinLimits(const Eigen::VectorXd& q, double tolerance = 1e-9) const;
  //! Throws InvalidArgument "joint 'elbow' (6) = 120 deg outside [5.5, 106] deg" for the first
  //! joint outside its limits, or when q has the wrong size or a non-finite entry.
  void checkLimits(const Eigen::VectorXd& q) const;
  Eigen::VectorXd clampToLimits(const Eigen::VectorXd& q) const;
  //! A joint vector drawn uniformly within the limits.
  Eigen::VectorXd sampleUniform(Rng& rng) const;
  //! Middle of every joint range.
  Eigen::VectorXd midRange() const;

  //! Forward kinematics of every link: element 0 is T_base_in_root (H0), element i+1 the pose of
  //! link frame i (after joint i) in the root frame. Checks q against the limits.
  std::vector<Eigen::Isometry3d> linkPoses(const Eigen::VectorXd& q) const;
  //! Same without the limit check (for numerical differentiation near a limit).
  std::vector<Eigen::Isometry3d> linkPosesUnchecked(const Eigen::VectorXd& q) const;
  //! Pose of the last link frame in the root frame.
  Eigen::Isometry3d endPose(const Eigen::VectorXd& q) const;

 private:
  Eigen::Isometry3d T_base_in_root_ = Eigen::Isometry3d::Identity();
  std::vector<DhLink> links_;
};

//! The fixed root → DH frame 0 rotation of every iCub chain (aligns z with the torso pitch axis).
Eigen::Isometry3d icubRootToDhBase();

//! Built-in iCub (v1) torso + right arm: torso_pitch, torso_roll, torso_yaw, shoulder_pitch,
//! shoulder_roll, shoulder_yaw, elbow, wrist_prosup, wrist_pitch, wrist_yaw. Same parameters as
//! `spec/icub_right_arm_dh.json` (public iKin documentation). The last frame is the palm frame:
//! origin on the palm, x towards the fingers, z the palm normal pointing out of the palm.
DhChain icubTorsoRightArm();

enum class Eye { kLeft, kRight };

//! Built-in iCub (v1) torso + head chain to one eye: torso_pitch, torso_roll, torso_yaw,
//! neck_pitch, neck_roll, neck_yaw, eyes_tilt, eye_version (public iKin documentation).
DhChain icubTorsoEye(Eye eye);

//! Index ranges of the arm chain.
constexpr int kIcubTorsoJoints = 3;
constexpr int kIcubArmJoints = 10;

}  // namespace mop::sim
