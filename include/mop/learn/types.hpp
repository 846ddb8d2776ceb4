#pragma once
//! \file types.hpp
//! Shared types of the learning layer: a sample matrix is row-major float, one row per sample.

#include <Eigen/Core>
#include <vector>

namespace mop::learn {

//! Samples × dimensions, one row per sample.
using FeatureMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

//! Rows of `x` selected by `rows` (in that order).
FeatureMatrix selectRows(const FeatureMatrix& x, const std::vector<int>& rows);

//! Elements of `v` selected by `idx`.
template <typename T>
std::vector<T> selectElements(const std::vector<T>& v, const std::vector<int>& idx) {
  std::vector<T> out;
  out.reserve(idx.size());
  for (int i : idx) out.push_back(v[static_cast<std::size_t>(i)]);
  return out;
}

}  // namespace mop::learn
