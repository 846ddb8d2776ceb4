#include <gtest/gtest.h>

#include <set>

#include "mop/classify/protocol.hpp"
#include "mop/core/error.hpp"
#include "synthetic_table.hpp"

using namespace mop;
using namespace mop::classify;

TEST(Split, NoObjectOnBothSidesAndViewsAlternate) {
  test::SyntheticTableOptions so;
  so.objects = 8;
  so.views = 36;
  so.with_bow = false;
  const FeatureTable t = test::syntheticTable(so);
  SplitOptions opt;  // 6 training objects per class
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Split s = makeSplit(t, {}, opt, seed);
    for (const auto& o : s.train_objects) EXPECT_EQ(s.test_objects.count(o), 0u) << o;
    EXPECT_EQ(s.train_objects.size(), 4u * 6u);
    EXPECT_EQ(s.test_objects.size(), 4u * 2u);
    EXPECT_EQ(s.train_views.size(), 24u * 18u);  // 18 training views per object
    EXPECT_EQ(s.test_views.size(), 8u * 18u);
    std::set<int> train_v(s.train_views.begin(), s.train_views.end());
    for (int v : s.test_views) EXPECT_EQ(train_v.count(v), 0u);
    for (int v : s.train_views)
      EXPECT_EQ(t.views[static_cast<std::size_t>(v)].view % 2, 0);  // 0°, 20°, ...
    for (int v : s.test_views)
      EXPECT_EQ(t.views[static_cast<std::size_t>(v)].view % 2, 1);  // 10°, 30°, ...
    for (int v : s.train_views) {
      const auto& vf = t.views[static_cast<std::size_t>(v)];
      EXPECT_TRUE(s.train_objects.count(vf.category + "/" + vf.instance));
    }
  }
  const Split a = makeSplit(t, {}, opt, 5), b = makeSplit(t, {}, opt, 5),
              c = makeSplit(t, {}, opt, 6);
  EXPECT_EQ(a.train_objects, b.train_objects);
  EXPECT_NE(a.train_objects, c.train_objects);
}

TEST(Split, SmallClassesKeepATestObjectAndTrainingViewsSubsample) {
  test::SyntheticTableOptions so;
  so.objects = 3;
  so.views = 36;
  so.with_bow = false;
  const FeatureTable t = test::syntheticTable(so);
  SplitOptions opt;
  opt.train_views = 3;  // one every 120°
  const Split s = makeSplit(t, {}, opt, 1);
  EXPECT_EQ(s.train_objects.size(), 4u * 2u);  // 3 objects: 2 train, 1 test
  EXPECT_EQ(s.test_objects.size(), 4u * 1u);
  EXPECT_EQ(s.train_views.size(), 8u * 3u);
  std::set<int> angles;
  for (int v : s.train_views) angles.insert(t.views[static_cast<std::size_t>(v)].view);
  EXPECT_EQ(angles, (std::set<int>{0, 12, 24}));  // 0°, 120°, 240°
  opt.allow_fewer = false;  // now classes with < 7 objects are excluded, and too few remain
  EXPECT_THROW(makeSplit(t, {}, opt, 1), DataError);
}

namespace {

// A table of `classes` × `objects` (global descriptors only) without the views `drop` selects.
template <class Drop>
FeatureTable tableWithout(int classes, int objects, Drop drop) {
  test::SyntheticTableOptions so;
  so.classes = classes;
  so.objects = objects;
  so.with_bow = false;
  FeatureTable t = test::syntheticTable(so);
  t.views.erase(std::remove_if(t.views.begin(), t.views.end(), drop), t.views.end());
  return t;
}

}  // namespace

TEST(Split, ExclusionMergingAndFailedViewsAreReported) {
  // class3 has only one object left: it cannot keep a test object and train.
  FeatureTable t = tableWithout(
      4, 3, [](const ViewFeatures& v) { return v.category == "class3" && v.instance != "obj0"; });
  t.views[0].failed[1] = true;  // a view whose descriptor failed
  ClassMapping m;
  m.merge = {{"class1", "merged"}, {"class2", "merged"}};
  const Split s = makeSplit(t, m, {}, 3);
  EXPECT_EQ(s.class_names, (std::vector<std::string>{"class0", "merged"}));
  ASSERT_EQ(s.excluded_classes.size(), 1u);
  EXPECT_NE(s.excluded_classes[0].find("class3"), std::string::npos);
  EXPECT_EQ(s.excluded_failed_views, 1);
  EXPECT_EQ(s.view_label[0], -1);
  // merged class: 6 objects → 5 train, 1 test
  int merged_test = 0;
  for (const auto& o : s.test_objects) merged_test += o.rfind("class0", 0) != 0;
  EXPECT_EQ(merged_test, 1);
  m.exclude = {"class0"};
  EXPECT_EQ(m.apply("class0"), "");
  EXPECT_EQ(ClassMapping::thesisMpiIpa().apply("knives"), "silverware");
  EXPECT_EQ(ClassMapping::thesisMpiIpa().apply("phones"), "");
}

