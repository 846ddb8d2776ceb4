#pragma once
//! \file feature_benchmark.hpp
//! The speed benchmark of the descriptors (issue 4, `mop bench features`): milliseconds per
//! descriptor for one 612 × 612 fused view on one and on two cores, with the peers users would
//! otherwise pick run on the same view in the same process. The view is the dissertation's
//! setting: the CLI and bench/bench_features.cpp render one household-library object with the
//! simulator's turntable rig at full resolution (1388×1038 colour, 204×204 ToF) and build the
//! view with fusedBenchView() (mop::fusion ToF → colour, 612 × 612 around the object). Peers:
//!   opencv_sift — OpenCV SIFT detect + compute on the masked grey image (beside surf);
//!   pcl_3dsc    — PCL ShapeContext3DEstimation on SC3D's own support points, keypoints and
//!                 normals, same radius (0.05 m) and minimal radius (5 mm), PCL's fixed
//!                 12 azimuth × 11 elevation × 15 radial bins (its bin counts cannot be set),
//!                 point-density radius = radius / 5 (beside sc3d; PCL's time excludes normals,
//!                 ours includes them);
//!   pcl_esf     — PCL ESFEstimation on all object points (a reference global 3D descriptor);
//!   opencv_hog  — OpenCV HOGDescriptor (8 px cells, 16 px blocks, 9 bins) with one window
//!                 covering the object's bounding box (cropped to a multiple of 8 px) (beside
//!                 phog).
//! Each time is the median of `repetitions` runs after one warm-up run. Peers run with one
//! thread (cv::setNumThreads(1); PCL's 3DSC and ESF are single-threaded).

#include <functional>
#include <string>
#include <vector>

#include "mop/core/json.hpp"
#include "mop/core/options.hpp"
#include "mop/core/progress.hpp"
#include "mop/features/descriptor.hpp"

namespace mop::io {
struct TofColorCalibration;
}

namespace mop::features {

//! A fused view as in sec. 2.3.1: `tof_depth` (CV_32FC1 z [m] at the ToF camera's native
//! resolution) registered to `color` with mop::fusion::TofToColorRegistration (3× bilinear
//! upsampling, Eq. 1-2), the object mask taken from `color_mask` (CV_8UC1, 255 = object) where
//! each fused pixel lands in the colour image, then a size × size window centred on the object's
//! bounding box (clamped to the fused grid; the camera's principal point shifted with it).
//! DataError when the fused grid is smaller than `size` or no fused pixel is on the object.
ObjectView fusedBenchView(const cv::Mat& color, const cv::Mat& color_mask, const cv::Mat& tof_depth,
                          const io::TofColorCalibration& calibration, int size = 612,
                          std::uint64_t seed = 1);

//! One timed item: a name and the work it does on a view.
struct BenchItem {
  std::string name;
  std::function<void(const ObjectView&)> run;
};

struct FeatureBenchmarkOptions {
  int repetitions = 7;  //!< timed runs per measurement (median reported)
  void validate() const;
};

//! The descriptors under test: every descriptor of the built-in registry with default options
//! (bag-of-words ones time local descriptors + quantisation, against a vocabulary of
//! min(50, n) words built untimed from this view's own n local descriptors).
std::vector<BenchItem> descriptorBenchItems(const ObjectView& view);
//! The peers listed in the file comment, keyed opencv_sift, pcl_3dsc, pcl_esf, opencv_hog.
std::vector<BenchItem> peerBenchItems(const ObjectView& view);

struct ItemTiming {
  double ms = 0;      //!< median wall time [ms]
  double min_ms = 0;  //!< fastest run's wall time [ms] (least disturbed by other processes)
  double cpu_ms = 0;  //!< median process CPU time [ms] (all threads)
};

//! Times item.run(view) with `threads` OpenMP/OpenCV threads (after one warm-up run).
ItemTiming timeItem(const BenchItem& item, const ObjectView& view, int threads, int repetitions);

//! {"descriptors": {name: {"ms_1core", "ms_2core", "min_ms_1core", "min_ms_2core",
//!  "cpu_ms_1core", "cpu_ms_2core"}}, "total_ms_1core", "total_ms_2core", "total_cpu_ms_1core",
//!  "peers": {name: {"ms", "min_ms", "cpu_ms", "threads"}}, "view": {...}, "repetitions"}.
//! `ms*` are median wall times; on a shared, loaded machine compare `min_ms*` and `cpu_ms*`.
Json runFeatureBenchmark(const ObjectView& view, const FeatureBenchmarkOptions& options = {},
                         const ProgressOptions& progress = {});

//! The benchmark's view (issue 4): the turntable rig renders household-library object
//! `category`/`instance` at thesis resolution, mop::fusion registers its ToF depth to the left
//! colour image and fusedBenchView cuts 612 × 612 around the object.
ObjectView householdBenchView(const std::string& category, int instance, std::uint64_t seed);

//! `mop bench features`' table: ms on 1 and 2 cores per descriptor and in total, then the peers.
std::string featureBenchmarkTable(const Json& result);

//! `mop bench features` as one call: the household object's view (householdBenchView), then
//! runFeatureBenchmark on it, its "view.source" saying what was rendered.
struct HouseholdBenchRun {
  FeatureBenchmarkOptions benchmark;
  std::uint64_t seed = 1;
  std::string category = "coffee_pots";
  int instance = 0;
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.benchmark.repetitions,
      field("--repetitions", "timed runs per measurement (median reported)").atLeast(1));
    v(o.seed, field("--seed", "seed of the object draw, sensor noise and D2 pairs"));
    v(o.category, field("--category",
                        "household-library class of the rendered object (Table 1 names, e.g. "
                        "coffee_pots, cups)"));
    v(o.instance, field("--instance", "instance of that class").atLeast(0));
  }
};
Json runHouseholdBenchmark(const HouseholdBenchRun& run, const ProgressOptions& progress = {});

}  // namespace mop::features
