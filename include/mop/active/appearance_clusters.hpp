#pragma once
//! \file appearance_clusters.hpp
//! Boosting with global object information (sec. 3.5.3, Fig. 42): k-means clusters over all
//! keyframes of all objects; P(o|z) from the clusters' object make-up (Eq. 33–35).

#include <Eigen/Core>
#include <cstdint>

#include "mop/active/object_memory.hpp"

namespace mop::active {

struct AppearanceClusterOptions {
  int clusters = 20;  //!< K of the k-means
  int attempts = 3;   //!< k-means restarts (best compactness kept)
  //! Scale of P(c|z) = exp(-‖c − z‖ / scale). Eq. (34) has scale 1, which only suits features
  //! whose distances are of order 1; 0 (the default) sets it to the mean distance of the
  //! keyframes to their cluster centres, so the estimator adapts to the feature's units.
  double distance_scale = 0.0;
  std::uint64_t seed = 11;
  void validate() const;
};

class AppearanceClusters {
 public:
  AppearanceClusters(const ObjectMemory& memory, const AppearanceClusterOptions& options = {});
  //! P(o | z) for every object, normalised to sum 1.
  Eigen::VectorXd objectProbabilities(const Eigen::VectorXf& z) const;
  int clusterCount() const { return static_cast<int>(centers_.rows()); }
  const Eigen::MatrixXf& centers() const { return centers_; }  //!< clusters × dim
  //! P(c | o): clusters × objects, the share of object o's keyframes in cluster c.
  const Eigen::MatrixXd& clusterMakeup() const { return p_c_given_o_; }
  const Eigen::VectorXd& clusterPrior() const { return p_c_; }  //!< P(c) = |c| / |KF|
  double distanceScale() const { return scale_; }               //!< the scale of P(c|z) in use

 private:
  AppearanceClusterOptions options_;
  Eigen::MatrixXf centers_;      // clusters × dim
  Eigen::MatrixXd p_c_given_o_;  // clusters × objects: |KF|_c,o / |KF|_o
  Eigen::VectorXd p_c_;          // |c| / |KF|
  double scale_ = 1.0;           // distance scale in use
};

}  // namespace mop::active
