// mop-full: the command-line tool with every command (the `mop` front, front.cpp, executes it
// for everything but --help, --version and the light kinds of `mop info`). Exit status: 0 ok, 1
// bad data or failed run, 2 bad usage.

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app.hpp"
#include "cli.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"

namespace mop::cli {

CLI::App* experimentCommand(CLI::App& app) { return topCommand(app, "experiment"); }
CLI::App* benchCommand(CLI::App& app) { return topCommand(app, "bench"); }

void registerAllCommands(CLI::App& app, const GlobalOptions& g) {
  registerBenchCommand(app, g);
  registerDemoCommand(app, g);
  registerExperimentActiveCommands(app, g);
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

double runChain(const std::vector<ChainStep>& steps, const GlobalOptions& g,
                const std::string& done_dir, std::size_t shown_total) {
  namespace fs = std::filesystem;
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  const auto t_all = Clock::now();
  const std::size_t n = std::max(shown_total, steps.size());
  std::size_t k = 0;
  for (const ChainStep& s : steps) {
    std::cerr << "== [" << ++k << "/" << n << "] " << s.title;
    const fs::path done = fs::path(done_dir) / s.name / ".done";
    if (!done_dir.empty() && fs::exists(done)) {
      std::cerr << ": done earlier, kept\n";
      continue;
    }
    std::cerr << "\n";
    const auto t = Clock::now();
    if (s.call) {
      s.call();
    } else {
      std::vector<std::string> args = s.args;
      if (g.quiet) args.insert(args.begin(), "--quiet");
      if (const int rc = runMop(args); rc != 0)
        throw Error("step '" + (s.name.empty() ? s.title : s.name) + "' failed with exit status " +
                    std::to_string(rc) +
                    (done_dir.empty() ? "" : " (rerun the command to resume from it)"));
    }
    const double sec = seconds(t);
    if (!done_dir.empty()) {
      fs::create_directories(done.parent_path());
      writeTextAtomic(done.string(), std::to_string(sec) + " s\n");
    }
    std::cerr << "   ok (" << sec << " s)\n";
  }
  return seconds(t_all);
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
