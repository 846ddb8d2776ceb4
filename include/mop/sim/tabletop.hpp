#pragma once
//! \file tabletop.hpp
//! The table-top scene rig: labelled synthetic scenes like those of the Object Segmentation
//! Database (OSD/mOSD, Richtsfeld et al. 2012), seen by the Kinect model (kinect_model.hpp).
//! A table with objects resting on it or on one another (no interpenetration: footprints are
//! convex polygons kept apart by a separating axis), a floor and a wall behind, one Kinect
//! view from a random pose above the table's near edge. Labelled the way mOSD labels its
//! clouds: 0 invalid (no depth, or cropped: floor and wall, as mOSD removed them), 1 table,
//! 20 + 10·k object k (0-based), so `mop eval-seg` scores the scenes unchanged.
//!
//! Kinds follow OSD: isolated boxes, stacked boxes, occluded objects (one in front of another
//! as seen by the camera), cylindrical objects and bowls, mixed objects (boxes and cylinders,
//! some in contact side by side), complex scenes (many objects, touching, stacked, occluding).

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mop/core/json.hpp"
#include "mop/core/options.hpp"
#include "mop/core/progress.hpp"
#include "mop/io/point_cloud.hpp"
#include "mop/sim/kinect_model.hpp"
#include "mop/sim/renderer.hpp"

namespace mop::sim {

enum class TableTopKind { Boxes, Stacked, Occluded, Cylinders, Mixed, Complex };
std::string toString(TableTopKind kind);
//! "boxes", "stacked", "occluded", "cylinders", "mixed", "complex"; InvalidArgument otherwise.
TableTopKind tableTopKindFromString(const std::string& name);

struct TableTopRigOptions {
  TableTopKind kind = TableTopKind::Boxes;
  KinectOptions kinect;
  bool ideal_sensor = false;  //!< true: rendered depth as is (no noise, no missing returns)
  double camera_distance_min_m = 0.75, camera_distance_max_m = 1.1;  //!< to the look-at point [m]
  double elevation_min_deg = 35, elevation_max_deg = 55;             //!< above the table [deg]
  double azimuth_max_deg = 20;  //!< camera turned about the table normal by up to ± this [deg]
  double table_size_x_m = 1.2, table_size_y_m = 0.9;  //!< table top [m]
  double table_height_m = 0.74;                       //!< above the floor [m]
  //! Objects from this object-set document (format of docs/formats.md) instead of the built-in
  //! OSD-like boxes, cylinders and bowls; an object counts as a box (it may carry others) when
  //! its first part is a "box" primitive, as round when it is a "cylinder" or "revolve".
  std::optional<Json> object_set;
  std::string object_set_dir;  //!< directory that the set's mesh and texture files are relative to
  void validate() const;

  //! The flags of `mop synth tabletop` (the scene layout; the rest keeps its defaults).
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.kind, field("--kind", "boxes, stacked, occluded, cylinders, mixed or complex"),
      options::Names<TableTopKind>{{"boxes", TableTopKind::Boxes},
                                   {"stacked", TableTopKind::Stacked},
                                   {"occluded", TableTopKind::Occluded},
                                   {"cylinders", TableTopKind::Cylinders},
                                   {"mixed", TableTopKind::Mixed},
                                   {"complex", TableTopKind::Complex}});
    v(o.ideal_sensor,
      field("--sensor", "kinect (structured-light model, docs/sim.md) or ideal (rendered depth)"),
      options::Names<bool>{{"kinect", false}, {"ideal", true}});
  }
};

//! One object in a generated scene.
struct PlacedObject {
  std::string name;
  std::string shape;        //!< "box", "cylinder", "bowl", "cup" or "other"
  std::uint32_t label = 0;  //!< mOSD label: 20 + 10·k
  Eigen::Isometry3d T_model_in_world = Eigen::Isometry3d::Identity();  //!< table top at world z = 0
  Eigen::Vector3d size = Eigen::Vector3d::Zero();                      //!< model bounds [m]
  int on_top_of = -1;      //!< index of the object it rests on (-1: the table)
  int touching = -1;       //!< index of an object it was placed against (-1: none)
  std::size_t points = 0;  //!< labelled points in the cloud
};

