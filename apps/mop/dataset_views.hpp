#pragma once
// The dataset options of the commands that read dataset views (classify::datasetViews:
// `mop features`, `mop train DATASET`, `mop experiment categorization --dataset`), defined in
// cmd_features.cpp.

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "mop/classify/dataset_views.hpp"

namespace mop::cli {

using classify::datasetId;
using classify::DatasetViewOptions;
using classify::datasetViews;
using classify::isWashingtonDataset;

//! Adds --washington-views and --washington-video to `cmd`.
void addDatasetViewOptions(CLI::App* cmd, DatasetViewOptions& options);
//! The same options as command-line arguments (to pass them on to `mop features`).
std::vector<std::string> datasetViewArgs(const DatasetViewOptions& options);

//! A feature file kept from an earlier run is reused only for the same input: IoError naming
//! `file` when its dataset field is not `dataset_id`, or when `options_path` (a
//! --descriptor-options file; empty = none) sets an option the file's columns do not have or
//! have with another value (`hint` says what to do instead).
void requireFeaturesOf(const std::string& file, const std::string& dataset_id,
                       const std::string& hint, const std::string& options_path = "");

}  // namespace mop::cli
