// mop experiment categorization: the evaluation protocol of sec. 2.6.1-2.6.3 on a feature file
// (mop features) or a dataset (features extracted first), the PCL peers on the same splits,
// learning curves, and optionally real mOSD segments classified by a model trained on the
// synthetic views (--real-mosd).

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli.hpp"
#include "dataset_views.hpp"
#include "mop/classify/categorization_experiment.hpp"
#include "mop/classify/peers.hpp"
#include "mop/classify/protocol.hpp"
#include "mop/classify/real_mosd.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/features/extraction.hpp"

namespace fs = std::filesystem;

namespace mop::cli {

namespace {

//! "boxes=books,drink_cartons;cylinders=cans" → real class → synthetic categories.
std::map<std::string, std::vector<std::string>> parseRealClasses(const std::string& s) {
  std::map<std::string, std::vector<std::string>> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ';')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      throw UsageError("--real-classes: '" + item + "' is not CLASS=CATEGORY[,CATEGORY...]");
    std::stringstream cs(item.substr(eq + 1));
    std::string c;
    auto& cats = out[item.substr(0, eq)];
    while (std::getline(cs, c, ','))
      if (!c.empty()) cats.push_back(c);
  }
  if (out.size() < 2) throw UsageError("--real-classes: needs at least 2 classes, got '" + s + "'");
  return out;
}

//! Parses a comma-separated list of positive, increasing integers (empty = none given).
std::vector<int> curvePoints(const std::string& text, const std::string& option) {
  std::vector<int> out;
  if (text.empty()) return out;
  for (const std::string& item : splitList(text)) {
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || v < 1)
      throw UsageError(option + ": '" + item + "' is not a positive integer");
    if (!out.empty() && v <= out.back()) throw UsageError(option + ": values must increase");
    out.push_back(v);
  }
  if (out.empty()) throw UsageError(option + ": no values");
  return out;
}

struct CatArgs {
  std::string dataset, features, peer_features, out, real_mosd, descriptor_options;
  std::string real_classes = "boxes=books,drink_cartons;cylinders=cans,cups";
  std::string curve_objects, curve_views;  // comma-separated curve points (empty = defaults)
  bool quick = false, json = false, thesis_classes = false, no_peers = false, no_curves = false;
  int splits = 0, train_objects = 6, curve_repetitions = 0, words = 50, min_objects = -1;
  DatasetViewOptions views;
  int mlp_bags = classify::FusionOptions{}.bags;
  double mlp_bag_fraction = classify::FusionOptions{}.bag_fraction;
  std::uint64_t seed = 1;
};

void addCategorizationOptions(CLI::App* cmd, CatArgs& a) {
  cmd->add_option("--dataset", a.dataset,
                  "mop dataset directory or Washington RGB-D Object Dataset folder (features are "
                  "extracted into OUT)");
  addDatasetViewOptions(cmd, a.views);
  cmd->add_option(
      "--descriptor-options", a.descriptor_options,
      "with --dataset: descriptor options JSON passed to mop features (see mop features --help)");
  cmd->add_option("--features", a.features, "feature file written by mop features");
  cmd->add_option("--peer-features", a.peer_features,
                  "feature file with the PCL peer descriptors pcl_esf, pcl_vfh (default with "
                  "--dataset: extracted into OUT/peers.mopfeat)");
  cmd->add_option("--out", a.out, "output directory")->required();
  cmd->add_option("--splits", a.splits, "random splits (default 5, --quick 2)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--train-objects", a.train_objects, "training objects per class (default 6)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--min-objects", a.min_objects,
                  "exclude (and report) classes with fewer objects (default 0; 6 for a Washington "
                  "folder, the dissertation's selection)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--curve-repetitions", a.curve_repetitions,
                  "random splits per learning-curve point (default 30, --quick 1)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--words", a.words, "bag-of-words vocabulary size (default 50, sec. 2.4)")
      ->check(CLI::Range(2, 100000));
  cmd->add_option(
      "--curve-objects", a.curve_objects,
      "training objects per class of the Fig. 19 curve, e.g. 1,2,4,6 (default 1-10 up to "
      "--train-objects; --quick: 1 and --train-objects)");
  cmd->add_option(
      "--curve-views", a.curve_views,
      "training views per object of the Fig. 20-22 curves, e.g. 1,3,6 (default 1,2,3,4,6,9,"
      "12,18 up to half the views; --quick: 1,3)");
  addMlpBagOptions(cmd, a.mlp_bags, a.mlp_bag_fraction);
  cmd->add_flag("--no-curves", a.no_curves, "skip the learning curves (Fig. 19-22)");
  cmd->add_flag("--no-peers", a.no_peers, "skip the PCL peers");
  cmd->add_option("--seed", a.seed, "seed of the splits");
  cmd->add_flag("--quick", a.quick,
                "coarse grid (2^4 steps, 3 grid folds), 2 splits, 1 repetition per curve point");
  cmd->add_flag("--thesis-classes", a.thesis_classes,
                "exclude perforators/phones, merge forks/knives/spoons (sec. 2.6.1)");
  cmd->add_option("--real-mosd", a.real_mosd,
                  "labelled mOSD clouds DIR/<class>/*.pcd: train on the synthetic views of "
                  "--real-classes, classify every labelled object (3d and 2d+3d)");
  cmd->add_option(
      "--real-classes", a.real_classes,
      "real class = synthetic categories, e.g. 'boxes=books,drink_cartons;cylinders=cans,cups'");
  cmd->add_flag("--json", a.json, "print the summary JSON on stdout");
}

