#pragma once
//! \file supporting_plane.hpp
//! The supporting plane of a table-top scene (sec. 2.6.4: "planes (such as the supporting table)
//! can be found easily through well-known algorithms such as ... RANSAC [Fischler 81]") and the
//! table coordinate frame the region of interest is given in.
//!
//! RANSAC is PCL's (RandomSampleConsensus on SampleConsensusModelPlane), run on a strided
//! subset of the valid points for speed; its sampler is seeded from `PlaneOptions::seed`. The
//! inliers are then taken over all valid points and the plane refined by least squares on them.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "mop/io/point_cloud.hpp"

namespace mop::scene {

struct PlaneOptions {
  double distance_threshold = 0.01;  //!< RANSAC inlier distance to the plane [m]
  int max_iterations = 500;          //!< RANSAC iterations (upper bound)
  double probability = 0.99;         //!< RANSAC stopping confidence
  //! RANSAC runs on at most this many valid points (a uniform stride over the cloud).
  std::size_t max_sample_points = 20000;
  //! A plane with fewer inliers than this fraction of the valid points is "no plane".
  double min_inlier_fraction = 0.05;
  std::size_t min_inliers = 300;  //!< and at least this many inliers
  bool refine = true;      //!< least-squares refit on the inliers (PCL optimizeModelCoefficients)
  std::uint64_t seed = 1;  //!< seeds RANSAC's sampler

  //! Throws InvalidArgument naming the field and value.
  void validate() const;
};

struct SupportingPlane {
  bool found = false;
  //! n·p + d = 0 in the cloud's (camera) frame, |n| = 1, oriented so that the cloud's origin
  //! (the camera) has positive distance: "above the table" is positive.
  Eigen::Vector4d coefficients = Eigen::Vector4d::Zero();
  std::vector<int> inliers;  //!< indices into the cloud within distance_threshold
  //! Table frame: origin = inlier centroid projected onto the plane, z = plane normal (towards
  //! the camera), x = the camera's x axis projected onto the plane, y = z × x.
  Eigen::Isometry3d T_table_in_camera = Eigen::Isometry3d::Identity();
  std::string message;           //!< why no plane was found (empty when found)
  std::size_t valid_points = 0;  //!< finite points of the cloud (found or not)

  //! Signed distance of a cloud-frame point to the plane [m] (positive above the table).
  double signedDistance(const Eigen::Vector3d& p) const {
    return coefficients.head<3>().dot(p) + coefficients[3];
  }
};

//! Finds the dominant plane of `cloud` (any points; NaN points are skipped). Never throws for
//! unusable data: returns found = false with a message instead (no valid points, too few
//! inliers). Throws InvalidArgument for bad options.
SupportingPlane findSupportingPlane(const CloudXYZRGBA& cloud, const PlaneOptions& options = {});

}  // namespace mop::scene
