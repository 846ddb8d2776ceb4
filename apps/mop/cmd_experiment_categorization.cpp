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

#include "bind_options.hpp"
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

struct CatArgs {
  std::string dataset, features, peer_features, out, real_mosd, descriptor_options;
  std::string real_classes = "boxes=books,drink_cartons;cylinders=cans,cups";
  std::string curve_objects, curve_views;  // comma-separated curve points (empty = defaults)
  bool quick = false, json = false, no_peers = false, no_curves = false;
  int curve_repetitions = 0;
  DatasetViewOptions views;
  classify::ProtocolOptions protocol;  // --splits, --train-objects, --min-objects
  classify::TrainModelOptions model;   // the classifier's flags, as mop train's
  BoundOptions<classify::ProtocolOptions> protocol_flags;
};

void addCategorizationOptions(CLI::App* cmd, CatArgs& a) {
  cmd->add_option("--dataset", a.dataset,
                  "mop dataset directory or Washington RGB-D Object Dataset folder (features are "
                  "extracted into OUT)");
  bindOptions(cmd, a.views);
  cmd->add_option(
      "--descriptor-options", a.descriptor_options,
      "with --dataset: descriptor options JSON passed to mop features (see mop features --help)");
  cmd->add_option("--features", a.features, "feature file written by mop features");
  cmd->add_option("--peer-features", a.peer_features,
                  "feature file with the PCL peer descriptors pcl_esf, pcl_vfh (default with "
                  "--dataset: extracted into OUT/peers.mopfeat)");
  cmd->add_option("--out", a.out, "output directory")->required();
  a.protocol_flags = bindOptions(cmd, a.protocol);
  bindOptions(cmd, a.model, {"quick"});
  cmd->add_option("--curve-repetitions", a.curve_repetitions,
                  "random splits per learning-curve point (default 30, --quick 1)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option(
      "--curve-objects", a.curve_objects,
      "training objects per class of the Fig. 19 curve, e.g. 1,2,4,6 (default 1-10 up to "
      "--train-objects; --quick: 1 and --train-objects)");
  cmd->add_option(
      "--curve-views", a.curve_views,
      "training views per object of the Fig. 20-22 curves, e.g. 1,3,6 (default 1,2,3,4,6,9,"
      "12,18 up to half the views; --quick: 1,3)");
  cmd->add_flag("--no-curves", a.no_curves, "skip the learning curves (Fig. 19-22)");
  cmd->add_flag("--no-peers", a.no_peers, "skip the PCL peers");
  cmd->add_flag("--quick", a.quick,
                "coarse grid (2^4 steps, 3 grid folds), 2 splits, 1 repetition per curve point");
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
      for (const auto& arg : options::commandLine(a.views)) args.push_back(arg);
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
  classify::TrainModelOptions m = a.model;
  m.quick = a.quick;
  classify::ProtocolOptions po = classify::withModelOptions(a.protocol, m);
  if (!a.protocol_flags.given("min-objects") && !a.dataset.empty() &&
      isWashingtonDataset(a.dataset))
    po.split.min_objects = 6;
  if (!a.protocol_flags.given("splits")) po.splits = a.quick ? 2 : 5;
  return po;
}

void runCategorization(const CatArgs& a, const GlobalOptions& g) {
  if (a.dataset.empty() == a.features.empty())
    throw UsageError("give exactly one of --dataset DIR and --features FILE");
  if (!a.descriptor_options.empty() && a.dataset.empty())
    throw UsageError("--descriptor-options needs --dataset (a feature file records its options)");
  classify::CategorizationExperimentOptions eo;
  // Usage errors before any work.
  eo.curve_objects = options::parseIncreasingInts(a.curve_objects, "--curve-objects");
  eo.curve_views = options::parseIncreasingInts(a.curve_views, "--curve-views");
  eo.curve_repetitions = a.curve_repetitions;
  eo.curves = !a.no_curves;
  eo.quick = a.quick;
  if (!a.real_mosd.empty()) {
    classify::RealMosdOptions ro;
    ro.dir = a.real_mosd;
    ro.classes = classify::parseRealClasses(a.real_classes);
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
                  {"mlp_bags", a.model.mlp_bags},
                  {"mlp_bag_fraction", a.model.mlp_bag_fraction}});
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
