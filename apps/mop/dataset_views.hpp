#pragma once
// The dataset options of the commands that read dataset views (classify::datasetViews:
// `mop features`, `mop train DATASET`, `mop experiment categorization --dataset`), defined in
// cmd_features.cpp.

#include <memory>
#include <string>
#include <vector>

#include "mop/classify/dataset_views.hpp"
#include "mop/features/feature_file.hpp"

namespace mop::cli {

using classify::datasetId;
using classify::DatasetViewOptions;
using classify::datasetViews;
using classify::isWashingtonDataset;

using features::requireFeaturesOf;

}  // namespace mop::cli
