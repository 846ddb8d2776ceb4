// mop eval-seg DIR [--json]: the scene pipeline and two PCL peers scored on labelled clouds (mOSD,
// mop synth tabletop) by scene::evaluateSegmentation.

#include <iostream>
#include <memory>

#include "cli.hpp"
#include "mop/scene/evaluate_segmentation.hpp"
#include "scene_options.hpp"

namespace mop::cli {
namespace {

void runEvalSeg(const std::string& path, const scene::EvaluateSegmentationOptions& o, bool json,
                const GlobalOptions& g) {
  o.validate();
  const scene::SegmentationEvaluation e =
      scene::evaluateSegmentation(scene::listSceneClouds(path), o, g.progress());
  if (json) {
    printJson(e.toJson());
    return;
  }
  std::cout << e.summaryText();
}

}  // namespace

void registerEvalSegCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = topCommand(app, "eval-seg");
  struct Args {
    std::string path;
    bool json = false, no_peers = false, details = false;
    SceneFlags scene;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("DIR", a->path, "folder of labelled .pcd clouds (or one cloud)")->required();
  cmd->add_flag("--details", a->details,
                "--json: per cloud, every object's verdict (found, over, under, partial, missed), "
                "best IoU, coverage and pieces");
  cmd->add_flag("--json", a->json, "print JSON on stdout");
  cmd->add_flag("--no-peers", a->no_peers, "skip the PCL peers");
  addSceneOptions(cmd, a->scene);
  cmd->callback([a, &g]() {
    scene::EvaluateSegmentationOptions o;
    o.segmentation = a->scene.resolve();
    o.peers = !a->no_peers;
    o.details = a->details;
    runEvalSeg(a->path, o, a->json, g);
  });
}

}  // namespace mop::cli
