// mop bench features|… [--json]: speed, with peers in the same run.
// `bench` is one command with one sub-subcommand per benchmark; each adds itself in
// registerBenchCommand below (features and active here; render and scene in their own files).

#include <iostream>

#include "bind_options.hpp"
#include "cli.hpp"
#include "mop/active/speed.hpp"
#include "mop/bench/feature_benchmark.hpp"

namespace mop::cli {

namespace {

void registerBenchFeatures(CLI::App& bench, const GlobalOptions& g) {
  auto* cmd = bench.add_subcommand(
      "features",
      "milliseconds per descriptor for one 612x612 fused view (1 and 2 cores), with OpenCV SIFT, "
      "PCL 3DSC, PCL ESF and OpenCV HOG on the same view");
  auto run = std::make_shared<features::HouseholdBenchRun>();
  auto json = std::make_shared<bool>(false);
  bindOptions(cmd, *run);
  cmd->add_flag("--json", *json, "print JSON on stdout");
  cmd->callback([run, json, &g]() {
    const Json j = features::runHouseholdBenchmark(*run, g.progress());
    if (*json)
      printJson(j);
    else
      std::cout << features::featureBenchmarkTable(j);
  });
}

void registerBenchActive(CLI::App& bench) {
  auto* cmd = bench.add_subcommand(
      "active",
      "milliseconds per recognition iteration at the dissertation's settings (150 "
      "particles per object, 300 planning particles, recursive raster to +-1 deg): filter "
      "update, variance and expected-entropy planning, for 24, 100 and 1000 objects");
  auto o = std::make_shared<active::SpeedOptions>();
  auto json = std::make_shared<bool>(false);
  bindOptions(cmd, *o);
  cmd->add_flag("--json", *json, "print JSON on stdout");
  cmd->callback([o, json]() {
    const active::SpeedReport r = active::measureSpeed(*o);
    if (*json)
      printJson(r.toJson());
    else
      std::cout << r.table();
  });
}

}  // namespace

void registerBenchCommand(CLI::App& app, const GlobalOptions& g) {
  registerBenchFeatures(*benchCommand(app), g);
  registerBenchActive(*benchCommand(app));
}

}  // namespace mop::cli
