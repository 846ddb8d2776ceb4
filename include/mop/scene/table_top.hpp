#pragma once
//! \file table_top.hpp
//! Object candidates in a table-top scene, the pipeline of sec. 2.6.4: remove the supporting
//! plane (RANSAC), keep a 3D region of interest given in table coordinates (100 × 120 cm in the
//! dissertation), cluster the remaining points with mean shift in Euclidean space, the modes
//! being object candidates; clusters below a size are dropped.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mop/core/json.hpp"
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
};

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
