#pragma once
//! \file viewpoint.hpp
//! The one viewpoint type of mop: a position (θ, φ) on the view sphere of an object (sec. 3.3.1,
//! Eq. 11-12), used by the in-hand rig (mop::sim) and the recogniser (mop::active) alike.
//! Angles are stored in radians; the degree forms are explicit (fromDegrees, thetaDeg, phiDeg).
//!
//! Convention: the direction of a viewpoint is the unit gaze vector G from the object towards the
//! eye in the object's (hand's) frame N, G = (sinθ cosφ, sinθ sinφ, cosθ): θ is the elevation from
//! N_z (0 = the eye looks straight down N_z onto the object), φ the azimuth from N_x towards N_y.

#include <Eigen/Core>

#include "mop/core/geometry.hpp"
#include "mop/core/rng.hpp"

namespace mop {

struct Viewpoint {
  double theta = 0;  //!< elevation from the frame's z axis [rad], 0..π
  double phi = 0;    //!< azimuth about the frame's z axis, from x towards y [rad]

  //! A viewpoint given in degrees.
  static Viewpoint fromDegrees(double theta_deg, double phi_deg) {
    return {theta_deg * kRadPerDeg, phi_deg * kRadPerDeg};
  }
  double thetaDeg() const { return theta * kDegPerRad; }  //!< θ [deg]
  double phiDeg() const { return phi * kDegPerRad; }      //!< φ [deg]

  //! Unit direction (the gaze G): (sinθ cosφ, sinθ sinφ, cosθ).
  Eigen::Vector3d direction() const;
  //! The viewpoint of a direction (need not be unit; non-zero): θ = acos(z), φ = atan2(y, x) in
  //! (-π, π].
  static Viewpoint fromDirection(const Eigen::Vector3d& d);
  //! Viewpoint shifted by an action (Δθ, Δφ) in angle coordinates (Eq. 20 without noise).
  Viewpoint moved(double dtheta, double dphi) const { return {theta + dtheta, phi + dphi}; }
};

//! Φ⟨a, b⟩: the angle between the two viewing directions [rad] (Eq. 14, 16, 17).
double angleBetween(const Viewpoint& a, const Viewpoint& b);

//! A viewpoint drawn area-uniformly from the band θ ∈ [theta_min, theta_max], φ ∈ [phi_min,
//! phi_max] [rad]: cos θ uniform (drawn first), then φ uniform. The one sampler of a view-sphere
//! band (the in-hand datasets, the rig's segmentation source and the recogniser's regions).
Viewpoint sampleViewBand(Rng& rng, double theta_min, double theta_max, double phi_min,
                         double phi_max);

}  // namespace mop
