#include "mop/io/dataset.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/image.hpp"

namespace fs = std::filesystem;

namespace mop::io {

namespace {

constexpr const char* kViewFormat = "mop-view";
constexpr const char* kViewFile = "view.json";

bool validName(const std::string& s) {
  if (s.empty() || s.size() > 128 || s[0] == '.') return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return false;
  return true;
}

void requireName(const std::string& field, const std::string& value) {
  requireField(validName(value), field, "'" + value + "'",
               "must be 1-128 characters of [A-Za-z0-9_.-], not starting with '.'");
}

std::string viewDirName(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "view_%04d", index);
  return buf;
}

//! Parses "view_NNNN" → index, or -1.
int parseViewDirName(const std::string& s) {
  if (s.size() != 9 || s.compare(0, 5, "view_") != 0) return -1;
  int v = 0;
  for (std::size_t i = 5; i < 9; ++i) {
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) return -1;
    v = v * 10 + (s[i] - '0');
  }
  return v;
}

std::string imageFile(const std::string& sensor, const char* what) {
  return sensor + "_" + what + ".png";
}

Json sensorToJson(const SensorSpec& s) {
  Json j = {{"kind", toString(s.kind)}, {"camera", mop::toJson(s.camera)}};
  if (s.kind == SensorKind::kDepth) j["depth_scale"] = s.depth_scale;
  return j;
}

SensorSpec sensorFromJson(const Json& j, const std::string& where) {
  rejectUnknownFields(j, {"kind", "camera", "depth_scale"}, where);
  SensorSpec s;
  const auto kind = requireJson<std::string>(j, "kind", where);
  if (kind == "color")
    s.kind = SensorKind::kColor;
  else if (kind == "depth")
    s.kind = SensorKind::kDepth;
  else
    throw IoError(where, "field 'kind' is '" + kind + "', expected 'color' or 'depth'");
  s.camera = cameraFromJson(requireJson<Json>(j, "camera", where), where);
  if (s.kind == SensorKind::kDepth) {
    s.depth_scale = requireJson<double>(j, "depth_scale", where);
    if (!(s.depth_scale > 0) || !std::isfinite(s.depth_scale))
      throw IoError(where, "field 'depth_scale' must be a positive number of metres per count");
  } else if (j.contains("depth_scale")) {
    throw IoError(where, "field 'depth_scale' is only allowed for depth sensors");
  }
  return s;
}

bool processAlive(long pid) {
  if (pid <= 0) return false;
  if (::kill(static_cast<pid_t>(pid), 0) == 0) return true;
  return errno != ESRCH;
}

//! Temporary view directory names: ".tmp.view_NNNN.<pid>.<counter>".
long tempDirPid(const std::string& name) {
  if (name.rfind(".tmp.", 0) != 0) return -1;
  const auto a = name.find('.', 5 + 9);
  if (a == std::string::npos) return -1;
  const auto b = name.find('.', a + 1);
  try {
    return std::stol(name.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1));
  } catch (...) {
    return -1;
  }
}

std::string newTempName(int index) {
  static std::atomic<unsigned> counter{0};
  std::ostringstream s;
  s << ".tmp." << viewDirName(index) << "." << ::getpid() << "." << counter++;
  return s.str();
}

void checkImage(const cv::Mat& m, int type, const PinholeCamera& cam, const std::string& what) {
  if (m.empty()) throw DataError(what + ": image is empty");
  if (m.type() != type)
    throw DataError(what + ": expected " + describeType(type) + ", got " + describeType(m.type()));
  if (m.cols != cam.width() || m.rows != cam.height()) {
    std::ostringstream s;
    s << what << ": image is " << m.cols << "x" << m.rows << " but the sensor is " << cam.width()
      << "x" << cam.height();
    throw DataError(s.str());
  }
}

}  // namespace

const char* toString(SensorKind k) { return k == SensorKind::kColor ? "color" : "depth"; }

// ---------------------------------------------------------------------------------------------
// DatasetInfo

