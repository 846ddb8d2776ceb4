#pragma once
//! \file table_top.hpp
//! Object candidates in a table-top scene, the pipeline of sec. 2.6.4: remove the supporting
//! plane (RANSAC), keep a 3D region of interest given in table coordinates (100 × 120 cm in the
//! dissertation), cluster the remaining points with mean shift in Euclidean space, the modes
//! being object candidates; clusters below a size are dropped.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mop/core/json.hpp"
#include "mop/core/options.hpp"
#include "mop/io/point_cloud.hpp"
#include "mop/scene/convex_merge.hpp"
#include "mop/scene/footprint_split.hpp"
#include "mop/scene/mean_shift.hpp"
#include "mop/scene/refine.hpp"
#include "mop/scene/supporting_plane.hpp"

namespace mop::scene {

//! The region of interest: a box standing on the table, in table coordinates (x = camera x
//! projected on the table, y away from the camera along the table, z up). Its centre on the
//! table is the table frame's origin (the centroid of the plane inliers) plus `center`.
struct RegionOfInterest {
  double size_x = 1.0;  //!< extent along table x [m] (sec. 2.6.4: 100 cm)
  double size_y = 1.2;  //!< extent along table y [m] (sec. 2.6.4: 120 cm)
  //! Points closer to the plane than this are the table [m]. The dissertation gives no value;
  //! 5 mm keeps the low parts of objects (a bowl's inner bottom, the visible feet of occluded
  //! objects) and is better than 1 cm on every mOSD subset (docs/scene.md).
  double min_height = 0.005;
  double max_height = 0.5;  //!< points higher above the table are ignored [m]
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  //!< offset of the box centre on the table [m]

  void validate() const;
  //! True when the table-frame point lies inside the box.
  bool contains(const Eigen::Vector3d& p_in_table) const;
};

//! The defaults are the best general method found (docs/scene.md, "Choosing the defaults":
//! leave-one-subset-out on mOSD learn and synthetic scenes of every kind): mean shift at 6 cm
//! with the cues beyond the dissertation (convex merge with the colour edge on flat
//! boundaries, support split, container merge, footprint split).
//! `dissertation()` gives the pipeline of sec. 2.6.4 alone (8 cm, no cues).
struct TableTopOptions {
  PlaneOptions plane;
  RegionOfInterest roi;
  MeanShiftOptions mean_shift = [] {
    MeanShiftOptions m;
    m.bandwidth = 0.06;  // with the cues; the dissertation's pipeline alone is best at 8 cm
    return m;
  }();
  //! Beyond the dissertation, on by default: split clusters into connected fragments and
  //! re-merge fragments across convex boundaries (convex_merge.hpp).
  ConvexMergeOptions convex_merge = [] {
    ConvexMergeOptions c;
    c.enabled = true;
    c.color_edge = 0.05;  // flat boundaries across a colour edge do not merge (docs/scene.md)
    return c;
  }();
  //! Beyond the dissertation, on by default (refine.hpp): split objects standing on others at
  //! the visible top face below them. Applied after the convex merge.
  SupportSplitOptions support_split = [] {
    SupportSplitOptions c;
    c.enabled = true;
    return c;
  }();
  //! Beyond the dissertation, on by default (refine.hpp): join a container's concave inside
  //! with its outside across the rim. Applied after the support split.
  ContainerMergeOptions container_merge = [] {
    ContainerMergeOptions c;
    c.enabled = true;
    return c;
  }();
  //! Beyond the dissertation, on by default (footprint_split.hpp): cut clusters whose top-view
  //! footprint has a neck (objects side by side in contact), with the neck cut across the major
  //! axis where a concave crease parts two convex pieces (two touching cans). Applied last.
  FootprintSplitOptions footprint_split = [] {
    FootprintSplitOptions c;
    c.enabled = true;
    c.neck_ratio = 0.5;
    c.neck_min_concave = 0.5;
    return c;
  }();
  std::size_t min_cluster_points = 300;  //!< smaller clusters are dropped [points]
  //! The dissertation's pipeline (sec. 2.6.4) alone: plane, region of interest, flat-kernel
  //! mean shift at 8 cm, the modes as candidates (no cues).
  static TableTopOptions dissertation();
  //! Throws InvalidArgument naming the field and value.
  void validate() const;

