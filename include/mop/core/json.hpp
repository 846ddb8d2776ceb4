#pragma once
//! \file json.hpp
//! JSON helpers on nlohmann::json: checked file reading, atomic writing, typed field access
//! with errors that name the file and the field, and Eigen/camera conversions.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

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
namespace detail {
template <typename T>
struct IsVector : std::false_type {};
template <typename T, typename A>
struct IsVector<std::vector<T, A>> : std::true_type {};

//! A JSON number as T, range-checked: nlohmann's get<int>() / get<float>() of a number beyond
//! the type's range is undefined behaviour (fuzz/regressions/calibration/).
template <typename T>
T checkedNumber(const Json& v, const std::string& key, const std::string& where) {
  if (!v.is_number()) return v.get<T>();  // nlohmann's type_error names the type
  const double d = v.get<double>();
  if constexpr (std::is_integral_v<T>) {
    const bool exact = v.is_number_integer() || std::floor(d) == d;
    const bool in_range =
        v.is_number_unsigned()
            ? v.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<T>::max())
            : d >= static_cast<double>(std::numeric_limits<T>::lowest()) &&
                  d <= static_cast<double>(std::numeric_limits<T>::max());
    if (!exact || !in_range)
      throw IoError(where, "field '" + key + "': " + v.dump() + " is not an integer in range");
    return v.is_number_float() ? static_cast<T>(d) : v.get<T>();
  } else {
    if (std::isfinite(d) && std::abs(d) > static_cast<double>(std::numeric_limits<T>::max()))
      throw IoError(where, "field '" + key + "': " + v.dump() + " is out of range");
    return v.get<T>();
  }
}
}  // namespace detail

template <typename T>
T requireJson(const Json& obj, const std::string& key, const std::string& where) {
  if (!obj.is_object() || !obj.contains(key)) throw IoError(where, "missing field '" + key + "'");
  try {
    const Json& v = obj.at(key);
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      return detail::checkedNumber<T>(v, key, where);
    } else if constexpr (detail::IsVector<T>::value) {
      using E = typename T::value_type;
      if constexpr (std::is_arithmetic_v<E> && !std::is_same_v<E, bool>) {
        if (!v.is_array()) return v.get<T>();  // type_error below
        T out;
        out.reserve(v.size());
        for (const auto& e : v) out.push_back(detail::checkedNumber<E>(e, key, where));
        return out;
      } else {
        return v.get<T>();
      }
    } else {
      return v.get<T>();
    }
  } catch (const nlohmann::json::exception& e) {
    throw IoError(where, "field '" + key + "': " + e.what());
  }
}

//! Checks that `j` is a result file of `format` at `version`: an object with {"format": format,
//! "version": version}. A file without a format field (written by an older mop), with another
//! format or another version is an IoError naming `where`; for a missing field it says which
//! command writes the current format (`writer`).
void requireResultFormat(const Json& j, const std::string& format, int version,
                         const std::string& where, const std::string& writer);

//! A number field that may be null: nlohmann writes NaN (and ±inf) as null, so null reads as
//! NaN. IoError naming `where` when the field is missing or neither a number nor null.
double requireNumberOrNull(const Json& obj, const std::string& key, const std::string& where);
//! Checks a field a writer derives from others (an accuracy from counts): it must hold
//! `expected` within 1e-9 (null for NaN); IoError naming `where` and both values otherwise.
void requireDerivedNumber(const Json& obj, const std::string& key, double expected,
                          const std::string& where);

//! Rejects fields not in `allowed` (typos in hand-written files): IoError naming the field.
void rejectUnknownFields(const Json& obj, std::initializer_list<const char*> allowed,
                         const std::string& where);

//! A count matrix as nested rows ([[...], ...]).
Json toJson(const Eigen::MatrixXi& counts);
//! A `rows` × `cols` matrix of non-negative integer counts written by toJson (IoError naming
//! `where` and the row otherwise).
Eigen::MatrixXi countMatrixFromJson(const Json& j, Eigen::Index rows, Eigen::Index cols,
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
