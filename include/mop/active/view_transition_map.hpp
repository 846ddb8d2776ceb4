#pragma once
//! \file view_transition_map.hpp
//! View-Transition-Maps (sec. 3.2, Wallraven 2007): keyframes of one object annotated with the
//! joint state they were recorded at, and the matrix of joint-space transitions between every
//! pair of keyframes (Eq. 5–6), used to verify a hypothesis by executing a transition and
//! comparing the view reached with the keyframe it should lead to (Eq. 7–10).

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <vector>

#include "mop/active/object_memory.hpp"
#include "mop/core/rng.hpp"

namespace mop::active {

class ViewTransitionMap {
 public:
  //! Builds the map from keyframes in recording order; every keyframe needs a joint state of
  //! the same size (InvalidArgument otherwise).
  explicit ViewTransitionMap(const ObjectModel& model);

  int size() const { return static_cast<int>(keyframes_.size()); }
  //! t_{i,j}: the joint motion from keyframe i to keyframe j (t_{j,i} = −t_{i,j}, t_{i,i} = 0).
  Eigen::VectorXd transition(int i, int j) const;
  const Keyframe& keyframe(int i) const { return keyframes_[i]; }
  const std::string& name() const { return name_; }
  //! Index and distance (Eq. 7) of the keyframe nearest to a feature.
  std::pair<int, double> match(const Eigen::VectorXf& feature) const;

 private:
  std::string name_;
  std::vector<Keyframe> keyframes_;
  //! Upper triangle filled by Eq. (6) from the recorded consecutive transitions (Eq. 5).
  std::vector<std::vector<Eigen::VectorXd>> vtm_;
};

//! Matching score of a verified transition (Eq. 10). The dissertation prints
//! exp(−α d(KF_i,KF_j) d(KF'_i,KF'_j)); with a product, an exact first match would score 1
//! whatever the verification found, so the two distances are added: exp(−α (d_c + d_t)).
inline double vtmScore(double d_current, double d_target, double alpha) {
  return std::exp(-alpha * (d_current + d_target));
}

//! Joint limits for checking that a transition leads to a valid configuration.
struct JointLimits {
  Eigen::VectorXd min, max;  //!< [rad]
  bool contains(const Eigen::VectorXd& q) const {
    return q.size() == min.size() && (q.array() >= min.array()).all() &&
           (q.array() <= max.array()).all();
  }
};

//! One verification step of the recognition process (sec. 3.2.4.1).
struct VtmQuery {
  int object = -1;            //!< candidate object (index into the maps)
  int matched = -1;           //!< KF'_c
  int target = -1;            //!< KF'_t
  double match_distance = 0;  //!< d(KF_c, KF'_c)
  Eigen::VectorXd motion;     //!< T_{c,t}, to add to the current joint state (Eq. 9)
};

//! Finds the best-matching keyframe over all objects' maps and picks a random transition from
//! it that keeps the arm within its limits and moves at least `min_motion` [rad] (joint-space
//! norm). nullopt when no keyframe matches within `match_threshold` or no transition is valid.
std::optional<VtmQuery> queryVtm(const std::vector<ViewTransitionMap>& maps,
                                 const Eigen::VectorXf& feature, const Eigen::VectorXd& joints,
                                 const JointLimits& limits, double match_threshold,
                                 double min_motion, Rng& rng, int exclude_object = -1);

}  // namespace mop::active
