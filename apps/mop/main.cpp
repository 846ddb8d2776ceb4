#include <chrono>
// mop: the command-line tool. Exit status: 0 ok, 1 bad data or failed run, 2 bad usage.

#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "mop/core/error.hpp"
#include "mop/core/version.hpp"

namespace mop::cli {
void printJson(const Json& j) { std::cout << j.dump(2) << std::endl; }

void addMlpBagOptions(CLI::App* cmd, int& bags, double& fraction) {
  std::ostringstream f;
  f << fraction;
  cmd->add_option("--mlp-bags", bags,
                  "MLPs averaged per class in layer 2, each on a random subset of the training "
                  "objects (default " +
                      std::to_string(bags) + "; 1 = the dissertation's single MLP per class)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option(
         "--mlp-bag-fraction", fraction,
         "probability that a training object is in one MLP's subset (default " + f.str() + ")")
      ->check(CLI::Range(0.01, 1.0));
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}
}  // namespace mop::cli

namespace mop::cli {

namespace {
CLI::App* sharedCommand(CLI::App& app, const std::string& name, const std::string& help) {
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    if (sub->get_name() == name) return sub;
  CLI::App* cmd = app.add_subcommand(name, help);
  cmd->require_subcommand(1);
  return cmd;
}
}  // namespace

CLI::App* experimentCommand(CLI::App& app) {
  return sharedCommand(app, "experiment", "reproduce the dissertation's experiments");
}
CLI::App* benchCommand(CLI::App& app) {
  return sharedCommand(app, "bench",
                       "speed, with peer libraries on the same input in the same run");
}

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

StepRun runMopStep(std::vector<std::string> args, const GlobalOptions& g) {
  if (g.quiet) args.insert(args.begin(), "--quiet");
  const auto t0 = std::chrono::steady_clock::now();
  StepRun r;
  r.exit_code = runMop(args);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

int runMop(const std::vector<std::string>& args) {
  CLI::App app{
      "mop - multimodal object perception for robotics (colour + depth categorisation, "
      "active in-hand recognition)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("mop ") + mop::versionString());
  GlobalOptions g;
  app.add_flag("-q,--quiet", g.quiet, "no progress output on stderr");
  registerAllCommands(app, g);

  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them reversed
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "mop: " << e.what() << "\n";
    return 2;
  } catch (const mop::InvalidArgument& e) {
    std::cerr << "mop: invalid argument: " << e.what() << "\n";
    return 2;
  } catch (const mop::Error& e) {
    std::cerr << "mop: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "mop: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace mop::cli

int main(int argc, char** argv) {
  return mop::cli::runMop(std::vector<std::string>(argv + 1, argv + argc));
}
