#pragma once
//! \file view_estimate_map.hpp
//! V_est of sec. 3.5.1: for every object, the expected appearance at every point of a grid on
//! its view sphere, interpolated from the k nearest keyframes with weights that fall with the
//! angular distance. Computed once per object; lookups are O(1).
//!
//! Beside the interpolated view, every grid cell keeps the object's keyframes within an angular
//! neighbourhood (with weights falling with the angle): the keyframe-mixture observation model
//! of docs/active.md, which compares an observation with each keyframe seen near the
//! hypothesised viewpoint instead of with their average. On the rendered rig the appearance at
//! one viewpoint varies with the hand's roll about the gaze (shading, occlusion by the hand),
//! so the average of neighbouring keyframes resembles none of them.

#include <Eigen/Core>
#include <mutex>
#include <vector>

#include "mop/active/object_memory.hpp"

namespace mop::active {

struct ViewEstimateOptions {
  double grid_step = deg2rad(5.0);  //!< grid spacing in θ and φ [rad]
  int k = 4;                        //!< keyframes interpolated per grid point
  ViewRegion region;                //!< part of the sphere covered by the map
  //! Keyframe mixture: keyframes within this angle of a cell belong to it, weighted by a
  //! Gaussian of the angle with σ = neighbourhood / 2 [rad]; cells with fewer than k such
  //! keyframes take the k nearest.
  double neighbourhood = deg2rad(20.0);
  void validate() const;
};

//! Leave-one-out spread of an object memory: every keyframe is compared with the interpolation
//! of its object's k nearest *other* keyframes (the V_est rule of sec. 3.5.1), pooled over all
//! objects. It measures how far a real observation falls from the expected view: sensor and
//! segmentation noise plus the interpolation error between keyframes.
struct ObservationSpread {
  double rms = 0;                //!< √(mean d²) [feature-distance units]
  double median = 0;             //!< median d
  int samples = 0;               //!< keyframes used (objects with ≥ 2 keyframes)
  std::vector<float> distances;  //!< the leave-one-out distances d
  //! Maximum-likelihood scale σ of a Student-t with ν degrees of freedom fitted to the
  //! distances (iteratively reweighted; ν = 0: Gaussian, σ = rms) — the learned width.
  double scale(double nu) const;
  //! Log-likelihood of the distances under the observation model's own family as a density
  //! over d ≥ 0: half-Student-t with ν degrees of freedom and scale σ (ν = 0: half-normal).
  double logLikelihood(double nu, double sigma) const;
  //! The tail ν of largest profile likelihood (each candidate with its own scale(ν)) among
  //! `candidates` (0 = Gaussian); the first of equals. Throws InvalidArgument when there are no
  //! distances or no candidates.
  double fitTailDof(const std::vector<double>& candidates) const;
};
//! The tails the filter's learned tail chooses among: 0.5 … 30 (never Gaussian, whose light tail
//! lets one bad view eliminate the true object).
const std::vector<double>& defaultTailDofCandidates();
ObservationSpread estimateObservationSpread(const ObjectMemory& memory, int k = 4);
//! The same for the keyframe mixture: every keyframe against the nearest *other* keyframe of its
//! object within `neighbourhood` (or its nearest by angle when there is none).
ObservationSpread estimateMixtureSpread(const ObjectMemory& memory, double neighbourhood);

class ViewEstimateMap {
 public:
  ViewEstimateMap(const ObjectMemory& memory, const ViewEstimateOptions& options = {});

  //! Expected feature of object `o` at viewpoint `v` (nearest grid cell; v is clamped into the
  //! region).
  const float* at(int o, const Viewpoint& v) const;
  //! Squared distance between `z` and the expected feature (the quantity of Eq. 21).
  float squaredDistance(int o, const Viewpoint& v, const Eigen::VectorXf& z) const;
  int objectCount() const { return objects_; }
  int dim() const { return dim_; }
  const ViewRegion& region() const { return options_.region; }
  bool inRegion(const Viewpoint& v) const { return options_.region.contains(v); }
  //! estimateObservationSpread(memory, k) of the memory the map was built from.
  const ObservationSpread& observationSpread() const { return spread_; }
  //! estimateMixtureSpread(memory, neighbourhood) of the memory the map was built from.
  const ObservationSpread& mixtureSpread() const { return mixture_spread_; }

  //! Bytes held by the map (expected views, keyframe copies, mixture lists).
  std::size_t memoryBytes() const;
  //! Keyframes of all objects, in memory order (rows), and the object of each.
  int keyframeCount() const { return static_cast<int>(kf_object_.size()); }
  //! Distances ‖F_k − z‖ from `z` to every keyframe, into `out` (resized).
  void keyframeDistances(const Eigen::VectorXf& z, std::vector<float>& out) const;
  //! Σ_k w_k(v) · f_k / Σ_k w_k(v) over the keyframes of object o near viewpoint v (v clamped
  //! into the region), with f_k a per-keyframe value (e.g. the likelihood of ‖F_k − z‖).
  double mixture(int o, const Viewpoint& v, const std::vector<double>& f) const {
    return mixtureOfCell(cellOf(o, v), f);
  }
  //! The grid cell of (o, v) over all objects (0 … cells() − 1), and the mixture of one cell.
  int cellOf(int o, const Viewpoint& v) const { return o * nt_ * np_ + cellIndex(v); }
  int cells() const { return objects_ * nt_ * np_; }
  double mixtureOfCell(int cell, const std::vector<double>& f) const;
  //! The mixture entries of one cell: keyframe indices and weights (summing to 1).
  int cellBegin(int cell) const { return cell_start_[static_cast<std::size_t>(cell)]; }
  int cellEnd(int cell) const { return cell_start_[static_cast<std::size_t>(cell) + 1]; }
  int entryKeyframe(int e) const { return cell_kf_[static_cast<std::size_t>(e)]; }
  float entryWeight(int e) const { return cell_w_[static_cast<std::size_t>(e)]; }
  //! Distances between all pairs of keyframes (row-major n × n), computed on first use and
  //! shared by every user of the map (thread-safe); for the planner's mixture predictions.
  const std::vector<float>& keyframePairDistances() const;

 private:
  int cellIndex(const Viewpoint& v) const;
  ViewEstimateOptions options_;
  int objects_ = 0, dim_ = 0, nt_ = 0, np_ = 0;
  std::vector<float> data_;  // [object][theta][phi][dim]
  ObservationSpread spread_, mixture_spread_;
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> kf_features_;
  Eigen::VectorXf kf_sqnorm_;
  std::vector<int> kf_object_;
  // Keyframe mixture per cell ([object][theta][phi]): entries cell_start_[c] .. cell_start_[c+1]
  // of cell_kf_ (global keyframe index) and cell_w_ (weights summing to 1).
  std::vector<int> cell_start_, cell_kf_;
  std::vector<float> cell_w_;
  mutable std::once_flag pair_once_;
  mutable std::vector<float> pair_distances_;
};

}  // namespace mop::active
