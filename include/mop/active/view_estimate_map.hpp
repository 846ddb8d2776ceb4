#pragma once
//! \file view_estimate_map.hpp
//! V_est of sec. 3.5.1: for every object, the expected appearance at every point of a grid on
//! its view sphere, interpolated from the k nearest keyframes with weights that fall with the
//! angular distance. Computed once per object; lookups are O(1).

#include <Eigen/Core>
#include <vector>

#include "mop/active/object_memory.hpp"

namespace mop::active {

struct ViewEstimateOptions {
  double grid_step = deg2rad(5.0);  //!< grid spacing in θ and φ [rad]
  int k = 4;                        //!< keyframes interpolated per grid point
  ViewRegion region;                //!< part of the sphere covered by the map
  void validate() const;
};

//! Leave-one-out spread of an object memory: every keyframe is compared with the interpolation
//! of its object's k nearest *other* keyframes (the V_est rule of sec. 3.5.1), pooled over all
//! objects. It measures how far a real observation falls from the expected view: sensor and
//! segmentation noise plus the interpolation error between keyframes.
struct ObservationSpread {
  double rms = 0;     //!< √(mean d²) [feature-distance units]: the learned width σ
  double median = 0;  //!< median d
  int samples = 0;    //!< keyframes used (objects with ≥ 2 keyframes)
};
ObservationSpread estimateObservationSpread(const ObjectMemory& memory, int k = 4);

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

 private:
  int cellIndex(const Viewpoint& v) const;
  ViewEstimateOptions options_;
  int objects_ = 0, dim_ = 0, nt_ = 0, np_ = 0;
  std::vector<float> data_;  // [object][theta][phi][dim]
  ObservationSpread spread_;
};

}  // namespace mop::active
