#include "mop/segment/color_gmm.hpp"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>
#include <string>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/lab_tables.hpp"

namespace mop::segment {

namespace {

constexpr double kLog2Pi = 1.8378770664093453;  // log(2π)

const char* shapeName(CovarianceShape s) {
  switch (s) {
    case CovarianceShape::kFull:
      return "full";
    case CovarianceShape::kDiagonal:
      return "diagonal";
    case CovarianceShape::kSpherical:
      return "spherical";
  }
  return "?";
}

int emCovType(CovarianceShape s) {
  switch (s) {
    case CovarianceShape::kFull:
      return cv::ml::EM::COV_MAT_GENERIC;
    case CovarianceShape::kDiagonal:
      return cv::ml::EM::COV_MAT_DIAGONAL;
    case CovarianceShape::kSpherical:
      return cv::ml::EM::COV_MAT_SPHERICAL;
  }
  return cv::ml::EM::COV_MAT_GENERIC;
}

// Restores OpenCV's thread-local RNG when it goes out of scope, so seeding EM's k-means++
// initialisation does not leak into the caller's random state.
class ScopedCvRng {
 public:
  explicit ScopedCvRng(std::uint64_t seed) : saved_(cv::theRNG().state) {
    // cv::RNG treats state 0 as "use the default"; any other value is taken as is.
    cv::theRNG().state = seed == 0 ? 0x9e3779b97f4a7c15ULL : seed;
  }
  ~ScopedCvRng() { cv::theRNG().state = saved_; }
  ScopedCvRng(const ScopedCvRng&) = delete;
  ScopedCvRng& operator=(const ScopedCvRng&) = delete;

