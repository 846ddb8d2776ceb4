#pragma once
//! \file footprint_split.hpp
//! An optional refinement beyond the dissertation: split a cluster whose footprint on the table
//! has a neck. Two objects standing side by side in contact (two cans, a box against a box of
//! another size) can fall into one mean-shift mode and meet at no convex or colour boundary, but
//! seen from above their union is not convex: the top-view outline of the cluster's voxel bins
//! has two deep convexity defects facing each other at the contact. The cluster is cut along
//! the line through the two deepest defects (OpenCV convexHull / convexityDefects on the bins
//! rasterised in table coordinates).

#include <Eigen/Core>
#include <vector>

namespace mop::scene {

struct FootprintSplitOptions {
  bool enabled = false;
  double cell = 0.01;               //!< raster of the footprint [m]
  double min_defect_depth = 0.015;  //!< both defects at least this deep [m]
  double max_solidity = 0.92;       //!< only footprints whose area / hull area is below this
  int min_part_bins = 20;           //!< both parts at least this many bins
  //! Also cut across the footprint's major axis where its width (slices of `cell`) falls below
  //! this share of the widest slice on either side (0 = off): two touching cans, whose discs
  //! meet at a point that the raster closes.
  double neck_ratio = 0.0;
  //! The neck cut also needs a concave crease where it cuts (the LCCP criterion, Stein et al.
  //! 2014): of the bin pairs closer than `connect_radius` across the cut, at least this share
  //! are concave, (n_a - n_b)·(p_a - p_b) < 0 with normals more than `flat_tolerance_deg` apart
  //! (0 = no check). Two touching cans meet at a concave crease; a bowl's inside and outside, or
  //! one object narrowed by occlusion, do not.
  double neck_min_concave = 0.0;
  //! ... and neither part itself concave: of its own curved bin pairs (normals more than
  //! `flat_tolerance_deg` apart) less than this share concave (a cup's inside is 88-100 %).
  double neck_max_part_concave = 0.5;
  double connect_radius = 0.018;     //!< neighbour distance of bins across the cut [m]
  double flat_tolerance_deg = 10.0;  //!< normals closer than this are flat [deg]
  double normal_radius = 0.025;      //!< PCA radius of the bin normals (binNormals) [m]
  //! Throws InvalidArgument naming the field and value.
  void validate() const;
};

//! New cluster label for every bin (labels of unsplit clusters are kept; split-off parts get new
//! labels after the largest existing one). `centres_in_table`: bin centres, table frame [m];
//! `normals_in_table`: their normals (binNormals, oriented to the camera), needed only when
//! `neck_ratio > 0` and `neck_min_concave > 0` (empty otherwise).
std::vector<int> splitAtFootprintNecks(const std::vector<Eigen::Vector3f>& centres_in_table,
                                       const std::vector<int>& bin_labels,
                                       const FootprintSplitOptions& options,
                                       const std::vector<Eigen::Vector3f>& normals_in_table = {});

}  // namespace mop::scene
