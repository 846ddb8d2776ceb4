// mop bench scene [--json] [CLOUDS…]: milliseconds per 640×480 cloud of the table-top
// segmentation (default options) and the PCL peers (Euclidean clustering, LCCP) on the same
// clouds in the same process, timed on one core (thread CPU time; wall time beside it).

#include <time.h>

#include <chrono>
#include <filesystem>
#include <iostream>

#include "cli.hpp"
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
CloudXYZRGBA loadBenchCloud(const std::string& path) {
  if (fs::path(path).extension() != ".pcd") return *toOrganizedCloud(io::readKinectFrame(path));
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
  cmd->add_flag("--json", a->json, "print JSON on stdout");
  cmd->callback([a]() {
    std::vector<std::string> paths = a->clouds;
    if (paths.empty()) {
      const std::string& data = a->data;
      for (const char* f : {"learn0.pcd", "learn20.pcd", "learn28.pcd", "learn38.pcd"})
        paths.push_back(data + "/mosd/learn/" + f);
      paths.push_back(data + "/kinect-frames/frame_20121214T142255.814212.xml");
    }
    std::vector<CloudXYZRGBA> clouds;
    for (const auto& p : paths) {
      clouds.push_back(loadBenchCloud(p));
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
    if (a->json) {
      printJson(doc);
      return;
    }
    std::cout << doc["clouds"] << " clouds, ms per cloud on one core (CPU):\n  mop (default) "
              << doc["ours"]["ms_per_cloud"].get<double>() << "\n  pcl_euclidean "
              << doc["peers"]["pcl_euclidean"]["ms_per_cloud"].get<double>() << "\n  pcl_lccp      "
              << doc["peers"]["pcl_lccp"]["ms_per_cloud"].get<double>() << "\n";
  });
}

}  // namespace mop::cli
