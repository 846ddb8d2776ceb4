#pragma once
//! \file svm.hpp
//! Binary RBF support vector machines trained with libsvm (C-SVC), and the C/γ grid search of
//! the libsvm guide by cross-validation (sec. 2.5.1: "SVM parameters are optimized through
//! cross-validation on the training set").
//!
//! A trained BinarySvm holds its decision function
//!   f(x) = Σ_i α_i y_i K(s_i, x) − ρ,   K(s, x) = exp(−γ ‖s − x‖²)
//! with the sign oriented so that f(x) > 0 means "member of the positive class". The model is
//! evaluated from its support vectors directly (checked against libsvm's svm_predict_values in
//! the tests), which lets a bank of SVMs trained on the same samples share kernel evaluations.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "mop/learn/archive.hpp"
#include "mop/learn/types.hpp"

struct svm_model;  // libsvm

namespace mop::learn {

//! Parameters of one C-SVC training run.
struct RbfSvmOptions {
  double C = 1.0;        //!< soft-margin cost
  double gamma = 0.125;  //!< RBF width γ [1 / (scaled feature unit)²]
  //! Weight the positive class by n_negative / n_positive (one-vs-rest problems are 1 : n−1;
  //! without it a low-C SVM answers "negative" for everything).
  bool balance_classes = true;
  bool probability = false;  //!< also fit libsvm's Platt sigmoid (5-fold internal CV, slower)
  double cache_mb = 100;     //!< libsvm kernel cache [MB]
  double eps = 1e-3;         //!< libsvm stopping tolerance
  void validate() const;
};

//! RBF kernel matrices of one (scaled) sample matrix, precomputed for libsvm's
//! PRECOMPUTED kernel type. The pairwise squared distances D_ij = ‖x_i‖² + ‖x_j‖² − 2 x_i·x_j
//! are computed once, in double, the way libsvm's own RBF kernel computes them; the kernel
//! K = exp(−γ D) is built per γ on first use. Every SVM trained on rows of the same matrix —
//! all classes, C values and folds of a grid search, the out-of-fold committees, the final SVMs
//! — then looks kernel values up instead of recomputing them (each libsvm training otherwise
//! evaluates up to n² d-dimensional kernels of its own). Thread-safe; keeps the most recently
//! used kernel matrices within `budget_mb` (one takes 16 (n + 2) n bytes).
class RbfKernelCache {
 public:
  explicit RbfKernelCache(const FeatureMatrix& x, double budget_mb = 1024);
  ~RbfKernelCache();
  RbfKernelCache(const RbfKernelCache&) = delete;
  RbfKernelCache& operator=(const RbfKernelCache&) = delete;

  const FeatureMatrix& samples() const;
  Eigen::Index rows() const;
  //! K(x_i, x_j) at γ, from the cached matrix (built if needed).
  double value(double gamma, Eigen::Index i, Eigen::Index j) const;
  //! Kernel matrices built so far (for tests of the sharing).
  std::size_t built() const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

class BinarySvm {
 public:
  BinarySvm() = default;
  //! Trains on rows of `x` (already scaled) with labels `positive[i]`. Throws DataError when
  //! either class is empty, InvalidArgument for bad options.
  static BinarySvm train(const FeatureMatrix& x, const std::vector<bool>& positive,
                         const RbfSvmOptions& options);
  //! Trains on the rows `rows` of the cache's samples, with labels `positive[t]` for row
  //! rows[t]; supportIndices() then index into `rows`. Same model as train() on those rows.
  static BinarySvm train(const RbfKernelCache& kernels, const std::vector<int>& rows,
                         const std::vector<bool>& positive, const RbfSvmOptions& options);

  //! f(x) of the header comment; `x` has dim() values.
  double decision(const float* x) const;
  //! Decision values of every row.
  std::vector<double> decision(const FeatureMatrix& x) const;
  //! P(positive | x) from the Platt sigmoid 1 / (1 + exp(A f + B)); requires hasProbability().
  double probability(const float* x) const;
  //! Platt probability of a decision value (requires hasProbability()).
  double probabilityOfDecision(double f) const;
  bool hasProbability() const { return prob_a_.has_value(); }

