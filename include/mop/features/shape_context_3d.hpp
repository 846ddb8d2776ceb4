#pragma once
//! \file shape_context_3d.hpp
//! Simplified 3D shape context (Körtgen et al. 2003), sec. 2.4.2.3: at each keypoint, the
//! histogram of neighbouring surface points within a fixed metric radius over elevation (the
//! angle between the keypoint normal and the direction to the neighbour) × distance — no
//! azimuth, since its origin around the normal is not defined. A local descriptor; the bag of
//! words turns a view's set into one vector.
//!
//! - Support points: object pixels on a grid of `support_step` pixels (uniform subsample of the
//!   organized cloud).
//! - Keypoints: the support points whose pixel also lies on the coarser grid of `keypoint_step`
//!   pixels (a uniform subsample of the object's surface in the image).
//! - Keypoint normal: smallest-eigenvalue direction of the covariance of the support points
//!   within `normal_radius`, oriented towards the camera (origin of the point frame).
//! - Bins (Table 2: 165 = 11 × 15, which are also PCL's elevation and radial bin counts):
//!   11 elevation bins uniform in angle over [0°, 180°] (bin 5 holds 90°, the tangent plane) and
//!   15 radial bins with log-spaced edges between min_radius and radius (as in PCL's 3DSC; points
//!   closer than min_radius join the first bin). Index = elevation_bin · radial_bins + radial_bin.
//! - Each histogram counts neighbours (the keypoint itself excluded) and is normalised to sum 1;
//!   keypoints with fewer than min_neighbours neighbours (or no normal) are dropped.
//! Radii (the dissertation gives none): 3 cm normals, 16 cm support, 2 cm inner bin edge, for
//! the σ ≈ 1 cm ToF noise at 1 m; chosen on a development dataset with no evaluation object
//! (docs/features.md, "Why these radii").
//! Neighbours are found in 3D (a k-d tree over the support points for the normals, a test of
//! every support point for the histograms), so the result depends only on the points, not on
//! where they sit in the image: rotating or translating the whole cloud leaves it unchanged.

#include <Eigen/Core>
#include <vector>

#include "mop/core/json.hpp"
#include "mop/features/descriptor.hpp"

namespace mop::features {

struct ShapeContext3DOptions {
  double radius = 0.16;         //!< support radius (fixed metric value, sec. 2.4) [m]
  double min_radius = 0.02;     //!< inner edge of the log radial bins [m] (PCL: radius / 10)
  int elevation_bins = 11;      //!< uniform in angle over [0°, 180°]
  int radial_bins = 15;         //!< log-spaced over [min_radius, radius]
  double normal_radius = 0.03;  //!< neighbourhood of the keypoint normal [m]
  int support_step = 4;         //!< support-point grid spacing [px]
  int keypoint_step = 12;       //!< keypoint grid spacing [px]; a multiple of support_step
  int min_neighbours = 5;       //!< keypoints with fewer neighbours are dropped
  void validate() const;        //!< throws InvalidArgument naming the field
  Json toJson() const;          //!< every field
  //! Missing fields keep their defaults; unknown fields, wrong types and invalid values throw
  //! InvalidArgument naming the field.
  static ShapeContext3DOptions fromJson(const Json& j, const std::string& where = "sc3d");
};

//! The points SC3D works on, exposed so peers (PCL's 3DSC) can be run on identical input.
struct ShapeContext3DInput {
  std::vector<Eigen::Vector3f> support;  //!< support points (camera frame) [m]
  std::vector<int> keypoints;            //!< indices into `support`
  std::vector<Eigen::Vector3f> normals;  //!< unit normal per keypoint, towards the camera
};

class ShapeContext3D : public LocalDescriptor {
 public:
  explicit ShapeContext3D(ShapeContext3DOptions options = {});
  std::string name() const override { return "sc3d"; }
  Modality modality() const override { return Modality::k3D; }
  int localDim() const override { return options_.elevation_bins * options_.radial_bins; }
  //! One row per kept keypoint (CV_32F, n × localDim()); 0 rows for degenerate views.
  cv::Mat computeLocal(const ObjectView& view) const override;
  //! Support points, keypoints and their normals (keypoints without a normal are dropped).
  ShapeContext3DInput prepare(const ObjectView& view) const;
  //! Histograms of prepared input (rows of kept keypoints, in keypoint order).
  cv::Mat describe(const ShapeContext3DInput& input) const;
  const ShapeContext3DOptions& options() const { return options_; }

 private:
  ShapeContext3DOptions options_;
};

}  // namespace mop::features
