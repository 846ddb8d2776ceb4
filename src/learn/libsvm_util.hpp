#pragma once
// Private helpers around the libsvm C API.

#include <libsvm/svm.h>

#include <memory>
#include <vector>

#include "mop/learn/svm.hpp"

namespace mop::learn::detail {

struct SvmModelDeleter {
  void operator()(svm_model* m) const { svm_free_and_destroy_model(&m); }
};
using SvmModelPtr = std::unique_ptr<svm_model, SvmModelDeleter>;

//! libsvm's sparse rows for a dense matrix (zeros skipped, index 1-based, −1 terminated).
class SvmNodes {
 public:
  explicit SvmNodes(const FeatureMatrix& x);
  svm_node* row(int i) const {
    return const_cast<svm_node*>(&nodes_[start_[static_cast<std::size_t>(i)]]);
  }
  int rows() const { return static_cast<int>(start_.size()); }

 private:
  std::vector<svm_node> nodes_;
  std::vector<std::size_t> start_;
};

//! C-SVC / RBF parameters; `weights` (label +1 weight) must outlive the returned struct.
svm_parameter makeParameter(const RbfSvmOptions& o, double positive_weight, int* weight_label,
                            double* weight);

//! Trains on the rows `idx` of `nodes` with labels ±1. Returns null when one class is absent.
//! The model references `nodes`, which must outlive it.
SvmModelPtr trainSubset(const SvmNodes& nodes, const std::vector<bool>& positive,
                        const std::vector<int>& idx, const RbfSvmOptions& o);

//! Decision value oriented so that > 0 means positive (label +1).
double orientedDecision(const svm_model* m, const svm_node* x);

//! Silences libsvm's console output (once per process).
void silenceLibsvm();

}  // namespace mop::learn::detail
