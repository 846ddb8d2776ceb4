#include "mop/learn/scaling.hpp"

#include <cmath>

#include "mop/core/error.hpp"

namespace mop::learn {

FeatureScaler FeatureScaler::fit(const FeatureMatrix& x) {
  if (x.rows() == 0 || x.cols() == 0) throw DataError("FeatureScaler::fit: empty sample matrix");
  if (!x.allFinite()) throw DataError("FeatureScaler::fit: non-finite feature values");
  FeatureScaler s;
  s.lo_.resize(static_cast<std::size_t>(x.cols()));
  s.hi_.resize(static_cast<std::size_t>(x.cols()));
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    s.lo_[static_cast<std::size_t>(j)] = x.col(j).minCoeff();
    s.hi_[static_cast<std::size_t>(j)] = x.col(j).maxCoeff();
  }
  return s;
}

void FeatureScaler::transformRow(const float* in, float* out) const {
  for (std::size_t j = 0; j < lo_.size(); ++j) {
    const float range = hi_[j] - lo_[j];
    out[j] = range > 0 ? -1.0f + 2.0f * (in[j] - lo_[j]) / range : 0.0f;
  }
}

FeatureMatrix FeatureScaler::transform(const FeatureMatrix& x) const {
  if (x.cols() != dim())
    throw DataError("FeatureScaler: " + std::to_string(x.cols()) +
                    " columns, the scaling was fitted on " + std::to_string(dim()));
  FeatureMatrix out(x.rows(), x.cols());
  for (Eigen::Index i = 0; i < x.rows(); ++i) transformRow(x.row(i).data(), out.row(i).data());
  return out;
}

void FeatureScaler::save(ArchiveWriter& w) const {
  w.tag("scaler");
  w.floats(lo_);
  w.floats(hi_);
}

FeatureScaler FeatureScaler::load(ArchiveReader& r) {
  r.expect("scaler");
  FeatureScaler s;
  s.lo_ = r.floats();
  s.hi_ = r.floats();
  if (s.lo_.size() != s.hi_.size()) r.fail("scaler: min and max of different length");
  return s;
}

}  // namespace mop::learn
