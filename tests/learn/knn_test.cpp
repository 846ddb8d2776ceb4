#include "mop/learn/knn.hpp"

#include <gtest/gtest.h>

#include "mop/core/error.hpp"

using namespace mop;
using namespace mop::learn;

TEST(Knn, NearestNeighbourAndVoting) {
  FeatureMatrix x(5, 2);
  x << 0, 0,  //
      0, 1,   //
      5, 5,   //
      5, 6,   //
      6, 5;
  const std::vector<int> labels = {0, 0, 1, 1, 1};
  for (KnnDistance d : {KnnDistance::kL1, KnnDistance::kL2}) {
    KnnOptions o;
    o.distance = d;
    const auto c = KnnClassifier::train(x, labels, o);
    FeatureMatrix q(2, 2);
    q << 0.2f, 0.3f, 4.8f, 5.1f;
    EXPECT_EQ(c.predict(q), (std::vector<int>{0, 1}));
  }
  KnnOptions o3;
  o3.k = 3;
  o3.distance = KnnDistance::kL2;
  const auto c3 = KnnClassifier::train(x, labels, o3);
  const float q[2] = {2.4f, 2.4f};  // nearest two are class 0, third is class 1 → majority 0
  EXPECT_EQ(c3.predict(q), 0);
  EXPECT_THROW(c3.predict(FeatureMatrix(1, 3)), DataError);
}

TEST(Knn, ChiSquareDistanceAndRoundTrip) {
  FeatureMatrix x(2, 3);
  x << 0.5f, 0.5f, 0.0f,  //
      0.0f, 0.5f, 0.5f;
  KnnOptions o;
  o.distance = KnnDistance::kChiSquare;
  const auto c = KnnClassifier::train(x, {3, 7}, o);
  // ½ [ (0.5)²/0.5 + 0 + (0.5)²/0.5 ] = 0.5
  EXPECT_DOUBLE_EQ(c.distance(x.row(0).data(), x.row(1).data()), 0.5);
  ArchiveWriter w;
  c.save(w);
  ArchiveReader r(w.bytes(), "memory");
  const auto back = KnnClassifier::load(r);
  const float q[3] = {0.1f, 0.5f, 0.4f};
  EXPECT_EQ(back.predict(q), 7);
  EXPECT_THROW(KnnClassifier::train(FeatureMatrix(0, 3), {}, o), DataError);
}
