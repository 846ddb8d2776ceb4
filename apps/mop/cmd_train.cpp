// mop train FEATURES|DATASET --out MODEL: the composite classifier of sec. 2.5 on every view.
// mop classify MODEL FEATURES [--json]: label, confidence and per-class scores of every view.

#include <filesystem>
#include <iostream>

#include "bind_options.hpp"
#include "cli.hpp"
#include "dataset_views.hpp"
#include "info_kinds.hpp"
#include "mop/classify/model_file.hpp"
#include "mop/classify/protocol.hpp"
#include "mop/classify/train_model.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/version.hpp"

namespace mop::cli {

namespace {

//! A feature file, or a dataset directory whose features are extracted first (`mop features`)
//! into `feat` (MODEL.features.mopfeat), which a later run on the same dataset reuses.
classify::FeatureTable featuresOf(const std::string& input, const std::string& feat, bool quiet) {
  std::error_code ec;
  if (std::filesystem::is_directory(input, ec)) {
    if (std::filesystem::exists(feat)) {
      requireFeaturesOf(feat, datasetId(input),
                        "remove it to extract the features of the new dataset");
    } else {
      std::vector<std::string> args = {"features", input, "--out", feat};
      if (quiet) args.insert(args.begin(), "--quiet");
      const int rc = runMop(args);
      if (rc != 0)
        throw DataError(input + ": feature extraction failed (mop features exit " +
                        std::to_string(rc) + ")");
    }
    return classify::loadFeatureTable(feat);
  }
  return classify::loadFeatureTable(input);
}

}  // namespace

Json describeModel(const std::string& path) {
  Json j = classify::modelInfo(classify::loadModel(path));
  j["kind"] = "model";
  j["path"] = path;
  return j;
}

void registerTrainCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = topCommand(app, "train");
  struct Args {
    std::string input, out;
    bool json = false;
    classify::TrainModelOptions options;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option(
         "INPUT", a->input,
         "feature file, or a dataset directory (mop or Washington RGB-D) whose features are "
         "extracted into MODEL.features.mopfeat first")
      ->required();
  cmd->add_option("--out", a->out, "model file to write")->required();
  bindOptions(cmd, a->options);
  cmd->add_flag("--json", a->json, "print the model summary as JSON");
  cmd->callback([a, &g]() {
    const classify::FeatureTable table =
        featuresOf(a->input, a->out + ".features.mopfeat", g.quiet);
    const classify::ModelFile m = classify::trainModel(table, a->options, g.progress());
    classify::saveModel(a->out, m);
    if (a->json) printJson(classify::modelInfo(classify::loadModel(a->out)));
  });
}

void registerClassifyCommand(CLI::App& app, const GlobalOptions& /*g*/) {
  auto* cmd = topCommand(app, "classify");
  struct Args {
    std::string model, mode;
    std::vector<std::string> inputs;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("MODEL", a->model, "model file (mop train)")->required();
  cmd->add_option("VIEWS", a->inputs, "feature files (mop features) whose views are classified")
      ->required();
  cmd->add_option("--mode", a->mode, "2d, 3d or 2d+3d (default: the model's largest mode)");
  cmd->add_flag("--json", a->json, "print JSON on stdout");
  cmd->callback([a]() {
    const classify::ModelFile m = classify::loadModel(a->model);
    const std::string mode = a->mode.empty() ? m.classifier.defaultMode() : a->mode;
    if (!m.classifier.hasMode(mode)) throw UsageError("--mode " + mode + ": not in the model");
    Json out = Json::array();
    const auto& classes = m.classifier.bank().classNames();
    for (const auto& in : a->inputs) {
      const classify::FeatureTable t = classify::loadFeatureTable(in);
      const std::vector<classify::Prediction> ps = classify::classifyTable(m, t, mode, in);
      for (std::size_t i = 0; i < ps.size(); ++i) {
        const auto& v = t.views[i];
        const classify::Prediction& p = ps[i];
        Json scores = Json::object();
        for (std::size_t c = 0; c < p.scores.size(); ++c) scores[classes[c]] = p.scores[c];
        const std::string label = classes[static_cast<std::size_t>(p.label)];
        out.push_back({{"view", v.category + "/" + v.instance + "/" + std::to_string(v.view)},
                       {"label", label},
                       {"confidence", p.confidence},
                       {"scores", scores}});
        if (!a->json)
          std::cout << v.category << "/" << v.instance << "/" << v.view << "\t" << label << " ("
                    << p.confidence << ")\n";
      }
    }
    if (a->json) printJson(Json{{"mode", mode}, {"views", out}});
  });
}

}  // namespace mop::cli
