#include <gtest/gtest.h>

#include <algorithm>

#include "mop/classify/model_file.hpp"
#include "mop/classify/protocol.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/rng.hpp"
#include "mop/learn/cross_validation.hpp"
#include "synthetic_table.hpp"

using namespace mop;
using namespace mop::classify;

namespace {
ProtocolOptions quickOptions() {
  ProtocolOptions o;
  o.split.train_objects = 3;
  o.splits = 2;
  o.bank.grid.log2c_step = 4;
  o.bank.grid.log2g_step = 4;
  o.bank.grid.fine = false;
  o.bank.grid.folds = 3;
  o.bank.oof_folds = 3;
  o.fusion.candidates = {{2}, {4}};
  o.fusion.mlp.max_iterations = 200;
  o.vocabulary.words = 6;
  return o;
}
//! `n` samples of 5 standard-normal values with random labels a/b, `per_object` per object.
TrainingSet randomLabelSet(Rng& rng, int n, int per_object) {
  TrainingSet ts;
  ts.class_names = {"a", "b"};
  ts.descriptor_names = {"x"};
  ts.features.resize(1);
  ts.features[0].resize(n, 5);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < 5; ++j) ts.features[0](i, j) = static_cast<float>(rng.normal());
    ts.labels.push_back(rng.bernoulli(0.5) ? 1 : 0);
    ts.groups.push_back(i / per_object);
  }
  return ts;
}
}  // namespace

TEST(Composite, FusionOfModalitiesBeatsEachModality) {
  test::SyntheticTableOptions so;
  const FeatureTable t = test::syntheticTable(so);
  const ProtocolReport rep = runProtocol(t, quickOptions());
  ASSERT_EQ(rep.mode_accuracy.count("2d+3d"), 1u);
  const double a2 = rep.mode_accuracy.at("2d").mean, a3 = rep.mode_accuracy.at("3d").mean;
  const double a23 = rep.mode_accuracy.at("2d+3d").mean;
  // Each modality alone confuses pairs of classes (≈ 50 %); together they separate all.
  EXPECT_GE(a23, 0.9);
  EXPECT_GT(a23, std::max(a2, a3) + 0.05);
  EXPECT_LT(rep.mode_roc.at("2d+3d").eer, rep.mode_roc.at("2d").eer);
  EXPECT_EQ(rep.descriptor_accuracy.size(), 5u);
  const Json j = rep.toJson();
  EXPECT_TRUE(j["modes"]["2d+3d"].contains("eer"));
  EXPECT_TRUE(j["descriptors"].contains("loc"));
}

TEST(Composite, OutOfFoldOutputsComeFromSvmsThatDidNotSeeTheSample) {
  // Random labels: an RBF SVM memorises its training samples, but a held-out prediction
  // cannot beat chance. If the MLP inputs were in-sample they would look perfect.
  Rng rng(3);
  const TrainingSet ts = randomLabelSet(rng, 120, 6);
  SvmBankOptions bo;
  bo.grid.log2c_min = 10;  // force a memorising SVM: large C, narrow kernel
  bo.grid.log2c_max = 10;
  bo.grid.log2g_min = 3;
  bo.grid.log2g_max = 3;
  bo.grid.fine = false;
  std::vector<Eigen::MatrixXd> oof;
  const SvmBank bank = SvmBank::train(ts, bo, &oof);
  int in_right = 0, oof_right = 0;
  for (int i = 0; i < 120; ++i) {
    const auto d = bank.decisions(0, ts.features[0].row(i).data());
    in_right += (d[1] > d[0]) == (ts.labels[static_cast<std::size_t>(i)] == 1);
    oof_right += (oof[0](i, 1) > oof[0](i, 0)) == (ts.labels[static_cast<std::size_t>(i)] == 1);
  }
  EXPECT_GE(in_right, 115);
  EXPECT_LE(oof_right, 80);  // chance is 60 ± 5.5
}

