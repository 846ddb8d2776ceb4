// Speed of the composite classifier (sec. 2.5): training on one protocol split, and prediction
// per view excluding feature extraction (goal <= 1 ms), with the PCL peers' classifiers on the
// same input (ESF + SVM bank argmax, VFH + 1-NN under chi-square), and the layer-1 grid search
// of one descriptor on mop's shared precomputed kernel against libsvm's own RBF kernel; and the
// bag-of-words vocabularies of one split (OpenCV kmeans), which training leaves out.
//
//   MOP_BENCH_FEATURES=OUT/features.mopfeat MOP_BENCH_PEERS=OUT/peers.mopfeat
//     build/bench/bench_classify --benchmark_format=json   (one command line)
//
// With MOP_BENCH_FEATURES the table is a real feature file (mop features), split like the
// protocol's first split (6 training objects per class, thesis classes when the file has the
// MPI-IPA categories); without it, a synthetic table of the same shape (14 classes, 6 training
// objects x 6 views, the descriptor dimensions of Table 2). Training uses 2 OpenMP threads (the
// machine's two cores) and the grid of `mop experiment categorization --quick` (log2 step 4,
// 3 folds) unless MOP_BENCH_FULL_GRID=1 (libsvm guide grid with refinement, 5 folds).

#include <benchmark/benchmark.h>
#include <omp.h>

#include <cstdlib>
#include <memory>
#include <set>

#include "mop/classify/composite.hpp"
#include "mop/classify/feature_table.hpp"
#include "mop/classify/peers.hpp"
#include "mop/classify/protocol.hpp"
#include "mop/core/rng.hpp"
#include "mop/learn/knn.hpp"
#include "mop/learn/scaling.hpp"
#include "mop/learn/svm.hpp"

using namespace mop;
using namespace mop::classify;

namespace {

FeatureTable syntheticRealisticTable() {
  // Dimensions of the view-level vectors: bag-of-words columns are 50-word histograms.
  const std::vector<std::pair<std::string, std::pair<std::string, int>>> cols = {
      {"surf", {"2d", 50}},   {"phog", {"2d", 150}},        {"selfsim", {"2d", 50}},
      {"color", {"2d", 225}}, {"d2", {"3d", 64}},           {"shape_index", {"3d", 50}},
      {"sc3d", {"3d", 50}},   {"depth_buffer", {"3d", 256}}};
  FeatureTable t;
  t.source = "synthetic (Table 2 dimensions)";
  for (const auto& [n, md] : cols)
    t.columns.push_back(DescriptorColumn{n, md.first, false, md.second, {}});
  Rng rng(7);
  const int classes = 14, objects = 7, views = 12;
  for (int c = 0; c < classes; ++c) {
    std::vector<std::vector<double>> centre;
    for (const auto& col : t.columns) {
      std::vector<double> m(static_cast<std::size_t>(col.dim));
      for (auto& x : m) x = rng.uniform(0, 1);
      centre.push_back(m);
    }
    for (int o = 0; o < objects; ++o) {
      std::vector<std::vector<double>> obj = centre;
      for (auto& m : obj)
        for (auto& x : m) x += rng.normal(0, 0.3);
      for (int v = 0; v < views; ++v) {
        ViewFeatures vf;
        vf.category = "c" + std::to_string(c);
        vf.instance = "o" + std::to_string(o);
        vf.view = v;
        for (const auto& m : obj) {
          std::vector<float> f;
          for (double x : m) f.push_back(static_cast<float>(x + rng.normal(0, 0.4)));
          vf.global.push_back(f);
          vf.local.emplace_back();
          vf.failed.push_back(false);
        }
        t.views.push_back(std::move(vf));
      }
    }
  }
  return t;
}

struct Setup {
  FeatureTable table, peers;
  bool have_peers = false;
  ProtocolOptions options;
  Split split;
  TrainingSet train;
  std::map<std::string, std::string> modality;
  std::vector<FeatureMatrix> test;
  std::unique_ptr<CompositeClassifier> trained;  // trained on first use (the prediction benchmarks)
  SvmBank esf_bank;
  learn::KnnClassifier vfh_knn;
  FeatureMatrix esf_test, vfh_test;

