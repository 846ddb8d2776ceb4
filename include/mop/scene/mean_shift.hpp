#pragma once
//! \file mean_shift.hpp
//! Mean-shift clustering of 3D points in Euclidean space (sec. 2.6.4: "mean shift clustering of
//! the remaining points in Euclidean space was performed with the resulting modes being regarded
//! as object candidates").
//!
//! For speed the points are first binned into small voxels (`bin_size`); mean shift then runs on
//! the voxel centroids weighted by their point counts, which for the flat kernel equals mean
//! shift on the points up to the voxel quantisation. Seeds are the bins themselves (exact basins
//! of attraction) or the centroids of a coarser seed grid (`seed_spacing`), whose bins inherit
//! the seed's mode. Windows are summed from a dense grid of cells over the bins (each (x, y)
//! column of cells the ball meets read as one run; the same bins as a k-d tree radius search,
//! whose float test d² < h² decides). Converged modes closer than
//! `merge_distance` are merged (the mode with more support is kept). Deterministic: no random
//! choices.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace mop::scene {

enum class MeanShiftKernel {
  kFlat,      //!< uniform weight inside the ball of radius `bandwidth`
  kGaussian,  //!< exp(-d^2 / (2 bandwidth^2)), truncated at `gaussian_support` bandwidths
};
const char* toString(MeanShiftKernel k);
//! "flat" or "gaussian"; throws InvalidArgument otherwise.
MeanShiftKernel meanShiftKernelFromString(const std::string& s);

struct MeanShiftOptions {
  //! Kernel radius (flat) or standard deviation (Gaussian) [m]. The dissertation gives no value;
  //! 8 cm is the best flat-kernel value on mOSD (docs/scene.md).
  double bandwidth = 0.08;
  MeanShiftKernel kernel = MeanShiftKernel::kFlat;
  double gaussian_support = 2.5;  //!< Gaussian kernel truncation radius [bandwidths]
  //! Points are binned into cubic voxels of this edge [m]; mean shift runs on the weighted
  //! voxel centroids. 0 = no binning (every point is its own bin; exact but slow).
  double bin_size = 0.01;
  //! Seeds: 0 = every bin is a seed (exact basin assignment); > 0 = one seed per cubic cell of
  //! this edge [m] (centroid of its bins), must be ≤ bandwidth.
  double seed_spacing = 0.02;
  int max_iterations = 100;   //!< per seed
  double convergence = 1e-4;  //!< stop when a shift is shorter than this [m]
  //! Shared trajectories: space is cut into cubic cells of this edge [m]; a trajectory that
  //! enters a cell an earlier trajectory passed through stops there and takes that trajectory's
  //! end point and support (the spatial-discretisation acceleration of mean shift,
  //! Carreira-Perpiñán 2006). 0 = every trajectory runs to convergence (exact). Must be
  //! ≤ bandwidth / 4. The 5 mm default leaves the mOSD segmentation unchanged (docs/scene.md).
  double path_cell = 0.005;
  //! Modes closer than this are merged [m]; < 0 means bandwidth / 2 (the default).
  double merge_distance = -1.0;

  //! Throws InvalidArgument naming the field and value.
  void validate() const;
  double effectiveMergeDistance() const {
    return merge_distance < 0 ? bandwidth / 2 : merge_distance;
  }
};

struct MeanShiftResult {
  std::vector<Eigen::Vector3d> modes;  //!< after merging, ordered by decreasing support
  std::vector<int> labels;             //!< per input point: index into `modes`
  std::vector<std::size_t> sizes;      //!< input points per mode
  std::size_t bins = 0;                //!< number of voxel bins the points fell into
  std::size_t seeds = 0;               //!< number of mean-shift trajectories run
  int max_iterations_used = 0;         //!< longest trajectory [iterations]
  std::size_t iterations = 0;          //!< mean-shift steps of all trajectories together
  std::size_t shared = 0;              //!< trajectories stopped on an earlier one's path
  // The voxel bins mean shift ran on (for refinements that work on bins, e.g. table_top.hpp).
  std::vector<Eigen::Vector3f> bin_centres;  //!< weighted centroid of each bin [m]
  std::vector<float> bin_weights;            //!< points per bin
  std::vector<int> bin_labels;               //!< mode of each bin (index into `modes`)
  std::vector<int> bin_of_point;             //!< per input point: its bin
};

//! Mean shift on `points` [m]. Every point must be finite (DataError otherwise). An empty input
//! gives an empty result.
MeanShiftResult meanShift(const std::vector<Eigen::Vector3f>& points,
                          const MeanShiftOptions& options = {});

}  // namespace mop::scene
