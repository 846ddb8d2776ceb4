#pragma once
//! \file shape_index_histogram.hpp
//! Shape-index histogram (Koenderink & van Doorn 1992), sec. 2.4.2.2.
//!
//! Signed principal curvatures come from a least-squares quadric fitted around each sampled
//! point of the organized point image: depth z as a function of x, y (camera frame, relative to
//! the point, coordinates scaled by the radius for conditioning),
//!   z = a x² + b xy + c y² + d x + e y + f,
//! and the exact curvatures of that graph at the point (Monge patch: first and second
//! fundamental forms, so a tilted surface needs no separate normal estimate). Sign convention:
//! with the normal oriented towards the camera, curvature is positive where the surface bends
//! away from the normal — a sphere seen from outside has κ1 = κ2 = +1/R (a cap, s = +1), seen
//! from inside κ1 = κ2 = −1/R (a cup, s = −1); the outside of a cylinder is a ridge (s = +0.5),
//! the inside a rut (s = −0.5); a symmetric saddle gives s = 0.
//!
//! The neighbourhood of a point at depth z is a window_samples × window_samples grid of pixels
//! spanning ±radius·f/z pixels (f = focal length of `ObjectView::camera`), restricted to object
//! pixels within `radius` [m] of the point (so depth discontinuities do not leak in).
//!
//! Radius (the dissertation gives none): 5 cm. The turntable ToF has σ ≈ 1 cm depth noise at
//! 1 m (±1 % of the distance, sec. 2.3) and ≈ 3.75 mm pixels; a 1 cm neighbourhood holds a few
//! ToF pixels and its curvatures are noise (test DefaultRadiusResolvesANoisyTofSphere). Chosen
//! on a development dataset (seed 2, not the evaluation objects): single-descriptor accuracy
//! 16.5 / 29.9 / 29.2 / 38.3 / 28.8 % for radius 1 / 2 / 3 / 5 / 8 cm (docs/features.md).
//!
//! Shape index, Eq. (3) with the factor 2/π (the printed π/2 would not give the stated range
//! [−1, 1]; see issue 4):  s = (2/π) · atan((κ2 + κ1) / (κ2 − κ1)),  κ2 ≥ κ1,
//! evaluated as atan2 so umbilic points (κ1 = κ2) give ±1. Planar points (curvedness
//! sqrt((κ1² + κ2²)/2) below min_curvedness) have no defined shape index: they count in the
//! normalisation but fall in no bin, so the histogram sums to the fraction of curved points.

#include <vector>

#include "mop/core/json.hpp"
#include "mop/features/descriptor.hpp"

namespace mop::features {

struct ShapeIndexOptions {
  int bins = 50;                //!< histogram bins over [−1, 1] (Table 2: 50 dimensions)
  double radius = 0.05;         //!< neighbourhood radius of the quadric fit [m] (see above)
  int sample_step = 3;          //!< shape index at every sample_step-th pixel (rows and columns)
  int window_samples = 7;       //!< neighbourhood grid per side (odd, >= 3)
  int min_neighbours = 8;       //!< fewer object neighbours → the point is skipped
  double min_curvedness = 1.0;  //!< points with curvedness below this are planar [1/m]
  void validate() const;        //!< throws InvalidArgument naming the field
  Json toJson() const;          //!< every field
  //! Missing fields keep their defaults; unknown fields, wrong types and invalid values throw
  //! InvalidArgument naming the field.
  static ShapeIndexOptions fromJson(const Json& j, const std::string& where = "shape_index");
};

//! Signed principal curvatures (κ1 ≤ κ2 [1/m]) at every sample_step-th object pixel, as a
//! CV_32FC2 image of the view's size; NaN where not computed (off the sample grid, off the
//! object, or too few neighbours for the fit). Throws DataError for a malformed view.
cv::Mat principalCurvatures(const ObjectView& view, const ShapeIndexOptions& options = {});

//! Shape index of Eq. (3) for κ1 ≤ κ2; 0 when both are 0.
float shapeIndex(float k1, float k2);

class ShapeIndexHistogram : public Descriptor {
 public:
  explicit ShapeIndexHistogram(ShapeIndexOptions options = {});
  std::string name() const override { return "shape_index"; }
  Modality modality() const override { return Modality::k3D; }
  int dim() const override { return options_.bins; }
  //! Histogram of shape indices divided by the number of fitted points (see the file comment);
  //! all zeros when no point could be fitted (e.g. fewer than 3 object points).
  std::vector<float> compute(const ObjectView& view) const override;
  const ShapeIndexOptions& options() const { return options_; }

 private:
  ShapeIndexOptions options_;
};

}  // namespace mop::features