  Setup() {
    const char* f = std::getenv("MOP_BENCH_FEATURES");
    table = f ? loadFeatureTable(f) : syntheticRealisticTable();
    if (const char* p = std::getenv("MOP_BENCH_PEERS")) {
      peers = loadFeatureTable(p);
      have_peers = true;
    }
    std::set<std::string> cats;
    for (const auto& v : table.views) cats.insert(v.category);
    if (cats.count("forks") && cats.count("phones")) options.mapping = ClassMapping::thesisMpiIpa();
    const char* full = std::getenv("MOP_BENCH_FULL_GRID");
    if (!(full && std::string(full) == "1")) {
      options.bank.grid.log2c_step = options.bank.grid.log2g_step = 4;
      options.bank.grid.fine = false;
      options.bank.grid.folds = options.bank.oof_folds = 3;
    }
    options.bank.threads = options.fusion.threads = 2;
    options.bank.grid.threads = 2;
    split = makeSplit(table, options.mapping, options.split, deriveSeed(options.seed, 0));
    features::VocabularyOptions vo = options.vocabulary;
    const auto vocab = buildVocabularies(table, split.train_views, vo);
    train = splitTrainingSet(table, split, vocab, &modality);
    test = descriptorMatrices(table, split.test_views, vocab);
    if (have_peers) {
      std::map<std::string, int> row;
      for (std::size_t i = 0; i < peers.views.size(); ++i)
        row[peers.views[i].category + "/" + peers.views[i].instance + "/" +
            std::to_string(peers.views[i].view)] = static_cast<int>(i);
      auto mat = [&](const std::vector<int>& views, int col) {
        FeatureMatrix m(static_cast<Eigen::Index>(views.size()),
                        peers.columns[static_cast<std::size_t>(col)].dim);
        for (std::size_t i = 0; i < views.size(); ++i) {
          const auto& tv = table.views[static_cast<std::size_t>(views[i])];
          const auto& g = peers
                              .views[static_cast<std::size_t>(row.at(
                                  tv.category + "/" + tv.instance + "/" + std::to_string(tv.view)))]
                              .global[static_cast<std::size_t>(col)];
          for (int j = 0; j < m.cols(); ++j)
            m(static_cast<Eigen::Index>(i), j) = g[static_cast<std::size_t>(j)];
        }
        return m;
      };
      const int esf = peers.columnIndex(kPeerEsf), vfh = peers.columnIndex(kPeerVfh);
      TrainingSet ts = train;
      ts.descriptor_names = {kPeerEsf};
      ts.features = {mat(split.train_views, esf)};
      esf_bank = SvmBank::train(ts, options.bank, nullptr);
      esf_test = mat(split.test_views, esf);
      vfh_knn =
          learn::KnnClassifier::train(mat(split.train_views, vfh), train.labels, options.peer_knn);
      vfh_test = mat(split.test_views, vfh);
    }
  }
};

Setup& setup() {
  static Setup s;
  return s;
}

// The composite classifier of the split, trained once when a prediction benchmark first needs
// it (a run of BM_TrainComposite alone trains only inside its timed loop).
const CompositeClassifier& trainedClassifier() {
  Setup& s = setup();
  if (!s.trained)
    s.trained = std::make_unique<CompositeClassifier>(
        CompositeClassifier::train(s.train, s.modality, {}, s.options.bank, s.options.fusion));
  return *s.trained;
}

void BM_TrainComposite(benchmark::State& state) {
  Setup& s = setup();
  for (auto _ : state) {
    const CompositeClassifier cc =
        CompositeClassifier::train(s.train, s.modality, {}, s.options.bank, s.options.fusion);
    benchmark::DoNotOptimize(&cc);
  }
  state.counters["train_views"] = static_cast<double>(s.train.samples());
  state.counters["classes"] = static_cast<double>(s.train.class_names.size());
  state.counters["svms"] =
      static_cast<double>(s.train.class_names.size() * s.train.features.size());
  state.counters["threads"] = 2;
}

// The bag-of-words vocabularies of one split (OpenCV kmeans over the training views' local
// descriptors: SURF, self-similarity, SC3D), which every protocol split and learning-curve
// point builds before training and BM_TrainComposite leaves out.
void BM_BuildVocabularies(benchmark::State& state) {
  Setup& s = setup();
  bool any_bow = false;
  for (const auto& c : s.table.columns) any_bow = any_bow || c.bow;
  if (!any_bow) {
    state.SkipWithError(
        "the table has no bag-of-words columns: set MOP_BENCH_FEATURES to a mop feature file");
    return;
  }
  std::size_t words = 0;
  for (auto _ : state) {
    const auto vocab = buildVocabularies(s.table, s.split.train_views, s.options.vocabulary);
    words = 0;
    for (const auto& v : vocab) words += static_cast<std::size_t>(v.size());
    benchmark::DoNotOptimize(words);
  }
  state.counters["train_views"] = static_cast<double>(s.split.train_views.size());
  state.counters["words"] = static_cast<double>(words);
}

// The C/γ grid search of every class of one descriptor (phog, the layer-1 work of one column),
// one thread: on mop's shared precomputed kernel (one matrix per γ for all classes, C values and
// folds) against libsvm's own RBF kernel, which every training and held-out prediction
// evaluates anew (the same folds and grid, point by point with crossValidatedDecision).
struct GridInput {
  FeatureMatrix x;
  std::vector<std::vector<bool>> positive;
  learn::GridSearchOptions grid;
};

const GridInput& gridInput() {
  static const GridInput in = [] {
    Setup& s = setup();
    GridInput g;
    const auto k = static_cast<std::size_t>(s.table.columnIndex("phog"));
    g.x = learn::FeatureScaler::fit(s.train.features[k]).transform(s.train.features[k]);
    for (std::size_t c = 0; c < s.train.class_names.size(); ++c) {
      std::vector<bool> p;
      for (int l : s.train.labels) p.push_back(l == static_cast<int>(c));
      g.positive.push_back(p);
    }
    g.grid = s.options.bank.grid;
    g.grid.fine = false;
    g.grid.threads = 1;
    return g;
  }();
  return in;
}

void BM_GridSearchDescriptor_KernelCache(benchmark::State& state) {
  const GridInput& in = gridInput();
  const auto& groups = setup().train.groups;
  for (auto _ : state) {
    const learn::RbfKernelCache kernels(in.x);
    for (const auto& p : in.positive) {
      const learn::GridSearchResult r = learn::gridSearchRbf(kernels, p, groups, in.grid);
      benchmark::DoNotOptimize(r.C);
    }
  }
  state.counters["samples"] = static_cast<double>(in.x.rows());
  state.counters["dim"] = static_cast<double>(in.x.cols());
  state.counters["classes"] = static_cast<double>(in.positive.size());
}

void BM_GridSearchDescriptor_LibsvmRbf(benchmark::State& state) {
  const GridInput& in = gridInput();
  const auto& groups = setup().train.groups;
  const learn::GridSearchOptions& g = in.grid;
  for (auto _ : state) {
    for (const auto& p : in.positive)
      for (double lc = g.log2c_min; lc <= g.log2c_max + 1e-9; lc += g.log2c_step)
        for (double lg = g.log2g_min; lg <= g.log2g_max + 1e-9; lg += g.log2g_step) {
          learn::RbfSvmOptions o = g.svm;
          o.C = std::exp2(lc);
          o.gamma = std::exp2(lg);
          const std::vector<double> d =
              learn::crossValidatedDecision(in.x, p, groups, o, g.folds, g.seed);
          benchmark::DoNotOptimize(d.data());
        }
  }
  state.counters["samples"] = static_cast<double>(in.x.rows());
  state.counters["dim"] = static_cast<double>(in.x.cols());
  state.counters["classes"] = static_cast<double>(in.positive.size());
}

void predictMode(benchmark::State& state, const std::string& mode) {
  Setup& s = setup();
  const CompositeClassifier& classifier = trainedClassifier();
  omp_set_num_threads(1);
  const Eigen::Index n = s.test[0].rows();
  Eigen::Index i = 0;
  for (auto _ : state) {
    std::vector<const float*> raw;
    for (const auto& m : s.test) raw.push_back(m.row(i).data());
    const Prediction p = classifier.predict(mode, raw);
    benchmark::DoNotOptimize(p.label);
    i = (i + 1) % n;
  }
  state.counters["test_views"] = static_cast<double>(n);
}

void BM_PredictComposite_2d3d(benchmark::State& state) { predictMode(state, "2d+3d"); }
void BM_PredictComposite_3d(benchmark::State& state) { predictMode(state, "3d"); }
void BM_PredictComposite_2d(benchmark::State& state) { predictMode(state, "2d"); }

// One peer prediction per iteration, cycling through the peer's test rows; skipped without
// MOP_BENCH_PEERS.
template <typename Predict>
void predictPeer(benchmark::State& state, const FeatureMatrix& rows, Predict predict) {
  if (!setup().have_peers) {
    state.SkipWithError("set MOP_BENCH_PEERS to a peers.mopfeat");
    return;
  }
  Eigen::Index i = 0;
  for (auto _ : state) {
    predict(rows.row(i).data());
    i = (i + 1) % rows.rows();
  }
}

void BM_PredictPeer_EsfSvm(benchmark::State& state) {
  Setup& s = setup();
  predictPeer(state, s.esf_test, [&](const float* x) {
    const auto d = s.esf_bank.decisions(0, x);
    benchmark::DoNotOptimize(d.data());
  });
}

void BM_PredictPeer_VfhKnn(benchmark::State& state) {
  Setup& s = setup();
  predictPeer(state, s.vfh_test,
              [&](const float* x) { benchmark::DoNotOptimize(s.vfh_knn.predict(x)); });
}

}  // namespace

BENCHMARK(BM_TrainComposite)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_BuildVocabularies)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_GridSearchDescriptor_KernelCache)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GridSearchDescriptor_LibsvmRbf)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PredictComposite_2d3d)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PredictComposite_3d)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PredictComposite_2d)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PredictPeer_EsfSvm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PredictPeer_VfhKnn)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
