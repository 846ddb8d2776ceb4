#pragma once
//! \file d2_shape_distribution.hpp
//! The D2 shape distribution of Osada et al. (2002), sec. 2.4.2.1: the histogram of Euclidean
//! distances between random pairs of the object's surface points.
//!
//! Surface points are the finite points of the view's organized point image inside the mask (one
//! per pixel). Pairs are drawn uniformly at random with replacement (a pair with i == j is
//! skipped) from generators seeded by `ObjectView::seed`, so the same view and seed give the
//! same histogram on any number of threads.
//!
//! The histogram covers the fixed metric range [0, max_distance] (distances beyond it go into
//! the last bin). A fixed range keeps the object's size in the descriptor, which is what the
//! dissertation relies on when it notes that size is implicitly encoded by the 3D descriptors
//! (sec. 2.4); the histogram is normalised to sum 1.

#include <cstdint>
#include <vector>

#include "mop/core/json.hpp"
#include "mop/features/descriptor.hpp"

namespace mop::features {

struct D2Options {
  int bins = 64;              //!< histogram bins (Table 2: 64 dimensions)
  double max_distance = 0.5;  //!< upper end of the histogram range [m]
  int num_pairs = 1 << 17;    //!< random point pairs drawn per view
  void validate() const;      //!< throws InvalidArgument naming the field
  Json toJson() const;        //!< every field
  //! Missing fields keep their defaults; unknown fields, wrong types and invalid values throw
  //! InvalidArgument naming the field.
  static D2Options fromJson(const Json& j, const std::string& where = "d2");
};

class D2ShapeDistribution : public Descriptor {
 public:
  explicit D2ShapeDistribution(D2Options options = {});
  std::string name() const override { return "d2"; }
  Modality modality() const override { return Modality::k3D; }
  int dim() const override { return options_.bins; }
  //! Normalised histogram (sum 1); all zeros when the view has fewer than 2 object points.
  //! Throws DataError when the point image or mask has the wrong type or size.
  std::vector<float> compute(const ObjectView& view) const override;
  const D2Options& options() const { return options_; }

 private:
  D2Options options_;
};

}  // namespace mop::features
