#pragma once
//! \file exploration.hpp
//! Learning a new object by exploring its view sphere (sec. 3.4, Eq. 15–17): the next target is
//! the candidate viewpoint that is close to the current one but least seen so far.

#include <vector>

#include "mop/active/view_sphere.hpp"

namespace mop::active {

struct ExplorationOptions {
  //! α of Eq. (16): high = coarse, fast exploration; low = careful, slow.
  double alpha = 0.7;
  double field_of_view = deg2rad(30.0);  //!< fov of Eq. (17) [rad]
  double candidate_step = deg2rad(5.0);  //!< spacing of candidate viewpoints [rad]
  ViewRegion region;                     //!< where the arm can bring the object
  void validate() const;
};

class ViewSphereExplorer {
 public:
  explicit ViewSphereExplorer(const ExplorationOptions& options = {});
  //! Marks a viewpoint as visited (V of Eq. 17).
  void visit(const Viewpoint& v) { visited_.push_back(v); }
  //! τ(ϕ) of Eq. (17): 1 for a viewpoint seen exactly, 0 for one farther than fov from all.
  double seenness(const Viewpoint& v) const;
  //! ϕ_{t+1} of Eq. (15). Eq. (16) prints α τ(ϕ') · (1 − α) Φ⟨ϕ', ϕ_t⟩; a product would be
  //! minimised by any unseen view regardless of distance, so we use the weighted sum
  //! α τ(ϕ') + (1 − α) Φ⟨ϕ', ϕ_t⟩ / π, which has the behaviour the text describes.
  Viewpoint next(const Viewpoint& current) const;
  //! Fraction of the region's candidate grid with τ > 0.5 (coverage of the exploration).
  double coverage() const;
  const std::vector<Viewpoint>& visited() const { return visited_; }

 private:
  ExplorationOptions options_;
  std::vector<Viewpoint> candidates_;
  std::vector<Viewpoint> visited_;
};

}  // namespace mop::active
