#pragma once
//! \file color_histogram.hpp
//! Colour histogram, sec. 2.4.1.4: the object's pixels in CIE L*a*b* (D65 white, sRGB input,
//! computed by OpenCV on the float image so the values are the exact CIE formulas), binned by
//! a* and b* only (L* is omitted: colour, not luminance), 15 × 15 = 225 bins (Table 2),
//! normalised to sum 1 and flattened row-major (index = a_bin * bins + b_bin).

#include "mop/core/json.hpp"
#include "mop/features/descriptor.hpp"

namespace mop::features {

struct ColorHistogramOptions {
  int bins = 15;           //!< bins per axis (a*, b*); 15 × 15 = 225 dims (Table 2)
  double ab_min = -110.0;  //!< lower edge of the a* and b* range; values below go to bin 0
  double ab_max = 110.0;   //!< upper edge; values above go to the last bin. [-110, 110] holds
                           //!< the whole sRGB gamut (a* ∈ [-86, 98], b* ∈ [-108, 95])
  void validate() const;
  Json toJson() const;
  static ColorHistogramOptions fromJson(const Json& j, const std::string& where = "color");
};

class ColorHistogram : public Descriptor {
 public:
  explicit ColorHistogram(ColorHistogramOptions options = {});
  std::string name() const override { return "color"; }
  Modality modality() const override { return Modality::k2D; }
  int dim() const override { return options_.bins * options_.bins; }
  //! Histogram of the masked pixels; all zeros when the mask is empty.
  std::vector<float> compute(const ObjectView& view) const override;
  //! Bin index of an (a*, b*) pair.
  int binOf(double a, double b) const;
  const ColorHistogramOptions& options() const { return options_; }

 private:
  ColorHistogramOptions options_;
};

}  // namespace mop::features
