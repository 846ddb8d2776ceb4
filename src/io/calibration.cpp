#include "mop/io/calibration.hpp"

namespace mop::io {

namespace {
constexpr const char* kFormat = "mop-tof-color-calibration";
}

Json toJson(const TofColorCalibration& c) {
  return {{"format", kFormat},
          {"version", kCalibrationFormatVersion},
          {"color", mop::toJson(c.color)},
          {"tof", mop::toJson(c.tof)},
          {"T_tof_in_color", mop::toJson(c.T_tof_in_color)}};
}

TofColorCalibration tofColorCalibrationFromJson(const Json& j, const std::string& where) {
  if (!j.is_object()) throw IoError(where, "expected a JSON object");
  const auto format = requireJson<std::string>(j, "format", where);
  if (format != kFormat)
    throw IoError(where, "field 'format' is '" + format + "', expected '" + kFormat + "'");
  const int version = requireJson<int>(j, "version", where);
  if (version != kCalibrationFormatVersion)
    throw IoError(where, "unsupported calibration version " + std::to_string(version) +
                             " (this mop reads version " +
                             std::to_string(kCalibrationFormatVersion) + ")");
  rejectUnknownFields(j, {"format", "version", "color", "tof", "T_tof_in_color", "comment"}, where);
  TofColorCalibration c;
  c.color = cameraFromJson(requireJson<Json>(j, "color", where), where + " (color)");
  c.tof = cameraFromJson(requireJson<Json>(j, "tof", where), where + " (tof)");
  c.T_tof_in_color =
      isometryFromJson(requireJson<Json>(j, "T_tof_in_color", where), where + " (T_tof_in_color)");
  return c;
}

TofColorCalibration readTofColorCalibration(const std::string& path) {
  return tofColorCalibrationFromJson(readJsonFile(path), path);
}

void writeTofColorCalibration(const std::string& path, const TofColorCalibration& c) {
  writeJsonFile(path, toJson(c));
}

}  // namespace mop::io
