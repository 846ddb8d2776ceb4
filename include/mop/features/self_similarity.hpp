#pragma once
//! \file self_similarity.hpp
//! Local self-similarity descriptor (Shechtman & Irani, CVPR 2007), sec. 2.4.1.3, on a dense
//! grid over the masked object; local → bag of words (Table 2).
//!
//! At a grid point q the patch_size² patch around q is compared with every patch whose centre
//! lies within `radius` of q: SSD_q(d) = Σ (P_q − P_{q+d})² (grey levels 0..255). The
//! correlation surface is S_q(d) = exp(−SSD_q(d) / max(var_noise, var_auto(q))) where
//! var_noise = 2·noise_sigma²·patch_size² (the SSD of two copies of a patch under independent
//! pixel noise of std noise_sigma) and var_auto(q) is the largest SSD among the 8 displacements
//! of length ≤ √2 (Shechtman & Irani's "radius 1" auto-variance). S is binned in log-polar
//! coordinates, keeping the maximum per bin; the vector is stretched linearly to [0, 1].
//! Dimensions (Table 2: 91) = angular_bins 13 × radial_bins 7. Angular bin k is centred at
//! k·360°/13 measured from the +x image axis towards +y (image rows go down); radial bins are
//! logarithmic between inner_radius and radius (displacements closer than inner_radius fall
//! into the innermost ring). Displacements exactly on an angular bin edge count for both
//! bins, so the binning is exactly symmetric under mirroring the image about a horizontal
//! line (bin k ↔ bin −k) and, with a multiple of 4 angular bins, under 90° rotations (shift by
//! angular_bins/4). Layout: index = radial_bin · angular_bins + angular_bin.
//!
//! Speed (mop's choice; the surface is smooth at the scale of the 5×5 patch): every
//! displacement within dense_radius is evaluated, beyond it only those with even dx and dy
//! (a lattice symmetric under the rotations and mirrors above). Non-informative descriptors
//! whose every bin is above homogeneous_threshold (uniform regions: the patch matches its whole
//! neighbourhood, Shechtman & Irani sec. 3) are discarded.

#include <vector>

#include "mop/core/json.hpp"
#include "mop/features/descriptor.hpp"

namespace mop::features {

struct SelfSimilarityOptions {
  int patch_size = 5;     //!< side of the compared patches [px] (Shechtman & Irani: 5)
  int radius = 40;        //!< radius of the correlation region [px] (Shechtman & Irani: 40)
  int angular_bins = 13;  //!< 13 × 7 = 91 dims (Table 2)
  int radial_bins = 7;
  double inner_radius = 2.0;  //!< inner edge of the logarithmic rings [px]
  int grid_step = 10;         //!< spacing of the dense grid over the object [px]
  double noise_sigma = 5.0;   //!< pixel noise of acceptable photometric variation [grey levels]
  int dense_radius = 8;       //!< all displacements up to here, even lattice beyond [px]
  double homogeneous_threshold = 0.7;  //!< discard when min bin > this (1 = keep all)
  void validate() const;
  int dim() const { return angular_bins * radial_bins; }
  Json toJson() const;
  static SelfSimilarityOptions fromJson(const Json& j, const std::string& where = "selfsim");
};

class SelfSimilarity : public LocalDescriptor {
 public:
  explicit SelfSimilarity(SelfSimilarityOptions options = {});
  std::string name() const override { return "selfsim"; }
  Modality modality() const override { return Modality::k2D; }
  int localDim() const override { return options_.dim(); }
  //! Informative descriptors at grid points inside the mask (n × dim CV_32F, n may be 0).
  cv::Mat computeLocal(const ObjectView& view) const override;

  //! Descriptors of a CV_8UC1 image at the grid points where `mask` (CV_8UC1, same size, or
  //! empty = everywhere) is set. Pixels beyond the image count as 0 (background) when a mask
  //! is given and mirror the image (BORDER_REFLECT_101) when not. Benchmark entry point.
  cv::Mat computeGray(const cv::Mat& gray, const cv::Mat& mask = cv::Mat()) const;
  //! The descriptor at pixel `p` of a CV_8UC1 image (dim() values written to `out`); returns
  //! false when it is non-informative (homogeneous). Never writes NaN: a flat surface gives 0.
  //! The image is mirrored beyond its border.
  bool describeAt(const cv::Mat& gray, cv::Point p, float* out) const;
  const SelfSimilarityOptions& options() const { return options_; }

 private:
  struct Entry {
    int k;           // position in the row (dx + half_width)
    int bin0, bin1;  // bins it counts for (bin1 == bin0 when not on an edge)
    int slot = 0;    // position in the row's accumulator: (k - k0) / stride
  };
  struct Run {
    int begin, end, bin;  // slots [begin, end) all count for `bin`
  };
  struct Row {
    int dy, half_width;
    std::vector<Entry> entries;
    std::vector<Run> runs;  // the entries' slots grouped by bin
    // The displacements whose SSD is computed: k = k0, k0 + stride, ... (count of them);
    // stride 2 on the rows of the even lattice beyond dense_radius.
    int k0 = 0, stride = 1, count = 0;
  };
  //! The padded image, its even and odd columns (rows of stride 2 read one of them) and the
  //! sums of squares over the patch-sized window at each top-left corner.
  struct Padded {
    cv::Mat all, even, odd, window_sq;
  };
  Padded pad(const cv::Mat& padded) const;
  void describePadded(const Padded& padded, int x, int y, float* out, bool& informative,
                      std::vector<float>& acc) const;
  SelfSimilarityOptions options_;
  std::vector<Row> rows_;
  int pad_ = 0;
};

}  // namespace mop::features
