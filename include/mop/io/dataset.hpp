#pragma once
//! \file dataset.hpp
//! mop's own dataset layout (docs/formats.md, "mop dataset"): a JSON index `dataset.json`
//! (format version, sensors with calibration, categories → instances) and one directory per
//! view, `<category>/<instance>/view_<NNNN>/`, holding `view.json` (pose, joint state, free-form
//! extra) and PNG images per sensor: colour (8-bit BGR), native-resolution depth (16-bit counts,
//! `depth_scale` metres per count, 0 = missing) and optional masks.
//!
//! DatasetWriter writes each view into a temporary directory and renames it into place, so a
//! view is either complete or absent and an interrupted run can resume (hasView()).
//! DatasetReader validates the index on open and each view on read; errors name the file.
//!
//! It serves both rigs of the dissertation: the turntable (sec. 2.3: two colour cameras and a
//! ToF camera, the object turned in 10° steps → T_object_in_world, turntable angle) and the
//! in-hand rig (ch. 3: eye-camera images, the arm's joint state, per-view camera pose).

#include <Eigen/Geometry>
#include <map>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mop/core/camera.hpp"
#include "mop/core/json.hpp"
#include "mop/io/calibration.hpp"

namespace mop::io {

//! Version of the layout written by this mop; readers reject other versions.
inline constexpr int kDatasetFormatVersion = 1;
//! File name of the index in a dataset directory.
inline constexpr const char* kDatasetIndexName = "dataset.json";
//! The "format" field of dataset.json.
inline constexpr const char* kDatasetFormat = "mop-dataset";
//! DIR/dataset.json.
std::string datasetIndexPath(const std::string& dir);

enum class SensorKind { kColor, kDepth };
const char* toString(SensorKind k);

//! One camera of the rig. Its default pose is `camera.T_camera_in_world()` (world = the rig /
//! turntable frame); a view may override it (moving eye camera).
struct SensorSpec {
  SensorKind kind = SensorKind::kColor;
  PinholeCamera camera;  //!< intrinsics at the sensor's native resolution, distortion, pose
  //! Depth sensors only: metres per 16-bit count in the stored PNG (1e-4 → 0.1 mm, max 6.55 m).
  double depth_scale = 1e-4;
};

struct InstanceSpec {
  std::string name;  //!< unique within its category; [A-Za-z0-9_.-], not starting with '.'
  Json extra = Json::object();  //!< free-form (e.g. generator parameters, mesh file)
};

struct CategorySpec {
  std::string name;
  std::vector<InstanceSpec> instances;
};

//! Everything in dataset.json.
struct DatasetInfo {
  std::string name;                           //!< free text
  std::string rig;                            //!< "turntable", "inhand", or another free word
  std::map<std::string, SensorSpec> sensors;  //!< by sensor name (e.g. "left", "right", "tof")
  //! Sensor pair used for ToF→colour fusion (sec. 2.3.1), empty when the rig has none.
  std::string fusion_color, fusion_depth;
  std::vector<CategorySpec> categories;
  Json extra = Json::object();

  //! Throws InvalidArgument naming the field when names, sensors or cameras are inconsistent.
  void validate() const;
  //! Calibration of the fusion pair: both cameras and T_tof_in_color = T_color_in_world⁻¹ ·
  //! T_tof_in_world (Eq. 1). Throws DataError when the dataset has no fusion pair.
  TofColorCalibration fusionCalibration() const;
  const CategorySpec* findCategory(const std::string& name) const;
  std::size_t instanceCount() const;
};

//! Identifies a view: category / instance / index.
struct ViewKey {
  std::string category;
  std::string instance;
  int index = 0;  //!< 0..9999, directory view_<NNNN>
  bool operator<(const ViewKey& o) const;
  bool operator==(const ViewKey& o) const;
  std::string str() const;  //!< "category/instance/view_NNNN"
};

//! One view: images per sensor and the state of the rig when they were taken.
struct ViewRecord {
  ViewKey key;
  std::map<std::string, cv::Mat> color;  //!< sensor → CV_8UC3 BGR at the sensor's resolution
  std::map<std::string, cv::Mat> depth;  //!< sensor → CV_32FC1 z-depth [m]; 0 = missing
  std::map<std::string, cv::Mat> mask;   //!< sensor → CV_8UC1, 255 = object (optional)
  //! Pose of the object in the world (turntable: rotation about the turntable axis).
  std::optional<Eigen::Isometry3d> T_object_in_world;
  std::optional<double> turntable_angle_deg;  //!< turntable angle [deg]
  //! Per-view camera poses overriding the sensor defaults (moving eye camera).
  std::map<std::string, Eigen::Isometry3d> T_camera_in_world;
  std::vector<double> joint_positions;  //!< arm/head joint state [rad] (in-hand rig)
  Json extra = Json::object();          //!< free-form per-view data

  //! The sensor's camera for this view (default pose unless overridden).
  PinholeCamera camera(const DatasetInfo& info, const std::string& sensor) const;
};

//! Reads and validates a mop dataset directory.
class DatasetReader {
 public:
  //! Opens `dir` (or a path to its dataset.json); validates the index. IoError names the file.
  explicit DatasetReader(const std::string& dir);
  const DatasetInfo& info() const { return info_; }
  const std::string& directory() const { return dir_; }
  //! All complete views, sorted by category, instance, index (scans the instance directories).
  std::vector<ViewKey> views() const;
  //! Reads one view; validates view.json and every image (type, size). IoError names the file.
  ViewRecord readView(const ViewKey& key) const;
  //! True when `dir` holds a dataset.json declaring format "mop-dataset".
  static bool looksLikeDataset(const std::string& dir);

 private:
  std::string dir_;
  DatasetInfo info_;
};

struct DatasetWriterOptions {
  int png_compression = 3;       //!< 0 (fast, large) … 9 (slow, small)
  bool overwrite_views = false;  //!< replace existing views instead of refusing
  void validate() const;
};

//! Creates a dataset, or opens an existing one to add views (resume). Thread-safe: several
//! threads of one process may call writeView() concurrently (distinct keys). One process per
//! dataset at a time.
class DatasetWriter {
 public:
  //! Creates `dir` with `info` (sensors, categories declared so far), or, when `dir` already
  //! holds a dataset, checks that its sensors equal `info`'s and merges the categories and
  //! instances. Stale temporary view directories of dead processes are removed.
  DatasetWriter(const std::string& dir, const DatasetInfo& info, DatasetWriterOptions options = {});
  const DatasetInfo& info() const { return info_; }
  //! True when the view is complete on disk.
  bool hasView(const ViewKey& key) const;
  //! Writes the view atomically. Declares its category/instance in the index if new. Images
  //! must match their sensors' kinds and resolutions (DataError otherwise); an existing view is
  //! an IoError unless overwrite_views.
  void writeView(const ViewRecord& view);
  //! Adds an instance (with metadata) to the index, creating the category when needed.
  void declareInstance(const std::string& category, const InstanceSpec& instance);

 private:
  void writeIndexLocked();
  std::string dir_;
  DatasetInfo info_;
  DatasetWriterOptions options_;
  std::mutex mutex_;
};

//! dataset.json ⇄ DatasetInfo.
Json toJson(const DatasetInfo& info);
DatasetInfo datasetInfoFromJson(const Json& j, const std::string& where);

}  // namespace mop::io
