#pragma once
//! \file composite.hpp
//! The composite classifier of sec. 2.5 (Fig. 15).
//!
//! Layer 1 (SvmBank): one RBF SVM per descriptor and per class, one-vs-rest (n × d SVMs),
//! features scaled to [−1, 1] per dimension, C and γ chosen per SVM by the libsvm-guide grid
//! search with object-wise k-fold cross-validation on the training set only (sec. 2.5.1).
//!
//! Layer 2 (FusionLayer): one multilayer perceptron per class that takes that class's SVM
//! outputs of the descriptors of a mode (4 for 2D or 3D, 8 for 2D + 3D, or any subset) and
//! outputs a confidence in [−1, 1]; the hidden structure is chosen per class by
//! cross-validation (sec. 2.5.2). The SVM outputs that train the MLPs are out-of-fold: each
//! comes from an SVM trained without the object the sample belongs to. By default each class's
//! MLP is a bag of 16 MLPs of the chosen structure, each trained on a random half of the
//! training objects, whose outputs are averaged (FusionOptions::bags; 1 = the single MLP of the
//! dissertation): on the development dataset the single per-class MLPs were unstable (step-like
//! outputs fitted to a few training objects) and bagging raised 2D and 3D by 5–10 points.
//!
//! The MLPs see at prediction time the same kind of SVM output they were trained on: per
//! descriptor and class the k SVMs of the out-of-fold folds (each trained on (k−1)/k of the
//! training objects with the grid search's C and γ) form a committee whose mean decision value
//! feeds layer 2. Because the members share γ, the mean is itself one kernel expansion (the
//! members' α_i y_i averaged per training sample), so it costs about one SVM. An SVM trained
//! on all training samples would answer unseen objects on another scale than the out-of-fold
//! SVMs did (measured in docs/categorization.md: the fused accuracy fell below the single
//! descriptors'); it is still trained and is the single-descriptor classifier (Fig. 17).
//!
//! Decision: the class whose MLP output is highest; that output is the confidence.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mop/core/json.hpp"
#include "mop/core/progress.hpp"
#include "mop/learn/archive.hpp"
#include "mop/learn/mlp.hpp"
#include "mop/learn/scaling.hpp"
#include "mop/learn/svm.hpp"

namespace mop::classify {

using learn::FeatureMatrix;

//! Training data for the composite classifier: d descriptor matrices over the same samples.
struct TrainingSet {
  std::vector<std::string> class_names;       //!< n classes; labels index this
  std::vector<std::string> descriptor_names;  //!< d descriptors; features index this
  std::vector<FeatureMatrix> features;        //!< d matrices, samples × dim (unscaled)
  std::vector<int> labels;                    //!< class index per sample
  std::vector<int> groups;                    //!< object id per sample (object-wise CV folds)
  //! DataError naming the problem: sizes, non-finite values, classes without samples.
  void validate() const;
  std::size_t samples() const { return labels.size(); }
};

struct SvmBankOptions {
  learn::GridSearchOptions grid;  //!< the libsvm guide's grid by default
  //! Folds (object-wise, stratified by class, shared by all SVMs of the bank) of the
  //! out-of-fold SVM outputs for layer 2; their SVMs form the committee.
  int oof_folds = 5;
  std::uint64_t seed = 1;
  int threads = 0;  //!< OpenMP threads over (descriptor, class) pairs; 0 = all
  void validate() const;
  //! `--quick` (mop train, mop experiment categorization): a coarse grid (log2 steps of 4, no
  //! fine stage, 3 folds) and 5 out-of-fold folds for the committee.
  static SvmBankOptions quick();
};

//! Layer 1: n × d one-vs-rest RBF SVMs. Per descriptor the support vectors of all classes are
//! pooled, so a prediction computes each distance ‖x − s‖² once.
class SvmBank {
 public:
  struct ClassSvm {
    std::vector<int> pool_index;  //!< rows of the descriptor's pool
    std::vector<double> coef;     //!< α_i y_i (positive = member)
    double rho = 0, C = 0, gamma = 0;
    double cv_balanced_accuracy = 0;  //!< grid-search score of the chosen (C, γ)
    //! The committee of the out-of-fold SVMs (same C, γ): mean decision value
    //! Σ_i committee_coef_i K(s_i, x) − committee_rho. Empty when trained without `oof`.
    std::vector<int> committee_pool_index;
    std::vector<double> committee_coef;
    double committee_rho = 0;
    int committee_members = 0;  //!< folds whose SVM could be trained
  };
  struct DescriptorSvms {
    std::string name;
    learn::FeatureScaler scaler;
    FeatureMatrix pool;  //!< scaled support vectors
    std::vector<ClassSvm> classes;
  };

