#pragma once
//! \file extraction.hpp
//! Computes descriptors for every view of a collection and writes a feature file
//! (feature_file.hpp): both cores (one worker thread per core, each view computed by one
//! thread), progress on stderr, resumable (views already in FILE.partial are skipped).

#include <functional>
#include <string>
#include <vector>

#include "mop/core/progress.hpp"
#include "mop/features/feature_file.hpp"
#include "mop/features/registry.hpp"

namespace mop::features {

//! Where the views come from (a dataset reader, a simulator, a test).
class ViewSource {
 public:
  virtual ~ViewSource() = default;
  virtual std::size_t size() const = 0;
  //! Category, instance and index of view i (values empty).
  virtual ViewFeatures id(std::size_t i) const = 0;
  //! The fused object view i; called concurrently from several threads.
  virtual ObjectView load(std::size_t i) const = 0;
};

struct ExtractionOptions {
  int threads = 0;     //!< worker threads; 0 = std::thread::hardware_concurrency()
  bool resume = true;  //!< keep complete views of an earlier interrupted run
  void validate() const;
};

//! The header columns of `descriptors` (names, modality, bow, dims, options).
FeatureFileHeader featureHeader(const std::string& dataset,
                                const std::vector<DescriptorInstance>& descriptors);

//! One view's values, in the order of `descriptors` (1 × dim global, n × dim local). With
//! `ms`, also each descriptor's wall time [ms], in the same order.
std::vector<cv::Mat> computeDescriptors(const ObjectView& view,
                                        const std::vector<DescriptorInstance>& descriptors,
                                        std::vector<double>* ms = nullptr);

struct ExtractionResult {
  std::size_t views = 0;     //!< views in the file
  std::size_t computed = 0;  //!< computed in this run
  std::size_t resumed = 0;   //!< kept from an interrupted run
};

//! Writes `out` (atomically: FILE.partial, renamed when complete). The first error from any
//! view stops the run (FILE.partial stays for resuming) and is rethrown naming the view.
ExtractionResult extractFeatures(const ViewSource& source,
                                 const std::vector<DescriptorInstance>& descriptors,
                                 const std::string& dataset, const std::string& out,
                                 const ExtractionOptions& options = {},
                                 const ProgressOptions& progress = {});

}  // namespace mop::features
