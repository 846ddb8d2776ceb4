#pragma once
//! \file viewpoint_joint_map.hpp
//! Mapping a desired viewpoint to joint angles (sec. 3.3.1, Eq. 13–14): samples (viewpoint,
//! joints) collected by random movement; the joint configuration for a target viewpoint is a
//! weighted average of its nearest samples' configurations.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "mop/active/view_sphere.hpp"

namespace mop::active {

struct ViewpointJointMapOptions {
  int neighbours = 8;    //!< N of Eq. (13), pre-selected by viewpoint (approximate NN)
  double w_view = 1.0;   //!< w_Φ of Eq. (14) [1/rad]
  double w_joint = 0.0;  //!< w_q of Eq. (14): penalises large joint changes [1/rad]
  void validate() const;
};

class ViewpointJointMap {
 public:
  explicit ViewpointJointMap(const ViewpointJointMapOptions& options = {});
  ~ViewpointJointMap();
  ViewpointJointMap(ViewpointJointMap&&) noexcept;
  ViewpointJointMap& operator=(ViewpointJointMap&&) noexcept;

  void addSample(const Viewpoint& v, const Eigen::VectorXd& joints);
  std::size_t size() const { return views_.size(); }
  //! q̂ of Eq. (13). Eq. (14) defines W_i as a weighted sum of distances (a cost); we turn that
  //! cost into normalised weights W_i ∝ 1 / (cost_i + ε), so near samples dominate.
  //! `current` (may be empty) enables the w_q term.
  Eigen::VectorXd joints(const Viewpoint& target, const Eigen::VectorXd& current = {}) const;

 private:
  void rebuild() const;
  ViewpointJointMapOptions options_;
  std::vector<Viewpoint> views_;
  std::vector<Eigen::VectorXd> joints_;
  struct Index;
  mutable std::unique_ptr<Index> index_;
};

}  // namespace mop::active
