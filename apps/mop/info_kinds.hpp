#pragma once
// The kinds of files and directories `mop info` describes. Each kind is a pair of functions:
// `matches` (cheap, by name or a header peek) and `describe` (reads and validates; returns the
// JSON printed by --json; throws mop::Error, e.g. IoError naming the file). To add a kind
// (a model file, an object memory, ...), define the two functions in your cmd_<name>.cpp,
// declare them below, and add one line to infoKinds() in cmd_info.cpp.

#include <functional>
#include <string>
#include <vector>

#include "mop/core/json.hpp"

namespace mop::cli {

struct InfoKind {
  std::string name;
  std::function<bool(const std::string& path)> matches;
  std::function<Json(const std::string& path)> describe;
};

//! All kinds in dispatch order: the first whose matches() is true describes the path.
std::vector<InfoKind> infoKinds();

// mop::io's describers that read images (info_full_kinds.cpp; the front hands them to mop-full).
Json describeKinectFrame(const std::string& path);  //!< io::describeKinectFrame
Json describeMopDataset(const std::string& path);   //!< io::describeMopDataset

// Defined in cmd_train.cpp (mop::classify model files).
bool isModelPath(const std::string& path);
Json describeModel(
    const std::string& path);  //!< {"kind": "model", classes, descriptors, modes, ...}

// Defined in cmd_active.cpp (mop::active object memories: SQLite database or JSON export).
bool isObjectMemoryPath(const std::string& path);
Json describeObjectMemory(
    const std::string& path);  //!< {"kind": "object_memory", objects, keyframes, ...}

}  // namespace mop::cli
