#include "mop/active/appearance_clusters.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"

namespace mop::active {

void AppearanceClusterOptions::validate() const {
  requireField(clusters >= 1, "AppearanceClusterOptions.clusters", clusters, "must be >= 1");
  requireField(attempts >= 1, "AppearanceClusterOptions.attempts", attempts, "must be >= 1");
  requireField(distance_scale >= 0, "AppearanceClusterOptions.distance_scale", distance_scale,
               "must be >= 0 (0 = automatic)");
}

AppearanceClusters::AppearanceClusters(const ObjectMemory& memory,
                                       const AppearanceClusterOptions& options)
    : options_(options) {
  options_.validate();
  const int n = static_cast<int>(memory.keyframeCount());
  if (n == 0) throw InvalidArgument("AppearanceClusters: the object memory is empty");
  const int d = memory.featureDim();
  const int K = std::min(options_.clusters, n);
  cv::Mat samples(n, d, CV_32F);
  std::vector<int> owner(n);
  int r = 0;
  for (std::size_t o = 0; o < memory.size(); ++o)
    for (const auto& kf : memory.objects()[o].keyframes) {
      std::copy(kf.feature.data(), kf.feature.data() + d, samples.ptr<float>(r));
      owner[r++] = static_cast<int>(o);
    }
  // cv::kmeans draws from cv::theRNG(); seed it for reproducibility and restore it afterwards.
  cv::RNG saved = cv::theRNG();
  cv::theRNG().state = options_.seed ? options_.seed : 1;
  cv::Mat labels, centers;
  cv::kmeans(samples, K, labels,
             cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-5),
             options_.attempts, cv::KMEANS_PP_CENTERS, centers);
  cv::theRNG() = saved;
  centers_.resize(K, d);
  for (int k = 0; k < K; ++k)
    for (int j = 0; j < d; ++j) centers_(k, j) = centers.at<float>(k, j);
  const int O = static_cast<int>(memory.size());
  p_c_given_o_ = Eigen::MatrixXd::Zero(K, O);
  p_c_ = Eigen::VectorXd::Zero(K);
  for (int i = 0; i < n; ++i) {
    const int c = labels.at<int>(i);
    p_c_given_o_(c, owner[i]) += 1;
    p_c_[c] += 1;
  }
  for (int o = 0; o < O; ++o)
    p_c_given_o_.col(o) /= static_cast<double>(memory.objects()[o].keyframes.size());
  p_c_ /= n;
  scale_ = options_.distance_scale;
  if (scale_ == 0) {
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      const int c = labels.at<int>(i);
      sum += cv::norm(samples.row(i), centers.row(c));
    }
    scale_ = sum / n > 1e-12 ? sum / n : 1.0;
  }
}

Eigen::VectorXd AppearanceClusters::objectProbabilities(const Eigen::VectorXf& z) const {
  if (z.size() != centers_.cols())
    throw DataError("AppearanceClusters: observation dimension " + std::to_string(z.size()) +
                    " differs from " + std::to_string(centers_.cols()));
  const int K = clusterCount();
  // Eq. (34): P(c|z) = exp(-‖c − z‖); Eq. (33): P(o|c) ∝ P(c|o) P(o) / P(c) weighted by P(c|z);
  // Eq. (35): summed over clusters and normalised (P(o) is constant).
  Eigen::VectorXd pcz(K);
  for (int c = 0; c < K; ++c) pcz[c] = std::exp(-(centers_.row(c).transpose() - z).norm() / scale_);
  Eigen::VectorXd po = Eigen::VectorXd::Zero(p_c_given_o_.cols());
  for (int c = 0; c < K; ++c)
    if (p_c_[c] > 0) po += p_c_given_o_.row(c).transpose() * (pcz[c] / p_c_[c]);
  const double s = po.sum();
  if (s > 0)
    po /= s;
  else
    po.setConstant(1.0 / po.size());
  return po;
}

}  // namespace mop::active