void DatasetInfo::validate() const {
  requireField(!sensors.empty(), "DatasetInfo.sensors", sensors.size(),
               "needs at least one sensor");
  for (const auto& [name, s] : sensors) {
    requireName("DatasetInfo.sensors name", name);
    s.camera.intrinsics().validate();
    if (s.kind == SensorKind::kDepth)
      requireField(s.depth_scale > 0 && std::isfinite(s.depth_scale),
                   "DatasetInfo.sensors[" + name + "].depth_scale", s.depth_scale,
                   "must be a positive number of metres per count");
  }
  requireField(fusion_color.empty() == fusion_depth.empty(), "DatasetInfo.fusion_color",
               "'" + fusion_color + "'", "fusion_color and fusion_depth are set together");
  if (!fusion_color.empty()) {
    auto c = sensors.find(fusion_color);
    requireField(c != sensors.end() && c->second.kind == SensorKind::kColor,
                 "DatasetInfo.fusion_color", "'" + fusion_color + "'", "must name a colour sensor");
    auto d = sensors.find(fusion_depth);
    requireField(d != sensors.end() && d->second.kind == SensorKind::kDepth,
                 "DatasetInfo.fusion_depth", "'" + fusion_depth + "'", "must name a depth sensor");
  }
  std::set<std::string> cats;
  for (const auto& c : categories) {
    requireName("DatasetInfo.categories name", c.name);
    requireField(cats.insert(c.name).second, "DatasetInfo.categories name", c.name,
                 "appears twice");
    std::set<std::string> inst;
    for (const auto& i : c.instances) {
      requireName("DatasetInfo.categories[" + c.name + "].instances name", i.name);
      requireField(inst.insert(i.name).second,
                   "DatasetInfo.categories[" + c.name + "].instances name", i.name,
                   "appears twice");
    }
  }
}

TofColorCalibration DatasetInfo::fusionCalibration() const {
  if (fusion_color.empty()) throw DataError("dataset '" + name + "' has no fusion sensor pair");
  TofColorCalibration c;
  c.color = sensors.at(fusion_color).camera;
  c.tof = sensors.at(fusion_depth).camera;
  // Eq. (1): x_col = R x_tof + T with [R|T] = T_color_in_world⁻¹ · T_tof_in_world.
  c.T_tof_in_color = c.color.T_camera_in_world().inverse() * c.tof.T_camera_in_world();
  return c;
}

const CategorySpec* DatasetInfo::findCategory(const std::string& n) const {
  for (const auto& c : categories)
    if (c.name == n) return &c;
  return nullptr;
}

std::size_t DatasetInfo::instanceCount() const {
  std::size_t n = 0;
  for (const auto& c : categories) n += c.instances.size();
  return n;
}

Json toJson(const DatasetInfo& info) {
  Json sensors = Json::object();
  for (const auto& [name, s] : info.sensors) sensors[name] = sensorToJson(s);
  Json cats = Json::array();
  for (const auto& c : info.categories) {
    Json inst = Json::array();
    for (const auto& i : c.instances) inst.push_back({{"name", i.name}, {"extra", i.extra}});
    cats.push_back({{"name", c.name}, {"instances", inst}});
  }
  Json j = {{"format", kDatasetFormat}, {"version", kDatasetFormatVersion},
            {"name", info.name},        {"rig", info.rig},
            {"sensors", sensors},       {"categories", cats},
            {"extra", info.extra}};
  if (!info.fusion_color.empty())
    j["fusion"] = {{"color", info.fusion_color},
                   {"depth", info.fusion_depth},
                   {"T_tof_in_color", mop::toJson(info.fusionCalibration().T_tof_in_color)}};
  return j;
}

