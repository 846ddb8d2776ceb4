#pragma once
//! \file turntable.hpp
//! The turntable rig of sec. 2.3 (the MPI-IPA dataset): a Care-O-bot 3-like sensor head with a
//! stereo pair of colour cameras (1388×1038) and a time-of-flight camera (204×204, PMD
//! CamCube 2.0-like, its own intrinsics and a known extrinsic calibration to the left colour
//! camera), looking down at a step-motor turntable. Objects stand on the turntable in their
//! default orientation (objects with support "stand" are propped up on a stand) and are
//! recorded every 360°/views (10° → 36 views). Writes mop's dataset layout.
//!
//! World frame = turntable frame: origin at the centre of the turntable's top surface, z up
//! along the rotation axis; the head looks along +y at view 0.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>

#include "mop/core/camera.hpp"
#include "mop/core/json.hpp"
#include "mop/core/options.hpp"
#include "mop/core/progress.hpp"
#include "mop/io/dataset.hpp"
#include "mop/sim/kinect_model.hpp"
#include "mop/sim/object_set.hpp"
#include "mop/sim/renderer.hpp"
#include "mop/sim/tof_model.hpp"

namespace mop::sim {

//! The depth sensor of the rig.
enum class TurntableSensor {
  kTof,     //!< the dissertation's rig: stereo colour pair + a separate ToF camera (fused later)
  kKinect,  //!< one Kinect-like RGB-D camera, depth registered to colour (640 × 480, like mOSD)
};
//! "tof" / "kinect" → sensor; InvalidArgument naming the value otherwise.
TurntableSensor parseTurntableSensor(const std::string& name);
const char* turntableSensorName(TurntableSensor s);

//! What the rig varies per view, each drawn from the view's seed (domain randomisation: what the
//! real world varies and a fixed simulator does not). All off = the fixed rig of sec. 2.3.
struct TurntableRandomization {
  bool lighting = false;      //!< key/fill direction and intensity, colour temperature, ambient
  bool distance = false;      //!< camera distance to the object [distance_range_m]
  bool elevation = false;     //!< camera elevation above the table [elevation_range_deg]
  bool background = false;    //!< table and backdrop colour and texture (from a pool)
  bool object_color = false;  //!< per-view tint and brightness of the object's albedo
  bool noise = false;         //!< colour and depth sensor noise levels
  double distance_range_m[2] = {0.75, 1.4};      //!< camera – object-axis distance [m]
  double elevation_range_deg[2] = {15.0, 55.0};  //!< viewing elevation [deg]
  double color_temperature_k[2] = {2700.0, 7500.0};
  bool any() const {
    return lighting || distance || elevation || background || object_color || noise;
  }
  //! The list form, e.g. "lighting,distance" ("" when none).
  std::string list() const;
};
//! Parses "lighting,distance,elevation,background,object-color,noise", "all" or "none";
//! InvalidArgument naming an unknown item.
TurntableRandomization parseTurntableRandomization(const std::string& list);

struct TurntableRigOptions {
  //! Colour cameras (both; AVT Pike-like, ~50° horizontal field of view) at scale 1.
  Intrinsics color_intrinsics{1500.0, 1500.0, 696.8, 515.3, 1388, 1038};
  Distortion color_distortion{-0.12, 0.09, 0.0004, -0.0003, 0.0};
  //! Time-of-flight camera (CamCube 2.0-like, ~40° field of view) at scale 1.
  Intrinsics tof_intrinsics{280.0, 280.0, 101.1, 102.4, 204, 204};
  Distortion tof_distortion{-0.07, 0.02, 0.0, 0.0, 0.0};
  double stereo_baseline_m = 0.12;  //!< right camera along the left camera's +x [m]
  //! Known extrinsic calibration: the ToF camera in the left colour camera's frame (Eq. 1's
  //! R_tof^col, T_tof^col): translation [m] and rotation R = Rz·Ry·Rx [deg].
  Eigen::Vector3d tof_translation_in_left{0.06, -0.045, 0.005};
  Eigen::Vector3d tof_rotation_deg_in_left{0.8, -1.2, 0.5};
  double camera_distance_m = 0.95;  //!< horizontal distance of the left camera from the axis [m]
  double camera_height_m = 0.45;    //!< height of the left camera above the turntable [m]
  double target_height_m = 0.1;     //!< point on the axis the head looks at [m]
  int views = 36;                   //!< views per object, evenly spaced (36 → every 10°)
  double scale = 1.0;               //!< image size factor for every sensor (1 = thesis size)
  double color_noise = 2.0;         //!< σ of additive colour sensor noise [8-bit counts]
  TofOptions tof;
  TurntableSensor sensor = TurntableSensor::kTof;
  //! The Kinect (sensor kKinect): camera 640 × 480 (times `scale`); the object stands on the
  //! table itself (no turntable disc; turning the object is the same to the camera).
  KinectOptions kinect;
  TurntableRandomization randomize;
  void validate() const;

