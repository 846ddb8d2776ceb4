#pragma once
//! \file check.hpp
//! Helpers for options validation: `requireField(ok, "Options.field", value, "must be > 0")`.

#include <sstream>
#include <string>

#include "mop/core/error.hpp"

namespace mop {

//! Throws InvalidArgument "<field> = <value>: <rule>" when `ok` is false.
template <typename T>
void requireField(bool ok, const std::string& field, const T& value, const std::string& rule) {
  if (!ok) {
    std::ostringstream s;
    s << field << " = " << value << ": " << rule;
    throw InvalidArgument(s.str());
  }
}

}  // namespace mop
