#pragma once
// Private: the bin of a neighbour in the 3D shape context (shape_context_3d.cpp), by lookup
// table. The elevation bin of cos θ = c is the number of edges cos(k π / E), k = 1..E−1, with
// c <= edge; the radial bin of a squared distance d² is the number of squared log-spaced edges
// r_j², j = 1..R−1, with d² >= r_j². Counting every edge costs E − 1 + R − 1 = 24 comparisons
// per neighbour; here a table over a uniform grid of c (resp. d²) gives a lower bound of the
// count for every value of its cell (taken at the cell's far end, with a margin for the
// rounding of the cell index), and the count is finished by testing the next edges — the same
// comparisons as the direct count, so the same bin for every input (tested against
// directBins on seeded random values and on the edges themselves).

#include <algorithm>
#include <cmath>
#include <vector>

namespace mop::features::detail {

class ShapeContextBins {
 public:
  ShapeContextBins(int elevation_bins, int radial_bins, double min_radius, double radius)
      : radial_bins_(radial_bins), r2_max_(static_cast<float>(radius * radius)) {
    for (int k = 1; k < elevation_bins; ++k)
      cos_edges_.push_back(static_cast<float>(std::cos(k * M_PI / elevation_bins)));
    const double lmin = std::log(min_radius), lmax = std::log(radius);
    for (int j = 1; j < radial_bins; ++j) {
      const double r = std::exp(lmin + (lmax - lmin) * j / radial_bins);
      r2_edges_.push_back(static_cast<float>(r * r));
    }
    cos_edges_.push_back(-1e30f);  // sentinels: the scans below stop there
    r2_edges_.push_back(1e30f);
    // Elevation cells of c ∈ [-1, 1]: cell t = floor((c + 1) · T / 2). Lower bound of the
    // count: the count at a value above the cell's upper end.
    elevation_start_.resize(kCells);
    for (int t = 0; t < kCells; ++t) {
      const float above = static_cast<float>(-1.0 + 2.0 * (t + 1) / kCells + 1e-3);
      elevation_start_[t] = directElevation(above);
    }
    // Radial cells of d² ∈ [0, radius²): cell t = floor(d² · T / radius²). Lower bound: the
    // count at a value below the cell's lower end.
    radial_scale_ = static_cast<float>(kCells / (radius * radius));
    radial_start_.resize(kCells);
    for (int t = 0; t < kCells; ++t) {
      const float below = static_cast<float>(radius * radius * (t / double(kCells)) * (1 - 1e-3));
      radial_start_[t] = directRadial(below);
    }
  }

  //! Elevation bin of cos θ = c (any finite c).
  int elevation(float c) const {
    const int t = std::clamp(static_cast<int>((c + 1.0f) * (0.5f * kCells)), 0, kCells - 1);
    int k = elevation_start_[static_cast<std::size_t>(t)];
    while (c <= cos_edges_[static_cast<std::size_t>(k)]) ++k;
    return k;
  }
  //! Radial bin of a squared distance d2 >= 0.
  int radial(float d2) const {
    const int t = std::clamp(static_cast<int>(d2 * radial_scale_), 0, kCells - 1);
    int j = radial_start_[static_cast<std::size_t>(t)];
    while (d2 >= r2_edges_[static_cast<std::size_t>(j)]) ++j;
    return std::min(j, radial_bins_ - 1);
  }

  //! The direct counts (the definition).
  int directElevation(float c) const {
    int k = 0;
    for (std::size_t i = 0; i + 1 < cos_edges_.size(); ++i) k += (c <= cos_edges_[i]);
    return k;
  }
  int directRadial(float d2) const {
    int j = 0;
    for (std::size_t i = 0; i + 1 < r2_edges_.size(); ++i) j += (d2 >= r2_edges_[i]);
    return j;
  }
  const std::vector<float>& cosEdges() const { return cos_edges_; }  //!< with the sentinel
  const std::vector<float>& r2Edges() const { return r2_edges_; }    //!< with the sentinel
  float maxR2() const { return r2_max_; }

 private:
  static constexpr int kCells = 512;
  int radial_bins_;
  float r2_max_;
  float radial_scale_ = 0;
  std::vector<float> cos_edges_, r2_edges_;
  std::vector<int> elevation_start_, radial_start_;
};

}  // namespace mop::features::detail