TEST(Split, MinObjectsExcludesSmallClassesAndReportsThem) {
  // The dissertation's Washington selection: classes with fewer than N objects are left out.
  // class1 keeps 5 objects, class2 keeps 2.
  const FeatureTable t = tableWithout(4, 6, [](const ViewFeatures& v) {
    return (v.category == "class1" && v.instance == "obj5") ||
           (v.category == "class2" && v.instance != "obj0" && v.instance != "obj1");
  });
  SplitOptions opt;
  EXPECT_EQ(makeSplit(t, {}, opt, 1).class_names.size(), 4u);  // no rule: all four
  opt.min_objects = 6;
  const Split s = makeSplit(t, {}, opt, 1);
  EXPECT_EQ(s.class_names, (std::vector<std::string>{"class0", "class3"}));
  ASSERT_EQ(s.excluded_classes.size(), 2u);
  EXPECT_NE(s.excluded_classes[0].find("class1: 5 objects"), std::string::npos)
      << s.excluded_classes[0];
  EXPECT_NE(s.excluded_classes[1].find("class2: 2 objects"), std::string::npos)
      << s.excluded_classes[1];
  for (int v : s.train_views) EXPECT_NE(t.views[static_cast<std::size_t>(v)].category, "class1");
  for (int v : s.test_views) EXPECT_NE(t.views[static_cast<std::size_t>(v)].category, "class2");
  opt.min_objects = 7;  // nothing left
  EXPECT_THROW(makeSplit(t, {}, opt, 1), DataError);
  opt.min_objects = -1;
  EXPECT_THROW(makeSplit(t, {}, opt, 1), InvalidArgument);
}

// The vocabularies of a split are built concurrently (one column per thread); each must be the
// vocabulary that Vocabulary::build gives on its own for that column, whatever the threads, and
// a failing column's error must come out as itself.
TEST(Vocabularies, ConcurrentBuildEqualsEachColumnBuiltAlone) {
  test::SyntheticTableOptions so;
  so.objects = 3;
  FeatureTable t = test::syntheticTable(so);
  // Two more bag-of-words columns of other dimensions, derived from the first one.
  t.columns.push_back(DescriptorColumn{"loc_b", "3d", true, 5, {}});
  t.columns.push_back(DescriptorColumn{"loc_c", "3d", true, 2, {}});
  for (auto& v : t.views) {
    const cv::Mat& a = v.local[4];
    cv::Mat b(a.rows, 5, CV_32F), c(a.rows, 2, CV_32F);
    for (int r = 0; r < a.rows; ++r) {
      for (int j = 0; j < 5; ++j)
        b.at<float>(r, j) = a.at<float>(r, j % 3) * static_cast<float>(j + 1);
      c.at<float>(r, 0) = a.at<float>(r, 0) - a.at<float>(r, 1);
      c.at<float>(r, 1) = a.at<float>(r, 2);
    }
    v.global.emplace_back();
    v.global.emplace_back();
    v.local.push_back(b);
    v.local.push_back(c);
    v.failed.push_back(false);
    v.failed.push_back(false);
  }
  std::vector<int> views;
  for (int i = 0; i < static_cast<int>(t.views.size()); i += 2) views.push_back(i);
  features::VocabularyOptions vo;
  vo.words = 6;
  vo.attempts = 2;

  const std::vector<features::Vocabulary> got = buildVocabularies(t, views, vo);
  ASSERT_EQ(got.size(), t.columns.size());
  int bow_columns = 0;
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    if (!t.columns[c].bow) {
      EXPECT_TRUE(got[c].empty());
      continue;
    }
    ++bow_columns;
    std::vector<cv::Mat> sets;
    for (int v : views) sets.push_back(t.views[static_cast<std::size_t>(v)].local[c]);
    const features::Vocabulary alone = features::Vocabulary::build(sets, vo, t.columns[c].name);
    ASSERT_EQ(got[c].size(), 6);
    ASSERT_EQ(got[c].dim(), t.columns[c].dim);
    EXPECT_EQ(got[c].descriptor(), t.columns[c].name);
    EXPECT_EQ(cv::norm(got[c].words(), alone.words(), cv::NORM_INF), 0.0) << t.columns[c].name;
  }
  EXPECT_EQ(bow_columns, 3);
  // Built again: the same words (the per-thread RNG is seeded by every build).
  const std::vector<features::Vocabulary> again = buildVocabularies(t, views, vo);
  for (std::size_t c = 4; c < t.columns.size(); ++c)
    EXPECT_EQ(cv::norm(again[c].words(), got[c].words(), cv::NORM_INF), 0.0);

  // More words than the local descriptors of the training views: the DataError of that column.
  vo.words = 30;  // one training view has 20 local descriptors per column
  try {
    buildVocabularies(t, {0}, vo);
    FAIL() << "expected a DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("loc"), std::string::npos) << e.what();
  }
}
