#pragma once
//! \file mlp.hpp
//! Multilayer perceptrons through OpenCV ml ANN_MLP (sec. 2.5.2): symmetric sigmoid units
//! f(x) = (1 − e^{−x}) / (1 + e^{−x}) (ANN_MLP::SIGMOID_SYM with α = β = 1), so every output
//! lies in [−1, 1], trained by RPROP on targets ±1 without output rescaling. Inputs are
//! standardised by OpenCV from the training data. The number of hidden layers and nodes is
//! chosen by cross-validation (selectMlpStructure). Training and batch prediction are OpenCV's;
//! the one-row predict runs the same forward pass on the trained weights without OpenCV's
//! per-call allocations (tested equal to OpenCV's to 1e-6).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mop/learn/archive.hpp"
#include "mop/learn/types.hpp"

namespace mop::learn {

struct MlpOptions {
  std::vector<int> hidden = {8};  //!< nodes per hidden layer (empty = no hidden layer)
  int max_iterations = 300;       //!< RPROP epochs
  double epsilon = 1e-6;          //!< stop when the error changes less than this
  //! Weight samples so that positives and negatives (target > 0 / < 0) of a single-output
  //! problem carry equal total weight (one-vs-rest inputs are 1 : n−1). Above OpenCV's RPROP
  //! chunk (65536 / (2 · Σ layer sizes) samples), where OpenCV 4.6 misapplies sample weights,
  //! the smaller class is replicated round(larger / smaller) times instead.
  bool balance_classes = true;
  // No seed: OpenCV initialises ANN_MLP weights from a fixed internal seed, so training is
  // deterministic for given data (tested).
  void validate() const;
};

class Mlp {
 public:
  Mlp();
  ~Mlp();
  Mlp(const Mlp&);
  Mlp& operator=(const Mlp&);
  Mlp(Mlp&&) noexcept;
  Mlp& operator=(Mlp&&) noexcept;

  //! Trains on rows of `x` with targets `y` (rows × outputs, values in [−1, 1]).
  static Mlp train(const FeatureMatrix& x, const FeatureMatrix& y, const MlpOptions& options);
  //! Outputs for one input row (inputs() values), each in [−1, 1].
  std::vector<float> predict(const float* x) const;
  FeatureMatrix predict(const FeatureMatrix& x) const;
  int inputs() const;
  int outputs() const;
  const std::vector<int>& hidden() const { return hidden_; }
  bool empty() const;

  void save(ArchiveWriter& w) const;
  static Mlp load(ArchiveReader& r);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<int> hidden_;
};

//! Candidate hidden structures tried by selectMlpStructure (documented in docs/learn.md).
std::vector<std::vector<int>> defaultMlpCandidates();

struct MlpSelection {
  std::vector<int> hidden;       //!< the chosen structure
  std::vector<double> cv_error;  //!< weighted held-out MSE per candidate
  std::vector<std::vector<int>> candidates;
};

//! Chooses the hidden structure with the lowest (class-balanced) held-out mean squared error in
//! k-fold cross-validation over `groups` (stratified group folds; empty = sample-wise).
//! Ties go to the smaller network.
MlpSelection selectMlpStructure(const FeatureMatrix& x, const FeatureMatrix& y,
                                const std::vector<int>& groups,
                                const std::vector<std::vector<int>>& candidates,
                                const MlpOptions& base, int folds, std::uint64_t seed);

}  // namespace mop::learn
