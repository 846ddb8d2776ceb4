#include <gtest/gtest.h>

#include "mop/classify/protocol.hpp"
#include "mop/core/error.hpp"
#include "synthetic_table.hpp"

using namespace mop;
using namespace mop::classify;

namespace {
ProtocolOptions quickOptions() { return test::quickProtocolOptions(); }
}  // namespace

TEST(LearningCurve, MoreTrainingObjectsHelpWhenObjectsVaryWithinAClass) {
  test::SyntheticTableOptions so;
  so.objects = 5;
  so.object_spread = 0.9;  // strong intra-class variation: one object does not generalise
  so.with_bow = false;
  const FeatureTable t = test::syntheticTable(so);
  const LearningCurve c =
      runLearningCurve(t, quickOptions(), LearningCurve::Parameter::kTrainObjects, {1, 4}, 3);
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[0].value, 1);
  EXPECT_EQ(c.points[1].repetitions, 3);
  const auto& a1 = c.points[0].mode_accuracy.at("2d+3d");
  const auto& a4 = c.points[1].mode_accuracy.at("2d+3d");
  EXPECT_EQ(a1.n, 3);
  EXPECT_GT(a4.mean, a1.mean);
  EXPECT_EQ(c.points[1].mode_per_class.at("3d").size(), 4u);
  EXPECT_EQ(c.toJson()["parameter"], "train_objects");
  const std::string csv = c.toCsv();
  EXPECT_EQ(csv.rfind("train_objects,mode,class,accuracy,std,n\n", 0), 0u);
  EXPECT_NE(csv.find("4,2d+3d,all,"), std::string::npos);
  EXPECT_NE(csv.find("1,3d,class2,"), std::string::npos);
}

TEST(LearningCurve, ViewsCurveIsSeededAndRejectsBadValues) {
  test::SyntheticTableOptions so;
  so.views = 12;  // 6 training views per object
  so.with_bow = false;
  const FeatureTable t = test::syntheticTable(so);
  ProtocolOptions o = quickOptions();
  o.split.train_objects = 3;
  const auto a = runLearningCurve(t, o, LearningCurve::Parameter::kTrainViews, {1, 6}, 1);
  const auto b = runLearningCurve(t, o, LearningCurve::Parameter::kTrainViews, {1, 6}, 1);
  EXPECT_EQ(a.toJson(), b.toJson());
  EXPECT_EQ(a.parameterName(), "train_views");
  EXPECT_THROW(runLearningCurve(t, o, LearningCurve::Parameter::kTrainViews, {}, 1),
               InvalidArgument);
  EXPECT_THROW(runLearningCurve(t, o, LearningCurve::Parameter::kTrainViews, {0}, 1),
               InvalidArgument);
  EXPECT_THROW(runLearningCurve(t, o, LearningCurve::Parameter::kTrainObjects, {1}, 0),
               InvalidArgument);
}
