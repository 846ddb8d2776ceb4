// mop classify MODEL FEATURES… [--json]: label, confidence and per-class scores of every view
// (classify::classifyFeatureFiles).

#include <iostream>

#include "cli.hpp"
#include "mop/classify/model_file.hpp"

namespace mop::cli {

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
    const Json r =
        classify::classifyFeatureFiles(classify::loadModel(a->model), a->inputs, a->mode);
    if (a->json) return printJson(r);
    for (const auto& v : r["views"])
      std::cout << v["view"].get<std::string>() << "\t" << v["label"].get<std::string>() << " ("
                << v["confidence"].get<double>() << ")\n";
  });
}

}  // namespace mop::cli
