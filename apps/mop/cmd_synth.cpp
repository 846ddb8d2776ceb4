// mop synth turntable|inhand …: generate data with the simulator.
//
// This file owns the shared `synth` command and its `turntable` part; the in-hand rig adds its
// own `inhand` sub-subcommand to synthCommand(app) from its own file.

#include "bind_options.hpp"
#include "cli.hpp"
#include "mop/sim/turntable_set.hpp"

namespace mop::cli {

CLI::App* synthCommand(CLI::App& app) { return topCommand(app, "synth"); }

void registerSynthTurntableCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = synthCommand(app)->add_subcommand("turntable",
                                                "render the turntable dataset of sec. 2.3 (stereo "
                                                "colour + time-of-flight, or a Kinect; 36 views "
                                                "per object)");
  auto run = std::make_shared<sim::TurntableRun>();
  auto json = std::make_shared<bool>(false);
  bindOptions(cmd, run->set);
  bindOptions(cmd, run->rig);
  bindOptions(cmd, *run);
  cmd->add_flag("--json", *json, "print a JSON summary on stdout");
  cmd->callback([run, json, &g]() {
    const Json result = sim::runTurntable(*run, g.progress());
    if (*json) printJson(result);
  });
}

}  // namespace mop::cli
