#pragma once
//! \file phog.hpp
//! PHOG, pyramid of histograms of oriented gradients (Bosch, Zisserman & Munoz, CIVR 2007),
//! sec. 2.4.1.2, on the masked object's bounding box.
//!
//! Gradients: 3×3 Sobel on the grey object (pixels outside the mask are 0, so the silhouette is
//! an edge), magnitude m and orientation θ. As in Bosch et al., only edge pixels count (Canny on
//! the same image; optional). Each counted pixel adds m to the orientation histogram of its
//! cell, split linearly between the two nearest bin centres (circular), so the descriptor
//! varies continuously with the image.
//! Pyramid: level l divides the bounding box into 2^l × 2^l cells; levels 0 … levels−1.
//! Dimensions (Table 2: 150): levels = 2 (1 + 4 = 5 cells) × bins = 30 over θ ∈ [0°, 180°)
//! (unsigned gradients, 6° per bin) = 150. Of the pyramid shapes with 150 dimensions this is
//! the only one with Bosch's square cells and a bin count that divides 180° into whole degrees
//! (levels 0..2 would need 150/21 bins). The whole vector is normalised to sum 1 (Bosch);
//! a view without gradients gives the zero vector.
//! Layout: level 0 first, then level 1's cells row-major (top-left, top-right, bottom-left,
//! bottom-right), each a block of `bins` values, bin b centred at (b + 0.5)·range/bins.

#include "mop/core/json.hpp"
#include "mop/features/descriptor.hpp"

namespace mop::features {

struct PhogOptions {
  int levels = 2;              //!< pyramid levels 0..levels−1 (cells Σ 4^l)
  int bins = 30;               //!< orientation bins over angle_range
  double angle_range = 180.0;  //!< 180 = unsigned orientation, 360 = signed [deg]
  bool canny = true;           //!< count only Canny edge pixels (Bosch et al.)
  double canny_low = 50.0;     //!< Canny hysteresis thresholds (Sobel 3×3 on 0..255 grey)
  double canny_high = 150.0;
  void validate() const;
  Json toJson() const;
  static PhogOptions fromJson(const Json& j, const std::string& where = "phog");
};

class Phog : public Descriptor {
 public:
  explicit Phog(PhogOptions options = {});
  std::string name() const override { return "phog"; }
  Modality modality() const override { return Modality::k2D; }
  int dim() const override;
  std::vector<float> compute(const ObjectView& view) const override;
  //! PHOG of a whole CV_8UC1 image (the bounding box already cropped): benchmark entry point.
  std::vector<float> computeGray(const cv::Mat& gray) const;
  const PhogOptions& options() const { return options_; }

 private:
  PhogOptions options_;
};

}  // namespace mop::features
