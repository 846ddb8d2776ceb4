#include "mop/learn/types.hpp"

namespace mop::learn {

FeatureMatrix selectRows(const FeatureMatrix& x, const std::vector<int>& rows) {
  FeatureMatrix out(static_cast<Eigen::Index>(rows.size()), x.cols());
  for (std::size_t i = 0; i < rows.size(); ++i)
    out.row(static_cast<Eigen::Index>(i)) = x.row(rows[i]);
  return out;
}

}  // namespace mop::learn
