// The `mop scene` document (mop-scene-candidates) and Fig. 23's label texts.

#include <iomanip>
#include <sstream>

#include "mop/classify/scene_labels.hpp"

namespace mop::classify {

namespace {
Json vec3(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

// {class name: value} of one prediction's per-class values.
Json byClass(const std::vector<float>& values, const ViewClassifier& classifier) {
  Json j = Json::object();
  for (std::size_t c = 0; c < values.size(); ++c)
    j[classifier.className(static_cast<int>(c))] = values[c];
  return j;
}
}  // namespace

std::vector<scene::CandidateLabel> candidateLabelTexts(const CandidateLabels& labels,
                                                       const ViewClassifier& classifier) {
  std::vector<scene::CandidateLabel> out;
  for (const Prediction& p : labels.predictions) {
    std::ostringstream text;
    text << classifier.className(p.label) << " (" << std::fixed << std::setprecision(2)
         << p.probabilities.at(static_cast<std::size_t>(p.label)) << ")";
    out.push_back({text.str()});
  }
  return out;
}

Json sceneCandidatesJson(const ScenePipelineResult& run, const scene::TableTopOptions& options,
                         const std::string& file, const ViewClassifier* classifier,
                         const std::string& model_path) {
  const scene::TableTopScene& s = run.scene;
  Json cands = Json::array();
  for (std::size_t k = 0; k < s.candidates.size(); ++k) {
    const scene::SceneCandidate& c = s.candidates[k];
    Json box = Json::array();
    for (const auto& q : scene::boxCornersInCamera(c, s.plane.T_table_in_camera))
      box.push_back(vec3(q));
    Json j = {{"points", c.indices.size()},
              {"centroid", vec3(c.centroid)},
              {"mode", vec3(c.mode)},
              {"box_in_table",
               {{"min", vec3(c.box_in_table.min())}, {"max", vec3(c.box_in_table.max())}}},
              {"box_corners", box},
              {"label", nullptr},
              {"confidence", nullptr}};
    if (classifier) {
      const Prediction& p = run.labels.predictions.at(k);
      j["label"] = classifier->className(p.label);
      j["confidence"] = p.confidence;
      j["scores"] = byClass(p.scores, *classifier);
      j["probabilities"] = byClass(p.probabilities, *classifier);
    }
    if (!c.image_box.empty())
      j["image_box"] = {c.image_box.x, c.image_box.y, c.image_box.width, c.image_box.height};
    cands.push_back(j);
  }
  const double ms = s.plane_ms + s.roi_ms + s.cluster_ms + s.candidates_ms;
  Json doc = {{"format", "mop-scene-candidates"},
              {"version", 1},
              {"file", file},
              {"candidates", cands},
              {"plane_found", s.plane.found},
              {"plane", s.plane.found ? Json(std::vector<double>(s.plane.coefficients.data(),
                                                                 s.plane.coefficients.data() + 4))
                                      : Json(nullptr)},
              {"valid_points", s.valid_points},
              {"roi_points", s.roi_points},
              {"message", s.message},
              {"ms", ms},
              {"stage_ms",
               {{"plane", s.plane_ms},
                {"roi", s.roi_ms},
                {"cluster", s.cluster_ms},
                {"candidates", s.candidates_ms}}},
              {"options", scene::toJson(options)}};
  if (classifier) {
    const CandidateLabels& cl = run.labels;
    const double camera_ms = run.stage_ms.at("camera");
    doc["model"] = model_path;
    doc["mode"] = classifier->mode();
    doc["classify_ms"] = camera_ms + cl.views_ms + cl.descriptors_ms + cl.classify_ms;
    doc["classify_stage_ms"] = {{"camera", camera_ms},
                                {"views", cl.views_ms},
                                {"descriptors", cl.descriptors_ms},
                                {"classify", cl.classify_ms}};
  }
  return doc;
}

}  // namespace mop::classify
