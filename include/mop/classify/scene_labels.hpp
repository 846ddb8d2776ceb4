#pragma once
//! \file scene_labels.hpp
//! The categorisation half of the table-top pipeline (sec. 2.6.4, Fig. 23): every candidate of a
//! segmented scene becomes an object view (colour crop, mask, organized points, camera) and is
//! labelled by a trained model. `mop scene --model`, `mop bench scene --model` and the bindings
//! call this.

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mop/classify/view_classifier.hpp"
#include "mop/core/camera.hpp"
#include "mop/core/json.hpp"
#include "mop/io/point_cloud.hpp"
#include "mop/io/scene_input.hpp"
#include "mop/scene/candidate_view.hpp"
#include "mop/scene/table_top.hpp"

namespace mop::classify {

struct CandidateLabels {
  std::vector<Prediction> predictions;  //!< one per candidate, in the scene's order
  double views_ms = 0;                  //!< building the candidate views [ms]
  double descriptors_ms = 0;            //!< the mode's descriptors, all candidates [ms]
  double classify_ms = 0;               //!< histograms, SVM bank, fusion, all candidates [ms]
  std::map<std::string, double> descriptor_ms;  //!< each descriptor, all candidates [ms]
};

//! Labels every candidate of `scene` found in the organized `cloud` seen by `camera`; candidate
//! k's descriptor sampling is seeded with `seed + k`. DataError when the cloud is not organized.
CandidateLabels labelCandidates(const ViewClassifier& classifier, const CloudXYZRGBA& cloud,
                                const PinholeCamera& camera, const scene::TableTopScene& scene,
                                std::uint64_t seed);

//! The whole table-top pipeline on one frame: plane, region of interest, clustering,
//! candidates (scene::segmentTableTop), then — given a classifier — the camera of a PCD cloud
//! (scene::estimateCamera, when `camera` is not given), candidate views, descriptors and
//! classification.
struct ScenePipelineResult {
  scene::TableTopScene scene;
  CandidateLabels labels;               //!< empty without a classifier
  std::optional<PinholeCamera> camera;  //!< the given or fitted camera (when one was needed)
  //! Wall time per stage [ms]: plane, roi, cluster, candidates, camera, views, descriptors,
  //! classify; and their sum.
  std::map<std::string, double> stage_ms;
  double total_ms = 0;
};

//! `classifier` may be null (segmentation only). `threads` > 0 limits OpenMP to that many
//! threads for the call (1 = the one-core figure of the sensor-rate goal); 0 = the default.
//! DataError when a classifier is given and the cloud is not organized (and has candidates).
ScenePipelineResult runScenePipeline(const CloudXYZRGBA& cloud,
                                     const std::optional<PinholeCamera>& camera,
                                     const scene::TableTopOptions& options,
                                     const ViewClassifier* classifier, std::uint64_t seed,
                                     int threads = 0);

//! Fig. 23's text per candidate: "class (p)" with p the calibrated probability of the label, two
//! decimals; one per prediction of `labels`.
std::vector<scene::CandidateLabel> candidateLabelTexts(const CandidateLabels& labels,
                                                       const ViewClassifier& classifier);

//! One candidate of the `mop scene` document.
struct SceneCandidateRecord {
  std::size_t points = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero(), mode = Eigen::Vector3d::Zero();
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero(),
                  box_max = Eigen::Vector3d::Zero();  //!< table frame
  std::vector<Eigen::Vector3d> box_corners;           //!< the box's 8 corners, camera frame
  std::optional<std::string> label;                   //!< null without a classifier
  std::optional<float> confidence;                    //!< the label's score in [−1, 1]
  std::map<std::string, float> scores;                //!< by class name (with a classifier)
  std::map<std::string, float> probabilities;   //!< by class name, summing to 1 (with a classifier)
  std::optional<std::array<int, 4>> image_box;  //!< [x, y, w, h] (organized clouds)
};

//! The `mop scene` document of a run on one cloud (format "mop-scene-candidates", version 1;
//! docs/formats.md): written by `mop scene --json` / `--out`, read back by `mop report`.
struct SceneDocument {
  std::string file;
  std::vector<SceneCandidateRecord> candidates;
  bool plane_found = false;
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();  //!< n·p + d = 0 (when found; null otherwise)
  std::size_t valid_points = 0, roi_points = 0;
  std::string message;                     //!< why there are no candidates
  double ms = 0;                           //!< the segmentation stages
  std::map<std::string, double> stage_ms;  //!< plane, roi, cluster, candidates
  scene::TableTopOptions options;          //!< as recorded (scene::tableTopOptionsFromJson)
  // With a classifier:
  std::optional<std::string> model;  //!< the model file
  std::string mode;
  double classify_ms = 0;
  std::map<std::string, double> classify_stage_ms;  //!< camera, views, descriptors, classify

