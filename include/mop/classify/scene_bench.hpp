#pragma once
//! \file scene_bench.hpp
//! The speed of the table-top pipeline on real frames (`mop bench scene`): the segmentation with
//! its default options beside PCL's Euclidean clustering and LCCP on the same clouds in the same
//! process, and optionally the whole pipeline with a classifier model (segmentation, camera,
//! candidate views, descriptors, classification) per stage. Timed on the calling thread: thread
//! CPU time (the robust figure on a shared machine) with wall time beside it, the median of the
//! repetitions per cloud, averaged over the clouds. Google Benchmark's counterparts are in
//! bench/bench_scene.cpp.

#include <map>
#include <string>
#include <vector>

#include "mop/core/json.hpp"
#include "mop/core/options.hpp"

namespace mop::classify {

struct SceneBenchOptions {
  //! PCD clouds or Kinect frames (.xml, stem or a TIFF of the frame); each must be an organized
  //! 640 × 480 cloud. Empty: defaultBenchClouds(data).
  std::vector<std::string> clouds;
  std::string data = "../shared/data";  //!< the shared data folder (for the default clouds)
  int repetitions = 5;                  //!< timed runs per cloud and method, >= 1
  std::string model;                    //!< also time the whole pipeline with this model
  void validate() const;

  //! The flags of `mop bench scene` (`clouds` are its positional arguments).
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.data, field("--data", "the shared data folder holding mosd/learn and kinect-frames"));
    v(o.repetitions, field("--repetitions", "timed runs per cloud and method").atLeast(1));
    v(o.model, field("--model",
                     "also time the whole pipeline with this classifier model (mop train) on one "
                     "thread: segmentation, candidate views, descriptors, classification"));
  }
};

//! mOSD learn0, learn20, learn28, learn38 and the first Kinect frame under `data`.
std::vector<std::string> defaultBenchClouds(const std::string& data);

//! One method's time per cloud [ms].
struct CloudTiming {
  double cpu_ms = 0;                //!< thread CPU time, mean over clouds of the medians
  double wall_ms = 0;               //!< wall time, the same way
  std::vector<double> cpu_ms_each;  //!< per cloud, the median CPU time
  //! {"ms_per_cloud", "wall_ms_per_cloud", "ms_per_cloud_each"}.
  Json toJson() const;
};

//! The whole pipeline with a model, on one OpenMP thread.
struct PipelineTiming {
  double total_ms = 0;                     //!< wall time of the pipeline's own clock
  double cpu_ms = 0;                       //!< thread CPU time
  std::map<std::string, double> stage_ms;  //!< per stage (plane, roi, cluster, …)
  //! The "descriptors" stage split by descriptor (all candidates of a cloud) [ms].
  std::map<std::string, double> descriptor_ms;
  struct Cloud {
    double total_ms = 0;
    std::size_t candidates = 0;
    std::map<std::string, double> stage_ms;       //!< this cloud's stages (medians)
    std::map<std::string, double> descriptor_ms;  //!< this cloud's descriptors (medians)
  };
  std::vector<Cloud> per_cloud;
  std::string model;  //!< the model file
  std::string mode;   //!< its descriptor mode (2d, 3d, 2d+3d)
  //! {"total_ms", "cpu_ms", "stages", "descriptors", "threads": 1, "model", "mode",
  //! "per_cloud": [{"total_ms", "candidates", "stages", "descriptors"}]}.
  Json toJson() const;
};

struct SceneBenchResult {
  std::vector<std::string> files;
  int repetitions = 0;
  CloudTiming ours;                          //!< scene::segmentTableTop, default options
  std::map<std::string, CloudTiming> peers;  //!< "pcl_euclidean", "pcl_lccp"
  Json options;                              //!< the segmentation options used
  bool has_pipeline = false;
  PipelineTiming pipeline;  //!< when SceneBenchOptions::model was given
  //! {"clouds", "files", "repetitions", "ours", "peers", "options"[, "pipeline"]}
  //! (docs/scene.md, "mop bench scene").
  Json toJson() const;
  //! `mop bench scene`'s text: ms per cloud of mop and the peers, then the pipeline's stages.
  std::string summaryText() const;
};

//! Loads the model (a bad one is reported before any work) and the clouds (IoError / DataError
//! naming the file), then times every method on every cloud.
SceneBenchResult benchScene(const SceneBenchOptions& options);

}  // namespace mop::classify