struct TableTopSample {
  CloudXYZRGBA::Ptr cloud;            //!< organized 640 × 480, camera frame, NaN = invalid
  std::vector<std::uint32_t> labels;  //!< mOSD labels, one per point
  std::vector<PlacedObject> objects;
  PinholeCamera camera;  //!< colour (= registered depth) camera, pose in the world
  KinectImage image;     //!< the sensor's images (ids: 1 table, 2 floor/wall, 10 + k objects)
  //! {"objects": [{"name", "shape", "label", "size", "on_top_of", "touching", "points"}],
  //!  "camera": {"T_camera_in_world"}}
  Json toJson() const;
};

//! An object of an arrangement: an object-set "objects" element and its pose.
struct ArrangedObject {
  Json object;  //!< object-set element (docs/formats.md "Object sets")
  Eigen::Isometry3d T_model_in_world = Eigen::Isometry3d::Identity();  //!< table top at world z = 0
  int on_top_of = -1;                                                  //!< recorded in PlacedObject
  int touching = -1;                                                   //!< recorded in PlacedObject
};

//! What a scene is made of, before rendering.
struct TableTopArrangement {
  std::vector<ArrangedObject> objects;
  Eigen::Isometry3d T_camera_in_world = Eigen::Isometry3d::Identity();
};

//! Renders scenes of one kind; scene `index` with `seed` is the same on every call.
class TableTopRig {
 public:
  explicit TableTopRig(const TableTopRigOptions& options = {});
  const TableTopRigOptions& options() const { return options_; }
  //! The objects and camera of scene `index` (seeded), following the options' kind.
  TableTopArrangement arrange(int index, std::uint64_t seed) const;
  //! Renders an arrangement (the table, floor, wall and lights drawn from `seed`), labelled.
  TableTopSample render(Renderer& renderer, const TableTopArrangement& arrangement,
                        std::uint64_t seed) const;
  //! render(renderer, arrange(index, seed), seed + index).
  TableTopSample render(Renderer& renderer, int index, std::uint64_t seed) const;
  //! The camera pose of the rig's random draw for a look-at point on the table: distance,
  //! elevation and azimuth in the options' ranges (u in [0, 1]³ picks within them).
  Eigen::Isometry3d cameraPose(const Eigen::Vector3d& u, const Eigen::Vector3d& target) const;

 private:
  TableTopRigOptions options_;
};

//! Writes `scenes` scenes to `dir` (created): `<kind><n>.pcd` (n = 0 … scenes − 1, mOSD layout
//! x y z rgb label, binary_compressed, atomic) and `dataset.json` ({"format":
//! "mop-tabletop-dataset", "version": 1, "kind", "seed", "sensor", "scenes": [{"file", …
//! TableTopSample::toJson}]}), written last.
Json writeTableTopDataset(const std::string& dir, const TableTopRigOptions& options, int scenes,
                          std::uint64_t seed, const ProgressOptions& progress = {true});

//! An object set of primitive shapes for shape-category training: `per_class` boxes (category
//! "box") and round objects (category "cylinder"), plain or with a printed texture.
//! `--preset shapes` (`varied` false): closed boxes (sides 4-30 cm, height 3-30 cm) and closed
//! cylinders (radius 2.5-12 cm, height 4-25 cm), ranges chosen before looking at any test scene.
//! `--preset shapes-varied` (true, since 2026-12-25): each class takes turns through four kinds,
//! closed, open, stacked and a fourth (boxes: with a wider lid; round: bowls, the open kind being
//! cups and mugs), every kind printed with probability 0.5; made after seeing that the real
//! "Cylindric Objects" of the mOSD learn half are mostly bowls, cups and tins
//! (docs/categorization.md, "Varied shape classes").
Json primitiveShapeObjectSet(int per_class, std::uint64_t seed, bool varied = false);

}  // namespace mop::sim
