// mop bench features|… [--json]: speed, with peers in the same run.
// `bench` is one command with one sub-subcommand per benchmark; each adds itself in
// registerBenchCommand below (features here; render and active live in their own modules).

#include <cstdio>
#include <iostream>

#include "cli.hpp"
#include "mop/bench/feature_benchmark.hpp"
#include "mop/io/calibration.hpp"
#include "mop/sim/household.hpp"
#include "mop/sim/object_set.hpp"
#include "mop/sim/turntable.hpp"

namespace mop::cli {

namespace {

// The benchmark's input (issue 4: one 612x612 fused view of a household object): the turntable
// rig renders one household-library object at thesis resolution, mop::fusion registers the ToF
// depth to the left colour image, and a 612x612 window around the object is cut out.
features::ObjectView householdBenchView(const std::string& category, int instance,
                                        std::uint64_t seed) {
  sim::TurntableRig rig;  // defaults: 1388x1038 colour, 204x204 ToF (-> 612x612 fused)
  const sim::ObjectEntry object =
      sim::objectFromJson(sim::householdObject(category, instance, seed), "bench features");
  const sim::TurntableView tv = rig.renderView(object, 0, seed);
  return features::fusedBenchView(tv.left, tv.left_mask, tv.tof.depth,
                                  rig.datasetInfo("bench").fusionCalibration(), 612, seed);
}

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
    const features::ObjectView view = householdBenchView(*category, *instance, *seed);
    features::FeatureBenchmarkOptions o;
    o.repetitions = *reps;
    Json j = features::runFeatureBenchmark(view, o, g.progress());
    j["view"]["source"] =
        "mop::sim turntable rig, household " + *category + " instance " +
        std::to_string(*instance) + " (seed " + std::to_string(*seed) +
        "), view 0, ToF 204x204 fused into colour 1388x1038, 612x612 around the object";
    if (*json) {
      printJson(j);
      return;
    }
    std::printf("%-14s %10s %10s\n", "descriptor", "ms 1 core", "ms 2 cores");
    for (const auto& [name, t] : j["descriptors"].items())
      std::printf("%-14s %10.2f %10.2f\n", name.c_str(), t["ms_1core"].get<double>(),
                  t["ms_2core"].get<double>());
    std::printf("%-14s %10.2f %10.2f\n", "total", j["total_ms_1core"].get<double>(),
                j["total_ms_2core"].get<double>());
    std::printf("\n%-14s %10s\n", "peer", "ms");
    for (const auto& [name, t] : j["peers"].items())
      std::printf("%-14s %10.2f\n", name.c_str(), t["ms"].get<double>());
  });
}

}  // namespace

void registerBenchCommand(CLI::App& app, const GlobalOptions& g) {
  registerBenchFeatures(*benchCommand(app), g);
}

}  // namespace mop::cli
