// mop experiment active|vtm|rotation: the evaluations of chapter 3 (sec. 3.2.5, 3.6), run by
// mop::active's experiment functions on the analytic box world (--world box) or the rendered
// iCub rig (--world sim --set PRESET|FILE.json).

#include <iostream>

#include "active_options.hpp"
#include "bind_options.hpp"
#include "cli.hpp"
#include "mop/active/speed.hpp"
#include "mop/active/world.hpp"
#include "mop/core/files.hpp"

namespace mop::cli {

namespace {

using namespace mop::active;

struct Common {
  WorldArgs world;
  RecognizerArgs rec;
  int trials = 10, iterations = 15, views = 120;
  bool quick = false, json = false;
  std::string out;
};

ObjectMemory learn(const InHandWorld& w, int views, std::uint64_t seed, const GlobalOptions& g) {
  LearningOptions lo;
  lo.views = views;
  lo.seed = deriveSeed(seed, 10);
  return learnWorld(w, lo, g.progress());
}

void addCommon(CLI::App* cmd, Common& a, bool iterations) {
  addWorldOptions(cmd, a.world);
  addRecognizerOptions(cmd, a.rec);
  cmd->add_option("--trials", a.trials, "trials per object (and condition, offset)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  if (iterations)
    cmd->add_option("--iterations", a.iterations, "views after the first one")
        ->check(CLI::Range(1, 200))
        ->capture_default_str();
  cmd->add_option("--views", a.views, "exploration views per object when learning")
      ->check(CLI::Range(5, 5000))
      ->capture_default_str();
  cmd->add_flag("--json", a.json, "print the summary as JSON on stdout");
  cmd->add_option("--out", a.out, "output directory")->required();
}

ActiveExperimentOptions trialOptions(const Common& a) {
  return experimentOptions(a.rec, a.trials, a.iterations);
}

void registerActive(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = experimentCommand(app)->add_subcommand(
      "active",
      "recognition by turning the object: particle filter vs kNN, planned vs random "
      "views, with and without boosting (sec. 3.6)");
  auto a = std::make_shared<Common>();
  auto conditions = std::make_shared<std::string>();
  addCommon(cmd, *a, true);
  cmd->add_option(
      "--conditions", *conditions,
      "comma-separated conditions to run (default: all eight, e.g. pf+planned+boost,knn+random)");
  cmd->add_flag("--quick", a->quick,
                "8 boxes or 4 rig objects, 2 trials, 8 iterations (for tests)");
  cmd->callback([a, conditions, &g]() {
    Common args = *a;
    if (args.quick) {
      capQuickObjects(args.world.world);
      args.trials = std::min(args.trials, 2);
      args.iterations = std::min(args.iterations, 8);
      args.views = std::min(args.views, quickViews(args.world.world));
    }
    const InHandWorld world(args.world.resolve());
    const ObjectMemory memory = learn(world, args.views, world.options().seed, g);
    ActiveExperimentOptions eo = trialOptions(args);
    eo.conditions = splitList(*conditions);
    eo.seed = deriveSeed(world.options().seed, 20);
    const ActiveExperimentResult r = runActiveExperiment(world, memory, eo, g.progress());
    writeJsonFile(args.out + "/active.json", r.toJson());
    writeTextAtomic(args.out + "/active_accuracy.csv", r.curveCsv(false));
    writeTextAtomic(args.out + "/active_entropy.csv", r.curveCsv(true));
    if (args.json)
      printJson(r.summaryJson(world.kind()));
    else
      std::cout << r.summaryText();
  });
}

void registerRotation(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = experimentCommand(app)->add_subcommand(
      "rotation",
      "sensitivity to grasp changes: the object rotated in the hand by -30..+60 deg "
      "after learning (sec. 3.6.1.2, Fig. 45)");
  auto a = std::make_shared<Common>();
  auto offsets = std::make_shared<std::vector<double>>(RotationExperimentOptions{}.offsets_deg);
  addCommon(cmd, *a, true);
  cmd->add_option("--offsets", *offsets, "grasp rotations about the hand's z axis [deg]")
      ->capture_default_str();
  cmd->add_flag("--quick", a->quick,
                "8 boxes or 4 rig objects, 1 trial, 6 iterations, offsets -30 0 60");
  cmd->callback([a, offsets, &g]() {
    Common args = *a;
    RotationExperimentOptions ro;
    ro.offsets_deg = *offsets;
    if (args.quick) {
      capQuickObjects(args.world.world);
      args.trials = 1;
      args.iterations = std::min(args.iterations, 6);
      args.views = quickViews(args.world.world);
      ro.offsets_deg = {-30, 0, 60};
    }
    const InHandWorld world(args.world.resolve());
    const ObjectMemory memory = learn(world, args.views, world.options().seed, g);
    ro.trials = trialOptions(args);
    ro.trials.seed = deriveSeed(world.options().seed, 30);
    const RotationExperimentResult r = runRotationExperiment(world, memory, ro, g.progress());
    writeJsonFile(args.out + "/rotation.json", r.toJson());
    writeTextAtomic(args.out + "/rotation.csv", r.csv());
    if (args.json)
      printJson(r.summaryJson(world.kind()));
    else
      std::cout << r.csv();
  });
}

void registerVtm(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = experimentCommand(app)->add_subcommand(
      "vtm", "View-Transition-Map recognition (sec. 3.2.5, Fig. 32-34), with grasp rotations");
  auto a = std::make_shared<Common>();
  auto offsets = std::make_shared<std::vector<double>>(VtmExperimentOptions{}.offsets_deg);
  addCommon(cmd, *a, false);
  cmd->add_option("--offsets", *offsets, "grasp rotations about the hand's z axis [deg]")
      ->capture_default_str();
  cmd->add_flag("--quick", a->quick, "8 boxes or 4 rig objects, 2 trials");
  auto scaled = std::make_shared<bool>(false);
  cmd->add_flag("--memory-thresholds", *scaled,
                "scale the match/verify thresholds set on the box world (0.25, 0.15) to the "
                "memory's keyframe spread (its 95 % leave-one-out distance over the box world's)");
  cmd->callback([a, offsets, scaled, &g]() {
    Common args = *a;
    if (args.quick) {
      capQuickObjects(args.world.world);
      args.trials = 2;
      args.views = quickViews(args.world.world);
    }
    const InHandWorld world(args.world.resolve());
    const ObjectMemory memory = learn(world, args.views, world.options().seed, g);
    VtmExperimentOptions vo;
    vo.trials_per_object = args.trials;
    vo.offsets_deg = *offsets;
    vo.seed = world.options().seed;
    vo.thresholds_from_memory = *scaled;
    const VtmExperimentResult r = runVtmExperiment(world, memory, vo, g.progress());
    const Json j = r.toJson();
    writeJsonFile(args.out + "/vtm.json", j);
    if (args.json)
      printJson(j);
    else
      std::cout << r.summaryText();
  });
}

void registerBenchActive(CLI::App& app) {
  auto* cmd = benchCommand(app)->add_subcommand(
      "active",
      "milliseconds per recognition iteration at the dissertation's settings (150 "
      "particles per object, 300 planning particles, recursive raster to +-1 deg): filter "
      "update, variance and expected-entropy planning, for 24, 100 and 1000 objects");
  auto o = std::make_shared<SpeedOptions>();
  auto json = std::make_shared<bool>(false);
  bindOptions(cmd, *o);
  cmd->add_flag("--json", *json, "print JSON on stdout");
  cmd->callback([o, json]() {
    const SpeedReport r = measureSpeed(*o);
    if (*json)
      printJson(r.toJson());
    else
      std::cout << r.table();
  });
}

}  // namespace

void registerExperimentActiveCommands(CLI::App& app, const GlobalOptions& g) {
  registerActive(app, g);
  registerRotation(app, g);
  registerVtm(app, g);
  registerActiveToolsCommand(app, g);
  registerBenchActive(app);
}

}  // namespace mop::cli
