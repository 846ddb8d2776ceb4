// mop bench features|… [--json]: speed, with peers in the same run.
// `bench` is one command with one sub-subcommand per benchmark; each adds itself in
// registerBenchCommand below (features here; render and active live in their own modules).

#include <iostream>

#include "bind_options.hpp"
#include "cli.hpp"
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

}  // namespace

void registerBenchCommand(CLI::App& app, const GlobalOptions& g) {
  registerBenchFeatures(*benchCommand(app), g);
}

}  // namespace mop::cli
