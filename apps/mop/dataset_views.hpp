#pragma once
// The fused object views of a mop dataset as `mop features` reads them (defined in
// cmd_features.cpp), for commands that compute further descriptors from the same views (the
// PCL peers of `mop experiment categorization`).

#include <memory>
#include <string>
#include <vector>

#include "mop/core/json.hpp"
#include "mop/features/extraction.hpp"
#include "mop/features/registry.hpp"

namespace mop::cli {

//! IoError naming `dir` when it is not a readable mop dataset with a colour sensor.
std::unique_ptr<features::ViewSource> datasetViewSource(const std::string& dir);

//! The `--descriptor-options FILE` of `mop features`: {"<descriptor>": {options}, ...}, checked
//! against the registry (IoError naming the file for unknown or unselected descriptors and
//! invalid fields); an empty path gives {}.
Json readDescriptorOptions(const std::string& path, const features::DescriptorRegistry& registry,
                           const std::vector<std::string>& selected);

}  // namespace mop::cli
