// mop experiment all --out DIR [--quick]: every experiment of chapters 2 and 3 at the
// dissertation's sizes (or quick ones), each into its own folder of DIR, then the report
// (report::runAllExperiments). Resumable: an experiment whose folder holds its finished marker is
// not run again; a step that fails stops the run, and rerunning the command resumes from it.

#include <filesystem>
#include <iostream>
#include <memory>

#include "bind_options.hpp"
#include "cli.hpp"
#include "mop/report/runs.hpp"

namespace mop::cli {

void registerExperimentAllCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = experimentCommand(app)->add_subcommand(
      "all",
      "every experiment of chapters 2 and 3 (the dissertation's sizes, or --quick), then "
      "mop report; resumable: finished experiments are not run again");
  auto o = std::make_shared<report::AllExperimentsOptions>();
  // The example mesh set of the source tree, when it is there.
#ifdef MOP_SOURCE_DIR
  const std::filesystem::path mesh =
      std::filesystem::path(MOP_SOURCE_DIR) / "examples/mesh-objects/mesh8.json";
#else
  const std::filesystem::path mesh = "examples/mesh-objects/mesh8.json";
#endif
  if (std::filesystem::exists(mesh)) o->mesh_set = mesh.string();
  bindOptions(cmd, *o);
  cmd->callback([o, &g]() { std::cout << report::runAllExperiments(*o, g.progress()) << "\n"; });
}

}  // namespace mop::cli
