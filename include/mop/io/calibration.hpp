#pragma once
//! \file calibration.hpp
//! Calibration of a colour camera + time-of-flight camera pair for the sensor fusion of
//! sec. 2.3.1: both cameras' intrinsics and distortion, and the extrinsic T_tof_in_color
//! (R and T of Eq. 1). Stored as JSON (docs/formats.md, "ToF/colour calibration").

#include <Eigen/Geometry>
#include <string>

#include "mop/core/camera.hpp"
#include "mop/core/json.hpp"

namespace mop::io {

//! Format version written into calibration files; files with another version are rejected.
inline constexpr int kCalibrationFormatVersion = 1;

struct TofColorCalibration {
  PinholeCamera color;  //!< colour camera: intrinsics M of Eq. (2) and lens distortion
  PinholeCamera tof;    //!< time-of-flight camera at its native resolution (204×204 PMD)
  //! Maps ToF-camera coordinates into colour-camera coordinates: x_col = R x_tof + T, Eq. (1).
  Eigen::Isometry3d T_tof_in_color = Eigen::Isometry3d::Identity();
};

//! JSON object {"format": "mop-tof-color-calibration", "version": 1, "color": camera,
//! "tof": camera, "T_tof_in_color": 4×4}; cameras as in mop::toJson(PinholeCamera).
Json toJson(const TofColorCalibration& c);
//! Parses and validates; IoError(where, ...) names the missing or wrong field.
TofColorCalibration tofColorCalibrationFromJson(const Json& j, const std::string& where);
//! Reads a calibration file; every error names the file.
TofColorCalibration readTofColorCalibration(const std::string& path);
//! Writes a calibration file atomically.
void writeTofColorCalibration(const std::string& path, const TofColorCalibration& c);

}  // namespace mop::io