 private:
  std::uint64_t saved_;
};

// Cholesky factor of a symmetric 3×3 matrix; false when it is not positive definite.
bool cholesky3(const cv::Matx33d& S, cv::Matx33d& L) {
  L = cv::Matx33d::zeros();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j <= i; ++j) {
      double s = 0.5 * (S(i, j) + S(j, i));
      for (int k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      if (i == j) {
        if (!(s > 0) || !std::isfinite(s)) return false;
        L(i, i) = std::sqrt(s);
      } else {
        L(i, j) = s / L(j, j);
      }
    }
  }
  return true;
}

// Inverse of a lower-triangular 3×3 matrix by forward substitution.
cv::Matx33d lowerInverse3(const cv::Matx33d& L) {
  cv::Matx33d Li = cv::Matx33d::zeros();
  for (int c = 0; c < 3; ++c)
    for (int r = c; r < 3; ++r) {
      double s = (r == c) ? 1.0 : 0.0;
      for (int k = c; k < r; ++k) s -= L(r, k) * Li(k, c);
      Li(r, c) = s / L(r, r);
    }
  return Li;
}

// Σ with its eigenvalues raised to at least `floor` (cv::ml::EM keeps every eigenvalue of Σ_k
// at DBL_EPSILON or more; this is that rule for the rare Σ whose Cholesky factor fails).
cv::Matx33d clampEigenvalues(const cv::Matx33d& S, double floor) {
  cv::Matx33d sym = 0.5 * (S + S.t());
  cv::Mat values, vectors;
  cv::eigen(cv::Mat(sym), values, vectors);
  cv::Matx33d out = cv::Matx33d::zeros();
  for (int e = 0; e < 3; ++e) {
    const double l = std::max(values.at<double>(e), floor);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        out(r, c) += l * vectors.at<double>(e, r) * vectors.at<double>(e, c);
  }
  return out;
}

// Lower-triangular inverse of the Cholesky factor and log|Σ| of one component, for the E step.
struct EStepTerms {
  cv::Matx33d inv_chol;  // L⁻¹ (full), or diag(1/σ) otherwise
  double log_det = 0;
};

EStepTerms eStepTerms(const cv::Matx33d& cov, CovarianceShape shape) {
  constexpr double kMinEig = std::numeric_limits<double>::epsilon();
  EStepTerms t;
  if (shape != CovarianceShape::kFull) {
    t.inv_chol = cv::Matx33d::zeros();
    for (int d = 0; d < 3; ++d) {
      const double v = std::max(cov(d, d), kMinEig);
      t.inv_chol(d, d) = 1.0 / std::sqrt(v);
      t.log_det += std::log(v);
    }
    return t;
  }
  cv::Matx33d L;
  if (!cholesky3(cov, L)) {
    const bool ok = cholesky3(clampEigenvalues(cov, kMinEig), L);
    if (!ok) throw DataError("ColorGmm::train: covariance could not be factorised");
  }
  t.inv_chol = lowerInverse3(L);
  t.log_det = 2.0 * (std::log(L(0, 0)) + std::log(L(1, 1)) + std::log(L(2, 2)));
  return t;
}

// EM over N×3 CV_64F samples, K components, from the k-means++ partition cv::ml::EM starts
// from; the same E step (log-sum-exp responsibilities), M step (weighted means and scatter,
// components below N·DBL_EPSILON of weight take the lightest live component's parameters,
// eigenvalues at least DBL_EPSILON) and stopping rule (at most max_iterations E steps; stop
// when the log-likelihood falls or gains less than epsilon·|LL|). False where cv::ml::EM's
// training would fail (a k-means cluster empty, or no finite likelihood).
bool trainEmMop(const cv::Mat& data, int K, const ColorGmmOptions& o, std::uint64_t seed,
                std::vector<double>& weights, std::vector<cv::Vec3d>& means,
                std::vector<cv::Matx33d>& covs) {
  constexpr double kMinEig = std::numeric_limits<double>::epsilon();
  const int n = data.rows;
  const cv::Vec3d* x = data.ptr<cv::Vec3d>();
  // k-means++ partition exactly as cv::ml::EM's clusterTrainSamples makes it.
  cv::Mat data32, labels, centers32;
  data.convertTo(data32, CV_32F);
  {
    ScopedCvRng rng(seed);
    cv::kmeans(data32, K, labels, cv::TermCriteria(cv::TermCriteria::COUNT, 10, 0.5), 10,
               cv::KMEANS_PP_CENTERS, centers32);
  }
  weights.assign(K, 0.0);
  means.assign(K, cv::Vec3d());
  covs.assign(K, cv::Matx33d::zeros());
  for (int k = 0; k < K; ++k)
    means[k] =
        cv::Vec3d(centers32.at<float>(k, 0), centers32.at<float>(k, 1), centers32.at<float>(k, 2));
  std::vector<int> count(K, 0);
  for (int i = 0; i < n; ++i) {
    const int k = labels.at<int>(i);
    const cv::Vec3d d = x[i] - means[k];
    covs[k] += d * d.t();
    ++count[k];
  }
  for (int k = 0; k < K; ++k) {
    if (count[k] == 0) return false;
    covs[k] *= 1.0 / count[k];
    weights[k] = static_cast<double>(count[k]) / n;
    if (o.covariance == CovarianceShape::kSpherical) {
      // cv::ml::EM starts a spherical component at Σ's largest eigenvalue.
      cv::Mat values;
      cv::eigen(cv::Mat(0.5 * (covs[k] + covs[k].t())), values);
      covs[k] = cv::Matx33d::eye() * std::max(values.at<double>(0), kMinEig);
    } else if (o.covariance == CovarianceShape::kDiagonal) {
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          if (r != c) covs[k](r, c) = 0;
    }
  }

  std::vector<double> resp(static_cast<std::size_t>(n) * K);
  std::vector<double> lwd(K);
  std::vector<EStepTerms> terms(K);
  double ll = 0, prev_ll = 0;
  for (int iter = 0;; ++iter) {
    // E step.
    for (int k = 0; k < K; ++k) {
      terms[k] = eStepTerms(covs[k], o.covariance);
      lwd[k] = std::log(weights[k]) - 0.5 * terms[k].log_det;
    }
    ll = 0;
    for (int i = 0; i < n; ++i) {
      double* p = &resp[static_cast<std::size_t>(i) * K];
      double best = -std::numeric_limits<double>::infinity();
      for (int k = 0; k < K; ++k) {
        const cv::Vec3d d = x[i] - means[k];
        const cv::Matx33d& A = terms[k].inv_chol;
        const double y0 = A(0, 0) * d[0];
        const double y1 = A(1, 0) * d[0] + A(1, 1) * d[1];
        const double y2 = A(2, 0) * d[0] + A(2, 1) * d[1] + A(2, 2) * d[2];
        p[k] = lwd[k] - 0.5 * (y0 * y0 + y1 * y1 + y2 * y2);
        best = std::max(best, p[k]);
      }
      double sum = 0;
      for (int k = 0; k < K; ++k) sum += (p[k] = std::exp(p[k] - best));
      for (int k = 0; k < K; ++k) p[k] /= sum;
      ll += std::log(sum) + best - 1.5 * kLog2Pi;
    }
    if (iter >= o.max_iterations - 1) break;
    const double gain = ll - prev_ll;
    if (iter != 0 &&
        (gain < -std::numeric_limits<double>::epsilon() || gain < o.epsilon * std::abs(ll)))
      break;
    // M step.
    const double min_pos_weight = n * std::numeric_limits<double>::epsilon();
    std::vector<double> nk(K, 0.0);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < K; ++k) nk[k] += resp[static_cast<std::size_t>(i) * K + k];
    int lightest = -1;
    for (int k = 0; k < K; ++k) {
      if (nk[k] <= min_pos_weight) continue;
      if (lightest < 0 || nk[k] < nk[lightest]) lightest = k;
      cv::Vec3d m(0, 0, 0);
      for (int i = 0; i < n; ++i) m += resp[static_cast<std::size_t>(i) * K + k] * x[i];
      means[k] = m * (1.0 / nk[k]);
      cv::Matx33d c = cv::Matx33d::zeros();
      for (int i = 0; i < n; ++i) {
        const cv::Vec3d d = x[i] - means[k];
        const double r = resp[static_cast<std::size_t>(i) * K + k];
        if (o.covariance == CovarianceShape::kFull) {
          c += r * (d * d.t());
        } else {
          for (int e = 0; e < 3; ++e) c(e, e) += r * d[e] * d[e];
        }
      }
      c *= 1.0 / nk[k];
      if (o.covariance == CovarianceShape::kSpherical) {
        const double v = std::max((c(0, 0) + c(1, 1) + c(2, 2)) / 3.0, kMinEig);
        c = cv::Matx33d::eye() * v;
      } else if (o.covariance == CovarianceShape::kDiagonal) {
        for (int e = 0; e < 3; ++e) c(e, e) = std::max(c(e, e), kMinEig);
      }
      covs[k] = c;
    }
    if (lightest < 0) return false;
    for (int k = 0; k < K; ++k) {
      if (nk[k] <= min_pos_weight) {
        means[k] = means[lightest];
        covs[k] = covs[lightest];
      }
      weights[k] = nk[k] / n;
    }
    prev_ll = ll;
  }
  return ll > -std::numeric_limits<double>::max() / 10000.0;
}