  //! Trains the bank; `oof` receives per descriptor a samples × classes matrix of out-of-fold
  //! decision values (for layer 2) and the committees are kept (without `oof` neither is
  //! computed). `progress` (optional) advances once per SVM.
  static SvmBank train(const TrainingSet& data, const SvmBankOptions& options,
                       std::vector<Eigen::MatrixXd>* oof, Progress* progress = nullptr);

  //! Decision values of every class for descriptor `d` on one raw (unscaled) vector (the SVMs
  //! trained on all samples).
  std::vector<double> decisions(int d, const float* raw) const;
  //! Both outputs at once: the full SVMs' decisions and, when the bank has committees, the
  //! committees' mean decisions (else `committee` is cleared). Kernel values are shared.
  void evaluate(int d, const float* raw, std::vector<double>* full,
                std::vector<double>* committee) const;
  //! True when every SVM has a committee (trained with `oof`).
  bool hasCommittees() const;
  //! samples × classes decision values for descriptor `d`.
  Eigen::MatrixXd decisions(int d, const FeatureMatrix& raw) const;

  int classes() const { return static_cast<int>(class_names_.size()); }
  int descriptors() const { return static_cast<int>(descriptors_.size()); }
  const std::vector<std::string>& classNames() const { return class_names_; }
  const DescriptorSvms& descriptor(int d) const {
    return descriptors_[static_cast<std::size_t>(d)];
  }
  //! Index of a descriptor by name, −1 when absent.
  int descriptorIndex(const std::string& name) const;
  //! Chosen parameters and SV counts as JSON (for `mop info`).
  Json summary() const;

  void save(learn::ArchiveWriter& w) const;
  static SvmBank load(learn::ArchiveReader& r);

 private:
  std::vector<std::string> class_names_;
  std::vector<DescriptorSvms> descriptors_;
};

//! Temperature T of the softmax p_c = exp(s_c / T) / Σ_k exp(s_k / T) that minimises the mean
//! negative log-likelihood of `labels` under `scores` (samples × classes), searched on log T in
//! [0.005, 20] (temperature scaling, Guo et al. 2017). InvalidArgument for empty or mismatched
//! input.
double fitSoftmaxTemperature(const Eigen::MatrixXd& scores, const std::vector<int>& labels);
//! The softmax of `scores` at temperature `t` (sums to 1).
std::vector<float> softmaxProbabilities(const std::vector<float>& scores, double t);

struct FusionOptions {
  //! Candidate hidden structures; the best by per-class CV is used (sec. 2.5.2).
  std::vector<std::vector<int>> candidates = learn::defaultMlpCandidates();
  int folds = 3;  //!< CV folds of the structure selection
  learn::MlpOptions mlp;
  //! MLPs per class (bagging over training objects; their outputs are averaged). 1 = the
  //! dissertation's single MLP per class, trained on all samples. More than 1: each MLP of the
  //! chosen structure is trained on the samples of a random subset of the training objects
  //! (each kept with probability `bag_fraction`); chosen on the development dataset
  //! (docs/categorization.md, "Layer 2").
  int bags = 16;
  double bag_fraction = 0.5;
  std::uint64_t seed = 1;
  int threads = 0;  //!< OpenMP threads over classes; 0 = all
  void validate() const;
};

//! Training rows of one MLP of class `c`'s bag: every training object (`groups`) is kept with
//! probability `fraction` — whole objects, so a bag never sees part of an object — and at least
//! one object of class `c` and one of another class are always kept. Deterministic in `seed`.
std::vector<int> fusionBagRows(const std::vector<int>& labels, const std::vector<int>& groups,
                               int c, double fraction, std::uint64_t seed);

//! Layer 2 for one mode: per class an MLP (or a bag of MLPs) over the class's SVM outputs of
//! `descriptors`.
class FusionLayer {
 public:
  //! `descriptors` index the bank; `oof` as produced by SvmBank::train.
  static FusionLayer train(const std::vector<Eigen::MatrixXd>& oof, const std::vector<int>& labels,
                           const std::vector<int>& groups, const std::vector<int>& descriptors,
                           int classes, const FusionOptions& options);
  //! Per-class outputs in [−1, 1] given the committee decisions of the bank (`svm[d][c]`, all
  //! descriptors).
  std::vector<float> scores(const std::vector<std::vector<double>>& svm) const;
  const std::vector<int>& descriptors() const { return descriptors_; }
  //! Hidden structure chosen per class.
  std::vector<std::vector<int>> structures() const;
  //! MLPs per class (FusionOptions::bags at training).
  int bags() const { return mlps_.empty() ? 0 : static_cast<int>(mlps_.front().size()); }
  //! Class probabilities of `scores` (from scores()): softmax at the layer's fitted temperature.
  std::vector<float> probabilities(const std::vector<float>& scores) const {
    return softmaxProbabilities(scores, temperature_);
  }
  //! How the probabilities were calibrated: temperature, method ("out-of-bag": on each training
  //! sample the mean of the bag's MLPs that did not see its object; "in-sample" for a single
  //! MLP, which is over-confident), the samples and the NLL at T = 1 and at the fitted T.
  Json calibration() const;
  void save(learn::ArchiveWriter& w) const;
  static FusionLayer load(learn::ArchiveReader& r);

