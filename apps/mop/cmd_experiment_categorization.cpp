// mop experiment categorization: the evaluation protocol of sec. 2.6.1-2.6.3 on a feature file
// (mop features) or a dataset (features extracted first), the PCL peers on the same splits,
// learning curves, and optionally real mOSD segments classified by a model trained on the
// synthetic views (--real-mosd).

#include <memory>

#include "bind_options.hpp"
#include "cli.hpp"
#include "mop/classify/categorization_experiment.hpp"

namespace mop::cli {

void registerExperimentCategorizationCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = experimentCommand(app)->add_subcommand(
      "categorization",
      "object-wise random splits, composite classifier, accuracy per mode and "
      "descriptor, PCL peers, confusion matrices, ROC/EER, learning curves, real "
      "mOSD segments (sec. 2.6); an interrupted run resumes from OUT/checkpoint when rerun");
  struct Args {
    classify::CategorizationRun run;
    BoundOptions<classify::ProtocolOptions> protocol;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  bindOptions(cmd, a->run);
  bindOptions(cmd, a->run.views);
  a->protocol = bindOptions(cmd, a->run.protocol);
  bindOptions(cmd, a->run.model, {"quick"});
  cmd->add_flag("--json", a->json, "print the summary JSON on stdout");
  cmd->callback([a, &g]() {
    classify::CategorizationRun run = a->run;
    run.splits_given = a->protocol.given("splits");
    run.min_objects_given = a->protocol.given("min-objects");
    const auto r = classify::runCategorizationRun(run, g.progress());
    if (a->json) printJson(r.summaryJson());
  });
}

}  // namespace mop::cli
