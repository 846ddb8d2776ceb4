#pragma once
// The fused object views of a mop dataset as `mop features` reads them (defined in
// cmd_features.cpp), for commands that compute further descriptors from the same views (the
// PCL peers of `mop experiment categorization`).

#include <memory>
#include <string>

#include "mop/features/extraction.hpp"

namespace mop::cli {

//! IoError naming `dir` when it is not a readable mop dataset with a colour sensor.
std::unique_ptr<features::ViewSource> datasetViewSource(const std::string& dir);

}  // namespace mop::cli
