#pragma once
//! \file refine.hpp
//! An optional refinement of the clusters (beyond the dissertation, off by default), working on
//! the mean-shift voxel bins in table coordinates (z up, table at z = 0).
//!
//! **Support split**: an object standing on another hides part of the lower object's top
//! face; the visible rest of that face is a horizontal patch (normals along the table normal)
//! above the table, and the upper object rises above it inside the patch's footprint. Every
//! connected part of a cluster higher than such a face (plus a clearance) whose table
//! footprint lies mostly inside the face's convex hull becomes a cluster of its own (with the
//! non-horizontal bins just below it, down to the face: its lowest part).

#include <Eigen/Core>
#include <vector>

namespace mop::scene {

struct SupportSplitOptions {
  bool enabled = false;
  //! Horizontal faces lower than this are no support (a bowl's inner bottom, table noise) [m].
  double min_support_height = 0.03;
  double horizontal_tolerance_deg = 20.0;  //!< bin normal within this of the table normal [deg]
  double face_thickness = 0.01;   //!< height spread of one face [m]
  double connect_radius = 0.018;  //!< bins closer than this are neighbours [m]
  double normal_radius = 0.025;   //!< PCA radius of the bin normals (convex_merge.hpp) [m]
  double clearance = 0.015;       //!< the upper part starts this high above the face [m]
  int min_face_bins = 8;          //!< smallest support face [bins] (1 cm² each at 1 cm bins)
  int min_part_bins = 20;         //!< smallest upper part split off [bins]
  double min_inside_fraction = 0.5;  //!< share of the upper part's footprint over the face

  //! Throws InvalidArgument naming the field and value.
  void validate() const;
};

//! New cluster labels (0..k-1) of the bins after the support split. `centres_in_table` [m] and
//! `normals_in_table` (unit, zero = unknown) are per bin, `labels` the current clusters.
std::vector<int> splitAtSupportFaces(const std::vector<Eigen::Vector3f>& centres_in_table,
                                     const std::vector<Eigen::Vector3f>& normals_in_table,
                                     const std::vector<float>& weights,
                                     const std::vector<int>& labels,
                                     const SupportSplitOptions& options);

}  // namespace mop::scene
