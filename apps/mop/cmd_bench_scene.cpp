// mop bench scene [--json] [CLOUDS…]: milliseconds per 640×480 cloud of the table-top
// segmentation (default options) and the PCL peers (Euclidean clustering, LCCP) on the same
// clouds in the same process, timed on one core (thread CPU time; wall time beside it).

#include <time.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "cli.hpp"
#include "mop/classify/scene_labels.hpp"
#include "mop/core/error.hpp"
#include "mop/io/kinect.hpp"
#include "mop/io/pcd.hpp"
#include "mop/scene/peers.hpp"
#include "mop/scene/table_top.hpp"

namespace mop::cli {

namespace {

namespace fs = std::filesystem;

double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

//! A PCD cloud or a Kinect frame (its .xml, stem or a TIFF of it) as an organized cloud.
CloudXYZRGBA loadBenchCloud(const std::string& path, std::optional<PinholeCamera>* camera) {
  if (fs::path(path).extension() != ".pcd") {
    const RgbdFrame f = io::readKinectFrame(path);
    *camera = f.camera;
    return *toOrganizedCloud(f);
  }
  return *io::readPcdXYZRGBA(path);
}

//! Median over `repetitions` runs of `f` on every cloud, summed and divided by the clouds.
template <typename F>
Json timePerCloud(const std::vector<CloudXYZRGBA>& clouds, int repetitions, F&& f) {
  double cpu = 0, wall = 0;
  Json per = Json::array();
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
    std::nth_element(cs.begin(), cs.begin() + cs.size() / 2, cs.end());
    std::nth_element(ws.begin(), ws.begin() + ws.size() / 2, ws.end());
    cpu += cs[cs.size() / 2];
    wall += ws[ws.size() / 2];
    per.push_back(cs[cs.size() / 2]);
  }
  const double n = static_cast<double>(clouds.size());
  return {{"ms_per_cloud", cpu / n}, {"wall_ms_per_cloud", wall / n}, {"ms_per_cloud_each", per}};
}

//! The whole pipeline (segmentation, camera, candidate views, descriptors, classification) per
//! cloud on one OpenMP thread: the median over `repetitions` of each stage's wall time and of the
//! total, averaged over the clouds.
Json timePipeline(const std::vector<CloudXYZRGBA>& clouds,
                  const std::vector<std::optional<PinholeCamera>>& cameras,
                  const classify::ViewClassifier& classifier, int repetitions) {
  const scene::TableTopOptions defaults;
  std::map<std::string, double> stages;
  double total = 0, cpu_total = 0;
  Json per = Json::array();
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    const auto run = [&]() {
      return classify::runScenePipeline(clouds[i], cameras[i], defaults, &classifier,
                                        defaults.plane.seed, 1);
    };
    const auto warm = run();
    std::map<std::string, std::vector<double>> samples;
    std::vector<double> totals, cpus;
    for (int r = 0; r < repetitions; ++r) {
      const double c0 = threadCpuMs();
      const auto res = run();
      cpus.push_back(threadCpuMs() - c0);
      totals.push_back(res.total_ms);
      for (const auto& [name, ms] : res.stage_ms) samples[name].push_back(ms);
    }
    const auto median = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      return v[v.size() / 2];
    };
    for (auto& [name, v] : samples) stages[name] += median(v) / static_cast<double>(clouds.size());
    total += median(totals) / static_cast<double>(clouds.size());
    cpu_total += median(cpus) / static_cast<double>(clouds.size());
    per.push_back({{"total_ms", median(totals)}, {"candidates", warm.scene.candidates.size()}});
  }
  Json st = Json::object();
  for (const auto& [name, ms] : stages) st[name] = ms;
  return {{"total_ms", total}, {"cpu_ms", cpu_total}, {"stages", st},
          {"threads", 1},      {"model", ""},         {"per_cloud", per}};
}

}  // namespace