  //! The flags of `mop scene` and `mop eval-seg`, in their --help order; the Python module and
  //! the ROS node take the same names (table_top_parameters.hpp). `--plain` and `--cues` are not
  //! fields: applyPlainAndCues.
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.mean_shift.bandwidth, field("--bandwidth", "mean-shift bandwidth [m]"));
    v(o.mean_shift.kernel, field("--kernel", "mean-shift kernel: flat or gaussian"),
      options::Names<MeanShiftKernel>{{"flat", MeanShiftKernel::kFlat},
                                      {"gaussian", MeanShiftKernel::kGaussian}});
    v(o.mean_shift.bin_size, field("--bin-size", "mean-shift voxel bin [m] (0 = none)"));
    v(o.mean_shift.seed_spacing,
      field("--seed-spacing", "mean-shift seed grid [m] (0 = every bin)"));
    v(o.min_cluster_points, field("--min-points", "drop clusters with fewer points"));
    v(o.plane.distance_threshold, field("--plane-threshold", "RANSAC inlier distance [m]"));
    v(o.roi.size_x, field("--roi-x", "region of interest along the table x [m]"));
    v(o.roi.size_y, field("--roi-y", "region of interest along the table y [m]"));
    v(o.roi.min_height, field("--roi-min-height",
                              "lowest point above the table [m] (default changed from 1 cm to "
                              "5 mm: higher recall on mOSD, docs/scene.md)"));
    v(o.roi.max_height, field("--roi-height", "region of interest height [m]"));
    v(o.plane.seed, field("--seed", "RANSAC seed"));
    v(o.convex_merge.enabled,
      field("--convex-merge",
            "beyond the dissertation (on by default; with --plain: only this cue): split clusters "
            "into connected fragments and re-merge them across convex boundaries (normal cue)"));
    v(o.convex_merge.connect_radius,
      field("--connect-radius", "--convex-merge: neighbour distance of voxel bins [m]"));
    v(o.convex_merge.normal_radius,
      field("--normal-radius", "--convex-merge: PCA radius of the bin normals [m]"));
    v(o.convex_merge.flat_tolerance_deg,
      field("--flat-tolerance", "--convex-merge: normals closer than this count as flat [deg]"));
    v(o.convex_merge.min_convex_fraction,
      field("--convex-fraction",
            "--convex-merge: merge when this share of the boundary is convex or flat"));
    v(o.support_split.enabled,
      field("--support-split",
            "beyond the dissertation (on by default): split objects standing on others at the "
            "visible top face below them"));
    v(o.container_merge.enabled,
      field("--container-merge",
            "beyond the dissertation (on by default): join a concave cluster (a bowl's inside) "
            "with the cluster of the same height next to it (its outside)"));
    v(o.container_merge.bridge_radius,
      field("--container-gap", "--container-merge: largest gap between inside and outside [m]"));
    v(o.container_merge.min_concave_fraction,
      field("--container-concave",
            "--container-merge: concave share of the curved surface of an inside"));
    v(o.support_split.min_support_height,
      field("--support-min-height", "--support-split: lowest support face above the table [m]"));
    v(o.convex_merge.color_tolerance,
      field("--color-tolerance",
            "--convex-merge: colour cue, concave boundaries of similar RGB (distance below this, "
            "0 = off) merge too"));
    v(o.convex_merge.color_edge,
      field("--color-edge",
            "--convex-merge: colour edge, flat boundaries whose chromaticity differs by more than "
            "this (0-1.4, 0 = off) do not merge"));
    v(o.footprint_split.enabled,
      field("--footprint-split",
            "beyond the dissertation (on by default): cut clusters whose top-view footprint has "
            "a neck (objects side by side in contact)"));
    v(o.footprint_split.max_solidity,
      field("--footprint-solidity",
            "--footprint-split: only footprints whose area / convex hull area is below this"));
    v(o.footprint_split.neck_ratio,
      field("--footprint-neck",
            "--footprint-split: also cut where the footprint's width along its major axis falls "
            "below this share of its widest parts (0 = off)"));
    v(o.footprint_split.neck_min_concave,
      field("--footprint-neck-concave",
            "--footprint-neck: cut only where at least this share of the bin pairs across the cut "
            "is concave (0 = no check)"));
    v(o.convex_merge.color_edge_veto,
      field("--color-edge-veto",
            "--color-edge: convex boundaries across the colour edge do not merge either"));
  }
};

