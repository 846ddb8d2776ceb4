#include "mop/learn/cross_validation.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "mop/core/error.hpp"

using namespace mop;
using namespace mop::learn;

TEST(CrossValidation, KFoldBalancedAndSeeded) {
  const auto f = kFold(103, 5, 7);
  std::map<int, int> sizes;
  for (int x : f) ++sizes[x];
  ASSERT_EQ(sizes.size(), 5u);
  for (auto& [k, n] : sizes) EXPECT_TRUE(n == 20 || n == 21) << n;
  EXPECT_EQ(f, kFold(103, 5, 7));
  EXPECT_NE(f, kFold(103, 5, 8));
  EXPECT_THROW(kFold(10, 0, 1), InvalidArgument);
}

TEST(CrossValidation, StratifiedSpreadsEveryLabel) {
  std::vector<int> labels;
  for (int i = 0; i < 50; ++i) labels.push_back(i < 10 ? 1 : 0);
  const auto f = stratifiedKFold(labels, 5, 3);
  std::map<int, int> pos_per_fold;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (labels[i] == 1) ++pos_per_fold[f[i]];
  ASSERT_EQ(pos_per_fold.size(), 5u);
  for (auto& [k, n] : pos_per_fold) EXPECT_EQ(n, 2);
}

TEST(CrossValidation, GroupFoldsNeverSplitAnObject) {
  // 4 classes × 5 objects × 6 views, plus one class with a single object.
  std::vector<int> labels, groups;
  for (int c = 0; c < 4; ++c)
    for (int o = 0; o < 5; ++o)
      for (int v = 0; v < 6; ++v) {
        labels.push_back(c);
        groups.push_back(c * 10 + o);
      }
  for (int v = 0; v < 10; ++v) {
    labels.push_back(9);
    groups.push_back(99);
  }
  const auto f = stratifiedGroupKFold(labels, groups, 5, 11);
  std::map<int, std::set<int>> folds_of_group;
  std::map<int, std::set<int>> folds_of_label;
  for (std::size_t i = 0; i < f.size(); ++i) {
    folds_of_group[groups[i]].insert(f[i]);
    folds_of_label[labels[i]].insert(f[i]);
  }
  for (auto& [g, fs] : folds_of_group)
    if (g != 99) {
      EXPECT_EQ(fs.size(), 1u) << "object " << g << " split across folds";
    }
  for (int c = 0; c < 4; ++c) EXPECT_EQ(folds_of_label[c].size(), 5u) << "class " << c;
  // the single-object class is spread view-wise so that every training side has some of it
  EXPECT_EQ(folds_of_group[99].size(), 5u);
  EXPECT_EQ(f, stratifiedGroupKFold(labels, groups, 5, 11));
  EXPECT_THROW(stratifiedGroupKFold(labels, {1, 2}, 5, 1), InvalidArgument);
  const auto test = foldMembers(f, 2, true), train = foldMembers(f, 2, false);
  EXPECT_EQ(test.size() + train.size(), f.size());
}
