#pragma once
// The table-top segmentation options shared by `mop scene` and `mop eval-seg`
// (scene::TableTopOptions as command-line flags).

#include <CLI/CLI.hpp>
#include <string>

#include "mop/scene/table_top.hpp"

namespace mop::cli {

//! Adds the segmentation flags to `cmd`, writing into `o`; `kernel` and `plain` are finished by
//! finalSceneOptions after parsing.
void addSceneOptions(CLI::App* cmd, scene::TableTopOptions& o, std::string& kernel, bool& plain);

//! After parsing: --plain turns off the cues whose flags were not given and restores the
//! dissertation's bandwidth (and no colour edge) unless --bandwidth (--color-edge) was given;
//! the kernel name is parsed.
scene::TableTopOptions finalSceneOptions(const CLI::App* cmd, scene::TableTopOptions o,
                                         const std::string& kernel, bool plain);

}  // namespace mop::cli