  //! The flags of `mop synth turntable` (`randomize` is parsed from `--randomize LIST`).
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.views, field("--views", "views per object, evenly spaced over 360 deg").range(1, 3600));
    v(o.scale, field("--scale",
                     "image size factor for every sensor (1 = 1388x1038 colour, "
                     "204x204 ToF)")
                   .range(0.02, 4.0));
    v(o.sensor,
      field("--sensor",
            "tof: stereo colour + time-of-flight (sec. 2.3); kinect: one registered "
            "640x480 RGB-D camera (the Kinect model of docs/sim.md), like the real "
            "mOSD data"),
      options::Names<TurntableSensor>{{"tof", TurntableSensor::kTof},
                                      {"kinect", TurntableSensor::kKinect}});
  }
};

//! One view of the rig.
struct TurntableView {
  int index = 0;
  double angle_deg = 0;  //!< turntable angle [deg]
  Eigen::Isometry3d T_object_in_world = Eigen::Isometry3d::Identity();
  cv::Mat left, right;            //!< CV_8UC3 BGR colour images
  cv::Mat left_mask, right_mask;  //!< CV_8UC1, 255 = object
  TofImage tof;                   //!< ToF depth (z, m), amplitude, ids
  cv::Mat tof_mask;               //!< CV_8UC1, 255 = object (ground truth, centre sub-ray)
  //! Sensor kKinect (left/right/tof empty): registered colour + depth and the object mask.
  KinectImage kinect;
  cv::Mat kinect_mask;
  //! The cameras' poses of this view (they move with distance/elevation randomisation).
  Eigen::Isometry3d T_head_in_world = Eigen::Isometry3d::Identity();
  std::size_t triangles = 0;  //!< triangles in the scene
};

class TurntableRig {
 public:
  //! Throws InvalidArgument for bad options, UnavailableError when there is no EGL device.
  explicit TurntableRig(const TurntableRigOptions& options = {},
                        const RendererOptions& renderer = {});
  ~TurntableRig();
  TurntableRig(const TurntableRig&) = delete;
  TurntableRig& operator=(const TurntableRig&) = delete;

  const TurntableRigOptions& options() const { return options_; }
  //! Sensors at the rig's scale with their poses in the turntable frame.
  PinholeCamera leftCamera() const;
  PinholeCamera rightCamera() const;
  PinholeCamera tofCamera() const;
  //! Sensor kKinect: the registered RGB-D camera at its default pose.
  PinholeCamera kinectCamera() const;
  //! Sensors ("left", "right", "tof"), fusion pair (left, tof), rig "turntable"; no categories.
  //! Sensor kKinect: "kinect" (colour) and "kinect_depth" (depth, the same camera).
  io::DatasetInfo datasetInfo(const std::string& name) const;
  //! Resting pose of an object on the turntable at angle 0 (identity, or propped up on the
  //! stand for support "stand").
  Eigen::Isometry3d restingPose(const ObjectEntry& object) const;
  //! Renders view `index` (0 … views-1) of `object`; `seed` drives the sensor noise.
  TurntableView renderView(const ObjectEntry& object, int index, std::uint64_t seed);
  Renderer& renderer();

 private:
  struct Props;
  //! The head (left colour camera, or the Kinect): fixed, or at the view's random distance and
  //! elevation.
  Eigen::Isometry3d headPose(std::uint64_t seed) const;
  //! The scene of one view: lights (randomised with `randomize.lighting`), the object (tinted
  //! with `object_color`), turntable, table and wall (`background`), and the stand.
  Scene sceneOf(const ObjectEntry& object, const Eigen::Isometry3d& T_object_in_world,
                const Eigen::Isometry3d& T_table_rot, std::uint64_t seed) const;
  TurntableRigOptions options_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<Props> props_;
};

struct TurntableRunSummary {
  std::size_t objects = 0;
  std::size_t views_written = 0;
  std::size_t views_skipped = 0;  //!< already complete on disk (resumed run)
  double seconds = 0;
  Json toJson() const;
};

//! Renders every object of an object-set document (built one at a time) and writes a mop
//! dataset to `out_dir`: per view left/right colour + masks, ToF depth + mask, the object pose
//! and turntable angle; per instance the object's JSON description. Views already complete on
//! disk are skipped, so an interrupted run resumes; a view is never half-written. `base_dir`
//! resolves relative mesh/texture files of the document.
TurntableRunSummary writeTurntableDataset(const Json& object_set, const std::string& base_dir,
                                          const std::string& out_dir,
                                          const TurntableRigOptions& rig, std::uint64_t seed,
                                          const ProgressOptions& progress = {});

}  // namespace mop::sim
