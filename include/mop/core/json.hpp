#pragma once
//! \file json.hpp
//! JSON helpers on nlohmann::json: checked file reading, atomic writing, typed field access
//! with errors that name the file and the field, and Eigen/camera conversions.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>

#include "mop/core/camera.hpp"
#include "mop/core/error.hpp"

namespace mop {

using Json = nlohmann::json;

//! Parses a JSON file; IoError names the file and the parse error.
Json readJsonFile(const std::string& path);
//! Writes pretty-printed JSON atomically.
void writeJsonFile(const std::string& path, const Json& j);

//! Typed access to `obj[key]`; throws IoError(where, "missing field 'key'") or
//! IoError(where, "field 'key': expected ...").
template <typename T>
T requireJson(const Json& obj, const std::string& key, const std::string& where) {
  if (!obj.is_object() || !obj.contains(key)) throw IoError(where, "missing field '" + key + "'");
  try {
    return obj.at(key).get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw IoError(where, "field '" + key + "': " + e.what());
  }
}

//! Rejects fields not in `allowed` (typos in hand-written files): IoError naming the field.
void rejectUnknownFields(const Json& obj, std::initializer_list<const char*> allowed,
                         const std::string& where);

Json toJson(const Eigen::Isometry3d& T);  //!< 4×4 row-major nested array
Eigen::Isometry3d isometryFromJson(const Json& j, const std::string& where);
Json toJson(const Intrinsics& k);
Intrinsics intrinsicsFromJson(const Json& j, const std::string& where);
Json toJson(const Distortion& d);
Distortion distortionFromJson(const Json& j, const std::string& where);
Json toJson(const PinholeCamera& c);
PinholeCamera cameraFromJson(const Json& j, const std::string& where);

}  // namespace mop