void registerBenchSceneCommand(CLI::App& app, const GlobalOptions& /*g*/) {
  auto* cmd = benchCommand(app)->add_subcommand(
      "scene",
      "table-top segmentation speed per 640x480 cloud on one core (thread CPU time, median of the "
      "repetitions), "
      "with PCL Euclidean clustering and LCCP on the same clouds");
  struct Args {
    std::vector<std::string> clouds;
    std::string data = "../shared/data";
    int repetitions = 5;
    std::string model;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option(
      "CLOUDS", a->clouds,
      "PCD clouds or Kinect frames (default: mOSD learn0, learn20, learn28, learn38 and the first "
      "Kinect frame of --data, as bench/bench_scene.cpp)");
  cmd->add_option("--data", a->data, "the shared data folder holding mosd/learn and kinect-frames")
      ->capture_default_str();
  cmd->add_option("--repetitions", a->repetitions, "timed runs per cloud and method")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--model", a->model,
                  "also time the whole pipeline with this classifier model (mop train) on one "
                  "thread: segmentation, candidate views, descriptors, classification");
  cmd->add_flag("--json", a->json, "print JSON on stdout");
  cmd->callback([a]() {
    // The model first: a bad model is reported before any work.
    std::unique_ptr<classify::ViewClassifier> classifier;
    if (!a->model.empty()) classifier = std::make_unique<classify::ViewClassifier>(a->model);
    std::vector<std::string> paths = a->clouds;
    if (paths.empty()) {
      const std::string& data = a->data;
      for (const char* f : {"learn0.pcd", "learn20.pcd", "learn28.pcd", "learn38.pcd"})
        paths.push_back(data + "/mosd/learn/" + f);
      paths.push_back(data + "/kinect-frames/frame_20121214T142255.814212.xml");
    }
    std::vector<CloudXYZRGBA> clouds;
    std::vector<std::optional<PinholeCamera>> cameras;
    for (const auto& p : paths) {
      std::optional<PinholeCamera> cam;
      clouds.push_back(loadBenchCloud(p, &cam));
      cameras.push_back(cam);
      if (clouds.back().width != 640 || clouds.back().height != 480)
        throw DataError(p + ": not an organized 640 x 480 cloud");
    }
    const scene::TableTopOptions defaults;
    Json doc = {
        {"clouds", clouds.size()},
        {"files", paths},
        {"repetitions", a->repetitions},
        {"ours",
         timePerCloud(clouds, a->repetitions,
                      [&](const CloudXYZRGBA& c) { return scene::segmentTableTop(c, defaults); })},
        {"peers",
         {{"pcl_euclidean",
           timePerCloud(clouds, a->repetitions,
                        [](const CloudXYZRGBA& c) { return scene::pclEuclideanSegmentation(c); })},
          {"pcl_lccp",
           timePerCloud(clouds, a->repetitions,
                        [](const CloudXYZRGBA& c) { return scene::pclLccpSegmentation(c); })}}},
        {"options", scene::toJson(defaults)}};
    if (classifier) {
      doc["pipeline"] = timePipeline(clouds, cameras, *classifier, a->repetitions);
      doc["pipeline"]["model"] = a->model;
      doc["pipeline"]["mode"] = classifier->mode();
    }
    if (a->json) {
      printJson(doc);
      return;
    }
    std::cout << doc["clouds"] << " clouds, ms per cloud on one core (CPU):\n  mop (default) "
              << doc["ours"]["ms_per_cloud"].get<double>() << "\n  pcl_euclidean "
              << doc["peers"]["pcl_euclidean"]["ms_per_cloud"].get<double>() << "\n  pcl_lccp      "
              << doc["peers"]["pcl_lccp"]["ms_per_cloud"].get<double>() << "\n";
    if (classifier) {
      std::cout << "whole pipeline with " << a->model
                << " (one thread, wall ms per cloud): " << doc["pipeline"]["total_ms"].get<double>()
                << "\n";
      for (const auto& [name, ms] : doc["pipeline"]["stages"].items())
        std::cout << "  " << name << " " << ms.get<double>() << "\n";
    }
  });
}

}  // namespace mop::cli
