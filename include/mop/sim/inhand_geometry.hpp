#pragma once
//! \file inhand_geometry.hpp
//! Geometry of the in-hand rig without rendering (sec. 3.1, 3.3.1): the iCub torso + right arm
//! holds an object on its palm; the eyes sit at a fixed position in the torso (neck at zero,
//! iKin head chain) and the gaze tracks the held object. From a joint vector this gives every
//! link pose, the object pose, both eye cameras and the viewpoint (θ, φ) of Eq. (11)-(12).
//! Also: a sampled viewpoint → joint table (Eq. 13-14) and the reachable part of the view sphere.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mop/core/camera.hpp"
#include "mop/core/json.hpp"
#include "mop/sim/icub_kinematics.hpp"
#include "mop/sim/inhand_viewpoint.hpp"

namespace mop::sim {

struct InHandGeometryOptions {
  //! Distance from the palm surface to the centre of the held object along N_z [m] (about half
  //! the object's thickness plus the finger pads).
  double object_offset_m = 0.045;
  //! Grasp offset: rotation of the object about the hand's x, y, z axes [deg] (applied in that
  //! order, about the object centre). The dissertation's grasp-change experiments rotate about
  //! the vertical axis of the view sphere (N_z) by -30°…+60° (sec. 3.6.1.2, Fig. 45).
  Eigen::Vector3d grasp_rotation_deg = Eigen::Vector3d::Zero();
  //! Which eye gives the main image (the dissertation uses the left one, sec. 3.1).
  Eye main_eye = Eye::kLeft;
  //! Stereo baseline between the eyes [m] (iCub: 2 × 34 mm). The second camera is rectified
  //! parallel to the main one, shifted along its x axis (to the right for the left eye).
  double baseline_m = 0.068;
  //! Eye camera intrinsics (iCub dragonfly cameras at 320×240).
  Intrinsics intrinsics = defaultEyeIntrinsics();
  //! A configuration shows the object only when the eye–object distance lies in this range [m].
  double min_view_distance_m = 0.20;
  double max_view_distance_m = 0.65;
  //! … and when the object lies within this angle of the head's forward direction [deg]
  //! (neck yaw ±55° plus eye version ±50° would allow more; the gaze controller keeps well inside).
  double max_gaze_offset_deg = 70.0;
  //! … and when the object centre is at least this far in front of the torso's chest plane [m].
  double min_front_clearance_m = 0.08;

  static Intrinsics defaultEyeIntrinsics();
  void validate() const;
};

//! Everything the rig knows about one joint configuration.
struct InHandState {
  Eigen::VectorXd q;                          //!< torso + arm joints [rad]
  std::vector<Eigen::Isometry3d> link_poses;  //!< DhChain::linkPoses (H0 then 10 links)
  Eigen::Isometry3d T_palm_in_root;           //!< DH palm frame (last arm link)
  Eigen::Isometry3d T_N_in_root;       //!< hand frame N of Eq. (11)-(12), origin at the object
  Eigen::Isometry3d T_object_in_root;  //!< object frame (N with the grasp rotation)
  Eigen::Isometry3d T_head_in_root;    //!< neck base (torso top, head chain frame 3)
  Eigen::Vector3d eye_in_root;         //!< main eye centre [m]
  PinholeCamera main_camera;           //!< main eye, looking at the object
  PinholeCamera second_camera;         //!< stereo partner, rectified parallel
  Viewpoint viewpoint;                 //!< Eq. (11)-(12) in the hand frame N
  Viewpoint object_viewpoint;          //!< same in the object frame (ground truth)
  double view_distance_m = 0;          //!< eye ↔ object centre [m]
  double gaze_offset_deg = 0;          //!< object direction vs. head forward [deg]
  double front_clearance_m = 0;        //!< object in front of the chest plane [m]
  bool visible = false;                //!< all visibility conditions hold
};

class InHandGeometry {
 public:
  explicit InHandGeometry(const InHandGeometryOptions& options = {});
  const InHandGeometryOptions& options() const { return options_; }
  const DhChain& arm() const { return arm_; }