TEST(Composite, CommitteeIsTheMeanOfTheOutOfFoldSvms) {
  // Three classes of Gaussian blobs, 4 objects each. The committee of a (descriptor, class)
  // must equal the mean decision of k SVMs trained here with libsvm on the same object-wise
  // folds and the grid search's C and γ, and each out-of-fold value must be the decision of the
  // member that did not see the sample.
  Rng rng(11);
  TrainingSet ts;
  ts.class_names = {"a", "b", "c"};
  ts.descriptor_names = {"x"};
  ts.features.resize(1);
  const int objects = 12, views = 6;
  ts.features[0].resize(objects * views, 3);
  for (int o = 0; o < objects; ++o)
    for (int v = 0; v < views; ++v) {
      const int i = o * views + v;
      for (int j = 0; j < 3; ++j)
        ts.features[0](i, j) = static_cast<float>((j == o % 3 ? 1.5 : 0.0) + rng.normal());
      ts.labels.push_back(o % 3);
      ts.groups.push_back(o);
    }
  SvmBankOptions bo;
  bo.grid.log2c_step = bo.grid.log2g_step = 4;
  bo.grid.fine = false;
  bo.grid.folds = 3;
  bo.oof_folds = 4;
  bo.seed = 5;
  std::vector<Eigen::MatrixXd> oof;
  const SvmBank bank = SvmBank::train(ts, bo, &oof);
  ASSERT_TRUE(bank.hasCommittees());
  // The bank's fold assignment (documented: object-wise, stratified, seed derived from the
  // bank's seed); recomputed independently of the bank's code path.
  const std::vector<int> folds = learn::stratifiedGroupKFold(ts.labels, ts.groups, bo.oof_folds,
                                                             deriveSeed(bo.seed, 1000003ULL));
  const auto& ds = bank.descriptor(0);
  const FeatureMatrix xs = ds.scaler.transform(ts.features[0]);
  FeatureMatrix probe(20, 3);
  for (Eigen::Index i = 0; i < probe.rows(); ++i)
    for (int j = 0; j < 3; ++j) probe(i, j) = static_cast<float>(2.0 * rng.normal());
  const FeatureMatrix ps = ds.scaler.transform(probe);
  std::vector<double> full, committee;
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(ds.classes[static_cast<std::size_t>(c)].committee_members, bo.oof_folds);
    learn::RbfSvmOptions o = bo.grid.svm;
    o.C = ds.classes[static_cast<std::size_t>(c)].C;
    o.gamma = ds.classes[static_cast<std::size_t>(c)].gamma;
    std::vector<double> mean(static_cast<std::size_t>(probe.rows()), 0.0);
    for (int f = 0; f < bo.oof_folds; ++f) {
      const auto train = learn::foldMembers(folds, f, false),
                 held = learn::foldMembers(folds, f, true);
      std::vector<bool> pos;
      for (int r : train) pos.push_back(ts.labels[static_cast<std::size_t>(r)] == c);
      const learn::BinarySvm m = learn::BinarySvm::train(learn::selectRows(xs, train), pos, o);
      // BinarySvm::decision is checked against libsvm's own evaluation in svm_test.
      for (int r : held) {
        const double ref = m.decision(xs.row(r).data());
        EXPECT_NEAR(oof[0](r, c), ref, 1e-9 * (1 + std::abs(ref)));
      }
      for (Eigen::Index i = 0; i < probe.rows(); ++i)
        mean[static_cast<std::size_t>(i)] += m.decision(ps.row(i).data()) / bo.oof_folds;
    }
    // The full SVM: trained here with libsvm on all samples with the same C and γ.
    std::vector<bool> all_pos;
    for (int l : ts.labels) all_pos.push_back(l == c);
    const learn::BinarySvm whole = learn::BinarySvm::train(xs, all_pos, o);
    for (Eigen::Index i = 0; i < probe.rows(); ++i) {
      bank.evaluate(0, probe.row(i).data(), &full, &committee);
      const double ref = mean[static_cast<std::size_t>(i)];
      EXPECT_NEAR(committee[static_cast<std::size_t>(c)], ref, 1e-7 * (1 + std::abs(ref)));
      const double ref_full = whole.decision(ps.row(i).data());
      EXPECT_NEAR(full[static_cast<std::size_t>(c)], ref_full, 1e-7 * (1 + std::abs(ref_full)));
      EXPECT_EQ(full, bank.decisions(0, probe.row(i).data()));
    }
  }
  // Without out-of-fold outputs there is no committee, and fusion refuses such a bank.
  const SvmBank plain = SvmBank::train(ts, bo, nullptr);
  EXPECT_FALSE(plain.hasCommittees());
  plain.evaluate(0, probe.row(0).data(), &full, &committee);
  EXPECT_TRUE(committee.empty());
  EXPECT_EQ(full.size(), 3u);
}

