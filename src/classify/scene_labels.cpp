#include "mop/classify/scene_labels.hpp"

#include <omp.h>

#include <chrono>

#include "mop/core/error.hpp"

namespace mop::classify {

CandidateLabels labelCandidates(const ViewClassifier& classifier, const CloudXYZRGBA& cloud,
                                const PinholeCamera& camera, const scene::TableTopScene& scene,
                                std::uint64_t seed) {
  if (cloud.height <= 1 && !scene.candidates.empty())
    throw DataError("unorganized cloud: candidates cannot become image views to classify");
  CandidateLabels out;
  for (std::size_t k = 0; k < scene.candidates.size(); ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const scene::CandidateView v = scene::makeCandidateView(cloud, camera, scene.candidates[k]);
    out.views_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ViewClassifier::Timing t;
    out.predictions.push_back(classifier.classify(v, seed + k, &t));
    out.descriptors_ms += t.descriptors_ms;
    for (const auto& [name, ms] : t.descriptor_ms) out.descriptor_ms[name] += ms;
    out.classify_ms += t.classify_ms;
  }
  return out;
}

namespace {
//! Limits OpenMP's threads for a scope and restores the previous limit.
class OmpThreadLimit {
 public:
  explicit OmpThreadLimit(int threads) : previous_(omp_get_max_threads()), active_(threads > 0) {
    if (active_) omp_set_num_threads(threads);
  }
  ~OmpThreadLimit() {
    if (active_) omp_set_num_threads(previous_);
  }
  OmpThreadLimit(const OmpThreadLimit&) = delete;
  OmpThreadLimit& operator=(const OmpThreadLimit&) = delete;

 private:
  int previous_;
  bool active_;
};
}  // namespace

ScenePipelineResult runScenePipeline(const CloudXYZRGBA& cloud,
                                     const std::optional<PinholeCamera>& camera,
                                     const scene::TableTopOptions& options,
                                     const ViewClassifier* classifier, std::uint64_t seed,
                                     int threads) {
  const OmpThreadLimit limit(threads);
  const auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
  };
  const auto t0 = std::chrono::steady_clock::now();
  ScenePipelineResult r;
  r.scene = scene::segmentTableTop(cloud, options);
  r.stage_ms = {{"plane", r.scene.plane_ms},
                {"roi", r.scene.roi_ms},
                {"cluster", r.scene.cluster_ms},
                {"candidates", r.scene.candidates_ms},
                {"camera", 0.0},
                {"views", 0.0},
                {"descriptors", 0.0},
                {"classify", 0.0}};
  r.camera = camera;
  if (classifier && !r.scene.candidates.empty()) {
    if (cloud.height <= 1)
      throw DataError("unorganized cloud: candidates cannot become image views to classify");
    if (!r.camera) {
      const auto tc = std::chrono::steady_clock::now();
      r.camera = scene::estimateCamera(cloud);
      r.stage_ms["camera"] = since(tc);
    }
    r.labels = labelCandidates(*classifier, cloud, *r.camera, r.scene, seed);
    r.stage_ms["views"] = r.labels.views_ms;
    r.stage_ms["descriptors"] = r.labels.descriptors_ms;
    r.stage_ms["classify"] = r.labels.classify_ms;
  }
  r.total_ms = since(t0);
  return r;
}

}  // namespace mop::classify