//! `--plain` and `--cues` of `mop scene` on options parsed from the fields: `plain` gives the
//! dissertation's pipeline alone (sec. 2.6.4), restoring its bandwidth and colour edge unless
//! those were given and turning off the cues whose flags were not given (all of them stay on with
//! `cues`); `cues` turns on the convex merge, the support split and the container merge.
//! `given(name)` says whether a field was set (its flag's name without dashes: "bandwidth").
TableTopOptions applyPlainAndCues(TableTopOptions o, bool plain, bool cues,
                                  const std::function<bool(const std::string&)>& given);

//! The options as recorded in `mop scene --json` / `mop eval-seg --json` ("options").
Json toJson(const TableTopOptions& o);
//! The inverse of toJson: the recorded fields over the defaults (the region's centre, the
//! plane's iterations and the other fields toJson does not record keep their defaults). Every
//! field toJson writes is required; IoError naming `where` and the field otherwise.
TableTopOptions tableTopOptionsFromJson(const Json& j, const std::string& where);

//! One object candidate (a mean-shift mode and the points assigned to it).
struct SceneCandidate {
  std::vector<int> indices;                            //!< into the input cloud
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  //!< mean of the points, camera frame [m]
  Eigen::Vector3d mode = Eigen::Vector3d::Zero();      //!< mean-shift mode, camera frame [m]
  Eigen::AlignedBox3d box_in_table;  //!< axis-aligned bounds in table coordinates [m]
  //! Pixel bounds for organized clouds (u = column, v = row); empty for unorganized clouds.
  cv::Rect image_box;
};

struct TableTopScene {
  SupportingPlane plane;
  std::vector<SceneCandidate> candidates;  //!< ordered by decreasing size
  std::size_t valid_points = 0;            //!< finite points in the cloud
  std::size_t above_table_points = 0;      //!< valid points higher than roi.min_height
  std::size_t roi_points = 0;              //!< points clustered (above the table, in the ROI)
  std::size_t clusters = 0;                //!< mean-shift modes before the size filter
  std::size_t dropped_clusters = 0;        //!< modes below min_cluster_points
  //! Why there are no candidates (no valid points, no plane, nothing above the plane, empty
  //! region of interest, all clusters too small); empty when there are candidates.
  std::string message;
  //! Wall time of the stages [ms]: plane RANSAC, region of interest, clustering (mean shift and
  //! the optional merge), candidates (boxes, size filter).
  double plane_ms = 0, roi_ms = 0, cluster_ms = 0, candidates_ms = 0;
};

//! Runs the pipeline. Unusable data never throws: it gives zero candidates and a message.
//! Throws InvalidArgument for bad options.
TableTopScene segmentTableTop(const CloudXYZRGBA& cloud, const TableTopOptions& options = {});

//! Corners of a candidate's box in the camera frame [m] (the 8 corners of box_in_table).
std::vector<Eigen::Vector3d> boxCornersInCamera(const SceneCandidate& c,
                                                const Eigen::Isometry3d& T_table_in_camera);

}  // namespace mop::scene