  int dim() const { return static_cast<int>(sv_.cols()); }
  int supportVectorCount() const { return static_cast<int>(sv_.rows()); }
  const FeatureMatrix& supportVectors() const { return sv_; }
  //! α_i y_i, oriented so that positive = member.
  const std::vector<double>& coefficients() const { return coef_; }
  double rho() const { return rho_; }
  double C() const { return c_; }
  double gamma() const { return gamma_; }
  //! Training-set row of each support vector (0-based).
  const std::vector<int>& supportIndices() const { return sv_index_; }
  bool empty() const { return sv_.rows() == 0 && coef_.empty() && rho_ == 0.0; }

  void save(ArchiveWriter& w) const;
  static BinarySvm load(ArchiveReader& r);

  //! Decision value computed by libsvm itself (svm_predict_values) from a model rebuilt from
  //! this one; for cross-checks in tests.
  double libsvmDecision(const float* x) const;

 private:
  static BinarySvm fromLibsvm(const svm_model* m, const FeatureMatrix& x,
                              const std::vector<int>* rows, const RbfSvmOptions& options);
  FeatureMatrix sv_;
  std::vector<double> coef_;
  std::vector<int> sv_index_;
  double rho_ = 0.0, c_ = 0.0, gamma_ = 0.0;
  std::optional<double> prob_a_, prob_b_;
};

//! The grid of the libsvm guide: log2 C ∈ [−5, 15] and log2 γ ∈ [−15, 3] in steps of 2 (coarse),
//! then a fine grid of step `fine_step` within ±`fine_radius` around the best coarse point.
struct GridSearchOptions {
  double log2c_min = -5, log2c_max = 15, log2c_step = 2;
  double log2g_min = -15, log2g_max = 3, log2g_step = 2;
  bool fine = true;          //!< refine around the best coarse point
  double fine_step = 0.5;    //!< step of the fine grid [log2 units]
  double fine_radius = 1.0;  //!< half-width of the fine grid [log2 units]
  int folds = 5;             //!< k of the k-fold cross-validation
  std::uint64_t seed = 1;    //!< fold assignment
  int threads = 0;           //!< OpenMP threads over grid points (0 = all available)
  RbfSvmOptions svm;         //!< everything but C and γ
  void validate() const;
};

//! One evaluated grid point.
struct GridPoint {
  double log2c = 0, log2g = 0;
  double balanced_accuracy = 0;  //!< mean of TPR and TNR of sign(f) on held-out folds
  double auc = 0;                //!< area under the held-out ROC (tie-break)
};

struct GridSearchResult {
  double C = 1, gamma = 1;  //!< the chosen parameters
  GridPoint best;
  std::vector<GridPoint> evaluated;  //!< coarse then fine points, in evaluation order
  //! Held-out decision values at the chosen point (one per sample).
  std::vector<double> heldout_decision;
};

//! Grid search by k-fold cross-validation. `groups` (object ids) keeps all samples of one group
//! in one fold (stratifiedGroupKFold); pass an empty vector for sample-wise stratified folds.
//! The score is the held-out balanced accuracy; ties go to the higher AUC, then smaller C, then
//! smaller γ. Grid points run in parallel (OpenMP) unless called from a parallel region.
GridSearchResult gridSearchRbf(const FeatureMatrix& x, const std::vector<bool>& positive,
                               const std::vector<int>& groups, const GridSearchOptions& options);
//! The same search on the samples of `kernels` (shared by the searches of every class of a
//! one-vs-rest bank, so that each kernel matrix is computed once).
GridSearchResult gridSearchRbf(const RbfKernelCache& kernels, const std::vector<bool>& positive,
                               const std::vector<int>& groups, const GridSearchOptions& options);

//! Held-out decision values of a k-fold cross-validation with fixed parameters (out-of-fold
//! predictions: each value comes from an SVM that did not see the sample). Folds as in
//! gridSearchRbf. A fold whose training side lacks one of the classes gives 0 for its samples
//! only if no SVM can be trained — it never reuses an SVM that saw the sample.
std::vector<double> crossValidatedDecision(const FeatureMatrix& x,
                                           const std::vector<bool>& positive,
                                           const std::vector<int>& groups,
                                           const RbfSvmOptions& options, int folds,
                                           std::uint64_t seed);

}  // namespace mop::learn
