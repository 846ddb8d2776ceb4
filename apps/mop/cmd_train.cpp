// mop train FEATURES|DATASET --out MODEL: the composite classifier of sec. 2.5 on every view.

#include <iostream>

#include "bind_options.hpp"
#include "cli.hpp"
#include "info_kinds.hpp"
#include "mop/classify/dataset_views.hpp"
#include "mop/classify/model_file.hpp"
#include "mop/classify/protocol.hpp"
#include "mop/classify/train_model.hpp"

namespace mop::cli {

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
        classify::featuresOfInput(a->input, a->out + ".features.mopfeat", g.progress());
    const classify::ModelFile m = classify::trainModel(table, a->options, g.progress());
    classify::saveModel(a->out, m);
    if (a->json) printJson(classify::modelInfo(classify::loadModel(a->out)));
  });
}

}  // namespace mop::cli
