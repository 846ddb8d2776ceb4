#include "mop/classify/scene_bench.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <sstream>

#include "mop/classify/scene_labels.hpp"
#include "mop/classify/view_classifier.hpp"
#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/io/scene_input.hpp"
#include "mop/scene/peers.hpp"
#include "mop/scene/table_top.hpp"

namespace mop::classify {

namespace {

double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

//! Median over `repetitions` runs of `f` on every cloud (after one warm-up run), averaged over
//! the clouds.
template <typename F>
CloudTiming timePerCloud(const std::vector<CloudXYZRGBA>& clouds, int repetitions, F&& f) {
  CloudTiming t;
  for (const auto& c : clouds) {
    f(c);  // warm-up
    std::vector<double> cs, ws;
    for (int r = 0; r < repetitions; ++r) {
      const double c0 = threadCpuMs();
      const auto w0 = std::chrono::steady_clock::now();
      f(c);
      ws.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count());
      cs.push_back(threadCpuMs() - c0);
    }
    t.cpu_ms_each.push_back(median(cs));
    t.cpu_ms += t.cpu_ms_each.back();
    t.wall_ms += median(ws);
  }
  const double n = static_cast<double>(clouds.size());
  t.cpu_ms /= n;
  t.wall_ms /= n;
  return t;
}

//! The whole pipeline per cloud on one OpenMP thread: the median over `repetitions` of each
//! stage's time and of the total, averaged over the clouds.
PipelineTiming timePipeline(const std::vector<CloudXYZRGBA>& clouds,
                            const std::vector<std::optional<PinholeCamera>>& cameras,
                            const ViewClassifier& classifier, int repetitions) {
  const scene::TableTopOptions defaults;
  const double n = static_cast<double>(clouds.size());
  PipelineTiming t;
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    const auto run = [&]() {
      return runScenePipeline(clouds[i], cameras[i], defaults, &classifier, defaults.plane.seed, 1);
    };
    const auto warm = run();
    std::map<std::string, std::vector<double>> samples, descriptor_samples;
    std::vector<double> totals, cpus;
    for (int r = 0; r < repetitions; ++r) {
      const double c0 = threadCpuMs();
      const auto res = run();
      cpus.push_back(threadCpuMs() - c0);
      totals.push_back(res.total_ms);
      for (const auto& [name, ms] : res.stage_ms) samples[name].push_back(ms);
      for (const auto& [name, ms] : res.labels.descriptor_ms)
        descriptor_samples[name].push_back(ms);
    }
    PipelineTiming::Cloud cloud{median(totals), warm.scene.candidates.size(), {}, {}};
    for (auto& [name, v] : samples) {
      cloud.stage_ms[name] = median(v);
      t.stage_ms[name] += median(v) / n;
    }
    for (auto& [name, v] : descriptor_samples) {
      cloud.descriptor_ms[name] = median(v);
      t.descriptor_ms[name] += median(v) / n;
    }
    t.total_ms += median(totals) / n;
    t.cpu_ms += median(cpus) / n;
    t.per_cloud.push_back(std::move(cloud));
  }
  return t;
}

}  // namespace

void SceneBenchOptions::validate() const {
  requireField(repetitions >= 1, "SceneBenchOptions.repetitions", repetitions, "must be >= 1");
  requireField(!clouds.empty() || !data.empty(), "SceneBenchOptions.data", data,
               "must name the shared data folder when no clouds are given");
}

std::vector<std::string> defaultBenchClouds(const std::string& data) {
  std::vector<std::string> paths;
  for (const char* f : {"learn0.pcd", "learn20.pcd", "learn28.pcd", "learn38.pcd"})
    paths.push_back(data + "/mosd/learn/" + f);
  paths.push_back(data + "/kinect-frames/frame_20121214T142255.814212.xml");
  return paths;
}

Json CloudTiming::toJson() const {
  return {
      {"ms_per_cloud", cpu_ms}, {"wall_ms_per_cloud", wall_ms}, {"ms_per_cloud_each", cpu_ms_each}};
}

Json PipelineTiming::toJson() const {
  const auto object = [](const std::map<std::string, double>& m) {
    Json o = Json::object();
    for (const auto& [name, ms] : m) o[name] = ms;
    return o;
  };
  Json per = Json::array();
  for (const auto& c : per_cloud)
    per.push_back({{"total_ms", c.total_ms},
                   {"candidates", c.candidates},
                   {"stages", object(c.stage_ms)},
                   {"descriptors", object(c.descriptor_ms)}});
  return {{"total_ms", total_ms},
          {"cpu_ms", cpu_ms},
          {"stages", object(stage_ms)},
          {"descriptors", object(descriptor_ms)},
          {"threads", 1},
          {"model", model},
          {"mode", mode},
          {"per_cloud", per}};
}

std::string SceneBenchResult::summaryText() const {
  std::ostringstream out;
  out << files.size() << " clouds, ms per cloud on one core (CPU):\n  mop (default) " << ours.cpu_ms
      << "\n  pcl_euclidean " << peers.at("pcl_euclidean").cpu_ms << "\n  pcl_lccp      "
      << peers.at("pcl_lccp").cpu_ms << "\n";
  if (has_pipeline) {
    out << "whole pipeline with " << pipeline.model
        << " (one thread, wall ms per cloud): " << pipeline.total_ms << "\n";
    for (const auto& [name, ms] : pipeline.stage_ms) out << "  " << name << " " << ms << "\n";
  }
  return out.str();
}

Json SceneBenchResult::toJson() const {
  Json p = Json::object();
  for (const auto& [name, t] : peers) p[name] = t.toJson();
  Json j = {{"clouds", files.size()}, {"files", files}, {"repetitions", repetitions},
            {"ours", ours.toJson()},  {"peers", p},     {"options", options}};
  if (has_pipeline) j["pipeline"] = pipeline.toJson();
  return j;
}

SceneBenchResult benchScene(const SceneBenchOptions& o) {
  o.validate();
  // The model first: a bad model is reported before any work.
  std::unique_ptr<ViewClassifier> classifier;
  if (!o.model.empty()) classifier = std::make_unique<ViewClassifier>(o.model);
  SceneBenchResult r;
  r.files = o.clouds.empty() ? defaultBenchClouds(o.data) : o.clouds;
  r.repetitions = o.repetitions;
  std::vector<CloudXYZRGBA> clouds;
  std::vector<std::optional<PinholeCamera>> cameras;
  for (const auto& p : r.files) {
    io::SceneInput in = io::readSceneInput(p);
    clouds.push_back(std::move(in.cloud));
    cameras.push_back(in.camera);
    if (clouds.back().width != 640 || clouds.back().height != 480)
      throw DataError(p + ": not an organized 640 x 480 cloud");
  }
  const scene::TableTopOptions defaults;
  r.options = scene::toJson(defaults);
  r.ours = timePerCloud(clouds, o.repetitions,
                        [&](const CloudXYZRGBA& c) { return scene::segmentTableTop(c, defaults); });
  r.peers["pcl_euclidean"] = timePerCloud(clouds, o.repetitions, [](const CloudXYZRGBA& c) {
    return scene::pclEuclideanSegmentation(c);
  });
  r.peers["pcl_lccp"] = timePerCloud(
      clouds, o.repetitions, [](const CloudXYZRGBA& c) { return scene::pclLccpSegmentation(c); });
  if (classifier) {
    r.has_pipeline = true;
    r.pipeline = timePipeline(clouds, cameras, *classifier, o.repetitions);
    r.pipeline.model = o.model;
    r.pipeline.mode = classifier->mode();
  }
  return r;
}

}  // namespace mop::classify
