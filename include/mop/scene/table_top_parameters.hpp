#pragma once
//! \file table_top_parameters.hpp
//! The options of `mop scene` by name, for callers that pass options as key/value pairs: the
//! Python module (`mop.scene.segment(..., bandwidth=0.06)`) and the ROS node (`~bandwidth`).
//! A name is the CLI's long option without "--" and with '-' turned into '_' (`--roi-min-height`
//! is `roi_min_height`); defaults are TableTopOptions' (the same as the CLI's). `plain` and
//! `cues` are the CLI's `--plain` and `--cues` and act as they do there.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "mop/scene/table_top.hpp"

namespace mop::scene {

//! A parameter's value: bool (flags), integer, real or text (`kernel`).
using TableTopValue = std::variant<bool, std::int64_t, double, std::string>;

struct TableTopParameter {
  enum class Type { kBool, kInt, kDouble, kString };
  std::string name;  //!< e.g. "roi_min_height"
  Type type = Type::kDouble;
  std::string help;  //!< one line, with the unit
  //! The value this option has in `o`.
  std::function<TableTopValue(const TableTopOptions& o)> get;
};

//! Every option of `mop scene` (the order of `mop scene --help`), `plain` and `cues` included.
const std::vector<TableTopParameter>& tableTopParameters();

//! Options from given name → value pairs, as `mop scene` builds them from its flags: the
//! defaults, each given value, then `plain` (turns off the cues that were not given and restores
//! the dissertation's bandwidth and colour edge unless they were given) and `cues`.
//! An integer is accepted for a real; a real with an integral value for an integer.
//! Throws InvalidArgument naming an unknown name (and the known ones), a value of the wrong type,
//! or a bad value (TableTopOptions::validate()).
TableTopOptions tableTopOptionsFrom(const std::map<std::string, TableTopValue>& given);

//! "bool", "int", "double", "string".
std::string toString(TableTopParameter::Type t);

}  // namespace mop::scene