DatasetInfo datasetInfoFromJson(const Json& j, const std::string& where) {
  if (!j.is_object()) throw IoError(where, "expected a JSON object");
  const auto format = requireJson<std::string>(j, "format", where);
  if (format != kDatasetFormat)
    throw IoError(where, "field 'format' is '" + format + "', expected '" + kDatasetFormat + "'");
  const int version = requireJson<int>(j, "version", where);
  if (version != kDatasetFormatVersion)
    throw IoError(where, "unsupported dataset version " + std::to_string(version) +
                             " (this mop reads version " + std::to_string(kDatasetFormatVersion) +
                             ")");
  rejectUnknownFields(
      j, {"format", "version", "name", "rig", "sensors", "fusion", "categories", "extra"}, where);
  DatasetInfo info;
  info.name = requireJson<std::string>(j, "name", where);
  info.rig = requireJson<std::string>(j, "rig", where);
  const Json sensors = requireJson<Json>(j, "sensors", where);
  if (!sensors.is_object() || sensors.empty())
    throw IoError(where, "field 'sensors' must be a non-empty object");
  for (auto it = sensors.begin(); it != sensors.end(); ++it)
    info.sensors[it.key()] = sensorFromJson(it.value(), where + " (sensor '" + it.key() + "')");
  const Json cats = requireJson<Json>(j, "categories", where);
  if (!cats.is_array()) throw IoError(where, "field 'categories' must be an array");
  for (const auto& c : cats) {
    const std::string cw = where + " (category)";
    rejectUnknownFields(c, {"name", "instances"}, cw);
    CategorySpec cs;
    cs.name = requireJson<std::string>(c, "name", cw);
    const Json inst = requireJson<Json>(c, "instances", cw);
    if (!inst.is_array()) throw IoError(cw, "field 'instances' must be an array");
    for (const auto& i : inst) {
      const std::string iw = where + " (category '" + cs.name + "', instance)";
      rejectUnknownFields(i, {"name", "extra"}, iw);
      InstanceSpec is;
      is.name = requireJson<std::string>(i, "name", iw);
      if (i.contains("extra")) is.extra = i.at("extra");
      cs.instances.push_back(std::move(is));
    }
    info.categories.push_back(std::move(cs));
  }
  if (j.contains("extra")) info.extra = j.at("extra");
  if (j.contains("fusion")) {
    const Json& f = j.at("fusion");
    const std::string fw = where + " (fusion)";
    rejectUnknownFields(f, {"color", "depth", "T_tof_in_color"}, fw);
    info.fusion_color = requireJson<std::string>(f, "color", fw);
    info.fusion_depth = requireJson<std::string>(f, "depth", fw);
    try {
      info.validate();
    } catch (const InvalidArgument& e) {
      throw IoError(where, e.what());
    }
    if (f.contains("T_tof_in_color")) {
      const Eigen::Isometry3d stored = isometryFromJson(f.at("T_tof_in_color"), fw);
      const Eigen::Isometry3d derived = info.fusionCalibration().T_tof_in_color;
      if ((stored.matrix() - derived.matrix()).cwiseAbs().maxCoeff() > 1e-6)
        throw IoError(fw, "T_tof_in_color disagrees with the sensors' T_camera_in_world poses");
    }
  }
  try {
    info.validate();
  } catch (const InvalidArgument& e) {
    throw IoError(where, e.what());
  }
  return info;
}

// ---------------------------------------------------------------------------------------------
// ViewKey / ViewRecord

bool ViewKey::operator<(const ViewKey& o) const {
  if (category != o.category) return category < o.category;
  if (instance != o.instance) return instance < o.instance;
  return index < o.index;
}
bool ViewKey::operator==(const ViewKey& o) const {
  return category == o.category && instance == o.instance && index == o.index;
}
std::string ViewKey::str() const { return category + "/" + instance + "/" + viewDirName(index); }

PinholeCamera ViewRecord::camera(const DatasetInfo& info, const std::string& sensor) const {
  auto s = info.sensors.find(sensor);
  if (s == info.sensors.end()) throw DataError("no sensor '" + sensor + "' in the dataset");
  PinholeCamera cam = s->second.camera;
  auto p = T_camera_in_world.find(sensor);
  if (p != T_camera_in_world.end()) cam.setPose(p->second);
  return cam;
}

// ---------------------------------------------------------------------------------------------
// DatasetReader

DatasetReader::DatasetReader(const std::string& path) {
  fs::path p(path);
  if (p.filename() == kDatasetIndexName) p = p.parent_path();
  dir_ = p.empty() ? std::string(".") : p.string();
  requireDirectory(dir_);
  const std::string index = datasetIndexPath(dir_);
  std::error_code ec;
  if (!fs::exists(index, ec))
    throw IoError(dir_, std::string("not a mop dataset (no ") + kDatasetIndexName + ")");
  info_ = datasetInfoFromJson(readJsonFile(index), index);
}

std::vector<ViewKey> DatasetReader::views() const {
  std::vector<ViewKey> keys;
  for (const auto& c : info_.categories)
    for (const auto& i : c.instances) {
      const fs::path idir = fs::path(dir_) / c.name / i.name;
      std::error_code ec;
      if (!fs::is_directory(idir, ec)) continue;  // declared, no view written yet
      for (const auto& e : fs::directory_iterator(idir, ec)) {
        const int index = parseViewDirName(e.path().filename().string());
        if (index < 0 || !e.is_directory()) continue;
        if (!fs::is_regular_file(e.path() / kViewFile, ec)) continue;
        keys.push_back({c.name, i.name, index});
      }
      if (ec) throw IoError(idir.string(), "cannot list directory: " + ec.message());
    }
  std::sort(keys.begin(), keys.end());
  return keys;
}

