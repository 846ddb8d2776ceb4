// mop-full: the command-line tool with every command (the `mop` front, front.cpp, executes it
// for everything but --help, --version and the light kinds of `mop info`). Exit status: 0 ok, 1
// bad data or failed run, 2 bad usage.

#include <string>
#include <vector>

#include "app.hpp"
#include "cli.hpp"

namespace mop::cli {

CLI::App* experimentCommand(CLI::App& app) { return topCommand(app, "experiment"); }
CLI::App* benchCommand(CLI::App& app) { return topCommand(app, "bench"); }

void registerAllCommands(CLI::App& app, const GlobalOptions& g) {
  registerBenchCommand(app, g);
  registerDemoCommand(app, g);
  registerExperimentActiveCommands(app, g);
  registerActiveToolsCommand(app, g);
  registerExperimentAllCommand(app, g);
  registerEvalSegCommand(app, g);
  registerClassifyCommand(app, g);
  registerExperimentCategorizationCommand(app, g);
  registerFeaturesCommand(app, g);
  registerFuseCommand(app, g);
  registerExperimentSegmentationCommand(app, g);
  registerInfoCommand(app, g);
  registerReportCommand(app, g);
  registerBenchRenderCommand(app, g);
  registerBenchSceneCommand(app, g);
  registerSynthTurntableCommand(app, g);
  registerSceneCommand(app, g);
  registerTrainCommand(app, g);
  registerSynthInhandCommand(app, g);
  registerSynthTabletopCommand(app, g);
}

int runMop(const std::vector<std::string>& args) {
  GlobalOptions g;
  const std::unique_ptr<CLI::App> app = makeRootApp(g);
  registerAllCommands(*app, g);
  return parseAndRun(*app, args);
}

}  // namespace mop::cli

int main(int argc, char** argv) {
  return mop::cli::runMop(std::vector<std::string>(argv + 1, argv + argc));
}
