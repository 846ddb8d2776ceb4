#pragma once
//! \file convex_merge.hpp
//! An optional refinement of the mean-shift clusters, beyond the dissertation (which uses the
//! modes directly): the clusters are split into spatially connected fragments, and adjacent
//! fragments are merged again when the surface between them is convex or flat, as in
//! locally-convex connected patches (Stein et al., CVPR 2014): for neighbouring surface
//! elements a, b with centres p_a, p_b and normals n_a, n_b the connection is convex when
//! (n_a - n_b) · (p_a - p_b) > 0, or flat when the normals differ by less than a tolerance.
//! Objects touching each other (stacked boxes) meet at concave edges and stay apart; faces of
//! one object meet at convex edges and are joined, which removes mean shift's splits of large
//! objects. Runs on the mean-shift voxel bins with a k-d tree (nanoflann).

#include <Eigen/Core>
#include <vector>

namespace mop::scene {

struct ConvexMergeOptions {
  bool enabled = false;              //!< off: the dissertation's pipeline (modes = candidates)
  double connect_radius = 0.018;     //!< bins closer than this are neighbours [m]
  double normal_radius = 0.025;      //!< PCA neighbourhood of a bin's normal [m]
  double flat_tolerance_deg = 10.0;  //!< normals closer than this are a flat connection [deg]
  double min_convex_fraction = 0.5;  //!< merge when this share of boundary pairs is convex
  //! Colour cue (when bin colours are given and this is > 0): a concave boundary pair whose
  //! colours differ by less than this (Euclidean RGB distance, 0-441) still votes for merging
  //! (one object's concave parts, e.g. the inside of a bowl, share its colour).
  double color_tolerance = 0.0;
  //! Colour edge (when bin colours are given and this is > 0): a *flat* boundary pair whose
  //! chromaticities (r, g, b) / (r + g + b) differ by more than this (Euclidean, 0-1.4) does not
  //! vote for merging — two touching objects of different colours whose faces meet flush stay
  //! apart, while convex edges (one object's faces, often printed differently) still merge.
  //! Chromaticity, not RGB: the faces of one object differ in shading.
  double color_edge = 0.0;
  //! Veto instead (with color_edge > 0): pairs across a colour edge never vote for merging,
  //! convex ones included.
  bool color_edge_veto = false;

  //! Throws InvalidArgument naming the field and value.
  void validate() const;
};

//! Normal of every bin [unit]: smallest-eigenvalue direction of the weight-weighted covariance of
//! the bins within `radius` [m], oriented towards `viewpoint`; zero with fewer than 3 neighbours.
std::vector<Eigen::Vector3f> binNormals(const std::vector<Eigen::Vector3f>& bin_centres,
                                        const std::vector<float>& bin_weights,
                                        const Eigen::Vector3f& viewpoint, double radius);

//! New cluster label (0..k-1, ordered by first bin) for every bin. `bin_labels` are the
//! mean-shift modes of the bins; `viewpoint` [m] (the camera, in the bins' frame) orients the
//! normals. `bin_colors` (mean RGB per bin, 0-255) may be empty (no colour cue). `bin_normals`,
//! when given, are binNormals(bin_centres, bin_weights, viewpoint, options.normal_radius)
//! computed by the caller (the table-top pipeline shares them with the refinements).
std::vector<int> mergeConvexFragments(const std::vector<Eigen::Vector3f>& bin_centres,
                                      const std::vector<float>& bin_weights,
                                      const std::vector<int>& bin_labels,
                                      const Eigen::Vector3f& viewpoint,
                                      const ConvexMergeOptions& options,
                                      const std::vector<Eigen::Vector3f>& bin_colors = {},
                                      const std::vector<Eigen::Vector3f>* bin_normals = nullptr);

}  // namespace mop::scene
