#pragma once
//! \file knn_recognizer.hpp
//! The vision-only baseline of sec. 3.6: each observation votes for the objects of its k
//! nearest keyframes (Euclidean feature distance, Eq. 7); votes accumulate over the views of a
//! trial, ignoring the actions between them.

#include <Eigen/Core>

#include "mop/active/object_memory.hpp"

namespace mop::active {

class KnnRecognizer {
 public:
  explicit KnnRecognizer(const ObjectMemory& memory, int k = 5);
  void reset();
  void observe(const Eigen::VectorXf& z);
  //! Vote shares (+1 pseudo-count per object so that unseen objects keep a small probability).
  Eigen::VectorXd objectProbabilities() const;
  int mostProbableObject() const;
  int k() const { return k_; }
  int objects() const { return static_cast<int>(votes_.size()); }
  //! Votes cast so far (k per observation).
  double votesCast() const { return votes_.sum(); }

 private:
  int k_;
  Eigen::MatrixXf features_;  // keyframes × dim
  Eigen::VectorXf sq_norms_;
  std::vector<int> owner_;
  Eigen::VectorXd votes_;
};

}  // namespace mop::active