ViewRecord DatasetReader::readView(const ViewKey& key) const {
  const fs::path vdir = fs::path(dir_) / key.category / key.instance / viewDirName(key.index);
  const std::string vpath = (vdir / kViewFile).string();
  const Json j = readJsonFile(vpath);
  if (!j.is_object()) throw IoError(vpath, "expected a JSON object");
  const auto format = requireJson<std::string>(j, "format", vpath);
  if (format != kViewFormat)
    throw IoError(vpath, "field 'format' is '" + format + "', expected '" + kViewFormat + "'");
  const int version = requireJson<int>(j, "version", vpath);
  if (version != kDatasetFormatVersion)
    throw IoError(vpath, "unsupported view version " + std::to_string(version));
  rejectUnknownFields(
      j,
      {"format", "version", "category", "instance", "index", "images", "T_object_in_world",
       "turntable_angle_deg", "T_camera_in_world", "joint_positions", "extra"},
      vpath);
  ViewRecord v;
  v.key.category = requireJson<std::string>(j, "category", vpath);
  v.key.instance = requireJson<std::string>(j, "instance", vpath);
  v.key.index = requireJson<int>(j, "index", vpath);
  if (!(v.key == key))
    throw IoError(vpath, "describes view " + v.key.str() + " but lies in " + key.str());

  const Json images = requireJson<Json>(j, "images", vpath);
  if (!images.is_object()) throw IoError(vpath, "field 'images' must be an object");
  for (auto it = images.begin(); it != images.end(); ++it) {
    const std::string& sensor = it.key();
    auto s = info_.sensors.find(sensor);
    if (s == info_.sensors.end()) throw IoError(vpath, "images of unknown sensor '" + sensor + "'");
    const PinholeCamera& cam = s->second.camera;
    const std::string iw = vpath + " (images of '" + sensor + "')";
    rejectUnknownFields(it.value(), {"color", "depth", "mask"}, iw);
    auto file = [&](const char* what) {
      const auto name = requireJson<std::string>(it.value(), what, iw);
      if (!validName(name)) throw IoError(iw, std::string("bad file name for ") + what);
      return (vdir / name).string();
    };
    auto checkSize = [&](const cv::Mat& m, const std::string& f) {
      if (m.cols != cam.width() || m.rows != cam.height()) {
        std::ostringstream msg;
        msg << "image is " << m.cols << "x" << m.rows << " but sensor '" << sensor << "' is "
            << cam.width() << "x" << cam.height();
        throw IoError(f, msg.str());
      }
    };
    if (it.value().contains("color")) {
      if (s->second.kind != SensorKind::kColor) throw IoError(iw, "colour image for depth sensor");
      const std::string f = file("color");
      cv::Mat m = readColorImage(f);
      checkSize(m, f);
      v.color[sensor] = m;
    }
    if (it.value().contains("depth")) {
      if (s->second.kind != SensorKind::kDepth) throw IoError(iw, "depth image for colour sensor");
      const std::string f = file("depth");
      cv::Mat m = readDepth16(f);
      checkSize(m, f);
      v.depth[sensor] = depthCountsToMetres(m, s->second.depth_scale);
    }
    if (it.value().contains("mask")) {
      const std::string f = file("mask");
      cv::Mat m = readMask(f);
      checkSize(m, f);
      v.mask[sensor] = m;
    }
  }
  if (j.contains("T_object_in_world"))
    v.T_object_in_world =
        isometryFromJson(j.at("T_object_in_world"), vpath + " (T_object_in_world)");
  if (j.contains("turntable_angle_deg")) {
    const double a = requireJson<double>(j, "turntable_angle_deg", vpath);
    if (!std::isfinite(a)) throw IoError(vpath, "field 'turntable_angle_deg' is not finite");
    v.turntable_angle_deg = a;
  }
  if (j.contains("T_camera_in_world")) {
    const Json& poses = j.at("T_camera_in_world");
    if (!poses.is_object()) throw IoError(vpath, "field 'T_camera_in_world' must be an object");
    for (auto it = poses.begin(); it != poses.end(); ++it) {
      if (!info_.sensors.count(it.key()))
        throw IoError(vpath, "T_camera_in_world of unknown sensor '" + it.key() + "'");
      v.T_camera_in_world[it.key()] =
          isometryFromJson(it.value(), vpath + " (T_camera_in_world." + it.key() + ")");
    }
  }
  if (j.contains("joint_positions")) {
    v.joint_positions = requireJson<std::vector<double>>(j, "joint_positions", vpath);
    for (double q : v.joint_positions)
      if (!std::isfinite(q))
        throw IoError(vpath, "field 'joint_positions' holds a non-finite value");
  }
  if (j.contains("extra")) v.extra = j.at("extra");
  return v;
}

