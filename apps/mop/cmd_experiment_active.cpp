// mop experiment active|vtm|rotation: the evaluations of chapter 3 (sec. 3.2.5, 3.6), run by
// mop::active's experiment functions on the analytic box world (--world box) or the rendered
// iCub rig (--world sim --set PRESET|FILE.json).

#include <iostream>

#include "active_options.hpp"
#include "bind_options.hpp"
#include "cli.hpp"
#include "mop/active/runs.hpp"

namespace mop::cli {

namespace {

using namespace mop::active;

//! The flags of ExperimentRun (the world, the recogniser, the sizes, --out) and --json.
struct Args {
  ExperimentRun run;
  bool json = false;
};

std::shared_ptr<Args> addRunOptions(CLI::App* cmd, const std::string& quick_help,
                                    bool iterations = true) {
  auto a = std::make_shared<Args>();
  addWorldOptions(cmd, a->run.world);
  addRecognizerOptions(cmd, a->run.recognizer);
  bindOptions(cmd, a->run,
              iterations ? std::vector<std::string>{} : std::vector<std::string>{"iterations"});
  cmd->add_flag("--quick", a->run.quick, quick_help);
  cmd->add_flag("--json", a->json, "print the summary as JSON on stdout");
  return a;
}

void registerActive(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = experimentCommand(app)->add_subcommand(
      "active",
      "recognition by turning the object: particle filter vs kNN, planned vs random "
      "views, with and without boosting (sec. 3.6)");
  auto a = addRunOptions(cmd, "8 boxes or 4 rig objects, 2 trials, 8 iterations (for tests)");
  auto conditions = std::make_shared<std::string>();
  cmd->add_option(
      "--conditions", *conditions,
      "comma-separated conditions to run (default: all eight, e.g. pf+planned+boost,knn+random)");
  cmd->callback([a, conditions, &g]() {
    const auto r = runActiveExperimentRun(a->run, splitList(*conditions), g.progress());
    if (a->json)
      printJson(r.summaryJson(a->run.world.kind));
    else
      std::cout << r.summaryText();
  });
}

void registerRotation(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = experimentCommand(app)->add_subcommand(
      "rotation",
      "sensitivity to grasp changes: the object rotated in the hand by -30..+60 deg "
      "after learning (sec. 3.6.1.2, Fig. 45)");
  auto a = addRunOptions(cmd, "8 boxes or 4 rig objects, 1 trial, 6 iterations, offsets -30 0 60");
  auto offsets = std::make_shared<std::vector<double>>(RotationExperimentOptions{}.offsets_deg);
  cmd->add_option("--offsets", *offsets, "grasp rotations about the hand's z axis [deg]")
      ->capture_default_str();
  cmd->callback([a, offsets, &g]() {
    const auto r = runRotationExperimentRun(a->run, *offsets, g.progress());
    if (a->json)
      printJson(r.summaryJson(a->run.world.kind));
    else
      std::cout << r.csv();
  });
}

void registerVtm(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = experimentCommand(app)->add_subcommand(
      "vtm", "View-Transition-Map recognition (sec. 3.2.5, Fig. 32-34), with grasp rotations");
  auto a = addRunOptions(cmd, "8 boxes or 4 rig objects, 2 trials", false);
  auto offsets = std::make_shared<std::vector<double>>(VtmExperimentOptions{}.offsets_deg);
  cmd->add_option("--offsets", *offsets, "grasp rotations about the hand's z axis [deg]")
      ->capture_default_str();
  auto scaled = std::make_shared<bool>(false);
  cmd->add_flag("--memory-thresholds", *scaled,
                "scale the match/verify thresholds set on the box world (0.25, 0.15) to the "
                "memory's keyframe spread (its 95 % leave-one-out distance over the box world's)");
  cmd->callback([a, offsets, scaled, &g]() {
    const auto r = runVtmExperimentRun(a->run, *offsets, *scaled, g.progress());
    if (a->json)
      printJson(r.toJson());
    else
      std::cout << r.summaryText();
  });
}

}  // namespace

void registerExperimentActiveCommands(CLI::App& app, const GlobalOptions& g) {
  registerActive(app, g);
  registerRotation(app, g);
  registerVtm(app, g);
}

}  // namespace mop::cli
