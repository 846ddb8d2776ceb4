#include "mop/learn/cross_validation.hpp"

#include <algorithm>
#include <map>
#include <numeric>

#include "mop/core/check.hpp"
#include "mop/core/rng.hpp"

namespace mop::learn {

std::vector<int> kFold(int n, int k, std::uint64_t seed) {
  requireField(n >= 0, "kFold.n", n, "must be >= 0");
  requireField(k >= 1, "kFold.k", k, "must be >= 1");
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  Rng rng(seed);
  std::shuffle(order.begin(), order.end(), rng.engine());
  std::vector<int> folds(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    folds[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] = i % k;
  return folds;
}

std::vector<int> stratifiedKFold(const std::vector<int>& labels, int k, std::uint64_t seed) {
  requireField(k >= 1, "stratifiedKFold.k", k, "must be >= 1");
  std::map<int, std::vector<int>> by_label;
  for (std::size_t i = 0; i < labels.size(); ++i)
    by_label[labels[i]].push_back(static_cast<int>(i));
  std::vector<int> folds(labels.size(), 0);
  Rng rng(seed);
  int next = 0;  // continue the round-robin across labels so fold sizes stay balanced
  for (auto& [label, idx] : by_label) {
    std::shuffle(idx.begin(), idx.end(), rng.engine());
    for (int i : idx) folds[static_cast<std::size_t>(i)] = (next++) % k;
  }
  return folds;
}

std::vector<int> stratifiedGroupKFold(const std::vector<int>& labels,
                                      const std::vector<int>& groups, int k, std::uint64_t seed) {
  requireField(k >= 1, "stratifiedGroupKFold.k", k, "must be >= 1");
  requireField(groups.size() == labels.size(), "stratifiedGroupKFold.groups.size", groups.size(),
               "must equal labels.size() = " + std::to_string(labels.size()));
  // label -> group -> samples (a group with several labels goes with its first label)
  std::map<int, int> group_label;
  for (std::size_t i = 0; i < labels.size(); ++i) group_label.emplace(groups[i], labels[i]);
  std::map<int, std::vector<int>> label_groups;
  for (auto& [g, l] : group_label) label_groups[l].push_back(g);
  std::map<int, std::vector<int>> group_samples;
  for (std::size_t i = 0; i < labels.size(); ++i)
    group_samples[groups[i]].push_back(static_cast<int>(i));

  std::vector<int> folds(labels.size(), 0);
  Rng rng(seed);
  int next = 0;
  for (auto& [label, gs] : label_groups) {
    std::shuffle(gs.begin(), gs.end(), rng.engine());
    if (gs.size() < 2) {
      // Cannot hold one object out and keep another: spread this object's views instead.
      for (int g : gs) {
        auto idx = group_samples[g];
        std::shuffle(idx.begin(), idx.end(), rng.engine());
        for (int i : idx) folds[static_cast<std::size_t>(i)] = (next++) % k;
      }
      continue;
    }
    for (int g : gs) {
      const int f = (next++) % k;
      for (int i : group_samples[g]) folds[static_cast<std::size_t>(i)] = f;
    }
  }
  return folds;
}

std::vector<int> foldMembers(const std::vector<int>& folds, int f, bool in_fold) {
  std::vector<int> out;
  for (std::size_t i = 0; i < folds.size(); ++i)
    if ((folds[i] == f) == in_fold) out.push_back(static_cast<int>(i));
  return out;
}

}  // namespace mop::learn
