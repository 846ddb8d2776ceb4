#pragma once
//! \file depth_buffer.hpp
//! Depth-buffer descriptor (Heczko et al. 2002), sec. 2.4.2.4: the object's depth rendered into a
//! small square grey image, its 2D discrete Fourier transform, and the amplitudes of the central
//! 16 × 16 low-frequency window (after moving the zero frequency to the centre), normalised.
//!
//! Rendering (documented choices, the dissertation gives none):
//! - the object's points (finite points inside the mask) are projected orthographically along
//!   the ray from the camera to their centroid, onto the plane perpendicular to it;
//! - the square image of `image_size` pixels is centred on the projected bounding box; its side
//!   L is `extent` (0.4 m: metric, the object keeps its size; chosen on a development dataset,
//!   docs/features.md) or, with extent 0, the box's larger side (scale normalised);
//! - a pixel holds the nearest point's value 1 − (depth − nearest depth) / (2 L), clipped to
//!   [0, 1] (depth is scaled like the lateral axes, so the shape is not distorted); empty
//!   pixels are 0; single empty pixels inside the object are filled by a 3 × 3 grey closing.
//! The amplitudes |F| are divided by their sum over the window (L1, sum 1). Since the result
//! depends only on the 3D points, moving the object within the image does not change it.

#include <vector>

#include "mop/core/json.hpp"
#include "mop/features/descriptor.hpp"

namespace mop::features {

struct DepthBufferOptions {
  int image_size = 64;  //!< side of the rendered depth image [px] (even)
  int window = 16;      //!< side of the low-frequency window (16 × 16 = 256, Table 2) (even)
  //! Side of the rendered square [m]; 0 = the object's larger projected side (the object fills
  //! the image, scale normalised). With a metric side the image keeps the object's size; points
  //! outside the square (objects larger than it) are left out.
  double extent = 0.4;
  void validate() const;  //!< throws InvalidArgument naming the field
  Json toJson() const;    //!< every field
  //! Missing fields keep their defaults; unknown fields, wrong types and invalid values throw
  //! InvalidArgument naming the field.
  static DepthBufferOptions fromJson(const Json& j, const std::string& where = "depth_buffer");
};

//! The rendered depth image (CV_32F, image_size²; values in [0, 1], 0 = no object); all zeros
//! for fewer than 3 object points or zero extent. Throws DataError for a malformed view.
cv::Mat renderDepthBuffer(const ObjectView& view, const DepthBufferOptions& options = {});

class DepthBuffer : public Descriptor {
 public:
  explicit DepthBuffer(DepthBufferOptions options = {});
  std::string name() const override { return "depth_buffer"; }
  Modality modality() const override { return Modality::k3D; }
  int dim() const override { return options_.window * options_.window; }
  //! Row-major window of amplitudes (frequency rows −w/2..w/2−1), sum 1; all zeros for an
  //! empty rendering.
  std::vector<float> compute(const ObjectView& view) const override;
  const DepthBufferOptions& options() const { return options_; }

 private:
  DepthBufferOptions options_;
};

}  // namespace mop::features
