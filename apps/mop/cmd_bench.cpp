// mop bench features|… [--json]: speed, with peers in the same run.
// `bench` is one command with one sub-subcommand per benchmark; each adds itself in
// registerBenchCommand below (features here; render and active live in their own modules).

#include <iostream>

#include "cli.hpp"
#include "mop/bench/feature_benchmark.hpp"

namespace mop::cli {

namespace {

void registerBenchFeatures(CLI::App& bench, const GlobalOptions& g) {
  auto* cmd = bench.add_subcommand(
      "features",
      "milliseconds per descriptor for one 612x612 fused view (1 and 2 cores), with OpenCV SIFT, "
      "PCL 3DSC, PCL ESF and OpenCV HOG on the same view");
  auto json = std::make_shared<bool>(false);
  auto reps = std::make_shared<int>(7);
  auto seed = std::make_shared<std::uint64_t>(1);
  auto category = std::make_shared<std::string>("coffee_pots");
  auto instance = std::make_shared<int>(0);
  cmd->add_flag("--json", *json, "print JSON on stdout");
  cmd->add_option("--repetitions", *reps, "timed runs per measurement (median reported)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", *seed, "seed of the object draw, sensor noise and D2 pairs");
  cmd->add_option(
      "--category", *category,
      "household-library class of the rendered object (Table 1 names, e.g. coffee_pots, cups)");
  cmd->add_option("--instance", *instance, "instance of that class")->check(CLI::NonNegativeNumber);
  cmd->callback([json, reps, seed, category, instance, &g]() {
    const features::ObjectView view = features::householdBenchView(*category, *instance, *seed);
    features::FeatureBenchmarkOptions o;
    o.repetitions = *reps;
    Json j = features::runFeatureBenchmark(view, o, g.progress());
    j["view"]["source"] =
        "mop::sim turntable rig, household " + *category + " instance " +
        std::to_string(*instance) + " (seed " + std::to_string(*seed) +
        "), view 0, ToF 204x204 fused into colour 1388x1038, 612x612 around the object";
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
