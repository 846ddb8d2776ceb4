#include "mop/core/json.hpp"

#include <cmath>
#include <set>

#include "mop/core/files.hpp"

namespace mop {

Json readJsonFile(const std::string& path) {
  const std::string text = readTextFile(path);
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number beyond double's range such as 1e400
    // (fuzz/regressions/calibration/).
    throw IoError(path, std::string("invalid JSON: ") + e.what());
  }
}

void writeJsonFile(const std::string& path, const Json& j) {
  writeTextAtomic(path, j.dump(2) + "\n");
}

void requireResultFormat(const Json& j, const std::string& format, int version,
                         const std::string& where, const std::string& writer) {
  if (!j.is_object()) throw IoError(where, "expected a JSON object");
  if (!j.contains("format"))
    throw IoError(where, "no 'format' field: written by an older mop; rerun `" + writer +
                             "` to write it as format " + format + ", version " +
                             std::to_string(version));
  const Json& f = j.at("format");
  if (!f.is_string() || f.get<std::string>() != format)
    throw IoError(where, "field 'format' is " + f.dump() + ", expected \"" + format + "\"");
  const int found = requireJson<int>(j, "version", where);
  if (found != version)
    throw IoError(where, "format " + format + " version " + std::to_string(found) +
                             " is not supported (this mop reads version " +
                             std::to_string(version) + ")");
}

double requireNumberOrNull(const Json& obj, const std::string& key, const std::string& where) {
  if (!obj.is_object() || !obj.contains(key)) throw IoError(where, "missing field '" + key + "'");
  const Json& v = obj.at(key);
  if (v.is_null()) return std::nan("");
  if (!v.is_number())
    throw IoError(where, "field '" + key + "': expected a number or null, got " + v.dump());
  return v.get<double>();
}

void requireDerivedNumber(const Json& obj, const std::string& key, double expected,
                          const std::string& where) {
  const double v = requireNumberOrNull(obj, key, where);
  const bool same = std::isnan(v) ? std::isnan(expected) : std::abs(v - expected) <= 1e-9;
  if (!same)
    throw IoError(where, "field '" + key + "': " + obj.at(key).dump() +
                             " disagrees with the value derived from the other fields (" +
                             Json(expected).dump() + ")");
}

void rejectUnknownFields(const Json& obj, std::initializer_list<const char*> allowed,
                         const std::string& where) {
  if (!obj.is_object()) throw IoError(where, "expected a JSON object");
  std::set<std::string> ok(allowed.begin(), allowed.end());
  for (auto it = obj.begin(); it != obj.end(); ++it)
    if (!ok.count(it.key())) throw IoError(where, "unknown field '" + it.key() + "'");
}

Json toJson(const Eigen::MatrixXi& counts) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < counts.rows(); ++i) {
    Json row = Json::array();
    for (Eigen::Index j = 0; j < counts.cols(); ++j) row.push_back(counts(i, j));
    rows.push_back(row);
  }
  return rows;
}

Eigen::MatrixXi countMatrixFromJson(const Json& j, Eigen::Index rows, Eigen::Index cols,
                                    const std::string& where) {
  if (!j.is_array() || static_cast<Eigen::Index>(j.size()) != rows)
    throw IoError(where, "expected " + std::to_string(rows) + " rows of counts");
  Eigen::MatrixXi m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const Json& row = j[static_cast<std::size_t>(i)];
    const std::string w = where + "[" + std::to_string(i) + "]";
    if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != cols)
      throw IoError(w, "expected " + std::to_string(cols) + " counts");
    for (Eigen::Index c = 0; c < cols; ++c) {
      const Json& e = row[static_cast<std::size_t>(c)];
      if (!e.is_number()) throw IoError(w, "expected counts (numbers), got " + e.dump());
      const int v = detail::checkedNumber<int>(e, "count", w);
      if (v < 0) throw IoError(w, "counts must be >= 0, got " + std::to_string(v));
      m(i, c) = v;
    }
  }
  return m;
}

Json toJson(const Eigen::Isometry3d& T) {
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) {
    Json row = Json::array();
    for (int c = 0; c < 4; ++c) row.push_back(T.matrix()(r, c));
    rows.push_back(row);
  }
  return rows;
}

Eigen::Isometry3d isometryFromJson(const Json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 4) throw IoError(where, "pose must be a 4x4 array");
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    if (!j[r].is_array() || j[r].size() != 4) throw IoError(where, "pose must be a 4x4 array");
    for (int c = 0; c < 4; ++c) {
      if (!j[r][c].is_number()) throw IoError(where, "pose entries must be numbers");
      M(r, c) = j[r][c].get<double>();
    }
  }
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if (!M.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      std::abs(R.determinant() - 1) > 1e-6 || M.row(3) != Eigen::RowVector4d(0, 0, 0, 1))
    throw IoError(where, "pose is not a rigid transform");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.matrix() = M;
  return T;
}

Json toJson(const Intrinsics& k) {
  return {{"fx", k.fx}, {"fy", k.fy},       {"cx", k.cx},
          {"cy", k.cy}, {"width", k.width}, {"height", k.height}};
}

Intrinsics intrinsicsFromJson(const Json& j, const std::string& where) {
  Intrinsics k;
  k.fx = requireJson<double>(j, "fx", where);
  k.fy = requireJson<double>(j, "fy", where);
  k.cx = requireJson<double>(j, "cx", where);
  k.cy = requireJson<double>(j, "cy", where);
  k.width = requireJson<int>(j, "width", where);
  k.height = requireJson<int>(j, "height", where);
  try {
    k.validate();
  } catch (const InvalidArgument& e) {
    throw IoError(where, e.what());
  }
  return k;
}

Json toJson(const Distortion& d) {
  return {{"k1", d.k1}, {"k2", d.k2}, {"p1", d.p1}, {"p2", d.p2}, {"k3", d.k3}};
}

Distortion distortionFromJson(const Json& j, const std::string& where) {
  Distortion d;
  d.k1 = requireJson<double>(j, "k1", where);
  d.k2 = requireJson<double>(j, "k2", where);
  d.p1 = requireJson<double>(j, "p1", where);
  d.p2 = requireJson<double>(j, "p2", where);
  d.k3 = requireJson<double>(j, "k3", where);
  return d;
}

Json toJson(const PinholeCamera& c) {
  return {{"intrinsics", toJson(c.intrinsics())},
          {"distortion", toJson(c.distortion())},
          {"T_camera_in_world", toJson(c.T_camera_in_world())}};
}

PinholeCamera cameraFromJson(const Json& j, const std::string& where) {
  const Intrinsics k = intrinsicsFromJson(requireJson<Json>(j, "intrinsics", where), where);
  Distortion d;
  if (j.contains("distortion")) d = distortionFromJson(j.at("distortion"), where);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (j.contains("T_camera_in_world")) T = isometryFromJson(j.at("T_camera_in_world"), where);
  return PinholeCamera(k, d, T);
}

}  // namespace mop
