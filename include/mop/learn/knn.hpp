#pragma once
//! \file knn.hpp
//! k-nearest-neighbour classification by brute force (OpenCV's batchDistance for L1/L2; the χ²
//! histogram distance that the PCL VFH recipe uses is evaluated directly).

#include <vector>

#include "mop/learn/archive.hpp"
#include "mop/learn/types.hpp"

namespace mop::learn {

enum class KnnDistance { kL1, kL2, kChiSquare };

struct KnnOptions {
  int k = 1;
  KnnDistance distance = KnnDistance::kChiSquare;
  void validate() const;
};

class KnnClassifier {
 public:
  KnnClassifier() = default;
  //! Stores the training rows and their labels (≥ 0).
  static KnnClassifier train(const FeatureMatrix& x, const std::vector<int>& labels,
                             const KnnOptions& options);
  //! Majority label among the k nearest (ties: the label with the nearest member).
  int predict(const float* x) const;
  std::vector<int> predict(const FeatureMatrix& x) const;
  //! Distance between two rows under the configured metric.
  double distance(const float* a, const float* b) const;
  int size() const { return static_cast<int>(x_.rows()); }
  void save(ArchiveWriter& w) const;
  static KnnClassifier load(ArchiveReader& r);

 private:
  FeatureMatrix x_;
  std::vector<int> labels_;
  KnnOptions options_;
};

}  // namespace mop::learn