TEST(Composite, ModelFileRoundTripAndVersionCheck) {
  test::SyntheticTableOptions so;
  so.objects = 3;
  so.views = 8;
  const FeatureTable t = test::syntheticTable(so);
  const ProtocolOptions po = quickOptions();
  const Split split = makeSplit(t, {}, po.split, 1);
  const auto vocab = buildVocabularies(t, split.train_views, po.vocabulary);
  std::map<std::string, std::string> modality;
  const TrainingSet ts = splitTrainingSet(t, split, vocab, &modality);
  ModelFile m;
  m.columns = t.columns;
  m.vocabularies = vocab;
  m.classifier = CompositeClassifier::train(ts, modality, {}, po.bank, po.fusion);
  EXPECT_EQ(m.classifier.defaultMode(), "2d+3d");
  TempDir dir;
  const std::string path = dir.path() + "/m.mopmodel";
  saveModel(path, m);
  EXPECT_TRUE(looksLikeModel(path));
  const ModelFile back = loadModel(path);
  const auto test = descriptorMatrices(t, split.test_views, back.vocabularies);
  for (Eigen::Index i = 0; i < test[0].rows(); ++i) {
    std::vector<const float*> raw;
    for (const auto& x : test) raw.push_back(x.row(i).data());
    for (const std::string mode : {"2d", "3d", "2d+3d"}) {
      const Prediction a = m.classifier.predict(mode, raw), b = back.classifier.predict(mode, raw);
      // predict() evaluates only the committees; the same as fusing all of the bank's outputs.
      const Prediction f = m.classifier.fuse(mode, m.classifier.bankDecisions(raw));
      EXPECT_EQ(a.label, f.label);
      ASSERT_EQ(a.scores.size(), f.scores.size());
      for (std::size_t c = 0; c < a.scores.size(); ++c) EXPECT_EQ(a.scores[c], f.scores[c]);
      EXPECT_EQ(a.label, b.label);
      EXPECT_NEAR(a.confidence, b.confidence, 1e-5);
      EXPECT_GE(a.confidence, -1.0f);
      EXPECT_LE(a.confidence, 1.0f);
      EXPECT_EQ(a.scores.size(), 4u);
      // Calibrated probabilities: a distribution over the classes, argmax = label, saved.
      ASSERT_EQ(a.probabilities.size(), 4u);
      float sum = 0;
      for (float p : a.probabilities) sum += p;
      EXPECT_NEAR(sum, 1.0f, 1e-5);
      EXPECT_EQ(std::max_element(a.probabilities.begin(), a.probabilities.end()) -
                    a.probabilities.begin(),
                a.label);
      for (std::size_t c = 0; c < 4; ++c) EXPECT_NEAR(a.probabilities[c], b.probabilities[c], 1e-5);
    }
  }
  EXPECT_EQ(back.classifier.summary()["modes"]["2d+3d"]["calibration"]["method"], "out-of-bag");
  EXPECT_EQ(modelInfo(back)["kind"], "model");
  EXPECT_EQ(back.classifier.modes().at("2d+3d").bags(), FusionOptions{}.bags);  // the bags survive
  EXPECT_EQ(back.classifier.summary()["modes"]["3d"]["mlp_bags"], FusionOptions{}.bags);
  // another format version → clear error naming the file
  std::string bytes = readTextFile(path);
  bytes[8 + 9] = 99;  // first byte of the version after the magic
  writeTextAtomic(path, bytes);
  try {
    loadModel(path);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(std::string(e.what()).find("version"), std::string::npos) << e.what();
  }
  // feature columns from another descriptor configuration
  auto other = t.columns;
  other[0].dim = 7;
  EXPECT_THROW(requireCompatibleColumns(m.columns, other, "f.feat"), DataError);
  other = t.columns;
  other[1].options = {{"bins", 3}};
  EXPECT_THROW(requireCompatibleColumns(m.columns, other, "f.feat"), DataError);
  EXPECT_NO_THROW(requireCompatibleColumns(m.columns, t.columns, "f.feat"));
  EXPECT_THROW(m.classifier.predict("4d", {}), InvalidArgument);
  // classifyTable: every view of a table, the same as predicting its descriptor rows directly
  // (the table's columns in reverse order: matched by name, not position).
  FeatureTable shuffled = t;
  std::reverse(shuffled.columns.begin(), shuffled.columns.end());
  for (auto& v : shuffled.views) {
    std::reverse(v.global.begin(), v.global.end());
    std::reverse(v.local.begin(), v.local.end());
  }
  const std::vector<Prediction> all = classifyTable(m, shuffled, "2d+3d", "shuffled.mopfeat");
  ASSERT_EQ(all.size(), t.views.size());
  std::vector<int> every(t.views.size());
  for (std::size_t i = 0; i < every.size(); ++i) every[i] = static_cast<int>(i);
  const auto rows = descriptorMatrices(t, every, m.vocabularies);
  for (std::size_t i = 0; i < all.size(); i += 7) {
    std::vector<const float*> raw;
    for (const auto& x : rows) raw.push_back(x.row(static_cast<Eigen::Index>(i)).data());
    const Prediction direct = m.classifier.predict("2d+3d", raw);
    EXPECT_EQ(all[i].label, direct.label) << i;
    EXPECT_FLOAT_EQ(all[i].confidence, direct.confidence) << i;
  }
  EXPECT_THROW(classifyTable(m, t, "4d", "f.feat"), InvalidArgument);
  other = t.columns;
  other[0].dim = 7;
  FeatureTable bad = t;
  bad.columns = other;
  try {
    classifyTable(m, bad, "2d+3d", "bad.mopfeat");
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.mopfeat"), std::string::npos) << e.what();
  }
}