// cv::ml::EM (the peer): every component's weight, mean and covariance as trained.
bool trainEmOpenCv(const cv::Mat& data, int K, const ColorGmmOptions& o, std::uint64_t seed,
                   std::vector<double>& weights, std::vector<cv::Vec3d>& means,
                   std::vector<cv::Matx33d>& covs) {
  auto em = cv::ml::EM::create();
  em->setClustersNumber(K);
  em->setCovarianceMatrixType(emCovType(o.covariance));
  em->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS,
                                       o.max_iterations, o.epsilon));
  {
    ScopedCvRng rng(seed);
    if (!em->trainEM(data, cv::noArray(), cv::noArray(), cv::noArray())) return false;
  }
  const cv::Mat w = em->getWeights();
  const cv::Mat m = em->getMeans();
  std::vector<cv::Mat> c;
  em->getCovs(c);
  for (int i = 0; i < K; ++i) {
    weights.push_back(w.at<double>(0, i));
    means.emplace_back(m.at<double>(i, 0), m.at<double>(i, 1), m.at<double>(i, 2));
    cv::Matx33d ci;
    c[i].convertTo(cv::Mat(3, 3, CV_64F, ci.val), CV_64F);
    covs.push_back(ci);
  }
  return true;
}

}  // namespace

void ColorGmmOptions::validate() const {
  requireField(components >= 1 && components <= 64, "ColorGmmOptions.components", components,
               "must be in [1, 64]");
  requireField(max_iterations >= 1, "ColorGmmOptions.max_iterations", max_iterations,
               "must be >= 1");
  requireField(std::isfinite(epsilon) && epsilon > 0, "ColorGmmOptions.epsilon", epsilon,
               "must be > 0");
  requireField(std::isfinite(min_variance) && min_variance >= 0, "ColorGmmOptions.min_variance",
               min_variance, "must be >= 0");
  (void)shapeName(covariance);
  requireField(trainer == GmmTrainer::kMop || trainer == GmmTrainer::kOpenCv,
               "ColorGmmOptions.trainer", static_cast<int>(trainer), "must be kMop or kOpenCv");
}

ColorGmm::Component ColorGmm::prepare(double weight, const cv::Vec3d& mean,
                                      const cv::Matx33d& cov) {
  cv::Matx33d L;
  if (!cholesky3(cov, L)) throw InvalidArgument("ColorGmm: covariance is not positive definite");
  const cv::Matx33d Li = lowerInverse3(L);
  Component comp;
  comp.weight = weight;
  comp.mean = mean;
  comp.cov = cov;
  comp.inv_chol = Li;
  // log(w_k / sqrt|2πΣ_k|) with |Σ_k| = (L00 L11 L22)², Eq. (4).
  const double log_det = 2.0 * (std::log(L(0, 0)) + std::log(L(1, 1)) + std::log(L(2, 2)));
  comp.log_norm = std::log(weight) - 0.5 * (3.0 * kLog2Pi + log_det);
  return comp;
}

