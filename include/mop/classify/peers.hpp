#pragma once
//! \file peers.hpp
//! The PCL peers of the categorization experiment: what a ROS/PCL user would do instead of the
//! composite classifier, trained and scored on the same object-wise splits.
//!
//!   pcl_esf_svm — PCL ESFEstimation (640 bins) on all object points, one-vs-rest RBF SVMs with
//!                 the same per-SVM C/γ grid search as layer 1 (SvmBank), argmax decision;
//!   pcl_vfh_knn — PCL VFHEstimation (308 bins) on the object points after a voxel grid, normals
//!                 by pcl::NormalEstimation, nearest neighbour under the χ² distance (the PCL
//!                 "cluster recognition" tutorial recipe).
//!
//! The two descriptors are features::Descriptor implementations, so `features::extractFeatures`
//! writes them into an ordinary feature file (`peers.mopfeat`, columns pcl_esf and pcl_vfh)
//! from the same fused views as ours. PCL's ESF seeds rand() with time(nullptr) internally, so
//! ESF values are not reproducible between extractions (the feature file fixes them once
//! written); everything after extraction is seeded.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mop/classify/composite.hpp"
#include "mop/classify/feature_table.hpp"
#include "mop/classify/protocol.hpp"
#include "mop/features/registry.hpp"
#include "mop/learn/knn.hpp"
#include "mop/learn/metrics.hpp"

namespace mop::classify {

struct PclEsfOptions {
  int min_points = 10;  //!< fewer object points: an all-zero descriptor
  Json toJson() const;
  void validate() const;
};

struct PclVfhOptions {
  double voxel_m = 0.005;         //!< voxel-grid leaf size [m] before normals and VFH
  double normal_radius_m = 0.02;  //!< neighbourhood radius of the normal estimation [m]
  int min_points = 10;            //!< fewer points after the voxel grid: all-zero descriptor
  Json toJson() const;
  void validate() const;
};

inline constexpr const char* kPeerEsf = "pcl_esf";
inline constexpr const char* kPeerVfh = "pcl_vfh";

//! "pcl_esf": 3D, 640 values.
features::DescriptorInstance pclEsfDescriptor(const PclEsfOptions& options = {});
//! "pcl_vfh": 3D, 308 values.
features::DescriptorInstance pclVfhDescriptor(const PclVfhOptions& options = {});
//! Both peers' descriptors, ESF first.
std::vector<features::DescriptorInstance> peerDescriptors();

struct PeerOptions {
  SvmBankOptions svm;     //!< ESF + SVM: the layer-1 grid search (the protocol's bank options)
  learn::KnnOptions knn;  //!< VFH: 1-NN, χ² distance
  void validate() const;
};

//! Confusion matrices of the peers on one split ("pcl_esf_svm", "pcl_vfh_knn").
struct PeerSplitResult {
  std::map<std::string, learn::ConfusionMatrix> peer;
};

//! Trains and scores the peers on `split` (view indices of `table`). `peers` holds columns
//! pcl_esf / pcl_vfh for the same views (matched by category/instance/view); a peer whose
//! column is absent is left out. DataError naming the view when a split view has no peer
//! values.
PeerSplitResult runPeerSplit(const FeatureTable& table, const FeatureTable& peers,
                             const Split& split, const PeerOptions& options, std::uint64_t seed);

//! The ESF + SVM peer trained on rows `rows` of `peers` (column pcl_esf) with their labels and
//! object groups: one-vs-rest RBF SVMs, the layer-1 grid search. DataError when `peers` has no
//! pcl_esf column.
SvmBank trainEsfSvm(const FeatureTable& peers, const std::vector<int>& rows,
                    const std::vector<int>& labels, const std::vector<int>& groups,
                    const std::vector<std::string>& class_names, const PeerOptions& options,
                    std::uint64_t seed);
//! The peer's decision on one ESF vector (640 values): argmax of the one-vs-rest decisions.
int esfSvmPredict(const SvmBank& bank, const float* esf);
//! Row of `table.views[view]` in `peers` (same category/instance/index), or DataError.
std::vector<int> peerRows(const FeatureTable& table, const FeatureTable& peers,
                          const std::vector<int>& views);

}  // namespace mop::classify
