#include "mop/active/knn_recognizer.hpp"

#include <algorithm>
#include <numeric>

#include "mop/core/error.hpp"

namespace mop::active {

KnnRecognizer::KnnRecognizer(const ObjectMemory& memory, int k) : k_(k) {
  if (k < 1) throw InvalidArgument("KnnRecognizer.k = " + std::to_string(k) + ": must be >= 1");
  const int n = static_cast<int>(memory.keyframeCount());
  if (n == 0) throw InvalidArgument("KnnRecognizer: the object memory is empty");
  features_.resize(n, memory.featureDim());
  int r = 0;
  for (std::size_t o = 0; o < memory.size(); ++o)
    for (const auto& kf : memory.objects()[o].keyframes) {
      features_.row(r) = kf.feature.transpose();
      owner_.push_back(static_cast<int>(o));
      ++r;
    }
  sq_norms_ = features_.rowwise().squaredNorm();
  votes_ = Eigen::VectorXd::Zero(memory.size());
}

void KnnRecognizer::reset() { votes_.setZero(); }

void KnnRecognizer::observe(const Eigen::VectorXf& z) {
  if (z.size() != features_.cols())
    throw DataError("KnnRecognizer: observation dimension " + std::to_string(z.size()) +
                    " differs from " + std::to_string(features_.cols()));
  // ‖f − z‖² = ‖f‖² − 2 f·z + ‖z‖² for all keyframes at once.
  const Eigen::VectorXf d2 = sq_norms_ - 2.0f * (features_ * z);
  std::vector<int> idx(d2.size());
  std::iota(idx.begin(), idx.end(), 0);
  const int k = std::min<int>(k_, static_cast<int>(idx.size()));
  std::partial_sort(idx.begin(), idx.begin() + k, idx.end(),
                    [&](int a, int b) { return d2[a] < d2[b] || (d2[a] == d2[b] && a < b); });
  for (int i = 0; i < k; ++i) votes_[owner_[idx[i]]] += 1.0;
}

Eigen::VectorXd KnnRecognizer::objectProbabilities() const {
  Eigen::VectorXd p = votes_.array() + 1.0;
  return p / p.sum();
}

int KnnRecognizer::mostProbableObject() const {
  Eigen::Index k = 0;
  votes_.maxCoeff(&k);
  return static_cast<int>(k);
}

}  // namespace mop::active
