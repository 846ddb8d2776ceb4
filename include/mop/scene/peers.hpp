#pragma once
//! \file peers.hpp
//! The segmentations a user would otherwise pick from PCL, run on the same clouds for the mOSD
//! comparison (`mop eval-seg`). Both return candidates as lists of indices into the input cloud.

#include <cstddef>
#include <vector>

#include "mop/io/point_cloud.hpp"

namespace mop::scene {

//! PCL's cluster-extraction tutorial recipe: VoxelGrid (1 cm), then planes removed with
//! SACSegmentation (RANSAC, 100 iterations, 2 cm) while more than 30 % of the voxels remain,
//! then EuclideanClusterExtraction (2 cm tolerance, 100 – 25000 voxels). Each input point takes
//! the cluster of its voxel.
struct EuclideanPeerOptions {
  double leaf_size = 0.01;        //!< [m]
  double plane_threshold = 0.02;  //!< [m]
  int plane_iterations = 100;
  double remaining_fraction = 0.3;  //!< stop removing planes below this fraction of voxels
  double cluster_tolerance = 0.02;  //!< [m]
  int min_cluster_voxels = 100;
  int max_cluster_voxels = 25000;
  void validate() const;
};
std::vector<std::vector<int>> pclEuclideanSegmentation(const CloudXYZRGBA& cloud,
                                                       const EuclideanPeerOptions& options = {});

//! PCL's LCCPSegmentation on SupervoxelClustering with the parameters of PCL's LCCP example
//! (voxel 7.5 mm, seed 3 cm, colour 0, spatial 1, normal 4, concavity tolerance 10°,
//! smoothness 0.1). LCCP segments the whole scene, table included; a segment is a candidate when
//! at most half of its points lie within `plane_threshold` of the dominant plane (PCL
//! SACSegmentation RANSAC) and it has at least `min_segment_points` points off the plane.
struct LccpPeerOptions {
  double voxel_resolution = 0.0075;  //!< [m]
  double seed_resolution = 0.03;     //!< [m]
  double color_importance = 0.0;
  double spatial_importance = 1.0;
  double normal_importance = 4.0;
  double concavity_tolerance = 10.0;  //!< [deg]
  double smoothness_threshold = 0.1;
  bool single_camera_transform = false;
  double plane_threshold = 0.01;         //!< [m]
  std::size_t min_segment_points = 300;  //!< [points]
  void validate() const;
};
std::vector<std::vector<int>> pclLccpSegmentation(const CloudXYZRGBA& cloud,
                                                  const LccpPeerOptions& options = {});

}  // namespace mop::scene