ColorGmm ColorGmm::fromParameters(const std::vector<double>& weights,
                                  const std::vector<cv::Vec3d>& means,
                                  const std::vector<cv::Matx33d>& covariances) {
  if (weights.empty() || weights.size() != means.size() || weights.size() != covariances.size())
    throw InvalidArgument(
        "ColorGmm::fromParameters: weights, means and covariances must be "
        "non-empty and of equal length (got " +
        std::to_string(weights.size()) + ", " + std::to_string(means.size()) + ", " +
        std::to_string(covariances.size()) + ")");
  double sum = 0;
  for (double w : weights) {
    requireField(std::isfinite(w) && w > 0, "ColorGmm weight", w, "must be > 0");
    sum += w;
  }
  requireField(std::abs(sum - 1.0) < 1e-6, "ColorGmm sum of weights", sum, "must be 1");
  ColorGmm g;
  for (std::size_t k = 0; k < weights.size(); ++k)
    g.components_.push_back(prepare(weights[k], means[k], covariances[k]));
  return g;
}

ColorGmm ColorGmm::train(const cv::Mat& samples, const ColorGmmOptions& options,
                         std::uint64_t seed) {
  options.validate();
  if (samples.empty() || samples.rows == 0) throw DataError("ColorGmm::train: no samples");
  if (samples.cols != 3 || samples.channels() != 1 ||
      (samples.type() != CV_32F && samples.type() != CV_64F))
    throw DataError("ColorGmm::train: samples must be N×3 CV_32F or CV_64F (got " +
                    std::to_string(samples.rows) + "×" + std::to_string(samples.cols) + ", type " +
                    std::to_string(samples.type()) + ")");
  cv::Mat data;
  samples.convertTo(data, CV_64F);
  if (!cv::checkRange(data))
    throw DataError("ColorGmm::train: samples contain NaN or infinite values");

  const int n = data.rows;
  const int k = std::min(options.components, n);
  std::vector<double> weights;
  std::vector<cv::Vec3d> means;
  std::vector<cv::Matx33d> covs;
  bool trained = false;
  if (k > 1) {
    try {
      trained = options.trainer == GmmTrainer::kMop
                    ? trainEmMop(data, k, options, seed, weights, means, covs)
                    : trainEmOpenCv(data, k, options, seed, weights, means, covs);
    } catch (const cv::Exception&) {
      trained = false;  // e.g. k-means could not form k distinct clusters
    }
    // Drop the components EM emptied.
    std::size_t kept = 0;
    for (std::size_t i = 0; trained && i < weights.size(); ++i)
      if (weights[i] > 0) {
        weights[kept] = weights[i], means[kept] = means[i], covs[kept] = covs[i];
        ++kept;
      }
    weights.resize(kept), means.resize(kept), covs.resize(kept);
  }
  if (!trained || weights.empty()) {
    // One component (K = 1 requested, a single sample, or samples so degenerate that EM's
    // k-means initialisation cannot split them): the maximum-likelihood Gaussian, which is
    // what EM converges to for K = 1.
    weights.assign(1, 1.0);
    cv::Mat cov, mu;
    cv::calcCovarMatrix(data, cov, mu, cv::COVAR_NORMAL | cv::COVAR_ROWS | cv::COVAR_SCALE, CV_64F);
    means.assign(1, cv::Vec3d(mu.at<double>(0), mu.at<double>(1), mu.at<double>(2)));
    cv::Matx33d ci;
    cov.copyTo(cv::Mat(3, 3, CV_64F, ci.val));
    if (options.covariance != CovarianceShape::kFull) {
      const double tr = (ci(0, 0) + ci(1, 1) + ci(2, 2)) / 3.0;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          if (r != c) ci(r, c) = 0;
      if (options.covariance == CovarianceShape::kSpherical)
        for (int r = 0; r < 3; ++r) ci(r, r) = tr;
    }
    covs.assign(1, ci);
  }
  double wsum = 0;
  for (double w : weights) wsum += w;
  ColorGmm g;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    cv::Matx33d c = covs[i];
    for (int d = 0; d < 3; ++d) c(d, d) += options.min_variance;
    // A flat region with min_variance = 0 would leave Σ singular; the smallest regulariser
    // that keeps the Cholesky factor finite.
    const double floor_var = 1e-6;
    for (int d = 0; d < 3; ++d) c(d, d) = std::max(c(d, d), floor_var);
    g.components_.push_back(prepare(weights[i] / wsum, means[i], c));
  }
  return g;
}

