#include <gtest/gtest.h>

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
  TrainingSet ts;
  ts.class_names = {"a", "b"};
  ts.descriptor_names = {"x"};
  ts.features.resize(1);
  ts.features[0].resize(120, 5);
  for (int i = 0; i < 120; ++i) {
    for (int j = 0; j < 5; ++j) ts.features[0](i, j) = static_cast<float>(rng.normal());
    ts.labels.push_back(rng.bernoulli(0.5) ? 1 : 0);
    ts.groups.push_back(i / 6);
  }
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
  const std::vector<int> folds =
      learn::stratifiedGroupKFold(ts.labels, ts.groups, bo.oof_folds, deriveSeed(bo.seed, 1000003ULL));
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
      const auto train = learn::foldMembers(folds, f, false), held = learn::foldMembers(folds, f, true);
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
    for (Eigen::Index i = 0; i < probe.rows(); ++i) {
      bank.evaluate(0, probe.row(i).data(), &full, &committee);
      const double ref = mean[static_cast<std::size_t>(i)];
      EXPECT_NEAR(committee[static_cast<std::size_t>(c)], ref, 1e-7 * (1 + std::abs(ref)));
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
  TrainingSet ts;
  ts.class_names = split.class_names;
  std::map<std::string, std::string> modality;
  for (const auto& c : t.columns) {
    ts.descriptor_names.push_back(c.name);
    modality[c.name] = c.modality;
  }
  ts.features = descriptorMatrices(t, split.train_views, vocab);
  for (int v : split.train_views) {
    ts.labels.push_back(split.view_label[static_cast<std::size_t>(v)]);
    ts.groups.push_back(split.view_object[static_cast<std::size_t>(v)]);
  }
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
      EXPECT_EQ(a.label, b.label);
      EXPECT_NEAR(a.confidence, b.confidence, 1e-5);
      EXPECT_GE(a.confidence, -1.0f);
      EXPECT_LE(a.confidence, 1.0f);
      EXPECT_EQ(a.scores.size(), 4u);
    }
  }
  EXPECT_EQ(modelInfo(back)["kind"], "model");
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
