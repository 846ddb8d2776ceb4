#pragma once
//! \file scaling.hpp
//! Per-dimension linear scaling to [-1, 1], as the libsvm guide recommends (sec. 2.5.1): fitted
//! on training data only, saved with the model and applied unchanged to test data (test values
//! may fall outside [-1, 1]).

#include <vector>

#include "mop/learn/archive.hpp"
#include "mop/learn/types.hpp"

namespace mop::learn {

class FeatureScaler {
 public:
  FeatureScaler() = default;
  //! Fits min/max per column. Throws DataError on an empty matrix or non-finite values.
  static FeatureScaler fit(const FeatureMatrix& x);
  //! x' = -1 + 2 (x - min) / (max - min); constant columns map to 0.
  FeatureMatrix transform(const FeatureMatrix& x) const;
  void transformRow(const float* in, float* out) const;
  int dim() const { return static_cast<int>(lo_.size()); }
  const std::vector<float>& lo() const { return lo_; }
  const std::vector<float>& hi() const { return hi_; }
  void save(ArchiveWriter& w) const;
  static FeatureScaler load(ArchiveReader& r);

 private:
  std::vector<float> lo_, hi_;
};

}  // namespace mop::learn