double ColorGmm::logLikelihood(const cv::Vec3f& lab) const {
  if (components_.empty()) throw DataError("ColorGmm::logLikelihood: model is not trained");
  double terms[64];
  double best = -std::numeric_limits<double>::infinity();
  const int K = components();
  for (int k = 0; k < K; ++k) {
    const Component& c = components_[k];
    const double d0 = lab[0] - c.mean[0], d1 = lab[1] - c.mean[1], d2 = lab[2] - c.mean[2];
    const cv::Matx33d& A = c.inv_chol;
    const double y0 = A(0, 0) * d0;
    const double y1 = A(1, 0) * d0 + A(1, 1) * d1;
    const double y2 = A(2, 0) * d0 + A(2, 1) * d1 + A(2, 2) * d2;
    // Eq. (4): log w_k - ½ log|2πΣ_k| - ½ (I-μ_k)ᵀ Σ_k⁻¹ (I-μ_k).
    terms[k] = c.log_norm - 0.5 * (y0 * y0 + y1 * y1 + y2 * y2);
    best = std::max(best, terms[k]);
  }
  double s = 0;
  for (int k = 0; k < K; ++k) s += std::exp(terms[k] - best);
  return best + std::log(s);
}

cv::Mat ColorGmm::logLikelihood(const cv::Mat& lab) const {
  if (components_.empty()) throw DataError("ColorGmm::logLikelihood: model is not trained");
  if (lab.type() != CV_32FC3)
    throw DataError("ColorGmm::logLikelihood: image must be CV_32FC3 L*a*b* (got type " +
                    std::to_string(lab.type()) + ")");
  cv::Mat out(lab.size(), CV_32F);
  const int K = components();
  // Component constants as floats, laid out for the inner loop.
  struct FC {
    float m0, m1, m2, a00, a10, a11, a20, a21, a22, ln;
  };
  std::vector<FC> fc(K);
  for (int k = 0; k < K; ++k) {
    const Component& c = components_[k];
    const cv::Matx33d& A = c.inv_chol;
    fc[k] = {float(c.mean[0]), float(c.mean[1]), float(c.mean[2]), float(A(0, 0)),
             float(A(1, 0)),   float(A(1, 1)),   float(A(2, 0)),   float(A(2, 1)),
             float(A(2, 2)),   float(c.log_norm)};
  }
  float terms[64];
  for (int r = 0; r < lab.rows; ++r) {
    const cv::Vec3f* in = lab.ptr<cv::Vec3f>(r);
    float* o = out.ptr<float>(r);
    for (int x = 0; x < lab.cols; ++x) {
      const cv::Vec3f p = in[x];
      float best = -std::numeric_limits<float>::infinity();
      for (int k = 0; k < K; ++k) {
        const FC& c = fc[k];
        const float d0 = p[0] - c.m0, d1 = p[1] - c.m1, d2 = p[2] - c.m2;
        const float y0 = c.a00 * d0;
        const float y1 = c.a10 * d0 + c.a11 * d1;
        const float y2 = c.a20 * d0 + c.a21 * d1 + c.a22 * d2;
        terms[k] = c.ln - 0.5f * (y0 * y0 + y1 * y1 + y2 * y2);  // Eq. (4), log domain
        best = std::max(best, terms[k]);
      }
      float s = 0;
      for (int k = 0; k < K; ++k) s += std::exp(terms[k] - best);
      o[x] = best + std::log(s);
    }
  }
  return out;
}

cv::Mat bgrToLab(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw DataError("bgrToLab: image must be a non-empty CV_8UC3 BGR image (got type " +
                    std::to_string(bgr.type()) + ", " + std::to_string(bgr.cols) + "×" +
                    std::to_string(bgr.rows) + ")");
  cv::Mat lab8;
  cvtBgrToLab(bgr, lab8);
  // OpenCV's 8-bit Lab: L·255/100, a + 128, b + 128.
  cv::Mat lab(bgr.size(), CV_32FC3);
  for (int r = 0; r < bgr.rows; ++r) {
    const cv::Vec3b* in = lab8.ptr<cv::Vec3b>(r);
    cv::Vec3f* o = lab.ptr<cv::Vec3f>(r);
    for (int x = 0; x < bgr.cols; ++x)
      o[x] = cv::Vec3f(in[x][0] * (100.0f / 255.0f), in[x][1] - 128.0f, in[x][2] - 128.0f);
  }
  return lab;
}

}  // namespace mop::segment
