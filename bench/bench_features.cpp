// Speed of the descriptors of sec. 2.4 on one 612x612 fused view of a household object (the
// simulator's turntable rig renders household-library coffee pot 0 at thesis resolution;
// mop::fusion registers its ToF depth to the colour image; fusedBenchView cuts 612x612 around
// the object), on 1 and 2 threads, with the peers on the same view in the same process (OpenCV
// SIFT, PCL 3DSC, PCL ESF, OpenCV HOG; see feature_benchmark.hpp for how each is set up). Run:
//   build/bench/bench_features --benchmark_format=json
// `mop bench features --json` reports the same measurements in the JSON layout.

#include <benchmark/benchmark.h>
#include <omp.h>

#include <opencv2/core/utility.hpp>

#include "mop/bench/feature_benchmark.hpp"
#include "mop/io/calibration.hpp"
#include "mop/sim/household.hpp"
#include "mop/sim/object_set.hpp"
#include "mop/sim/turntable.hpp"

namespace {

using mop::features::BenchItem;
using mop::features::ObjectView;

const ObjectView& benchView() {
  static const ObjectView view = mop::features::householdBenchView("coffee_pots", 0, 1);
  return view;
}

void runItem(benchmark::State& state, const BenchItem& item) {
  const int threads = static_cast<int>(state.range(0));
  omp_set_num_threads(threads);
  cv::setNumThreads(threads);
  for (auto _ : state) item.run(benchView());
}

void registerAll() {
  static const std::vector<BenchItem> ours = mop::features::descriptorBenchItems(benchView());
  static const std::vector<BenchItem> peers = mop::features::peerBenchItems(benchView());
  for (const BenchItem& item : ours)
    benchmark::RegisterBenchmark(("descriptor/" + item.name).c_str(),
                                 [&item](benchmark::State& s) { runItem(s, item); })
        ->Arg(1)
        ->Arg(2)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  for (const BenchItem& item : peers)
    benchmark::RegisterBenchmark(("peer/" + item.name).c_str(),
                                 [&item](benchmark::State& s) { runItem(s, item); })
        ->Arg(1)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
}

}  // namespace

int main(int argc, char** argv) {
  registerAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
