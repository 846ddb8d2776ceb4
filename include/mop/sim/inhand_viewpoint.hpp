#pragma once
//! \file inhand_viewpoint.hpp
//! The viewpoint (θ, φ) of an object held in the robot hand, Eq. (11)-(12), sec. 3.3.1.
//!
//! N is the hand reference frame with its origin at the object (Fig. 38); G is the unit gaze
//! vector between hand and eye, pointing from the object towards the eye (so θ = 0 means the eye
//! looks straight down N_z onto the object).
//!
//!   θ = acos(G · N_z)           (11)   elevation [0°, 180°]
//!   φ = acos(G · N'_x)          (12)   azimuth  [0°, 360°)
//!
//! N'_x is N_x after tilting the plane N_x × N_y (about the in-plane axis perpendicular to G's
//! projection) until it contains G. acos gives |φ| ∈ [0°, 180°]; the side (G · N_y < 0 → φ > 180°)
//! completes it to the full circle so that the dissertation's reachable band 160°–270° is a single
//! interval. Equivalently φ = atan2(G · N_y, G · N_x) mod 360°.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mop/core/viewpoint.hpp"

namespace mop::sim {

//! A position on the view sphere of the held object: core's one viewpoint type, in radians
//! (thetaDeg()/phiDeg() and Viewpoint::fromDegrees for degrees). The rig's viewpoints have
//! θ ∈ [0, π] and φ ∈ [0, 2π).
using mop::Viewpoint;

//! N'_x of Eq. (12): N_x tilted with the N_x × N_y plane so that the plane contains G.
//! `G_in_N` is the unit gaze vector in hand-frame coordinates. For G parallel to ±N_z (θ = 0°
//! or 180°) the tilt is undefined and N_x is returned.
Eigen::Vector3d tiltedHandX(const Eigen::Vector3d& G_in_N);

//! Eq. (11)-(12) for a gaze vector in hand-frame coordinates (need not be normalised; non-zero).
Viewpoint viewpointFromGaze(const Eigen::Vector3d& G_in_N);

//! Eq. (11)-(12) from poses: hand frame N (origin at the object) and eye position, both in the
//! same (e.g. root) frame. G points from N's origin to the eye.
Viewpoint viewpointOf(const Eigen::Isometry3d& T_N_in_root, const Eigen::Vector3d& eye_in_root);

//! The unit gaze vector in N for a viewpoint (inverse of viewpointFromGaze): v.direction().
Eigen::Vector3d gazeFromViewpoint(const Viewpoint& v);

//! Φ⟨·,·⟩ of Eq. (14), (16)-(17): the angle between the gaze vectors of two viewpoints [deg].
double viewpointAngleDeg(const Viewpoint& a, const Viewpoint& b);

}  // namespace mop::sim
