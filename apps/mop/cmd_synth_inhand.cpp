// mop synth inhand --set NAME [--viewpoints N] [--seed S] --out DIR: renders the in-hand rig
// (sec. 3.1, 3.3.1) holding each object of a set at sampled viewpoints or given joint
// configurations and writes mop's dataset layout (docs/formats.md), one category per object,
// through sim::runInHand.

#include <memory>

#include "bind_options.hpp"
#include "cli.hpp"
#include "mop/sim/inhand_dataset.hpp"

namespace mop::cli {

void registerSynthInhandCommand(CLI::App& app, const GlobalOptions& g) {
  struct Args {
    sim::InHandRun run;
    std::vector<double> grasp{0.0, 0.0, 0.0};
    bool no_stereo = false, json = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = synthCommand(app)->add_subcommand(
      "inhand", "render the iCub in-hand rig holding each object of a set (sec. 3.1, 3.3.1)");
  bindOptions(cmd, a->run);
  bindOptions(cmd, a->run.options);
  cmd->add_option("--grasp-rotation", a->grasp, "object rotation about the hand's x,y,z axes [deg]")
      ->delimiter(',')
      ->expected(3);
  cmd->add_flag("--no-stereo", a->no_stereo, "render only the left eye");
  cmd->add_flag("--json", a->json, "print a JSON summary on stdout");
  cmd->callback([a, &g]() {
    sim::InHandRun run = a->run;
    run.grasp_deg = Eigen::Vector3d(a->grasp.at(0), a->grasp.at(1), a->grasp.at(2));
    run.stereo = !a->no_stereo;
    const sim::InHandRunResult r = sim::runInHand(run, g.progress());
    if (r.reachability) {
      Json j = r.reachability->toJson();
      if (!a->json) j.erase("counts");
      printJson(j);
    }
    if (a->json && !r.summary.is_null()) printJson(r.summary);
  });
}

}  // namespace mop::cli
