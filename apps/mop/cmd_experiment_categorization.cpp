// mop experiment categorization: the evaluation protocol of sec. 2.6.1-2.6.2 on a feature file
// (mop features) or a dataset (features extracted first).

#include <filesystem>

#include "cli.hpp"
#include "mop/classify/protocol.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"

namespace mop::cli {

void registerExperimentCategorizationCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = experimentCommand(app)->add_subcommand(
      "categorization", "object-wise random splits, composite classifier, accuracy per mode and "
                        "descriptor, confusion matrices, ROC/EER (sec. 2.6)");
  struct Args {
    std::string dataset, features, out;
    bool quick = false, json = false, thesis_classes = false;
    int splits = 0, train_objects = 6;
    std::uint64_t seed = 1;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--dataset", a->dataset, "mop dataset directory (features are extracted into OUT)");
  cmd->add_option("--features", a->features, "feature file written by mop features");
  cmd->add_option("--out", a->out, "output directory")->required();
  cmd->add_option("--splits", a->splits, "random splits (default 5, --quick 2)");
  cmd->add_option("--train-objects", a->train_objects, "training objects per class (default 6)");
  cmd->add_option("--seed", a->seed, "seed of the splits");
  cmd->add_flag("--quick", a->quick, "coarse grid (2^4 steps, 3 folds), 2 splits");
  cmd->add_flag("--thesis-classes", a->thesis_classes,
                "exclude perforators/phones, merge forks/knives/spoons (sec. 2.6.1)");
  cmd->add_flag("--json", a->json, "print the summary JSON on stdout");
  cmd->callback([a, &g]() {
    if (a->dataset.empty() == a->features.empty())
      throw UsageError("give exactly one of --dataset DIR and --features FILE");
    std::string feat = a->features;
    if (!a->dataset.empty()) {
      feat = a->out + "/features.mopfeat";
      if (!std::filesystem::exists(feat)) {
        std::vector<std::string> args = {"features", a->dataset, "--out", feat};
        if (g.quiet) args.insert(args.begin(), "--quiet");
        const int rc = runMop(args);
        if (rc != 0) throw DataError(a->dataset + ": feature extraction failed (exit " + std::to_string(rc) + ")");
      }
    }
    const classify::FeatureTable table = classify::loadFeatureTable(feat);
    classify::ProtocolOptions po;
    po.seed = a->seed;
    po.split.train_objects = a->train_objects;
    if (a->thesis_classes) po.mapping = classify::ClassMapping::thesisMpiIpa();
    po.splits = a->splits > 0 ? a->splits : (a->quick ? 2 : 5);
    if (a->quick) {
      po.bank.grid.log2c_step = po.bank.grid.log2g_step = 4;
      po.bank.grid.fine = false;
      po.bank.grid.folds = po.bank.oof_folds = 3;
      po.fusion.candidates = {{4}, {8}};
      po.fusion.mlp.max_iterations = 200;
    }
    const std::size_t classes =
        classify::makeSplit(table, po.mapping, po.split, po.seed).class_names.size();
    Progress progress("categorization: SVMs",
                      static_cast<std::size_t>(po.splits) * classes * table.columns.size(), g.progress());
    const classify::ProtocolReport rep = classify::runProtocol(table, po, &progress);
    progress.finish();
    Json full = rep.toJson();
    full["experiment"] = "categorization";
    full["features"] = feat;
    full["quick"] = a->quick;
    writeJsonFile(a->out + "/categorization.json", full);
    for (const auto& [m, cm] : rep.mode_confusion)
      writeTextAtomic(a->out + "/confusion_" + m + ".csv", cm.toCsv(rep.class_names));
    for (const auto& [d, cm] : rep.descriptor_confusion)
      writeTextAtomic(a->out + "/confusion_" + d + ".csv", cm.toCsv(rep.class_names));
    for (const auto& [m, roc] : rep.mode_roc) writeTextAtomic(a->out + "/roc_" + m + ".csv", roc.toCsv());
    Json summary;
    summary["modes"] = Json::object();
    for (const auto& [m, acc] : rep.mode_accuracy)
      summary["modes"][m] = {{"accuracy", acc.mean}, {"std", acc.std}, {"eer", rep.mode_roc.at(m).eer}};
    summary["descriptors"] = Json::object();
    for (const auto& [d, acc] : rep.descriptor_accuracy)
      summary["descriptors"][d] = {{"accuracy", acc.mean}, {"std", acc.std}};
    writeJsonFile(a->out + "/summary.json", summary);
    if (a->json) printJson(summary);
  });
}

}  // namespace mop::cli