TEST(Composite, FusionBagsKeepWholeObjectsAndEveryClass) {
  // 5 classes x 4 objects x 3 views; object o has class o / 4.
  std::vector<int> labels, groups;
  for (int o = 0; o < 20; ++o)
    for (int v = 0; v < 3; ++v) {
      labels.push_back(o / 4);
      groups.push_back(o);
    }
  double kept = 0;
  const int trials = 400;
  for (int s = 0; s < trials; ++s) {
    const int c = s % 5;
    const auto rows = fusionBagRows(labels, groups, c, 0.8, static_cast<std::uint64_t>(s));
    EXPECT_EQ(rows, fusionBagRows(labels, groups, c, 0.8, static_cast<std::uint64_t>(s)));
    std::map<int, int> per_object;
    bool pos = false, neg = false;
    for (int r : rows) {
      ++per_object[groups[static_cast<std::size_t>(r)]];
      (labels[static_cast<std::size_t>(r)] == c ? pos : neg) = true;
    }
    for (const auto& [o, n] : per_object) EXPECT_EQ(n, 3) << "object " << o << " split across bags";
    EXPECT_TRUE(pos);
    EXPECT_TRUE(neg);
    kept += static_cast<double>(per_object.size()) / 20.0;
  }
  EXPECT_NEAR(kept / trials, 0.8, 0.03);  // plus the rare forced positive
  EXPECT_EQ(fusionBagRows(labels, groups, 2, 1.0, 5).size(), labels.size());
  // a tiny fraction still keeps one object of the class and one other
  const auto few = fusionBagRows(labels, groups, 3, 1e-9, 7);
  EXPECT_EQ(few.size(), 6u);
}

TEST(Composite, SingleMlpFusionIsOneMlpOnTheOutOfFoldOutputs) {
  // bags = 1 is the dissertation's layer 2: per class one MLP of the chosen structure trained
  // on all (out-of-fold) samples. Compare with an MLP trained directly on the same inputs.
  Rng rng(11);
  const int N = 90, classes = 3;
  std::vector<Eigen::MatrixXd> oof(2, Eigen::MatrixXd(N, classes));
  std::vector<int> labels, groups;
  for (int i = 0; i < N; ++i) {
    labels.push_back(i % classes);
    groups.push_back(i / 3);
    for (int k = 0; k < 2; ++k)
      for (int c = 0; c < classes; ++c)
        oof[static_cast<std::size_t>(k)](i, c) = (labels.back() == c ? 1.0 : -1.0) + rng.normal();
  }
  FusionOptions fo;
  fo.candidates = {{4}};
  fo.mlp.max_iterations = 50;
  fo.bags = 1;
  const FusionLayer f = FusionLayer::train(oof, labels, groups, {0, 1}, classes, fo);
  FeatureMatrix x(N, 2), y(N, 1);
  learn::MlpOptions o = fo.mlp;
  o.hidden = {4};
  const int c = 1;
  for (int i = 0; i < N; ++i) {
    x(i, 0) = static_cast<float>(oof[0](i, c));
    x(i, 1) = static_cast<float>(oof[1](i, c));
    y(i, 0) = labels[static_cast<std::size_t>(i)] == c ? 1.0f : -1.0f;
  }
  const learn::Mlp direct = learn::Mlp::train(x, y, o);
  for (int i = 0; i < N; i += 7) {
    const std::vector<std::vector<double>> svm = {{oof[0](i, 0), oof[0](i, 1), oof[0](i, 2)},
                                                  {oof[1](i, 0), oof[1](i, 1), oof[1](i, 2)}};
    EXPECT_FLOAT_EQ(f.scores(svm)[c], direct.predict(x.row(i).data())[0]);
  }
  // a bag of 5 answers in [-1, 1] and differs from the single MLP
  fo.bags = 5;
  const FusionLayer b = FusionLayer::train(oof, labels, groups, {0, 1}, classes, fo);
  double diff = 0;
  for (int i = 0; i < N; ++i) {
    const std::vector<std::vector<double>> svm = {{oof[0](i, 0), oof[0](i, 1), oof[0](i, 2)},
                                                  {oof[1](i, 0), oof[1](i, 1), oof[1](i, 2)}};
    const auto s = b.scores(svm);
    for (float v : s) {
      EXPECT_GE(v, -1.0f);
      EXPECT_LE(v, 1.0f);
    }
    diff += std::abs(s[c] - f.scores(svm)[c]);
  }
  EXPECT_GT(diff, 1e-3);
  fo.bags = 0;
  EXPECT_THROW(FusionLayer::train(oof, labels, groups, {0, 1}, classes, fo), InvalidArgument);
  fo.bags = 2;
  fo.bag_fraction = 0;
  EXPECT_THROW(FusionLayer::train(oof, labels, groups, {0, 1}, classes, fo), InvalidArgument);
}

