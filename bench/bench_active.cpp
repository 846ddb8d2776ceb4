// Speed of the active-recognition loop (sec. 3.5) at the dissertation's settings (sec. 3.6: 150
// particles per object, 300 planning particles, candidate actions on the recursive 9 x 14 raster
// refined to ±1°; the flat 10° grid beside it) as the number of objects grows: one particle
// filter update, one plan with the variance (Eq. 30) and the expected-entropy (Eq. 29)
// criterion, one boosting step, on a synthetic memory of the rig's feature size (100-bin
// histograms, 110 keyframes per object). Peer: the kNN keyframe baseline on the same memory and
// observation. `mop bench active --json` reports the same pieces as one JSON document.
//   build/bench/bench_active --benchmark_format=json

#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "mop/active/box_world.hpp"
#include "mop/active/recognition_trial.hpp"

using namespace mop;
using namespace mop::active;

namespace {

constexpr int kDim = 100, kKeyframes = 110;

struct Fixture {
  explicit Fixture(int objects)
      : world(objects, kDim, 42),
        memory(world.learn(kKeyframes, ViewRegion{}, 1, 0.01)),
        model(memory, {}, {}) {}
  BoxWorld world;
  ObjectMemory memory;
  RecognitionModel model;
};

Fixture& fixture(int objects) {
  static std::map<int, std::unique_ptr<Fixture>> cache;
  auto& f = cache[objects];
  if (!f) f = std::make_unique<Fixture>(objects);
  return *f;
}

ParticleFilterOptions filterOptions() {
  ParticleFilterOptions o;
  o.particles_per_object = 150;  // sec. 3.6
  return o;
}

void BM_ParticleFilterUpdate(benchmark::State& state) {
  const int K = static_cast<int>(state.range(0));
  Fixture& f = fixture(K);
  ParticleFilter pf(f.model.map, filterOptions());
  Rng rng(3);
  const Eigen::VectorXf z = f.world.observe(0, {0.8, 3.5}, 0.01, &rng);
  pf.initialize(z);
  for (auto _ : state) {
    pf.update(0.01, -0.01, z);
    benchmark::DoNotOptimize(pf.objectProbabilities());
  }
  state.counters["particles"] = static_cast<double>(pf.particles().size());
}

void planBench(benchmark::State& state, PlanningCriterion c, CandidateSearch search) {
  const int K = static_cast<int>(state.range(0));
  Fixture& f = fixture(K);
  ParticleFilter pf(f.model.map, filterOptions());
  pf.initialize(f.world.observe(0, {0.8, 3.5}));
  ActionPlannerOptions po;
  po.criterion = c;
  po.search = search;
  po.sampled_particles = 300;  // sec. 3.6
  ActionPlanner planner(po);
  const ViewRegion region;
  std::size_t candidates = 0;
  for (auto _ : state) {
    const PlannedAction a = planner.plan(pf, {0.8, 3.5}, region);
    candidates = a.candidates.size();
    benchmark::DoNotOptimize(a.utility);
  }
  state.counters["candidates"] = static_cast<double>(candidates);
}
void BM_PlanVarianceRaster(benchmark::State& s) {
  planBench(s, PlanningCriterion::kVariance, CandidateSearch::kRecursiveRaster);
}
void BM_PlanVarianceGrid(benchmark::State& s) {
  planBench(s, PlanningCriterion::kVariance, CandidateSearch::kGrid);
}
void BM_PlanEntropyRaster(benchmark::State& s) {
  planBench(s, PlanningCriterion::kExpectedEntropy, CandidateSearch::kRecursiveRaster);
}
void BM_PlanEntropyGrid(benchmark::State& s) {
  planBench(s, PlanningCriterion::kExpectedEntropy, CandidateSearch::kGrid);
}

void BM_Boosting(benchmark::State& state) {
  Fixture& f = fixture(static_cast<int>(state.range(0)));
  const Eigen::VectorXf z = f.world.observe(0, {0.8, 3.5});
  for (auto _ : state) benchmark::DoNotOptimize(f.model.clusters.objectProbabilities(z));
}

void BM_KnnPeer(benchmark::State& state) {
  Fixture& f = fixture(static_cast<int>(state.range(0)));
  KnnRecognizer knn(f.memory, 3);
  const Eigen::VectorXf z = f.world.observe(0, {0.8, 3.5});
  for (auto _ : state) {
    knn.observe(z);
    benchmark::DoNotOptimize(knn.objectProbabilities());
  }
}

}  // namespace

BENCHMARK(BM_ParticleFilterUpdate)->Arg(24)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanVarianceRaster)->Arg(24)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanVarianceGrid)->Arg(24)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanEntropyRaster)->Arg(24)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanEntropyGrid)->Arg(24)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Boosting)->Arg(24)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KnnPeer)->Arg(24)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
