#pragma once
//! \file cross_validation.hpp
//! Fold assignments for k-fold cross-validation. With views of the same object in a data set,
//! folds must be built over objects (groups), otherwise near-identical views of one object land
//! on both sides and the validation score rewards memorising.

#include <cstdint>
#include <vector>

namespace mop::learn {

//! Fold index in [0, k) per sample; samples shuffled with `seed`, folds differ in size by ≤ 1.
std::vector<int> kFold(int n, int k, std::uint64_t seed);

//! Stratified k-fold: every label is spread as evenly as possible over the folds.
std::vector<int> stratifiedKFold(const std::vector<int>& labels, int k, std::uint64_t seed);

//! Stratified group k-fold: all samples of one group (object) share a fold, and the groups of
//! each label are dealt round-robin over the folds in a seeded order, so every fold holds
//! groups of as many labels as possible. Samples of a label with fewer than 2 groups cannot be
//! held out object-wise; they are spread view-wise over the folds instead (so each training
//! fold still has some of them) — see docs/learn.md.
std::vector<int> stratifiedGroupKFold(const std::vector<int>& labels,
                                      const std::vector<int>& groups, int k, std::uint64_t seed);

//! Indices with fold == f (test side) or fold != f (training side).
std::vector<int> foldMembers(const std::vector<int>& folds, int f, bool in_fold);

}  // namespace mop::learn
