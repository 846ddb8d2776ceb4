// mop bench features|… [--json]: speed, with peers in the same run.
// `bench` is one command with one sub-subcommand per benchmark; each adds itself in
// registerBenchCommand below (features here; render and active live in their own modules).

#include <cstdio>
#include <iostream>

#include "cli.hpp"
#include "mop/features/feature_benchmark.hpp"
#include "mop/features/synthetic_view.hpp"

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
  cmd->add_flag("--json", *json, "print JSON on stdout");
  cmd->add_option("--repetitions", *reps, "timed runs per measurement (median reported)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", *seed, "seed of the synthetic view (texture, noise, D2 pairs)");
  cmd->callback([json, reps, seed, &g]() {
    // The input: a textured can-like cylinder ray-cast into a 612x612 fused view.
    const features::ObjectView view =
        features::renderSyntheticView(features::householdObjectViewOptions(*seed));
    features::FeatureBenchmarkOptions o;
    o.repetitions = *reps;
    const Json j = features::runFeatureBenchmark(view, o, g.progress());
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
