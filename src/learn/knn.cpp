#include "mop/learn/knn.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <opencv2/core.hpp>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"

namespace mop::learn {

void KnnOptions::validate() const { requireField(k >= 1, "KnnOptions.k", k, "must be >= 1"); }

KnnClassifier KnnClassifier::train(const FeatureMatrix& x, const std::vector<int>& labels,
                                   const KnnOptions& options) {
  options.validate();
  if (x.rows() == 0) throw DataError("KnnClassifier::train: no training samples");
  if (static_cast<std::size_t>(x.rows()) != labels.size())
    throw DataError("KnnClassifier::train: sample and label counts differ");
  if (!x.allFinite()) throw DataError("KnnClassifier::train: non-finite feature values");
  KnnClassifier c;
  c.x_ = x;
  c.labels_ = labels;
  c.options_ = options;
  return c;
}

double KnnClassifier::distance(const float* a, const float* b) const {
  const Eigen::Index d = x_.cols();
  double s = 0;
  switch (options_.distance) {
    case KnnDistance::kL1:
      for (Eigen::Index j = 0; j < d; ++j) s += std::abs(static_cast<double>(a[j]) - b[j]);
      return s;
    case KnnDistance::kL2:
      for (Eigen::Index j = 0; j < d; ++j) {
        const double t = static_cast<double>(a[j]) - b[j];
        s += t * t;
      }
      return std::sqrt(s);
    case KnnDistance::kChiSquare:
      // χ²(a, b) = ½ Σ (a_j − b_j)² / (a_j + b_j), terms with a_j + b_j = 0 omitted.
      for (Eigen::Index j = 0; j < d; ++j) {
        const double num = static_cast<double>(a[j]) - b[j];
        const double den = static_cast<double>(a[j]) + b[j];
        if (den != 0) s += num * num / std::abs(den);
      }
      return 0.5 * s;
  }
  return s;
}

int KnnClassifier::predict(const float* x) const {
  if (x_.rows() == 0) throw DataError("KnnClassifier::predict: untrained classifier");
  std::vector<double> dist(static_cast<std::size_t>(x_.rows()));
  if (options_.distance == KnnDistance::kChiSquare) {
    for (Eigen::Index i = 0; i < x_.rows(); ++i)
      dist[static_cast<std::size_t>(i)] = distance(x, x_.row(i).data());
  } else {
    const cv::Mat q(1, static_cast<int>(x_.cols()), CV_32F, const_cast<float*>(x));
    const cv::Mat train(static_cast<int>(x_.rows()), static_cast<int>(x_.cols()), CV_32F,
                        const_cast<float*>(x_.data()));
    cv::Mat d;
    cv::batchDistance(q, train, d, CV_32F, cv::noArray(),
                      options_.distance == KnnDistance::kL1 ? cv::NORM_L1 : cv::NORM_L2);
    for (int i = 0; i < d.cols; ++i) dist[static_cast<std::size_t>(i)] = d.at<float>(0, i);
  }
  const int k = std::min<int>(options_.k, static_cast<int>(dist.size()));
  std::vector<int> order(dist.size());
  std::iota(order.begin(), order.end(), 0);
  std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int a, int b) {
    return dist[static_cast<std::size_t>(a)] < dist[static_cast<std::size_t>(b)] ||
           (dist[static_cast<std::size_t>(a)] == dist[static_cast<std::size_t>(b)] && a < b);
  });
  std::map<int, int> votes;
  for (int i = 0; i < k; ++i)
    ++votes[labels_[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])]];
  int best_votes = 0;
  for (auto& [l, v] : votes) best_votes = std::max(best_votes, v);
  // Tie: the tied label whose member is nearest (order is sorted by distance).
  for (int i = 0; i < k; ++i) {
    const int l = labels_[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])];
    if (votes[l] == best_votes) return l;
  }
  return labels_[static_cast<std::size_t>(order[0])];
}

std::vector<int> KnnClassifier::predict(const FeatureMatrix& x) const {
  if (x.cols() != x_.cols())
    throw DataError("KnnClassifier: " + std::to_string(x.cols()) +
                    "-dimensional input, trained on " + std::to_string(x_.cols()));
  std::vector<int> out(static_cast<std::size_t>(x.rows()));
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    out[static_cast<std::size_t>(i)] = predict(x.row(i).data());
  return out;
}

void KnnClassifier::save(ArchiveWriter& w) const {
  w.tag("knn");
  w.i32(options_.k);
  w.i32(static_cast<int>(options_.distance));
  w.u64(static_cast<std::uint64_t>(x_.rows()));
  w.u64(static_cast<std::uint64_t>(x_.cols()));
  w.floats(x_.data(), static_cast<std::size_t>(x_.size()));
  w.ints(labels_);
}

KnnClassifier KnnClassifier::load(ArchiveReader& r) {
  r.expect("knn");
  KnnClassifier c;
  c.options_.k = r.i32();
  const int d = r.i32();
  if (d < 0 || d > 2) r.fail("knn: unknown distance " + std::to_string(d));
  c.options_.distance = static_cast<KnnDistance>(d);
  const auto rows = r.u64(), cols = r.u64();
  const auto data = r.floats();
  if (data.size() != rows * cols) r.fail("knn: sample block has the wrong size");
  c.x_ = Eigen::Map<const FeatureMatrix>(data.data(), static_cast<Eigen::Index>(rows),
                                         static_cast<Eigen::Index>(cols));
  c.labels_ = r.ints();
  if (c.labels_.size() != rows) r.fail("knn: label count differs from sample count");
  return c;
}

}  // namespace mop::learn
