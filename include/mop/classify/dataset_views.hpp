#pragma once
//! \file dataset_views.hpp
//! The object views of a dataset as feature extraction reads them (`mop features`, the PCL
//! peers of `mop experiment categorization`): a mop dataset (dataset.json; the colour sensor's
//! image and mask with a registered depth sensor's points, or a ToF + colour rig fused first,
//! sec. 2.3.1) or a Washington RGB-D Object Dataset folder (its turntable views). In
//! mop::classify because the views come from mop::io readers and mop::fusion, which
//! mop::features does not link.

#include <memory>
#include <string>
#include <vector>

#include "mop/classify/feature_table.hpp"
#include "mop/core/options.hpp"
#include "mop/features/extraction.hpp"

namespace mop::classify {

//! How views are taken from a Washington RGB-D folder (io::WashingtonDataset::turntableViews).
struct DatasetViewOptions {
  int washington_views = 36;  //!< views per object, equally spaced over one recording
  int washington_video = 0;   //!< recording (1, 2, 4); 0 = each instance's lowest

  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.washington_views, field("--washington-views",
                                "Washington RGB-D folder: views per object, equally spaced "
                                "masked frames of one recording (36 as the dissertation's "
                                "turntable)")
                              .range(1, 100000));
    v(o.washington_video, field("--washington-video",
                                "Washington RGB-D folder: the recording to take the views from "
                                "(1, 2, 4; 0 = each object's lowest)")
                              .range(0, 1000));
  }
};

//! True when `dir` is a Washington RGB-D folder (and not a mop dataset).
bool isWashingtonDataset(const std::string& dir);

//! The views of `dir`, in the dataset's order (mop dataset: its view keys; Washington: per
//! object, equally spaced masked frames). A view's seed is the stable hash of its key. IoError
//! naming `dir` when it is neither a readable mop dataset with a colour sensor nor a Washington
//! folder with masked frames.
std::unique_ptr<features::ViewSource> datasetViews(const std::string& dir,
                                                   const DatasetViewOptions& options = {});

//! The dataset field of the feature files written from `dir`: its absolute path, plus the view
//! selection for a Washington folder (so that a file is never resumed with other views).
std::string datasetId(const std::string& dir, const DatasetViewOptions& options = {});

//! `mop features DATASET --out OUT`: the descriptors named (empty = every built-in one, Table 2
//! order) with the options of the JSON file `descriptor_options` ("" = defaults;
//! features::createDescriptors), computed for every view of the dataset into the feature file
//! `out` (features::extractFeatures, the dataset recorded as datasetId).
features::ExtractionResult extractDatasetFeatures(const std::string& dataset,
                                                  const DatasetViewOptions& views,
                                                  const std::vector<std::string>& descriptors,
                                                  const std::string& descriptor_options,
                                                  const std::string& out,
                                                  const features::ExtractionOptions& options = {},
                                                  const ProgressOptions& progress = {});

//! The dataset's features in the feature file `file`: reused when the file holds them already
//! (features::requireFeaturesOf with `descriptor_options`; IoError naming it and saying `hint`
//! otherwise), else extracted into it by extractDatasetFeatures (every built-in descriptor).
void reuseOrExtractFeatures(const std::string& dataset, const DatasetViewOptions& views,
                            const std::string& descriptor_options, const std::string& file,
                            const std::string& hint, const ProgressOptions& progress = {});

//! The features `mop train INPUT` trains on: INPUT itself when it is a feature file; for a dataset
//! directory, its features extracted into `cache` (every built-in descriptor, defaults), or
//! `cache` reused when it holds that dataset's features already (IoError naming it otherwise).
FeatureTable featuresOfInput(const std::string& input, const std::string& cache,
                             const ProgressOptions& progress = {});

}  // namespace mop::classify