//! The feature files to evaluate: --features as given, or extracted from --dataset into OUT
//! (kept files reused when they are of the same dataset and options); `peer_feat` empty with
//! --no-peers.
std::string featureFiles(const CatArgs& a, const GlobalOptions& g, std::string& peer_feat) {
  std::string feat = a.features;
  peer_feat = a.peer_features;
  if (!a.dataset.empty()) {
    feat = a.out + "/features.mopfeat";
    const std::string id = datasetId(a.dataset, a.views);
    const std::string hint = "remove it or choose another --out";
    if (fs::exists(feat)) {
      requireFeaturesOf(feat, id, hint, a.descriptor_options);
    } else {
      std::vector<std::string> args = {"features", a.dataset, "--out", feat};
      for (const auto& arg : datasetViewArgs(a.views)) args.push_back(arg);
      if (!a.descriptor_options.empty()) {
        args.push_back("--descriptor-options");
        args.push_back(a.descriptor_options);
      }
      if (g.quiet) args.insert(args.begin(), "--quiet");
      const int rc = runMop(args);
      if (rc != 0)
        throw DataError(a.dataset + ": feature extraction failed (exit " + std::to_string(rc) +
                        ")");
    }
    if (peer_feat.empty() && !a.no_peers) {
      peer_feat = a.out + "/peers.mopfeat";
      if (fs::exists(peer_feat)) {
        requireFeaturesOf(peer_feat, id, hint);
      } else {
        const auto source = datasetViews(a.dataset, a.views);
        features::extractFeatures(*source, classify::peerDescriptors(), id, peer_feat, {},
                                  g.progress());
      }
    }
  }
  if (a.no_peers) peer_feat.clear();
  return feat;
}

classify::ProtocolOptions protocolOptions(const CatArgs& a) {
  classify::ProtocolOptions po;
  po.seed = a.seed;
  po.split.train_objects = a.train_objects;
  po.split.min_objects = a.min_objects >= 0                                     ? a.min_objects
                         : !a.dataset.empty() && isWashingtonDataset(a.dataset) ? 6
                                                                                : 0;
  po.vocabulary.words = a.words;
  po.fusion.bags = a.mlp_bags;
  po.fusion.bag_fraction = a.mlp_bag_fraction;
  if (a.thesis_classes) po.mapping = classify::ClassMapping::thesisMpiIpa();
  po.splits = a.splits > 0 ? a.splits : (a.quick ? 2 : 5);
  if (a.quick) {
    po.bank = classify::SvmBankOptions::quick();
    po.fusion.candidates = {{4}, {8}};
    po.fusion.mlp.max_iterations = 200;
  }
  return po;
}

void runCategorization(const CatArgs& a, const GlobalOptions& g) {
  if (a.dataset.empty() == a.features.empty())
    throw UsageError("give exactly one of --dataset DIR and --features FILE");
  if (!a.descriptor_options.empty() && a.dataset.empty())
    throw UsageError("--descriptor-options needs --dataset (a feature file records its options)");
  classify::CategorizationExperimentOptions eo;
  // Usage errors before any work.
  eo.curve_objects = curvePoints(a.curve_objects, "--curve-objects");
  eo.curve_views = curvePoints(a.curve_views, "--curve-views");
  eo.curve_repetitions = a.curve_repetitions;
  eo.curves = !a.no_curves;
  eo.quick = a.quick;
  if (!a.real_mosd.empty()) {
    classify::RealMosdOptions ro;
    ro.dir = a.real_mosd;
    ro.classes = parseRealClasses(a.real_classes);
    ro.validate();
    eo.real = ro;
  }
  fs::create_directories(a.out);
  std::string peer_feat;
  const std::string feat = featureFiles(a, g, peer_feat);
  const classify::FeatureTable table = classify::loadFeatureTable(feat);
  classify::FeatureTable peers;
  if (!peer_feat.empty()) peers = classify::loadFeatureTable(peer_feat);
  eo.protocol = protocolOptions(a);
  const classify::CategorizationExperimentResult r = classify::runCategorizationExperiment(
      table, eo, peer_feat.empty() ? nullptr : &peers, g.progress());
  // Everything is computed: write the outputs.
  r.write(a.out, {{"features", feat},
                  {"peer_features", peer_feat},
                  {"quick", a.quick},
                  {"mlp_bags", a.mlp_bags},
                  {"mlp_bag_fraction", a.mlp_bag_fraction}});
  if (a.json) printJson(r.summaryJson());
}

}  // namespace

void registerExperimentCategorizationCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = experimentCommand(app)->add_subcommand(
      "categorization",
      "object-wise random splits, composite classifier, accuracy per mode and "
      "descriptor, PCL peers, confusion matrices, ROC/EER, learning curves, real "
      "mOSD segments (sec. 2.6)");
  auto a = std::make_shared<CatArgs>();
  addCategorizationOptions(cmd, *a);
  cmd->callback([a, &g]() { runCategorization(*a, g); });
}

}  // namespace mop::cli
