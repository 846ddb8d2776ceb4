// mop scene CLOUD|FRAME [--model MODEL] [--json] [--out DIR]: object candidates in a table-top
// scene (sec. 2.6.4), labelled by a classifier model when one is given (Fig. 23); the work is
// classify::labelSceneFile.

#include <iostream>
#include <memory>

#include "cli.hpp"
#include "mop/classify/scene_labels.hpp"
#include "scene_options.hpp"

namespace mop::cli {
namespace {

void runScene(const std::string& path, const classify::SceneFileOptions& o, bool json) {
  const classify::SceneFileResult r = classify::labelSceneFile(path, o);
  for (const auto& note : r.notes) std::cerr << "mop scene: " << note << "\n";
  if (json) {
    printJson(r.document);
    return;
  }
  std::cout << r.summaryText(path);
}

}  // namespace

void registerSceneCommand(CLI::App& app, const GlobalOptions& /*g*/) {
  auto* cmd = topCommand(app, "scene");
  struct Args {
    std::string path, out, model, mode;
    bool json = false;
    SceneFlags scene;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("CLOUD", a->path,
                  "point cloud (.pcd, organized or not) or Kinect frame (<stem>_depth.tiff, "
                  "<stem>_rgb.tiff, <stem>.xml or the stem)")
      ->required();
  cmd->add_option("--model", a->model,
                  "classifier model (mop train) labelling every candidate: label, confidence in "
                  "[-1, 1], per-class scores; the image shows 'label (confidence)' (Fig. 23)");
  cmd->add_option("--mode", a->mode, "--model: 2d, 3d or 2d+3d (default: the model's largest)");
  cmd->add_option("--out", a->out, "directory for the annotated image and candidates JSON");
  cmd->add_flag("--json", a->json, "print JSON on stdout");
  addSceneOptions(cmd, a->scene);
  cmd->callback([a]() {
    classify::SceneFileOptions o;
    o.segmentation = a->scene.resolve();
    o.model = a->model;
    o.mode = a->mode;
    o.out_dir = a->out;
    runScene(a->path, o, a->json);
  });
}

}  // namespace mop::cli
