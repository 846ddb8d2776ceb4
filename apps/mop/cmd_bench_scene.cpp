// mop bench scene [--json] [CLOUDS…]: milliseconds per 640×480 cloud of the table-top
// segmentation (default options) and the PCL peers (Euclidean clustering, LCCP) on the same
// clouds in the same process, timed on one core (thread CPU time; wall time beside it); with
// --model the whole pipeline per stage. The work is classify::benchScene.

#include <iostream>
#include <memory>

#include "bind_options.hpp"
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
  bindOptions(cmd, a->bench);
  cmd->add_flag("--json", a->json, "print JSON on stdout");
  cmd->callback([a]() {
    const classify::SceneBenchResult r = classify::benchScene(a->bench);
    if (a->json) {
      printJson(r.toJson());
      return;
    }
    std::cout << r.summaryText();
  });
}

}  // namespace mop::cli