 private:
  std::vector<int> descriptors_;
  std::vector<std::vector<learn::Mlp>> mlps_;  // per class: the bag (size FusionOptions::bags)
  double temperature_ = 1.0;
  std::string calibration_method_ = "none";
  int calibration_samples_ = 0;
  double nll_unit_ = 0, nll_fitted_ = 0;
};

//! One classified view.
struct Prediction {
  int label = -1;             //!< argmax of scores
  float confidence = 0;       //!< scores[label], in [−1, 1]
  std::vector<float> scores;  //!< MLP output per class
  //! Calibrated class probabilities (softmax of `scores` at the mode's fitted temperature; sum 1).
  std::vector<float> probabilities;
};

//! The whole classifier: a bank plus one fusion layer per mode ("2d", "3d", "2d+3d", or a
//! custom name for a descriptor subset).
class CompositeClassifier {
 public:
  //! Modality of each descriptor in `data`, "2d" or "3d", selects the descriptors of the
  //! standard modes; `modes` maps mode names to descriptor-name lists (empty map = the modes
  //! that the descriptors allow: "2d", "3d" and "2d+3d").
  static CompositeClassifier train(const TrainingSet& data,
                                   const std::map<std::string, std::string>& modality,
                                   std::map<std::string, std::vector<std::string>> modes,
                                   const SvmBankOptions& bank_options,
                                   const FusionOptions& fusion_options,
                                   Progress* progress = nullptr);
  //! Standard modes for descriptor modalities: "2d", "3d", "2d+3d" where non-empty.
  static std::map<std::string, std::vector<std::string>> standardModes(
      const std::vector<std::string>& descriptor_names,
      const std::map<std::string, std::string>& modality);

  //! `raw[d]` points at descriptor d's vector (bank order; only the mode's are read).
  Prediction predict(const std::string& mode, const std::vector<const float*>& raw) const;
  //! All bank outputs for one view: `full[d][c]` (single-descriptor SVMs) and
  //! `committee[d][c]` (layer 2's inputs); descriptors whose `raw` is null stay empty.
  struct BankDecisions {
    std::vector<std::vector<double>> full, committee;
  };
  BankDecisions bankDecisions(const std::vector<const float*>& raw) const;
  //! Fusion of precomputed bank outputs (reads `committee`).
  Prediction fuse(const std::string& mode, const BankDecisions& svm) const;

  const SvmBank& bank() const { return bank_; }
  const std::map<std::string, FusionLayer>& modes() const { return modes_; }
  bool hasMode(const std::string& m) const { return modes_.count(m) > 0; }
  //! The mode with the most descriptors ("2d+3d" when present).
  std::string defaultMode() const;
  Json summary() const;

  void save(learn::ArchiveWriter& w) const;
  static CompositeClassifier load(learn::ArchiveReader& r);

 private:
  SvmBank bank_;
  std::map<std::string, FusionLayer> modes_;
};

}  // namespace mop::classify
