// mop eval-seg DIR [--json]: the scene pipeline and two PCL peers scored on labelled clouds (mOSD,
// mop synth tabletop) by scene::evaluateSegmentation.

#include <iomanip>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "mop/scene/evaluate_segmentation.hpp"
#include "scene_options.hpp"

namespace mop::cli {
namespace {

using scene::TableTopOptions;

void runEvalSeg(const std::string& path, const scene::EvaluateSegmentationOptions& o, bool json,
                const GlobalOptions& g) {
  o.validate();
  const scene::SegmentationEvaluation e =
      scene::evaluateSegmentation(scene::listSceneClouds(path), o, g.progress());
  if (json) {
    printJson(e.toJson());
    return;
  }
  std::vector<std::string> order = scene::sceneSubsets();
  order.push_back("all");
  std::cout << std::left << std::setw(12) << "subset" << std::setw(15) << "method" << std::right
            << std::setw(8) << "objects" << std::setw(7) << "found" << std::setw(8) << "recall"
            << std::setw(8) << "prec." << std::setw(6) << "over" << std::setw(6) << "under"
            << std::setw(8) << "mIoU" << std::setw(9) << "ms"
            << "\n";
  auto row = [&](const std::string& subset, const std::string& method,
                 const scene::MethodEvaluation& m) {
    auto it = m.summary.find(subset);
    if (it == m.summary.end()) return;
    const auto& s = it->second;
    std::cout << std::left << std::setw(12) << subset << std::setw(15) << method << std::right
              << std::setw(8) << s.objects << std::setw(7) << s.found << std::fixed
              << std::setprecision(3) << std::setw(8) << s.recall() << std::setw(8) << s.precision()
              << std::setw(6) << s.over_segmented << std::setw(6) << s.under_segmented
              << std::setw(8) << s.meanIou() << std::setprecision(1) << std::setw(9)
              << s.msPerCloud() << "\n";
  };
  for (const auto& sub : order) {
    row(sub, "mop_meanshift", e.ours);
    for (const auto& [name, m] : e.peers) row(sub, name, m);
  }
}

}  // namespace

void registerEvalSegCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = topCommand(app, "eval-seg");
  struct Args {
    std::string path, kernel = "flat";
    bool json = false, no_peers = false, details = false, plain = false;
    TableTopOptions o;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("DIR", a->path, "folder of labelled .pcd clouds (or one cloud)")->required();
  cmd->add_flag("--details", a->details,
                "--json: per cloud, every object's verdict (found, over, under, partial, missed), "
                "best IoU, coverage and pieces");
  cmd->add_flag("--json", a->json, "print JSON on stdout");
  cmd->add_flag("--no-peers", a->no_peers, "skip the PCL peers");
  addSceneOptions(cmd, a->o, a->kernel, a->plain);
  cmd->callback([a, cmd, &g]() {
    scene::EvaluateSegmentationOptions o;
    o.segmentation = finalSceneOptions(cmd, a->o, a->kernel, a->plain);
    o.peers = !a->no_peers;
    o.details = a->details;
    runEvalSeg(a->path, o, a->json, g);
  });
}

}  // namespace mop::cli
