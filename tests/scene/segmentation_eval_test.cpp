#include "mop/scene/segmentation_eval.hpp"

#include <gtest/gtest.h>

#include "mop/core/error.hpp"

using namespace mop;
using namespace mop::scene;

namespace {
// 10 table points (id 0), object 2 on points 10-29, object 3 on points 30-39, 2 invalid.
std::vector<int> ids() {
  std::vector<int> v(42, 0);
  for (int i = 10; i < 30; ++i) v[i] = 2;
  for (int i = 30; i < 40; ++i) v[i] = 3;
  v[40] = v[41] = -1;
  return v;
}
std::vector<int> range(int a, int b) {
  std::vector<int> r;
  for (int i = a; i < b; ++i) r.push_back(i);
  return r;
}
}  // namespace

TEST(SegmentationEval, MosdLabelsMergePartsPerObject) {
  EXPECT_EQ(mosdObjectIds({0, 1, 9, 19, 20, 29, 30, 41}),
            (std::vector<int>{-1, 0, 0, 0, 2, 2, 3, 4}));
  EXPECT_EQ(mosdSubset("learn0.pcd"), "boxes");
  EXPECT_EQ(mosdSubset("/x/learn16.pcd"), "boxes");
  EXPECT_EQ(mosdSubset("learn17.pcd"), "stacked");
  EXPECT_EQ(mosdSubset("learn32.pcd"), "occluded");
  EXPECT_EQ(mosdSubset("learn33.pcd"), "cylindrical");
  EXPECT_EQ(mosdSubset("learn44.pcd"), "cylindrical");
  EXPECT_EQ(mosdSubset("learn45.pcd"), "other");
  EXPECT_EQ(mosdSubset("scene.pcd"), "other");
}

TEST(SegmentationEval, PerfectSegmentation) {
  const SegmentationScore s = scoreSegmentation(ids(), {range(10, 30), range(30, 40)});
  EXPECT_EQ(s.objects, 2);
  EXPECT_EQ(s.found, 2);
  EXPECT_EQ(s.candidates, 2);
  EXPECT_DOUBLE_EQ(s.precision(), 1.0);
  EXPECT_DOUBLE_EQ(s.recall(), 1.0);
  EXPECT_DOUBLE_EQ(s.meanIou(), 1.0);
  EXPECT_EQ(s.over_segmented, 0);
  EXPECT_EQ(s.under_segmented, 0);
}

TEST(SegmentationEval, MergedObjectsAreUnderSegmented) {
  // One candidate over both objects: IoU 20/30 with object 2 (found), 10/30 with object 3.
  const SegmentationScore s = scoreSegmentation(ids(), {range(10, 40)});
  EXPECT_EQ(s.found, 1);
  EXPECT_EQ(s.correct_candidates, 1);
  EXPECT_EQ(s.under_segmented, 1);
  EXPECT_NEAR(s.meanIou(), (20.0 / 30 + 10.0 / 30) / 2, 1e-12);
}

TEST(SegmentationEval, SplitObjectIsOverSegmented) {
  // Object 2 split 12 + 8, plus a table-only false positive.
  const SegmentationScore s =
      scoreSegmentation(ids(), {range(10, 22), range(22, 30), range(30, 40), range(0, 5)});
  EXPECT_EQ(s.over_segmented, 1);
  EXPECT_EQ(s.found, 2);  // 12/20 = 0.6 >= 0.5
  EXPECT_EQ(s.candidates, 4);
  EXPECT_EQ(s.correct_candidates, 2);
  EXPECT_DOUBLE_EQ(s.precision(), 0.5);
  EXPECT_NEAR(s.meanIou(), (0.6 + 1.0) / 2, 1e-12);
}

TEST(SegmentationEval, EmptyAndBadInput) {
  const SegmentationScore none = scoreSegmentation(ids(), {});
  EXPECT_EQ(none.found, 0);
  EXPECT_DOUBLE_EQ(none.recall(), 0.0);
  EXPECT_DOUBLE_EQ(none.precision(), 0.0);
  const SegmentationScore no_objects = scoreSegmentation(std::vector<int>(5, 0), {});
  EXPECT_DOUBLE_EQ(no_objects.recall(), 1.0);
  EXPECT_THROW(scoreSegmentation(ids(), {{0, 100}}), InvalidArgument);
  SegmentationScore sum = none;
  sum += scoreSegmentation(ids(), {range(10, 30)});
  EXPECT_EQ(sum.objects, 4);
  EXPECT_EQ(sum.found, 1);
  EXPECT_EQ(sum.clouds, 2);
  const Json j = toJson(sum, true);
  for (const char* k : {"objects", "found", "candidates", "precision", "recall", "mean_iou", "ms",
                        "over_segmented", "under_segmented", "clouds"})
    EXPECT_TRUE(j.contains(k)) << k;
}

TEST(SegmentationEval, ObjectVerdicts) {
  // Object 2 (points 10-29) split 12 + 8: over; object 3 (30-39) found exactly.
  auto m = matchObjects(ids(), {range(10, 22), range(22, 30), range(30, 40)});
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].id, 2);
  EXPECT_EQ(m[0].points, 20u);
  EXPECT_EQ(m[0].pieces, 2);
  EXPECT_NEAR(m[0].best_iou, 0.6, 1e-12);
  EXPECT_EQ(m[0].verdict, "found");  // 0.6 >= 0.5 although split
  EXPECT_EQ(m[1].verdict, "found");
  // Split 8 + 8 + 4: best IoU 0.4, three pieces: over.
  m = matchObjects(ids(), {range(10, 18), range(18, 26), range(26, 30)});
  EXPECT_EQ(m[0].verdict, "over");
  EXPECT_EQ(m[0].pieces, 3);
  EXPECT_EQ(m[1].verdict, "missed");
  EXPECT_DOUBLE_EQ(m[1].covered, 0.0);
  // Objects 2 and 3 plus 20 table points in one candidate: IoU 20/50 and 10/50, under.
  m = matchObjects(ids(), {[] {
                     auto r = range(0, 40);
                     r.push_back(41);
                     return r;
                   }()});
  EXPECT_EQ(m[0].verdict, "under");
  EXPECT_EQ(m[0].merged_with, std::vector<int>{3});
  EXPECT_EQ(m[1].merged_with, std::vector<int>{2});
  // One piece with half of object 3 only: partial.
  m = matchObjects(ids(), {range(30, 34)});
  EXPECT_EQ(m[1].verdict, "partial");
  EXPECT_NEAR(m[1].covered, 0.4, 1e-12);
  EXPECT_THROW(matchObjects(ids(), {{-1}}), InvalidArgument);
  EXPECT_EQ(toJson(m[1])["verdict"], "partial");
}
