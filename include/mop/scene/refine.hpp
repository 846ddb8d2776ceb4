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
  double face_thickness = 0.01;            //!< height spread of one face [m]
  double connect_radius = 0.018;           //!< bins closer than this are neighbours [m]
  double normal_radius = 0.025;            //!< PCA radius of the bin normals (convex_merge.hpp) [m]
  double clearance = 0.015;                //!< the upper part starts this high above the face [m]
  int min_face_bins = 8;             //!< smallest support face [bins] (1 cm² each at 1 cm bins)
  int min_part_bins = 20;            //!< smallest upper part split off [bins]
  double min_inside_fraction = 0.5;  //!< share of the upper part's footprint over the face

  //! Throws InvalidArgument naming the field and value.
  void validate() const;
};

//! Container merge: the inside of an open container (a bowl) seen over its rim is a concave
//! surface, its outside in front of it a convex one, and the thin rim between them often gives
//! no depth, leaving a gap of a few centimetres. A cluster whose surface is mostly concave (of
//! the neighbouring bin pairs whose normals differ by more than `flat_tolerance_deg`, at least
//! `min_concave_fraction` are concave, (n_a - n_b) · (p_a - p_b) < 0) is merged with the
//! cluster nearest to it (most bin pairs closer than `bridge_radius`) that reaches the same
//! height (their common rim, within `rim_tolerance`), lies in front of it (smaller mean table
//! y: nearer the camera) and spans it across the view (its table-x extent covers the inside's,
//! within `span_tolerance`): the outside wall frames the opening the inside is seen through.
struct ContainerMergeOptions {
  bool enabled = false;
  double connect_radius = 0.018;      //!< neighbouring bins inside a cluster [m]
  double normal_radius = 0.025;       //!< PCA radius of the bin normals [m]
  double flat_tolerance_deg = 10.0;   //!< smaller normal differences are flat [deg]
  double min_concave_fraction = 0.6;  //!< concave share of the non-flat pairs
  int min_curved_pairs = 50;          //!< fewer non-flat pairs: not curved enough to judge
  double bridge_radius = 0.04;        //!< gap bridged between inside and outside [m]
  int min_bridge_pairs = 3;           //!< fewer bin pairs across the gap: not neighbours
  double rim_tolerance = 0.015;       //!< tops of inside and outside agree within this [m]
  double span_tolerance = 0.02;       //!< x extent of the outside covers the inside's [m]
  double min_points = 300;            //!< smaller clusters take no part [points]

  //! Throws InvalidArgument naming the field and value.
  void validate() const;
};

//! New cluster labels (0..k-1) of the bins after the container merge (inputs as for the split).
std::vector<int> mergeContainerParts(const std::vector<Eigen::Vector3f>& centres_in_table,
                                     const std::vector<Eigen::Vector3f>& normals_in_table,
                                     const std::vector<float>& weights,
                                     const std::vector<int>& labels,
                                     const ContainerMergeOptions& options);

//! New cluster labels (0..k-1) of the bins after the support split. `centres_in_table` [m] and
//! `normals_in_table` (unit, zero = unknown) are per bin, `labels` the current clusters.
std::vector<int> splitAtSupportFaces(const std::vector<Eigen::Vector3f>& centres_in_table,
                                     const std::vector<Eigen::Vector3f>& normals_in_table,
                                     const std::vector<float>& weights,
                                     const std::vector<int>& labels,
                                     const SupportSplitOptions& options);

}  // namespace mop::scene