  //! Forward kinematics of the whole rig. Throws InvalidArgument naming the joint when q is
  //! outside the limits.
  InHandState evaluate(const Eigen::VectorXd& q) const;
  //! Gaze vector G (object → eye, unit) in N coordinates; no limit check (for derivatives).
  Eigen::Vector3d gazeInHand(const Eigen::VectorXd& q) const;
  //! A "home" pose in which the robot holds the object in front of its left eye, palm towards it.
  Eigen::VectorXd homePose() const;
  //! The fixed grasp: object frame in N (rotation only; N's origin is the object centre).
  Eigen::Matrix3d R_object_in_N() const { return R_object_in_N_; }

 private:
  InHandGeometryOptions options_;
  DhChain arm_;
  DhChain eye_chain_;
  Eigen::Matrix3d R_object_in_N_;
  Eigen::Vector3d head_up_local_, head_forward_local_;
};

//! Viewpoint → joint mapping by a sampled table (sec. 3.3.1, Eq. 13-14): random joint
//! configurations within the limits, kept when the object is visible; queries take the k nearest
//! samples by gaze angle Φ⟨·,·⟩, average their joints with weights from Eq. (14), and optionally
//! refine with damped least squares on the gaze vector.
struct ViewpointTableOptions {
  std::size_t samples = 20000;  //!< random joint configurations tried
  std::uint64_t seed = 1;
  std::size_t neighbours = 4;  //!< N of Eq. (13)
  double w_phi = 1.0;          //!< w_Φ of Eq. (14) [1/deg]
  double w_q = 0.0;            //!< w_q of Eq. (14) [1/rad], relative to `q_current`
  int refine_iterations = 30;  //!< damped-least-squares steps after the average (0 = none)
  double tolerance_deg = 0.5;  //!< stop refining below this viewpoint error [deg]
  void validate() const;
};

struct JointSolution {
  Eigen::VectorXd q;     //!< joint vector [rad], within limits
  Viewpoint achieved;    //!< viewpoint reached by q
  double error_deg = 0;  //!< Φ⟨achieved, target⟩ [deg]
  bool visible = false;  //!< object visible at q
};

class ViewpointJointTable {
 public:
  ViewpointJointTable(const InHandGeometry& geometry, const ViewpointTableOptions& options = {});
  ~ViewpointJointTable();
  ViewpointJointTable(ViewpointJointTable&&) noexcept;
  ViewpointJointTable& operator=(ViewpointJointTable&&) noexcept;

  std::size_t size() const;
  const Eigen::VectorXd& sampleJoints(std::size_t i) const;
  const Viewpoint& sampleViewpoint(std::size_t i) const;
  //! Joint configuration for a desired viewpoint; `q_current` (optional, empty = none) feeds the
  //! w_q term of Eq. (14).
  JointSolution solve(const Viewpoint& target, const Eigen::VectorXd& q_current = {}) const;

 private:
  struct Impl;
  InHandGeometry geometry_;  // a copy: the rig replaces its geometry with every setObject
  ViewpointTableOptions options_;
  std::unique_ptr<Impl> impl_;
};

//! The part of the view sphere the rig reaches (sec. 3.6): visible samples binned on θ × φ.
struct ReachabilityReport {
  std::size_t samples = 0;  //!< joint configurations drawn
  std::size_t visible = 0;  //!< of which the object was visible
  double bin_deg = 10.0;
  //! counts[θ bin][φ bin] over [0°,180°] × [0°,360°)
  std::vector<std::vector<std::size_t>> counts;
  double theta_min_deg = 0, theta_max_deg = 0;
  //! Smallest φ interval (may wrap through 0°) holding 98% of the upper-hemisphere samples.
  double phi_lo_deg = 0, phi_hi_deg = 0;
  double upper_hemisphere_fraction = 0;  //!< visible samples with θ ≤ 90°
  //! Fraction of the dissertation's band θ ∈ [0°,90°], φ ∈ [160°,270°] (in bin cells) reached.
  double thesis_band_coverage = 0;
  Json toJson() const;
};

ReachabilityReport measureReachability(const InHandGeometry& geometry, std::size_t samples,
                                       std::uint64_t seed, double bin_deg = 10.0);

}  // namespace mop::sim
