#include "mop/learn/svm.hpp"

#include <gtest/gtest.h>
#include <libsvm/svm.h>

#include <cmath>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/rng.hpp"
#include "mop/learn/scaling.hpp"

using namespace mop;
using namespace mop::learn;

namespace {

//! Two Gaussian blobs in `dim` dimensions, centres ±3 on every axis (separable with margin).
void blobs(int n, int dim, std::uint64_t seed, FeatureMatrix& x, std::vector<bool>& y) {
  Rng rng(seed);
  x.resize(n, dim);
  y.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const bool p = i % 3 == 0;  // 1 : 2 imbalance as in one-vs-rest
    y[static_cast<std::size_t>(i)] = p;
    for (int j = 0; j < dim; ++j) x(i, j) = static_cast<float>(rng.normal(p ? 3.0 : -3.0, 1.0));
  }
}

//! Disc (r < 1) vs ring (1.6 < r < 2.6): not linearly separable, needs a proper RBF width.
void ring(int n, std::uint64_t seed, FeatureMatrix& x, std::vector<bool>& y) {
  Rng rng(seed);
  x.resize(n, 2);
  y.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const bool p = i % 2 == 0;
    const double r = p ? std::sqrt(rng.uniform()) : rng.uniform(1.6, 2.6);
    const double a = rng.uniform(0, 2 * M_PI);
    x(i, 0) = static_cast<float>(r * std::cos(a));
    x(i, 1) = static_cast<float>(r * std::sin(a));
    y[static_cast<std::size_t>(i)] = p;
  }
}

double balancedAccuracy(const std::vector<double>& dec, const std::vector<bool>& y) {
  double tp = 0, p = 0, tn = 0, n = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (y[i]) {
      ++p;
      tp += dec[i] > 0;
    } else {
      ++n;
      tn += dec[i] <= 0;
    }
  }
  return 0.5 * (tp / p + tn / n);
}

}  // namespace

TEST(Svm, SeparatesASeparableProblemPerfectly) {
  FeatureMatrix x, xt;
  std::vector<bool> y, yt;
  blobs(150, 6, 1, x, y);
  blobs(300, 6, 2, xt, yt);
  const FeatureScaler sc = FeatureScaler::fit(x);
  GridSearchOptions g;
  g.fine = false;
  g.threads = 2;
  const GridSearchResult r = gridSearchRbf(sc.transform(x), y, {}, g);
  EXPECT_DOUBLE_EQ(r.best.balanced_accuracy, 1.0);
  RbfSvmOptions o;
  o.C = r.C;
  o.gamma = r.gamma;
  const BinarySvm svm = BinarySvm::train(sc.transform(x), y, o);
  EXPECT_DOUBLE_EQ(balancedAccuracy(svm.decision(sc.transform(x)), y), 1.0);
  EXPECT_DOUBLE_EQ(balancedAccuracy(svm.decision(sc.transform(xt)), yt), 1.0);
  EXPECT_EQ(r.evaluated.size(), 11u * 10u);  // the libsvm guide's coarse grid
}

TEST(Svm, GridSearchPicksSensibleParameters) {
  FeatureMatrix x, xt;
  std::vector<bool> y, yt;
  ring(240, 3, x, y);
  ring(600, 4, xt, yt);
  const FeatureScaler sc = FeatureScaler::fit(x);
  GridSearchOptions g;
  g.threads = 2;
  const GridSearchResult r = gridSearchRbf(sc.transform(x), y, {}, g);
  EXPECT_GT(r.evaluated.size(), 110u);  // coarse + fine
  EXPECT_GE(r.best.balanced_accuracy, 0.95);
  for (const auto& p : r.evaluated) EXPECT_LE(p.balanced_accuracy, r.best.balanced_accuracy);
  RbfSvmOptions chosen;
  chosen.C = r.C;
  chosen.gamma = r.gamma;
  const double good =
      balancedAccuracy(BinarySvm::train(sc.transform(x), y, chosen).decision(sc.transform(xt)), yt);
  EXPECT_GE(good, 0.95);
  // The corner of the grid (tiny C, very wide kernel) cannot separate a disc from a ring.
  RbfSvmOptions corner;
  corner.C = std::exp2(-5);
  corner.gamma = std::exp2(-15);
  const double bad =
      balancedAccuracy(BinarySvm::train(sc.transform(x), y, corner).decision(sc.transform(xt)), yt);
  EXPECT_LE(bad, 0.75);
  // Held-out decisions are out-of-fold: they agree with the reported CV score.
  double tp = 0, tn = 0, p = 0, n = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    (y[i] ? p : n) += 1;
    if (y[i] && r.heldout_decision[i] > 0) ++tp;
    if (!y[i] && r.heldout_decision[i] <= 0) ++tn;
  }
  EXPECT_NEAR(0.5 * (tp / p + tn / n), r.best.balanced_accuracy, 1e-12);
}

