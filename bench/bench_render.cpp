// Rendering speed of the simulator (mop::sim): a 320×240 in-hand view and a full turntable view
// (two 1388×1038 colour cameras + the 204×204 ToF camera), with triangle counts as counters.
// There is no peer renderer on these machines (the renderer is OpenGL itself, through EGL on
// Mesa's llvmpipe or a GPU), so the in-hand case is also run with only the colour output and
// with every output, to show the cost of each read-back.
// Run: build/bench/bench_render --benchmark_format=json

#include <benchmark/benchmark.h>

#include "mop/bench/render_bench.hpp"
#include "mop/sim/household.hpp"
#include "mop/sim/object_set.hpp"
#include "mop/sim/turntable.hpp"

namespace {

void BM_InHandView(benchmark::State& state, mop::sim::RenderOutputs outputs) {
  mop::sim::Renderer renderer;
  const auto b = mop::sim::makeInHandBenchScene();
  renderer.render(b.scene, b.camera, outputs);
  for (auto _ : state) {
    auto r = renderer.render(b.scene, b.camera, outputs);
    benchmark::DoNotOptimize(r.color.data);
  }
  state.counters["triangles"] = static_cast<double>(b.scene.triangleCount());
  state.counters["views_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_TurntableView(benchmark::State& state) {
  mop::sim::TurntableRigOptions o;
  o.scale = static_cast<double>(state.range(0)) / 100.0;
  mop::sim::TurntableRig rig(o);
  const auto obj =
      mop::sim::objectFromJson(mop::sim::householdObject("coffee_pots", 0, 1), "bench");
  std::size_t tris = rig.renderView(obj, 0, 1).triangles;
  int i = 0;
  for (auto _ : state) {
    auto v = rig.renderView(obj, i++ % o.views, 1);
    benchmark::DoNotOptimize(v.left.data);
    tris = v.triangles;
  }
  state.counters["triangles"] = static_cast<double>(tris);
  state.counters["views_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(BM_InHandView, color_depth_id, mop::sim::RenderOutputs{true, true, true, false})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_InHandView, color_only, mop::sim::RenderOutputs{true, false, false, false})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_InHandView, all_outputs, mop::sim::RenderOutputs{true, true, true, true})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_TurntableView)
    ->Arg(100)
    ->Arg(50)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);

BENCHMARK_MAIN();
