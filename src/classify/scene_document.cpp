// The `mop scene` document (mop-scene-candidates) and Fig. 23's label texts.

#include <iomanip>
#include <sstream>

#include "mop/classify/scene_labels.hpp"
#include "mop/core/error.hpp"

namespace mop::classify {

namespace {
Json vec3(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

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

SceneDocument SceneDocument::of(const ScenePipelineResult& run,
                                const scene::TableTopOptions& options, const std::string& file,
                                const ViewClassifier* classifier, const std::string& model_path) {
  const scene::TableTopScene& s = run.scene;
  SceneDocument d;
  d.file = file;
  for (std::size_t k = 0; k < s.candidates.size(); ++k) {
    const scene::SceneCandidate& c = s.candidates[k];
    SceneCandidateRecord r;
    r.points = c.indices.size();
    r.centroid = c.centroid;
    r.mode = c.mode;
    r.box_min = c.box_in_table.min();
    r.box_max = c.box_in_table.max();
    for (const auto& q : scene::boxCornersInCamera(c, s.plane.T_table_in_camera))
      r.box_corners.push_back(q);
    if (classifier) {
      const Prediction& p = run.labels.predictions.at(k);
      r.label = classifier->className(p.label);
      r.confidence = p.confidence;
      for (std::size_t i = 0; i < p.scores.size(); ++i)
        r.scores[classifier->className(static_cast<int>(i))] = p.scores[i];
      for (std::size_t i = 0; i < p.probabilities.size(); ++i)
        r.probabilities[classifier->className(static_cast<int>(i))] = p.probabilities[i];
    }
    if (!c.image_box.empty())
      r.image_box =
          std::array<int, 4>{c.image_box.x, c.image_box.y, c.image_box.width, c.image_box.height};
    d.candidates.push_back(std::move(r));
  }
  d.plane_found = s.plane.found;
  d.plane = s.plane.coefficients;
  d.valid_points = s.valid_points;
  d.roi_points = s.roi_points;
  d.message = s.message;
  d.ms = s.plane_ms + s.roi_ms + s.cluster_ms + s.candidates_ms;
  d.stage_ms = {{"plane", s.plane_ms},
                {"roi", s.roi_ms},
                {"cluster", s.cluster_ms},
                {"candidates", s.candidates_ms}};
  d.options = options;
  if (classifier) {
    const CandidateLabels& cl = run.labels;
    const double camera_ms = run.stage_ms.at("camera");
    d.model = model_path;
    d.mode = classifier->mode();
    d.classify_ms = camera_ms + cl.views_ms + cl.descriptors_ms + cl.classify_ms;
    d.classify_stage_ms = {{"camera", camera_ms},
                           {"views", cl.views_ms},
                           {"descriptors", cl.descriptors_ms},
                           {"classify", cl.classify_ms}};
  }
  return d;
}

Json SceneDocument::toJson() const {
  Json cands = Json::array();
  for (const SceneCandidateRecord& c : candidates) {
    Json box = Json::array();
    for (const auto& q : c.box_corners) box.push_back(vec3(q));
    Json j = {{"points", c.points},
              {"centroid", vec3(c.centroid)},
              {"mode", vec3(c.mode)},
              {"box_in_table", {{"min", vec3(c.box_min)}, {"max", vec3(c.box_max)}}},
              {"box_corners", box},
              {"label", c.label ? Json(*c.label) : Json(nullptr)},
              {"confidence", c.confidence ? Json(*c.confidence) : Json(nullptr)}};
    if (c.label) {
      j["scores"] = c.scores;
      j["probabilities"] = c.probabilities;
    }
    if (c.image_box) j["image_box"] = *c.image_box;
    cands.push_back(j);
  }
  Json doc = {{"format", kSceneDocumentFormat},
              {"version", 1},
              {"file", file},
              {"candidates", cands},
              {"plane_found", plane_found},
              {"plane", plane_found ? Json(std::vector<double>(plane.data(), plane.data() + 4))
                                    : Json(nullptr)},
              {"valid_points", valid_points},
              {"roi_points", roi_points},
              {"message", message},
              {"ms", ms},
              {"stage_ms", stage_ms},
              {"options", scene::toJson(options)}};
  if (model) {
    doc["model"] = *model;
    doc["mode"] = mode;
    doc["classify_ms"] = classify_ms;
    doc["classify_stage_ms"] = classify_stage_ms;
  }
  return doc;
}

namespace {
Eigen::Vector3d vec3From(const Json& j, const std::string& key, const std::string& where) {
  const auto v = requireJson<std::vector<double>>(j, key, where);
  if (v.size() != 3) throw IoError(where, "field '" + key + "': expected 3 numbers");
  return {v[0], v[1], v[2]};
}
}  // namespace

SceneDocument SceneDocument::fromJson(const Json& j, const std::string& where) {
  requireResultFormat(j, kSceneDocumentFormat, 1, where, "mop scene CLOUD --out DIR");
  SceneDocument d;
  d.file = requireJson<std::string>(j, "file", where);
  const Json& cands = requireJson<Json>(j, "candidates", where);
  if (!cands.is_array()) throw IoError(where, "field 'candidates': expected an array");
  for (std::size_t k = 0; k < cands.size(); ++k) {
    const std::string w = where + ": candidates[" + std::to_string(k) + "]";
    const Json& c = cands[k];
    SceneCandidateRecord r;
    r.points = requireJson<std::size_t>(c, "points", w);
    r.centroid = vec3From(c, "centroid", w);
    r.mode = vec3From(c, "mode", w);
    const Json& box = requireJson<Json>(c, "box_in_table", w);
    r.box_min = vec3From(box, "min", w + ": box_in_table");
    r.box_max = vec3From(box, "max", w + ": box_in_table");
    const auto corners = requireJson<std::vector<std::vector<double>>>(c, "box_corners", w);
    if (corners.size() != 8) throw IoError(w, "field 'box_corners': expected 8 corners");
    for (const auto& q : corners) {
      if (q.size() != 3) throw IoError(w, "field 'box_corners': expected 3 numbers per corner");
      r.box_corners.emplace_back(q[0], q[1], q[2]);
    }
    const Json& label = requireJson<Json>(c, "label", w);
    const Json& confidence = requireJson<Json>(c, "confidence", w);
    if (!label.is_null()) {
      r.label = requireJson<std::string>(c, "label", w);
      r.confidence = requireJson<float>(c, "confidence", w);
      r.scores = requireJson<std::map<std::string, float>>(c, "scores", w);
      r.probabilities = requireJson<std::map<std::string, float>>(c, "probabilities", w);
      if (!r.scores.count(*r.label) || !r.probabilities.count(*r.label))
        throw IoError(w, "field 'label': '" + *r.label + "' has no score or probability");
    } else if (!confidence.is_null()) {
      throw IoError(w, "field 'confidence': set without a label");
    }
    if (c.contains("image_box")) {
      const auto b = requireJson<std::vector<int>>(c, "image_box", w);
      if (b.size() != 4) throw IoError(w, "field 'image_box': expected [x, y, w, h]");
      r.image_box = std::array<int, 4>{b[0], b[1], b[2], b[3]};
    }
    d.candidates.push_back(std::move(r));
  }
  d.plane_found = requireJson<bool>(j, "plane_found", where);
  if (d.plane_found) {
    const auto p = requireJson<std::vector<double>>(j, "plane", where);
    if (p.size() != 4) throw IoError(where, "field 'plane': expected 4 coefficients");
    d.plane = Eigen::Vector4d(p[0], p[1], p[2], p[3]);
  }
  d.valid_points = requireJson<std::size_t>(j, "valid_points", where);
  d.roi_points = requireJson<std::size_t>(j, "roi_points", where);
  d.message = requireJson<std::string>(j, "message", where);
  d.ms = requireJson<double>(j, "ms", where);
  d.stage_ms = requireJson<std::map<std::string, double>>(j, "stage_ms", where);
  d.options =
      scene::tableTopOptionsFromJson(requireJson<Json>(j, "options", where), where + ": options");
  if (j.contains("model")) {
    d.model = requireJson<std::string>(j, "model", where);
    d.mode = requireJson<std::string>(j, "mode", where);
    d.classify_ms = requireJson<double>(j, "classify_ms", where);
    d.classify_stage_ms = requireJson<std::map<std::string, double>>(j, "classify_stage_ms", where);
  }
  return d;
}

Json sceneCandidatesJson(const ScenePipelineResult& run, const scene::TableTopOptions& options,
                         const std::string& file, const ViewClassifier* classifier,
                         const std::string& model_path) {
  return SceneDocument::of(run, options, file, classifier, model_path).toJson();
}

}  // namespace mop::classify
