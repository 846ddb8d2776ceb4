#include "mop/learn/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"

using namespace mop;
using namespace mop::learn;

TEST(Metrics, NormalizedAccuracyOfHandMadeConfusionMatrix) {
  // 3 classes with very different sizes:
  //   class 0: 90 samples, 81 right (recall 0.9)
  //   class 1: 10 samples,  5 right (recall 0.5)
  //   class 2:  4 samples,  1 right (recall 0.25)
  ConfusionMatrix cm(3);
  cm.add(0, 0, 81);
  cm.add(0, 1, 9);
  cm.add(1, 1, 5);
  cm.add(1, 0, 3);
  cm.add(1, 2, 2);
  cm.add(2, 2, 1);
  cm.add(2, 0, 3);
  const auto pc = cm.perClassAccuracy();
  EXPECT_DOUBLE_EQ(pc[0], 0.9);
  EXPECT_DOUBLE_EQ(pc[1], 0.5);
  EXPECT_DOUBLE_EQ(pc[2], 0.25);
  EXPECT_DOUBLE_EQ(cm.normalizedAccuracy(), (0.9 + 0.5 + 0.25) / 3.0);
  EXPECT_DOUBLE_EQ(cm.overallAccuracy(), 87.0 / 104.0);
  EXPECT_DOUBLE_EQ(cm.rowNormalized()(1, 2), 0.2);
  // A class without test samples is left out of the mean, not counted as 0.
  ConfusionMatrix cm4(4);
  cm4.merge(ConfusionMatrix(4));
  cm4.add(0, 0, 1);
  cm4.add(1, 0, 1);
  EXPECT_DOUBLE_EQ(cm4.normalizedAccuracy(), 0.5);
  EXPECT_TRUE(std::isnan(cm4.perClassAccuracy()[3]));
  EXPECT_THROW(cm.add(3, 0), InvalidArgument);
  const Json j = cm.toJson({"a", "b", "c"});
  EXPECT_DOUBLE_EQ(j["per_class_accuracy"]["b"].get<double>(), 0.5);
  EXPECT_NE(cm.toCsv({"a", "b", "c"}).find("b,3,5,2"), std::string::npos);
}

TEST(Metrics, EqualErrorRateOfHandMadeScores) {
  // Thresholds between 0.7 and 0.6 accept 3/4 positives and no negative; at 0.6 one of four
  // negatives is accepted: FPR = FNR = 0.25 exactly there.
  const std::vector<double> s = {0.9, 0.8, 0.7, 0.3, 0.6, 0.2, 0.1, 0.05};
  const std::vector<bool> t = {true, true, true, true, false, false, false, false};
  const RocCurve roc = rocCurve(s, t);
  EXPECT_DOUBLE_EQ(roc.eer, 0.25);
  // AUC = P(score_pos > score_neg) = (4+4+4+3)/16
  EXPECT_DOUBLE_EQ(roc.auc, 15.0 / 16.0);
  EXPECT_DOUBLE_EQ(roc.points.front().fpr, 0.0);
  EXPECT_DOUBLE_EQ(roc.points.back().tpr, 1.0);
  // Perfect separation: EER 0, AUC 1.
  const RocCurve perfect = rocCurve({3, 2, 1, 0}, {true, true, false, false});
  EXPECT_DOUBLE_EQ(perfect.eer, 0.0);
  EXPECT_DOUBLE_EQ(perfect.auc, 1.0);
}

TEST(Metrics, EqualErrorRateOfGaussianScoresMatchesAnalyticValue) {
  // Positives ~ N(+1, 1), negatives ~ N(−1, 1): the EER threshold is 0 by symmetry and
  // EER = Φ(−1) = 0.158655; AUC = Φ(2 / √2) = 0.921350.
  Rng rng(42);
  std::vector<double> s;
  std::vector<bool> t;
  for (int i = 0; i < 200000; ++i) {
    const bool p = i % 2 == 0;
    s.push_back(rng.normal(p ? 1.0 : -1.0, 1.0));
    t.push_back(p);
  }
  const RocCurve roc = rocCurve(s, t);
  EXPECT_NEAR(roc.eer, 0.158655, 0.003);
  EXPECT_NEAR(roc.auc, 0.921350, 0.003);
}

TEST(Metrics, PooledOneVsRestRocAndBadInput) {
  Eigen::MatrixXd scores(3, 3);
  scores << 0.9, 0.1, 0.0,  //
      0.2, 0.7, 0.1,        //
      0.3, 0.3, 0.4;
  const RocCurve roc = pooledOneVsRestRoc(scores, {0, 1, 2});
  EXPECT_DOUBLE_EQ(roc.auc, 1.0);  // each true-class score exceeds every wrong-class score
  EXPECT_THROW(rocCurve({1.0, 2.0}, {true, true}), DataError);
  EXPECT_THROW(rocCurve({1.0, std::nan("")}, {true, false}), DataError);
  EXPECT_THROW(rocCurve({1.0}, {true, false}), DataError);
}

TEST(Metrics, MeanStd) {
  const MeanStd m = meanStd({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_NEAR(m.std, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_EQ(meanStd({7}).std, 0.0);
}

TEST(Metrics, MaximumMeanDiscrepancyGrowsWithTheShiftBetweenSamples) {
  std::mt19937 gen(5);
  std::normal_distribution<float> n01(0, 1);
  const auto sample = [&](int rows, float shift) {
    Eigen::MatrixXf m(rows, 4);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < 4; ++j) m(i, j) = n01(gen) + (j == 0 ? shift : 0.0f);
    return m;
  };
  const Eigen::MatrixXf a = sample(300, 0);
  // One distribution: the unbiased estimate is ~0 (either sign, small).
  EXPECT_LT(std::abs(learn::maximumMeanDiscrepancy(a, sample(300, 0)).mmd2), 0.01);
  // Increasing shifts of one coordinate give increasing discrepancies.
  double last = 0.01;
  for (const float shift : {0.5f, 1.0f, 2.0f}) {
    const double m = learn::maximumMeanDiscrepancy(a, sample(300, shift)).mmd2;
    EXPECT_GT(m, last) << shift;
    last = m;
  }
  EXPECT_THROW(learn::maximumMeanDiscrepancy(a, Eigen::MatrixXf(1, 4)), InvalidArgument);
  EXPECT_THROW(learn::maximumMeanDiscrepancy(a, Eigen::MatrixXf(5, 3)), InvalidArgument);
}