TEST(Svm, DecisionMatchesLibsvmTrainedDirectly) {
  FeatureMatrix x;
  std::vector<bool> y;
  ring(120, 5, x, y);
  const FeatureMatrix xs = FeatureScaler::fit(x).transform(x);
  RbfSvmOptions o;
  o.C = 4;
  o.gamma = 0.5;
  o.balance_classes = false;
  const BinarySvm svm = BinarySvm::train(xs, y, o);
  // Train the same problem with the libsvm C API and compare decision values.
  svm_set_print_string_function([](const char*) {});
  std::vector<std::vector<svm_node>> rows;
  std::vector<svm_node*> px;
  std::vector<double> py;
  for (int i = 0; i < xs.rows(); ++i) {
    rows.push_back({{1, xs(i, 0)}, {2, xs(i, 1)}, {-1, 0}});
    py.push_back(y[static_cast<std::size_t>(i)] ? 1 : -1);
  }
  for (auto& r : rows) px.push_back(r.data());
  svm_problem prob{static_cast<int>(rows.size()), py.data(), px.data()};
  svm_parameter par{};
  par.svm_type = C_SVC;
  par.kernel_type = RBF;
  par.gamma = 0.5;
  par.C = 4;
  par.cache_size = 100;
  par.eps = 1e-3;
  par.shrinking = 1;
  svm_model* m = svm_train(&prob, &par);
  for (int i = 0; i < xs.rows(); ++i) {
    double dec = 0;
    svm_predict_values(m, px[static_cast<std::size_t>(i)], &dec);
    if (m->label[0] != 1) dec = -dec;
    EXPECT_NEAR(svm.decision(xs.row(i).data()), dec, 1e-5);
    EXPECT_NEAR(svm.libsvmDecision(xs.row(i).data()), dec, 1e-5);
  }
  svm_free_and_destroy_model(&m);
  EXPECT_GT(svm.supportVectorCount(), 0);
}

