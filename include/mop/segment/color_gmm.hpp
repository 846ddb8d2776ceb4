#pragma once
//! \file color_gmm.hpp
//! A Gaussian mixture over CIE L*a*b* colours, trained by EM and evaluated per pixel with
//! Eq. (4), sec. 3.1.2. One model is trained per image and region
//! (object or background) because the robot's camera moves.

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace mop::segment {

//! Covariance shape of every mixture component.
enum class CovarianceShape {
  kFull,      //!< full 3×3 Σ_k, as in Eq. (4)
  kDiagonal,  //!< diagonal Σ_k (faster training, less exact)
  kSpherical  //!< σ_k² I
};

//! Which EM trains the mixture. Both start from the same k-means++ partition (cv::kmeans, 10
//! attempts of 10 iterations, as cv::ml::EM does) and run the same E and M steps with the same
//! stopping rule, so they give the same model up to rounding (tests/segment/color_gmm_test.cpp
//! checks this for full and diagonal Σ); mop's own loop works on 3-vectors in place, where
//! cv::ml::EM allocates matrices per sample and step: on 200 samples, K = 5, 0.45 ms against
//! 5.6 ms (full Σ) and 1.9 ms (diagonal) for cv::ml::EM (bench/bench_segment.cpp BM_GmmTrain).
enum class GmmTrainer {
  kMop,    //!< mop's EM over 3-vectors (default)
  kOpenCv  //!< cv::ml::EM, the peer
};

struct ColorGmmOptions {
  //! K, the number of normal distributions N_k(μ, Σ) (sec. 3.1.2 does not state K; 5 is the
  //! common choice for colour GMMs in graph-cut segmentation).
  int components = 5;
  CovarianceShape covariance = CovarianceShape::kFull;
  GmmTrainer trainer = GmmTrainer::kMop;
  int max_iterations = 10;  //!< EM iterations at most
  double epsilon = 1e-3;    //!< EM stops when the log-likelihood gain < epsilon·|log-likelihood|
  //! Added to the diagonal of every Σ_k after EM [(L*a*b* unit)²]: keeps flat colour regions
  //! (one colour, tiny variance) from producing unbounded likelihoods.
  double min_variance = 4.0;

  //! Throws InvalidArgument naming the field and its value.
  void validate() const;
};

//! A trained mixture p(I) = Σ_k w_k N(I; μ_k, Σ_k) over 3-vectors (L*, a*, b*).
class ColorGmm {
 public:
  ColorGmm() = default;

  //! Trains on `samples` (N×3 CV_32F or CV_64F, one L*a*b* colour per row) by EM
  //! (options.trainer).
  //! K is reduced to N when there are fewer samples than components. `seed` fixes EM's
  //! k-means initialisation (same seed and samples → same model). Throws DataError for
  //! N = 0 or non-finite samples, InvalidArgument for bad options.
  static ColorGmm train(const cv::Mat& samples, const ColorGmmOptions& options, std::uint64_t seed);

  //! Builds a model from explicit parameters (weights sum to 1, covariances 3×3 positive
  //! definite). Throws InvalidArgument otherwise.
  static ColorGmm fromParameters(const std::vector<double>& weights,
                                 const std::vector<cv::Vec3d>& means,
                                 const std::vector<cv::Matx33d>& covariances);

  bool empty() const { return components_.empty(); }
  int components() const { return static_cast<int>(components_.size()); }
  double weight(int k) const { return components_.at(k).weight; }
  const cv::Vec3d& mean(int k) const { return components_.at(k).mean; }
  const cv::Matx33d& covariance(int k) const { return components_.at(k).cov; }

  //! log p(I), Eq. (4), sec. 3.1.2 (evaluated with log-sum-exp so it never underflows).
  double logLikelihood(const cv::Vec3f& lab) const;
  //! log p(I) for every pixel of a CV_32FC3 L*a*b* image → CV_32FC1 of the same size.
  cv::Mat logLikelihood(const cv::Mat& lab) const;

 private:
  struct Component {
    double weight = 0;
    cv::Vec3d mean;
    cv::Matx33d cov;
    // Precomputed for Eq. (4): log w_k - ½ log|2πΣ_k| and the lower-triangular L⁻¹ with
    // Σ_k = L Lᵀ, so that (I-μ)ᵀ Σ_k⁻¹ (I-μ) = |L⁻¹ (I-μ)|².
    double log_norm = 0;
    cv::Matx33d inv_chol;
  };
  static Component prepare(double weight, const cv::Vec3d& mean, const cv::Matx33d& cov);
  std::vector<Component> components_;
};

//! Converts a BGR CV_8UC3 image to CIE L*a*b* CV_32FC3 in the standard ranges (L* ∈ [0, 100],
//! a*, b* ∈ about [-127, 127]), via OpenCV's 8-bit conversion. Throws DataError on wrong type.
cv::Mat bgrToLab(const cv::Mat& bgr);

}  // namespace mop::segment
