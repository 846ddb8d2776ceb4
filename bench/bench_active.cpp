// Speed of the active-recognition loop (sec. 3.5) as the number of objects grows: one particle
// filter update, one next-best-view plan (variance criterion, Eq. 30, and expected entropy,
// Eq. 29), and one boosting step, on the analytic box world (mop::active::BoxWorld).
// Peer: the kNN keyframe baseline on the same memory and observation.
//   build/bench/bench_active --benchmark_format=json

#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "mop/active/box_world.hpp"
#include "mop/active/recognition_trial.hpp"

using namespace mop;
using namespace mop::active;

namespace {

struct Fixture {
  explicit Fixture(int objects)
      : world(objects, 12, 42), memory(world.learn(60, ViewRegion{}, 1)), model(memory, {}, {}) {}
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

ParticleFilterOptions filterOptions(int objects) {
  ParticleFilterOptions o;
  o.particles_per_object = 150;  // sec. 3.6
  (void)objects;
  return o;
}

void BM_ParticleFilterUpdate(benchmark::State& state) {
  const int K = static_cast<int>(state.range(0));
  Fixture& f = fixture(K);
  ParticleFilter pf(f.model.map, filterOptions(K));
  const Eigen::VectorXf z = f.world.observe(0, {0.8, 3.5});
  pf.initialize(z);
  for (auto _ : state) {
    pf.update(0.01, -0.01, z);
    benchmark::DoNotOptimize(pf.objectProbabilities());
  }
  state.counters["particles"] = static_cast<double>(pf.particles().size());
}

void planBench(benchmark::State& state, PlanningCriterion c) {
  const int K = static_cast<int>(state.range(0));
  Fixture& f = fixture(K);
  ParticleFilter pf(f.model.map, filterOptions(K));
  pf.initialize(f.world.observe(0, {0.8, 3.5}));
  ActionPlannerOptions po;
  po.criterion = c;
  ActionPlanner planner(po);
  const ViewRegion region;
  for (auto _ : state) benchmark::DoNotOptimize(planner.plan(pf, {0.8, 3.5}, region));
}
void BM_PlanVariance(benchmark::State& s) { planBench(s, PlanningCriterion::kVariance); }
void BM_PlanExpectedEntropy(benchmark::State& s) { planBench(s, PlanningCriterion::kExpectedEntropy); }

void BM_Boosting(benchmark::State& state) {
  Fixture& f = fixture(static_cast<int>(state.range(0)));
  const Eigen::VectorXf z = f.world.observe(0, {0.8, 3.5});
  for (auto _ : state) benchmark::DoNotOptimize(f.model.clusters.objectProbabilities(z));
}

void BM_KnnPeer(benchmark::State& state) {
  Fixture& f = fixture(static_cast<int>(state.range(0)));
  KnnRecognizer knn(f.memory);
  const Eigen::VectorXf z = f.world.observe(0, {0.8, 3.5});
  for (auto _ : state) {
    knn.observe(z);
    benchmark::DoNotOptimize(knn.objectProbabilities());
  }
}

}  // namespace

BENCHMARK(BM_ParticleFilterUpdate)->Arg(24)->Arg(100)->Arg(300)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanVariance)->Arg(24)->Arg(100)->Arg(300)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanExpectedEntropy)->Arg(24)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Boosting)->Arg(24)->Arg(300)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KnnPeer)->Arg(24)->Arg(300)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
