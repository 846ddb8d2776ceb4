// mop scene CLOUD|FRAME [--model MODEL] [--json] [--out DIR]: object candidates in a table-top
// scene (sec. 2.6.4), labelled by a classifier model when one is given (Fig. 23); the work is
// classify::labelSceneFile.

#include <iomanip>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "mop/classify/scene_labels.hpp"
#include "scene_options.hpp"

namespace mop::cli {
namespace {

using scene::TableTopOptions;

void runScene(const std::string& path, const classify::SceneFileOptions& o, bool json) {
  const classify::SceneFileResult r = classify::labelSceneFile(path, o);
  for (const auto& note : r.notes) std::cerr << "mop scene: " << note << "\n";
  if (json) {
    printJson(r.document);
    return;
  }
  const scene::TableTopScene& s = r.run.scene;
  std::cout << path << ": " << s.candidates.size() << " candidates (" << std::fixed
            << std::setprecision(1) << r.segmentation_ms << " ms)\n";
  for (std::size_t k = 0; k < s.candidates.size(); ++k) {
    const auto& c = s.candidates[k];
    std::cout << "  #" << k << "  " << std::setw(6) << c.indices.size() << " points  centroid ["
              << std::setprecision(3) << c.centroid.x() << ", " << c.centroid.y() << ", "
              << c.centroid.z() << "] m  size " << c.box_in_table.sizes().x() << " x "
              << c.box_in_table.sizes().y() << " x " << c.box_in_table.sizes().z() << " m";
    if (!r.labels.empty()) std::cout << "  " << r.labels[k].text;
    std::cout << "\n";
  }
}

}  // namespace

void registerSceneCommand(CLI::App& app, const GlobalOptions& /*g*/) {
  auto* cmd = topCommand(app, "scene");
  struct Args {
    std::string path, out, model, mode, kernel = "flat";
    bool json = false, plain = false;
    TableTopOptions o;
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
  addSceneOptions(cmd, a->o, a->kernel, a->plain);
  cmd->callback([a, cmd]() {
    classify::SceneFileOptions o;
    o.segmentation = finalSceneOptions(cmd, a->o, a->kernel, a->plain);
    o.model = a->model;
    o.mode = a->mode;
    o.out_dir = a->out;
    runScene(a->path, o, a->json);
  });
}

}  // namespace mop::cli
