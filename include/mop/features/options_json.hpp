#pragma once
//! \file options_json.hpp
//! Reading descriptor options from JSON: missing fields keep their default (the dissertation's
//! value), unknown fields and wrong types are errors naming the field. Used by the registry and
//! by the feature file, which records every descriptor's options so a later load can detect a
//! mismatch.

#include <string>

#include "mop/core/json.hpp"

namespace mop::features {

//! Sets `value` from `obj[key]` when present; InvalidArgument "<where>.<key>: ..." on a type
//! mismatch.
template <typename T>
void readOption(const Json& obj, const char* key, T& value, const std::string& where) {
  if (!obj.contains(key)) return;
  try {
    value = obj.at(key).get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw InvalidArgument(where + "." + key + " = " + obj.at(key).dump() + ": wrong type (" +
                          e.what() + ")");
  }
}

//! InvalidArgument naming the first field of `obj` not in `allowed` (or obj not an object).
void rejectUnknownOptions(const Json& obj, std::initializer_list<const char*> allowed,
                          const std::string& where);

}  // namespace mop::features