TEST(Composite, BadTrainingData) {
  TrainingSet ts;
  ts.class_names = {"a", "b"};
  ts.descriptor_names = {"x"};
  ts.features = {FeatureMatrix::Zero(4, 2)};
  ts.labels = {0, 0, 0, 0};
  ts.groups = {0, 1, 2, 3};
  EXPECT_THROW(ts.validate(), DataError);  // class b has no samples
  ts.labels = {0, 1, 0, 1};
  ts.features[0](0, 0) = std::nanf("");
  EXPECT_THROW(ts.validate(), DataError);
  ts.features[0](0, 0) = 0;
  ts.groups = {0};
  EXPECT_THROW(ts.validate(), DataError);
}

TEST(Composite, SoftmaxTemperatureIsRecoveredFromLabelsDrawnWithIt) {
  // Labels drawn from softmax(s / T0): the maximum-likelihood temperature is T0 (up to sampling).
  for (const double t0 : {0.1, 0.4, 2.0}) {
    Rng rng(static_cast<std::uint64_t>(t0 * 100));
    Eigen::MatrixXd s(6000, 3);
    std::vector<int> labels;
    for (Eigen::Index i = 0; i < s.rows(); ++i) {
      std::vector<float> row(3);
      for (int c = 0; c < 3; ++c)
        row[static_cast<std::size_t>(c)] = static_cast<float>(s(i, c) = rng.uniform(-1, 1));
      const auto p = softmaxProbabilities(row, t0);
      const double u = rng.uniform();
      labels.push_back(u < p[0] ? 0 : u < p[0] + p[1] ? 1 : 2);
    }
    EXPECT_NEAR(fitSoftmaxTemperature(s, labels), t0, 0.12 * t0) << t0;
  }
  EXPECT_THROW(fitSoftmaxTemperature(Eigen::MatrixXd(2, 3), {0}), InvalidArgument);
  EXPECT_THROW(fitSoftmaxTemperature(Eigen::MatrixXd::Zero(1, 3), {5}), InvalidArgument);
}

TEST(Composite, CalibratedProbabilitiesAreUnsureOnNoise) {
  // Random labels: nothing can be learned, so held-out probabilities must stay near chance.
  Rng rng(11);
  const TrainingSet ts = randomLabelSet(rng, 160, 4);
  const ProtocolOptions po = quickOptions();
  const CompositeClassifier cc =
      CompositeClassifier::train(ts, {{"x", "3d"}}, {{"all", {"x"}}}, po.bank, po.fusion);
  double max_p = 0;
  for (int i = 0; i < 200; ++i) {
    std::vector<float> x(5);
    for (auto& v : x) v = static_cast<float>(rng.normal());
    const Prediction p = cc.predict("all", {x.data()});
    max_p += *std::max_element(p.probabilities.begin(), p.probabilities.end()) / 200.0;
  }
  EXPECT_LT(max_p, 0.65);
  EXPECT_EQ(cc.modes().at("all").calibration()["method"], "out-of-bag");
}
