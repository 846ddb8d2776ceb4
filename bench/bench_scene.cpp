// Speed of the table-top scene segmentation (sec. 2.6.4) on real 640×480 Kinect clouds (mOSD
// learn set, one cloud per subset, and one uncropped Kinect frame of ../shared/data/kinect-frames
// read with mop::io), with the PCL peers on the same clouds in the same process:
// plane RANSAC + EuclideanClusterExtraction (PCL tutorial recipe) and LCCP on supervoxels.
//   build/bench/bench_scene --benchmark_format=json
// With MOP_BENCH_MODEL=MODEL (a model of `mop train`) BM_PipelineWithModel also times the whole
// pipeline on one OpenMP thread: segmentation, candidate views, descriptors, classification
// (classify::runScenePipeline), with the time of each stage as counters.
// Skips (with a message) when ../shared/data is absent.

#include <benchmark/benchmark.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "mop/classify/scene_labels.hpp"
#include "mop/io/kinect.hpp"
#include "mop/io/pcd.hpp"
#include "mop/scene/peers.hpp"
#include "mop/scene/table_top.hpp"

using namespace mop;
using namespace mop::scene;

namespace {

const char* kClouds[] = {"learn0.pcd", "learn20.pcd", "learn28.pcd", "learn38.pcd",
                         "frame_20121214T142255.814212"};

const CloudXYZRGBA* cloud(int i) {
  static std::map<int, std::unique_ptr<CloudXYZRGBA>> cache;
  auto& c = cache[i];
  if (!c) {
    // ../shared beside the source tree (as the tests use it).
    const auto shared =
        std::filesystem::path(__FILE__).parent_path().parent_path() / ".." / "shared";
    if (i == 4) {  // the Kinect frame (depth + rgb TIFF, intrinsics XML)
      const std::string stem = (shared / "data/kinect-frames" / kClouds[i]).string();
      if (!std::filesystem::exists(stem + ".xml")) return nullptr;
      c = std::make_unique<CloudXYZRGBA>(*toOrganizedCloud(io::readKinectFrame(stem)));
      return c.get();
    }
    const std::string path = (shared / "data/mosd/learn" / kClouds[i]).string();
    if (!std::filesystem::exists(path)) return nullptr;
    c = std::make_unique<CloudXYZRGBA>();
    if (pcl::io::loadPCDFile(path, *c) != 0) return nullptr;
  }
  return c.get();
}

template <typename F>
void run(benchmark::State& state, F&& segment) {
  const CloudXYZRGBA* c = cloud(static_cast<int>(state.range(0)));
  if (!c) {
    state.SkipWithError("../shared/data (mosd, kinect-frames) not found");
    return;
  }
  state.SetLabel(kClouds[state.range(0)]);
  std::size_t n = 0;
  for (auto _ : state) n = segment(*c);
  state.counters["candidates"] = static_cast<double>(n);
}

void BM_Default(benchmark::State& state) {  // mean shift 6 cm + the three cues
  run(state, [](const CloudXYZRGBA& c) { return segmentTableTop(c).candidates.size(); });
}
void BM_Dissertation(benchmark::State& state) {  // sec. 2.6.4 alone: mean shift 8 cm
  const TableTopOptions o = TableTopOptions::dissertation();
  run(state, [&](const CloudXYZRGBA& c) { return segmentTableTop(c, o).candidates.size(); });
}
void BM_ConvexMerge6cm(benchmark::State& state) {  // --plain --convex-merge --bandwidth 0.06
  TableTopOptions o = TableTopOptions::dissertation();
  o.convex_merge.enabled = true;
  o.mean_shift.bandwidth = 0.06;
  run(state, [&](const CloudXYZRGBA& c) { return segmentTableTop(c, o).candidates.size(); });
}
void BM_Cues8cm(benchmark::State& state) {  // --cues --bandwidth 0.08
  TableTopOptions o;
  o.mean_shift.bandwidth = 0.08;
  run(state, [&](const CloudXYZRGBA& c) { return segmentTableTop(c, o).candidates.size(); });
}
void BM_PclEuclidean(benchmark::State& state) {
  run(state, [](const CloudXYZRGBA& c) { return pclEuclideanSegmentation(c).size(); });
}
void BM_PclLccp(benchmark::State& state) {
  run(state, [](const CloudXYZRGBA& c) { return pclLccpSegmentation(c).size(); });
}

void BM_PipelineWithModel(benchmark::State& state) {
  static std::unique_ptr<classify::ViewClassifier> model;
  const char* path = std::getenv("MOP_BENCH_MODEL");
  if (!path) {
    state.SkipWithError("set MOP_BENCH_MODEL to a model file (mop train) to time the pipeline");
    return;
  }
  if (!model) model = std::make_unique<classify::ViewClassifier>(path);
  std::map<std::string, double> stages;
  int runs = 0;
  run(state, [&](const CloudXYZRGBA& c) {
    const auto r =
        classify::runScenePipeline(c, std::nullopt, TableTopOptions{}, model.get(), 1, 1);
    for (const auto& [name, ms] : r.stage_ms) stages[name] += ms;
    for (const auto& [name, ms] : r.labels.descriptor_ms) stages["d_" + name] += ms;
    ++runs;
    return r.scene.candidates.size();
  });
  for (const auto& [name, ms] : stages) state.counters[name + "_ms"] = ms / std::max(1, runs);
}

}  // namespace

// Reading a labelled mOSD cloud (binary_compressed, 307 200 points): mop's validated decoder
// (io::readPcd: header checks, LZF, labels) beside PCL's PCDReader on the same file.
std::string mosdPath(int i) {
  const auto shared = std::filesystem::path(__FILE__).parent_path().parent_path() / ".." / "shared";
  return (shared / "data/mosd/learn" / kClouds[i]).string();
}

void BM_ReadPcd(benchmark::State& state) {
  const std::string path = mosdPath(static_cast<int>(state.range(0)));
  if (!std::filesystem::exists(path)) return state.SkipWithError("../shared/data/mosd not found");
  state.SetLabel(kClouds[state.range(0)]);
  for (auto _ : state) benchmark::DoNotOptimize(io::readPcd(path).cloud->size());
}

void BM_PclReadPcd(benchmark::State& state) {
  const std::string path = mosdPath(static_cast<int>(state.range(0)));
  if (!std::filesystem::exists(path)) return state.SkipWithError("../shared/data/mosd not found");
  state.SetLabel(kClouds[state.range(0)]);
  for (auto _ : state) {
    pcl::PointCloud<pcl::PointXYZRGBL> c;
    pcl::io::loadPCDFile(path, c);
    benchmark::DoNotOptimize(c.size());
  }
}

BENCHMARK(BM_ReadPcd)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PclReadPcd)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PipelineWithModel)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Default)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Dissertation)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ConvexMerge6cm)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cues8cm)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PclEuclidean)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PclLccp)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
