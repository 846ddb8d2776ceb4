#include "mop/learn/mlp.hpp"

#include <gtest/gtest.h>

#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"

using namespace mop;
using namespace mop::learn;

namespace {
//! XOR-like data: four noisy clusters at (±1, ±1); positive when the signs differ.
void xorData(int n, std::uint64_t seed, FeatureMatrix& x, FeatureMatrix& y) {
  Rng rng(seed);
  x.resize(n, 2);
  y.resize(n, 1);
  for (int i = 0; i < n; ++i) {
    const int a = i % 2 ? 1 : -1, b = (i / 2) % 2 ? 1 : -1;
    x(i, 0) = static_cast<float>(a + rng.normal(0, 0.25));
    x(i, 1) = static_cast<float>(b + rng.normal(0, 0.25));
    y(i, 0) = a != b ? 1.0f : -1.0f;
  }
}
}  // namespace

TEST(Mlp, LearnsXorAndOutputsStayInMinusOneOne) {
  FeatureMatrix x, y, xt, yt;
  xorData(200, 1, x, y);
  xorData(400, 2, xt, yt);
  MlpOptions o;
  o.hidden = {4};
  o.max_iterations = 1000;
  const Mlp m = Mlp::train(x, y, o);
  const FeatureMatrix p = m.predict(xt);
  int right = 0;
  for (int i = 0; i < p.rows(); ++i) {
    EXPECT_GT(p(i, 0), -1.0f);
    EXPECT_LT(p(i, 0), 1.0f);
    right += (p(i, 0) > 0) == (yt(i, 0) > 0);
  }
  EXPECT_GE(right, 390) << "XOR test accuracy " << right / 4.0 << "%";
  // deterministic for given data
  EXPECT_EQ(Mlp::train(x, y, o).predict(xt), p);
}

namespace {
//! Where a balanced MLP on x ~ N(+1, 1) (1 in 14 samples, target +1) vs N(−1, 1) (target −1)
//! crosses zero; equal class weight puts the Bayes boundary at 0 (unweighted: ln 13 / 2 = 1.28).
float balancedCrossing(int samples, int hidden) {
  Rng rng(5);
  FeatureMatrix x(samples, 1), y(samples, 1);
  for (int i = 0; i < samples; ++i) {
    const bool p = i % 14 == 0;
    x(i, 0) = static_cast<float>((p ? 1 : -1) + rng.normal());
    y(i, 0) = p ? 1.0f : -1.0f;
  }
  MlpOptions o;
  o.hidden = {hidden};
  o.max_iterations = 100;
  const Mlp m = Mlp::train(x, y, o);
  float t = -3;
  while (t < 3 && m.predict(&t)[0] < 0) t += 0.01f;
  return t;
}
}  // namespace

TEST(Mlp, ClassBalanceHoldsBeyondOpenCvsRpropChunk) {
  // 1400 samples: one RPROP chunk for {2} (8192 samples), three for {64} (496). OpenCV 4.6
  // misreads sample weights beyond the first chunk (the boundary drifted to 0.96, towards the
  // unweighted 1.28); mop balances such sets by replication instead.
  const float small_net = balancedCrossing(1400, 2), wide_net = balancedCrossing(1400, 64);
  RecordProperty("crossing_2", std::to_string(small_net));
  RecordProperty("crossing_64", std::to_string(wide_net));
  EXPECT_NEAR(small_net, 0.0f, 0.25f);
  EXPECT_NEAR(wide_net, small_net, 0.3f);
}

TEST(Mlp, OneRowPredictionMatchesOpenCvsForwardPass) {
  // predict(const float*) runs mop's own forward pass over the trained weights; the batch
  // predict is OpenCV's ANN_MLP::predict. They must agree for every structure, also after a
  // save/load round trip.
  FeatureMatrix x, y;
  xorData(200, 4, x, y);
  Rng rng(9);
  FeatureMatrix probe(50, 2);
  for (Eigen::Index i = 0; i < probe.rows(); ++i)
    for (int j = 0; j < 2; ++j) probe(i, j) = static_cast<float>(rng.normal(0, 2));
  for (const std::vector<int>& hidden :
       {std::vector<int>{}, std::vector<int>{4}, std::vector<int>{8, 4}}) {
    MlpOptions o;
    o.hidden = hidden;
    o.max_iterations = 60;
    const Mlp m = Mlp::train(x, y, o);
    ArchiveWriter w;
    m.save(w);
    ArchiveReader r(w.bytes(), "mlp");
    const Mlp back = Mlp::load(r);
    const FeatureMatrix cv = m.predict(probe);
    for (Eigen::Index i = 0; i < probe.rows(); ++i) {
      EXPECT_NEAR(m.predict(probe.row(i).data())[0], cv(i, 0), 1e-6) << "hidden " << hidden.size();
      EXPECT_NEAR(back.predict(probe.row(i).data())[0], cv(i, 0), 1e-6);
    }
  }
}

TEST(Mlp, StructureSelectionPrefersAHiddenLayerForXor) {
  FeatureMatrix x, y;
  xorData(160, 3, x, y);
  MlpOptions o;
  o.max_iterations = 500;
  // A network without hidden units is linear in its inputs and cannot represent XOR.
  const MlpSelection s = selectMlpStructure(x, y, {}, {{}, {4}}, o, 4, 1);
  ASSERT_EQ(s.cv_error.size(), 2u);
  EXPECT_LT(s.cv_error[1], s.cv_error[0]);
  EXPECT_EQ(s.hidden, std::vector<int>{4});
}

TEST(Mlp, SaveLoadRoundTripAndBadInput) {
  FeatureMatrix x, y;
  xorData(80, 4, x, y);
  const Mlp m = Mlp::train(x, y, {});
  ArchiveWriter w;
  m.save(w);
  ArchiveReader r(w.bytes(), "memory");
  const Mlp back = Mlp::load(r);
  r.expectEnd();
  EXPECT_EQ(back.inputs(), 2);
  EXPECT_EQ(back.outputs(), 1);
  EXPECT_EQ(back.hidden(), m.hidden());
  const FeatureMatrix a = m.predict(x), b = back.predict(x);
  for (int i = 0; i < a.rows(); ++i) EXPECT_NEAR(a(i, 0), b(i, 0), 1e-6);
  const Mlp copy = m;  // copies are deep and equal
  EXPECT_NEAR(copy.predict(x)(5, 0), a(5, 0), 1e-6);
  EXPECT_THROW(m.predict(FeatureMatrix(2, 3)), DataError);
  FeatureMatrix bad = y;
  bad(0, 0) = 2;
  EXPECT_THROW(Mlp::train(x, bad, {}), DataError);
  MlpOptions o;
  o.hidden = {0};
  EXPECT_THROW(Mlp::train(x, y, o), InvalidArgument);
  EXPECT_THROW(Mlp().predict(x), DataError);
}
