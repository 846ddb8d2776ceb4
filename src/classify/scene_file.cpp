// classify::labelSceneFile: `mop scene FILE` as a library call (read, segment, label, draw,
// write).

#include <filesystem>
#include <iomanip>
#include <sstream>

#include "mop/classify/model_file.hpp"
#include "mop/classify/scene_labels.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/scene/candidate_view.hpp"

namespace mop::classify {

namespace fs = std::filesystem;

std::unique_ptr<ViewClassifier> loadSceneClassifier(const std::string& path,
                                                    const std::string& mode) {
  ModelFile m = loadModel(path);
  if (!mode.empty() && !m.classifier.hasMode(mode))
    throw InvalidArgument("--mode " + mode + ": not in the model " + path);
  return std::make_unique<ViewClassifier>(std::move(m), mode);
}

SceneFileResult labelSceneFile(const std::string& path, const SceneFileOptions& o) {
  const scene::TableTopOptions& seg = o.segmentation;
  seg.validate();
  // The model first: a bad model is reported before any work or output.
  std::unique_ptr<ViewClassifier> classifier;
  if (!o.model.empty()) classifier = loadSceneClassifier(o.model, o.mode);
  SceneFileResult r;
  r.input = io::readSceneInput(path);
  io::SceneInput& in = r.input;
  const bool organized = in.cloud.height > 1;
  if (classifier && !organized)
    throw DataError(path + ": unorganized cloud: candidates cannot become image views to classify");
  r.run = runScenePipeline(in.cloud, in.camera, seg, classifier.get(), seg.plane.seed);
  const scene::TableTopScene& s = r.run.scene;
  r.segmentation_ms = s.plane_ms + s.roi_ms + s.cluster_ms + s.candidates_ms;
  if (!s.message.empty()) r.notes.push_back(path + ": " + s.message);
  if (r.run.camera) in.camera = r.run.camera;
  if (!o.out_dir.empty() && organized && !in.camera && !s.candidates.empty())
    in.camera = scene::estimateCamera(in.cloud);

  // Labels (Fig. 23: "class (confidence)").
  if (classifier) r.labels = candidateLabelTexts(r.run.labels, *classifier);
  r.document = sceneCandidatesJson(r.run, seg, path, classifier.get(), o.model);

  if (!o.out_dir.empty()) {
    if (!organized) {
      r.notes.push_back(path + ": unorganized cloud, no annotated image written");
    } else {
      const PinholeCamera cam = in.camera ? *in.camera : scene::estimateCamera(in.cloud);
      const cv::Mat img = scene::drawCandidates(scene::cloudColorImage(in.cloud), cam, s, r.labels);
      fs::create_directories(o.out_dir);
      const std::string img_path = (fs::path(o.out_dir) / (in.stem + "_scene.png")).string();
      r.document["image"] = img_path;
      scene::writePngAtomic(img_path, img);
      writeJsonFile((fs::path(o.out_dir) / (in.stem + "_scene.json")).string(), r.document);
    }
  }
  return r;
}

std::string SceneFileResult::summaryText(const std::string& path) const {
  const scene::TableTopScene& s = run.scene;
  std::ostringstream out;
  out << path << ": " << s.candidates.size() << " candidates (" << std::fixed
      << std::setprecision(1) << segmentation_ms << " ms)\n";
  for (std::size_t k = 0; k < s.candidates.size(); ++k) {
    const auto& c = s.candidates[k];
    out << "  #" << k << "  " << std::setw(6) << c.indices.size() << " points  centroid ["
        << std::setprecision(3) << c.centroid.x() << ", " << c.centroid.y() << ", "
        << c.centroid.z() << "] m  size " << c.box_in_table.sizes().x() << " x "
        << c.box_in_table.sizes().y() << " x " << c.box_in_table.sizes().z() << " m";
    if (!labels.empty()) out << "  " << labels[k].text;
    out << "\n";
  }
  return out.str();
}

}  // namespace mop::classify
