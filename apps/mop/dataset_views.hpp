#pragma once
// The object views of a dataset as `mop features` reads them (defined in cmd_features.cpp), for
// commands that compute further descriptors from the same views (the PCL peers of
// `mop experiment categorization`): a mop dataset (dataset.json; a ToF + colour rig is fused
// first) or a Washington RGB-D Object Dataset folder (its turntable views, below).

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "mop/features/extraction.hpp"

namespace mop::cli {

//! How views are taken from a Washington RGB-D folder (io::WashingtonDataset::turntableViews).
struct DatasetViewOptions {
  int washington_views = 36;  //!< views per object, equally spaced over one recording
  int washington_video = 0;   //!< recording (1, 2, 4); 0 = each instance's lowest
};

//! Adds --washington-views and --washington-video to `cmd`.
void addDatasetViewOptions(CLI::App* cmd, DatasetViewOptions& options);
//! The same options as command-line arguments (to pass them on to `mop features`).
std::vector<std::string> datasetViewArgs(const DatasetViewOptions& options);

//! True when `dir` is a Washington RGB-D folder (and not a mop dataset).
bool isWashingtonDataset(const std::string& dir);

//! IoError naming `dir` when it is neither a readable mop dataset with a colour sensor nor a
//! Washington folder with masked frames.
std::unique_ptr<features::ViewSource> datasetViewSource(const std::string& dir,
                                                        const DatasetViewOptions& options = {});

//! The dataset field of the feature files written from `dir`: its absolute path, plus the view
//! selection for a Washington folder (so that a file is never resumed with other views).
std::string datasetId(const std::string& dir, const DatasetViewOptions& options = {});

//! A feature file kept from an earlier run is reused only for the same input: IoError naming
//! `file` when its dataset field is not `dataset_id`, or when `options_path` (a
//! --descriptor-options file; empty = none) sets an option the file's columns do not have or
//! have with another value (`hint` says what to do instead).
void requireFeaturesOf(const std::string& file, const std::string& dataset_id, const std::string& hint,
                       const std::string& options_path = "");

}  // namespace mop::cli