  //! The document of a run on `file`; `classifier` may be null (segmentation only).
  static SceneDocument of(const ScenePipelineResult& run, const scene::TableTopOptions& options,
                          const std::string& file, const ViewClassifier* classifier = nullptr,
                          const std::string& model_path = "");
  //! {"format": "mop-scene-candidates", "version": 1, "file", "candidates": [{"points",
  //! "centroid", "mode", "box_in_table": {"min", "max"}, "box_corners", "label", "confidence",
  //! with a classifier "scores" and "probabilities", and "image_box" when known}], "plane_found",
  //! "plane" (null when not found), "valid_points", "roi_points", "message", "ms", "stage_ms",
  //! "options", and with a classifier "model", "mode", "classify_ms", "classify_stage_ms"}.
  Json toJson() const;
  //! The inverse of toJson; format and version through core's requireResultFormat, IoError
  //! naming `where` and the field path otherwise.
  static SceneDocument fromJson(const Json& j, const std::string& where);
};
inline constexpr const char* kSceneDocumentFormat = "mop-scene-candidates";

//! SceneDocument::of(run, options, file, classifier, model_path).toJson().
Json sceneCandidatesJson(const ScenePipelineResult& run, const scene::TableTopOptions& options,
                         const std::string& file, const ViewClassifier* classifier = nullptr,
                         const std::string& model_path = "");

//! A classifier model for scene labelling: the model file with `mode` (empty: the model's
//! largest) checked before any work; InvalidArgument when the model has no such mode.
std::unique_ptr<ViewClassifier> loadSceneClassifier(const std::string& model_path,
                                                    const std::string& mode = "");

//! `mop scene FILE`: what to run on it and where to write.
struct SceneFileOptions {
  scene::TableTopOptions segmentation;
  std::string model;    //!< classifier model labelling every candidate (empty: none)
  std::string mode;     //!< the model's mode (empty: its largest)
  std::string out_dir;  //!< annotated image <stem>_scene.png and <stem>_scene.json (empty: none)
};

struct SceneFileResult {
  io::SceneInput input;  //!< the cloud read (camera: the given, fitted or estimated one)
  ScenePipelineResult run;
  std::vector<scene::CandidateLabel> labels;  //!< Fig. 23's texts, with a model
  Json document;               //!< sceneCandidatesJson, plus "image" when one was written
  double segmentation_ms = 0;  //!< plane + roi + cluster + candidates
  //! What the user should know (the pipeline's message; no image for an unorganized cloud).
  std::vector<std::string> notes;
  //! `mop scene`'s text: "PATH: N candidates (ms)", then a line per candidate (points,
  //! centroid, size in table coordinates, and the label text with a model).
  std::string summaryText(const std::string& path) const;
};

//! Reads a cloud or Kinect frame (io::readSceneInput), segments it, labels the candidates with
//! the model and, given `out_dir`, draws them on the colour image (organized clouds) and writes
//! the image and the document. The options and the model are checked before any work; a model
//! with an unorganized cloud is a DataError.
SceneFileResult labelSceneFile(const std::string& path, const SceneFileOptions& options);

}  // namespace mop::classify