// ---------------------------------------------------------------------------------------------
// DatasetWriter

void DatasetWriterOptions::validate() const {
  requireField(png_compression >= 0 && png_compression <= 9, "DatasetWriterOptions.png_compression",
               png_compression, "must be in 0..9");
}

DatasetWriter::DatasetWriter(const std::string& dir, const DatasetInfo& info,
                             DatasetWriterOptions options)
    : dir_(dir), info_(info), options_(options) {
  options_.validate();
  info_.validate();
  const std::string index = datasetIndexPath(dir_);
  std::error_code ec;
  if (fs::exists(index, ec)) {
    const DatasetInfo existing = datasetInfoFromJson(readJsonFile(index), index);
    Json a = Json::object(), b = Json::object();
    for (const auto& [n, s] : existing.sensors) a[n] = sensorToJson(s);
    for (const auto& [n, s] : info_.sensors) b[n] = sensorToJson(s);
    if (a != b || existing.fusion_color != info_.fusion_color ||
        existing.fusion_depth != info_.fusion_depth || existing.rig != info_.rig)
      throw IoError(index,
                    "existing dataset has different sensors, fusion pair or rig; "
                    "refusing to add views to it");
    // Merge: keep what is on disk, add what `info` declares on top.
    DatasetInfo merged = existing;
    for (const auto& c : info_.categories)
      for (const auto& i : c.instances) {
        CategorySpec* mc = nullptr;
        for (auto& x : merged.categories)
          if (x.name == c.name) mc = &x;
        if (!mc) {
          merged.categories.push_back({c.name, {}});
          mc = &merged.categories.back();
        }
        bool have = false;
        for (const auto& x : mc->instances) have = have || x.name == i.name;
        if (!have) mc->instances.push_back(i);
      }
    info_ = merged;
    // Remove temporary view directories left by runs that died mid-write.
    for (const auto& c : info_.categories)
      for (const auto& i : c.instances) {
        const fs::path idir = fs::path(dir_) / c.name / i.name;
        if (!fs::is_directory(idir, ec)) continue;
        std::vector<fs::path> stale;
        for (const auto& e : fs::directory_iterator(idir, ec)) {
          const long pid = tempDirPid(e.path().filename().string());
          if (pid > 0 && !processAlive(pid)) stale.push_back(e.path());
        }
        for (const auto& s : stale) fs::remove_all(s, ec);
      }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  writeIndexLocked();
}

void DatasetWriter::writeIndexLocked() { writeJsonFile(datasetIndexPath(dir_), toJson(info_)); }

bool DatasetWriter::hasView(const ViewKey& key) const {
  std::error_code ec;
  return fs::is_regular_file(
      fs::path(dir_) / key.category / key.instance / viewDirName(key.index) / kViewFile, ec);
}

void DatasetWriter::declareInstance(const std::string& category, const InstanceSpec& instance) {
  requireName("category", category);
  requireName("instance", instance.name);
  std::lock_guard<std::mutex> lock(mutex_);
  CategorySpec* c = nullptr;
  for (auto& x : info_.categories)
    if (x.name == category) c = &x;
  if (!c) {
    info_.categories.push_back({category, {}});
    c = &info_.categories.back();
  }
  for (auto& x : c->instances)
    if (x.name == instance.name) {
      if (x.extra == instance.extra) return;
      x.extra = instance.extra;
      writeIndexLocked();
      return;
    }
  c->instances.push_back(instance);
  writeIndexLocked();
}

void DatasetWriter::writeView(const ViewRecord& v) {
  const ViewKey& key = v.key;
  requireName("ViewRecord.key.category", key.category);
  requireName("ViewRecord.key.instance", key.instance);
  requireField(key.index >= 0 && key.index <= 9999, "ViewRecord.key.index", key.index,
               "must be in 0..9999");
  const std::string what = "view " + key.str();
  // Validate everything before touching the disk.
  auto sensorOf = [&](const std::string& name, SensorKind kind, const char* img) {
    auto s = info_.sensors.find(name);
    if (s == info_.sensors.end())
      throw DataError(what + ": " + img + " image of unknown sensor '" + name + "'");
    if (kind != s->second.kind && std::string(img) != "mask")
      throw DataError(what + ": " + img + " image for " + toString(s->second.kind) + " sensor '" +
                      name + "'");
    return s->second;
  };
  std::map<std::string, cv::Mat> counts;
  for (const auto& [n, m] : v.color)
    checkImage(m, CV_8UC3, sensorOf(n, SensorKind::kColor, "color").camera,
               what + " color '" + n + "'");
  for (const auto& [n, m] : v.depth) {
    const SensorSpec s = sensorOf(n, SensorKind::kDepth, "depth");
    checkImage(m, CV_32FC1, s.camera, what + " depth '" + n + "'");
    try {
      counts[n] = depthMetresToCounts(m, s.depth_scale);
    } catch (const DataError& e) {
      throw DataError(what + " depth '" + n + "': " + e.what());
    }
  }
  for (const auto& [n, m] : v.mask)
    checkImage(m, CV_8UC1, sensorOf(n, SensorKind::kColor, "mask").camera,
               what + " mask '" + n + "'");
  for (const auto& [n, T] : v.T_camera_in_world) {
    (void)T;
    if (!info_.sensors.count(n)) throw DataError(what + ": pose of unknown sensor '" + n + "'");
  }
  if (v.color.empty() && v.depth.empty())
    throw DataError(what + ": a view needs at least one colour or depth image");

  Json images = Json::object();
  for (const auto& [n, m] : v.color) images[n]["color"] = imageFile(n, "color");
  for (const auto& [n, m] : v.depth) images[n]["depth"] = imageFile(n, "depth");
  for (const auto& [n, m] : v.mask) images[n]["mask"] = imageFile(n, "mask");
  Json j = {{"format", kViewFormat},    {"version", kDatasetFormatVersion},
            {"category", key.category}, {"instance", key.instance},
            {"index", key.index},       {"images", images},
            {"extra", v.extra}};
  if (v.T_object_in_world) j["T_object_in_world"] = mop::toJson(*v.T_object_in_world);
  if (v.turntable_angle_deg) j["turntable_angle_deg"] = *v.turntable_angle_deg;
  if (!v.T_camera_in_world.empty()) {
    Json poses = Json::object();
    for (const auto& [n, T] : v.T_camera_in_world) poses[n] = mop::toJson(T);
    j["T_camera_in_world"] = poses;
  }
  if (!v.joint_positions.empty()) j["joint_positions"] = v.joint_positions;

  const fs::path idir = fs::path(dir_) / key.category / key.instance;
  const fs::path target = idir / viewDirName(key.index);
  if (hasView(key) && !options_.overwrite_views)
    throw IoError(target.string(), "view already exists (set overwrite_views to replace it)");
  // The category/instance is in the index before its first view appears on disk.
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const CategorySpec* c = info_.findCategory(key.category);
    bool have = false;
    if (c)
      for (const auto& x : c->instances) have = have || x.name == key.instance;
    if (!have) {
      CategorySpec* mc = const_cast<CategorySpec*>(c);
      if (!mc) {
        info_.categories.push_back({key.category, {}});
        mc = &info_.categories.back();
      }
      mc->instances.push_back(InstanceSpec{key.instance, Json::object()});
      writeIndexLocked();
    }
  }

  std::error_code ec;
  fs::create_directories(idir, ec);
  if (ec) throw IoError(idir.string(), "cannot create directory: " + ec.message());
  const fs::path tmp = idir / newTempName(key.index);
  fs::create_directory(tmp, ec);
  if (ec) throw IoError(tmp.string(), "cannot create directory: " + ec.message());
  try {
    for (const auto& [n, m] : v.color)
      writeImageAtomic((tmp / imageFile(n, "color")).string(), m, options_.png_compression);
    for (const auto& [n, m] : counts)
      writeImageAtomic((tmp / imageFile(n, "depth")).string(), m, options_.png_compression);
    for (const auto& [n, m] : v.mask)
      writeImageAtomic((tmp / imageFile(n, "mask")).string(), m, options_.png_compression);
    writeJsonFile((tmp / kViewFile).string(), j);
    if (fs::exists(target, ec)) {
      // Replace: move the old view aside, move the new one in, delete the old one.
      const fs::path old = idir / newTempName(key.index);
      fs::rename(target, old, ec);
      if (ec) throw IoError(target.string(), "cannot replace existing view: " + ec.message());
      fs::rename(tmp, target, ec);
      if (ec) throw IoError(target.string(), "cannot move view into place: " + ec.message());
      fs::remove_all(old, ec);
    } else {
      fs::rename(tmp, target, ec);
      if (ec) throw IoError(target.string(), "cannot move view into place: " + ec.message());
    }
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace mop::io
