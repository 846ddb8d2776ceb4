#pragma once
//! \file view_sphere.hpp
//! The view sphere of a held object (sec. 3.3.1, Fig. 38). A viewpoint ϕ = (θ, φ): elevation
//! θ = acos(G·N_z) (Eq. 11) and azimuth φ = acos(G·N'_x) (Eq. 12), with G the gaze vector and
//! N the hand frame (mop::Viewpoint, mop/core/viewpoint.hpp). Angles are in radians throughout
//! the API.

#include <Eigen/Core>
#include <vector>

#include "mop/core/geometry.hpp"
#include "mop/core/rng.hpp"
#include "mop/core/viewpoint.hpp"

namespace mop::active {

// π and the conversions are core's (mop/core/geometry.hpp), also reachable as mop::active::….
using mop::deg2rad;
using mop::kPi;
using mop::rad2deg;

// The viewpoint type and Φ⟨a, b⟩ are core's (mop/core/viewpoint.hpp), shared with mop::sim.
using mop::angleBetween;
using mop::Viewpoint;

//! Wraps an angle to (-π, π].
double wrapAngle(double a);

//! A rectangular part of the view sphere in (θ, φ). Default: the region the dissertation's
//! robot reached, elevation 0–90°, azimuth 160–270° (sec. 3.6).
struct ViewRegion {
  double theta_min = 0.0;
  double theta_max = kPi / 2;
  double phi_min = deg2rad(160);
  double phi_max = deg2rad(270);

  void validate() const;
  //! φ is compared modulo 2π.
  bool contains(const Viewpoint& v) const;
  //! Uniform on the sphere's surface within the region (area-uniform in cos θ).
  Viewpoint sample(Rng& rng) const;
  //! Grid with the given spacing [rad] in θ and φ, inclusive of the borders.
  std::vector<Viewpoint> grid(double step) const;
  //! Clamps a viewpoint into the region.
  Viewpoint clamp(const Viewpoint& v) const;
  //! The region widened by `margin` [rad] on every side (θ kept in [0, π], φ span at most 2π).
  ViewRegion grown(double margin) const;
};

}  // namespace mop::active