TEST(Svm, SaveLoadRoundTripAndProbability) {
  FeatureMatrix x;
  std::vector<bool> y;
  blobs(90, 4, 9, x, y);
  // overlap the classes a little so Platt scaling has something to fit
  for (int i = 0; i < 10; ++i)
    y[static_cast<std::size_t>(i * 7)] = !y[static_cast<std::size_t>(i * 7)];
  RbfSvmOptions o;
  o.probability = true;
  const FeatureMatrix xs = FeatureScaler::fit(x).transform(x);
  const BinarySvm svm = BinarySvm::train(xs, y, o);
  ASSERT_TRUE(svm.hasProbability());
  ArchiveWriter w;
  svm.save(w);
  TempDir dir;
  const std::string path = dir.path() + "/svm.bin";
  w.save(path, "mop-test", 3);
  ArchiveReader r = ArchiveReader::open(path, "mop-test", 3);
  const BinarySvm back = BinarySvm::load(r);
  r.expectEnd();
  for (int i = 0; i < xs.rows(); ++i) {
    EXPECT_EQ(back.decision(xs.row(i).data()), svm.decision(xs.row(i).data()));
    const double p = back.probability(xs.row(i).data());
    EXPECT_GT(p, 0.0);
    EXPECT_LT(p, 1.0);
  }
  // Platt probabilities increase with the decision value
  EXPECT_LT(svm.probabilityOfDecision(-1.0), svm.probabilityOfDecision(1.0));
  EXPECT_THROW(ArchiveReader::open(path, "mop-test", 4), IoError);
  EXPECT_THROW(ArchiveReader::open(path, "other-kind", 3), IoError);
  // truncated file
  const std::string bytes = readTextFile(path);
  writeTextAtomic(path, bytes.substr(0, bytes.size() / 2));
  ArchiveReader t = ArchiveReader::open(path, "mop-test", 3);
  try {
    BinarySvm::load(t);
    FAIL() << "truncated model loaded";
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

TEST(Svm, BadInput) {
  FeatureMatrix x(4, 2);
  x.setRandom();
  EXPECT_THROW(BinarySvm::train(x, {true, true, true, true}, {}), DataError);
  EXPECT_THROW(BinarySvm::train(x, {true, false}, {}), DataError);
  RbfSvmOptions o;
  o.C = -1;
  EXPECT_THROW(BinarySvm::train(x, {true, false, true, false}, o), InvalidArgument);
  x(0, 0) = std::nanf("");
  EXPECT_THROW(BinarySvm::train(x, {true, false, true, false}, {}), DataError);
  GridSearchOptions g;
  g.folds = 1;
  EXPECT_THROW(g.validate(), InvalidArgument);
  EXPECT_THROW(FeatureScaler::fit(FeatureMatrix(0, 3)), DataError);
}

TEST(RbfKernelCache, HoldsTheRbfKernelAndBuildsEachGammaOnce) {
  FeatureMatrix x;
  std::vector<bool> y;
  blobs(40, 7, 21, x, y);
  const FeatureMatrix xs = FeatureScaler::fit(x).transform(x);
  const RbfKernelCache k(xs);
  EXPECT_EQ(k.rows(), 40);
  EXPECT_EQ(k.built(), 0u);
  for (const double gamma : {0.05, 0.7})
    for (int i = 0; i < 40; i += 3)
      for (int j = 0; j < 40; j += 5) {
        double d2 = 0;
        for (int c = 0; c < 7; ++c) {
          const double d = static_cast<double>(xs(i, c)) - static_cast<double>(xs(j, c));
          d2 += d * d;
        }
        EXPECT_NEAR(k.value(gamma, i, j), std::exp(-gamma * d2), 1e-12);
        EXPECT_EQ(k.value(gamma, i, j), k.value(gamma, j, i));
      }
  EXPECT_EQ(k.value(0.7, 5, 5), 1.0);
  EXPECT_EQ(k.built(), 2u);  // one matrix per γ, whatever the number of lookups
  // A budget of one matrix: alternating γ rebuilds (least recently used evicted).
  const RbfKernelCache small(xs, 40.0 * 42.0 * 16.0 / (1024.0 * 1024.0));
  small.value(0.1, 0, 1);
  small.value(0.2, 0, 1);
  small.value(0.1, 0, 1);
  EXPECT_EQ(small.built(), 3u);
  FeatureMatrix bad = xs;
  bad(3, 2) = std::nanf("");
  EXPECT_THROW(RbfKernelCache{bad}, DataError);
  EXPECT_THROW(RbfKernelCache(xs, 0.0), InvalidArgument);
}

TEST(RbfKernelCache, SvmOnTheCachedKernelIsTheRbfSvm) {
  // libsvm on the precomputed kernel and libsvm with its own RBF kernel solve the same dual.
  FeatureMatrix x;
  std::vector<bool> y;
  ring(150, 8, x, y);
  const FeatureMatrix xs = FeatureScaler::fit(x).transform(x);
  const RbfKernelCache k(xs);
  RbfSvmOptions o;
  o.C = 8;
  o.gamma = 0.7;
  std::vector<int> all(150), odd;  // "odd": rows i % 3 != 0 (both classes)
  for (int i = 0; i < 150; ++i) all[static_cast<std::size_t>(i)] = i;
  for (int i = 0; i < 150; ++i)
    if (i % 3 != 0) odd.push_back(i);
  const BinarySvm rbf = BinarySvm::train(xs, y, o);
  const BinarySvm pre = BinarySvm::train(k, all, y, o);
  EXPECT_EQ(pre.supportIndices(), rbf.supportIndices());
  EXPECT_EQ(pre.C(), 8);
  EXPECT_EQ(pre.gamma(), 0.7);
  EXPECT_NEAR(pre.rho(), rbf.rho(), 1e-9);
  for (int i = 0; i < 150; ++i)
    EXPECT_NEAR(pre.decision(xs.row(i).data()), rbf.decision(xs.row(i).data()), 1e-9);
  // A subset: support indices refer to positions in `rows`, support vectors are those rows.
  const std::vector<bool> yo = selectElements(y, odd);
  const BinarySvm rbf_odd = BinarySvm::train(selectRows(xs, odd), yo, o);
  const BinarySvm pre_odd = BinarySvm::train(k, odd, yo, o);
  EXPECT_EQ(pre_odd.supportIndices(), rbf_odd.supportIndices());
  for (int s = 0; s < pre_odd.supportVectorCount(); ++s)
    EXPECT_TRUE(pre_odd.supportVectors().row(s).isApprox(xs.row(
        odd[static_cast<std::size_t>(pre_odd.supportIndices()[static_cast<std::size_t>(s)])])));
  for (int i = 0; i < 150; i += 3)
    EXPECT_NEAR(pre_odd.decision(xs.row(i).data()), rbf_odd.decision(xs.row(i).data()), 1e-9);
  EXPECT_THROW(BinarySvm::train(k, {0, 150}, {true, false}, o), DataError);
  EXPECT_THROW(BinarySvm::train(k, {0, 1, 2}, {true, false}, o), DataError);
  EXPECT_THROW(BinarySvm::train(k, {0, 2, 4}, {true, true, true}, o), DataError);
}

TEST(RbfKernelCache, GridSearchEqualsCrossValidationWithLibsvmsOwnKernel) {
  // Every grid point's held-out decisions come from the cached kernel; crossValidatedDecision
  // trains and predicts with libsvm's RBF kernel on the same folds.
  FeatureMatrix x;
  std::vector<bool> y;
  ring(120, 12, x, y);
  const FeatureMatrix xs = FeatureScaler::fit(x).transform(x);
  std::vector<int> groups(120);
  for (int i = 0; i < 120; ++i) groups[static_cast<std::size_t>(i)] = i / 4;  // 30 "objects"
  GridSearchOptions g;
  g.log2c_step = g.log2g_step = 4;
  g.fine = false;
  g.folds = 3;
  g.seed = 5;
  const RbfKernelCache k(xs);
  const GridSearchResult r = gridSearchRbf(k, y, groups, g);
  EXPECT_EQ(k.built(), 5u);  // the five γ of the coarse grid, shared by its six C values
  RbfSvmOptions o;
  o.C = r.C;
  o.gamma = r.gamma;
  const std::vector<double> cv = crossValidatedDecision(xs, y, groups, o, 3, 5);
  for (std::size_t i = 0; i < cv.size(); ++i) EXPECT_NEAR(r.heldout_decision[i], cv[i], 1e-8);
  for (const GridPoint& p : r.evaluated) {
    RbfSvmOptions q;
    q.C = std::exp2(p.log2c);
    q.gamma = std::exp2(p.log2g);
    EXPECT_NEAR(balancedAccuracy(crossValidatedDecision(xs, y, groups, q, 3, 5), y),
                p.balanced_accuracy, 1e-12)
        << "log2 C " << p.log2c << ", log2 gamma " << p.log2g;
  }
  // The matrix overload builds its own cache and finds the same point.
  const GridSearchResult again = gridSearchRbf(xs, y, groups, g);
  EXPECT_EQ(again.C, r.C);
  EXPECT_EQ(again.gamma, r.gamma);
  EXPECT_THROW(gridSearchRbf(k, std::vector<bool>(119, true), groups, g), DataError);
}

TEST(Scaling, MapsTrainingRangeToMinusOnePlusOne) {
  FeatureMatrix x(3, 3);
  x << 0, 5, 2,  //
      10, 5, 4,  //
      5, 5, 3;
  const FeatureScaler s = FeatureScaler::fit(x);
  const FeatureMatrix t = s.transform(x);
  EXPECT_FLOAT_EQ(t(0, 0), -1);
  EXPECT_FLOAT_EQ(t(1, 0), 1);
  EXPECT_FLOAT_EQ(t(2, 0), 0);
  EXPECT_FLOAT_EQ(t(1, 1), 0);  // constant column
  FeatureMatrix outside(1, 3);
  outside << 20, 5, 1;
  EXPECT_FLOAT_EQ(s.transform(outside)(0, 0), 3);  // test data may exceed the range
  EXPECT_THROW(s.transform(FeatureMatrix(1, 2)), DataError);
}
