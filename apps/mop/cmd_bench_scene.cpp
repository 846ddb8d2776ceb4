// mop bench scene [--json] [CLOUDS…]: milliseconds per 640×480 cloud of the table-top
// segmentation (default options) and the PCL peers (Euclidean clustering, LCCP) on the same
// clouds in the same process, timed on one core (thread CPU time; wall time beside it); with
// --model the whole pipeline per stage. The work is classify::benchScene.

#include <iostream>
#include <memory>

#include "cli.hpp"
#include "mop/classify/scene_bench.hpp"

namespace mop::cli {

void registerBenchSceneCommand(CLI::App& app, const GlobalOptions& /*g*/) {
  auto* cmd = benchCommand(app)->add_subcommand(
      "scene",
      "table-top segmentation speed per 640x480 cloud on one core (thread CPU time, median of the "
      "repetitions), "
      "with PCL Euclidean clustering and LCCP on the same clouds");
  struct Args {
    classify::SceneBenchOptions bench;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option(
      "CLOUDS", a->bench.clouds,
      "PCD clouds or Kinect frames (default: mOSD learn0, learn20, learn28, learn38 and the first "
      "Kinect frame of --data, as bench/bench_scene.cpp)");
  cmd->add_option("--data", a->bench.data,
                  "the shared data folder holding mosd/learn and kinect-frames")
      ->capture_default_str();
  cmd->add_option("--repetitions", a->bench.repetitions, "timed runs per cloud and method")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--model", a->bench.model,
                  "also time the whole pipeline with this classifier model (mop train) on one "
                  "thread: segmentation, candidate views, descriptors, classification");
  cmd->add_flag("--json", a->json, "print JSON on stdout");
  cmd->callback([a]() {
    const classify::SceneBenchResult r = classify::benchScene(a->bench);
    if (a->json) {
      printJson(r.toJson());
      return;
    }
    std::cout << r.files.size() << " clouds, ms per cloud on one core (CPU):\n  mop (default) "
              << r.ours.cpu_ms << "\n  pcl_euclidean " << r.peers.at("pcl_euclidean").cpu_ms
              << "\n  pcl_lccp      " << r.peers.at("pcl_lccp").cpu_ms << "\n";
    if (r.has_pipeline) {
      std::cout << "whole pipeline with " << r.pipeline.model
                << " (one thread, wall ms per cloud): " << r.pipeline.total_ms << "\n";
      for (const auto& [name, ms] : r.pipeline.stage_ms)
        std::cout << "  " << name << " " << ms << "\n";
    }
  });
}

}  // namespace mop::cli
