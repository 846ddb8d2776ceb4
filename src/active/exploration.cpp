#include "mop/active/exploration.hpp"

#include <algorithm>

#include "mop/core/check.hpp"

namespace mop::active {

void ExplorationOptions::validate() const {
  requireField(alpha >= 0 && alpha <= 1, "ExplorationOptions.alpha", alpha, "must be in [0, 1]");
  requireField(field_of_view > 0, "ExplorationOptions.field_of_view", field_of_view, "must be > 0");
  requireField(candidate_step > 0, "ExplorationOptions.candidate_step", candidate_step,
               "must be > 0");
  region.validate();
}

ViewSphereExplorer::ViewSphereExplorer(const ExplorationOptions& options) : options_(options) {
  options_.validate();
  candidates_ = options_.region.grid(options_.candidate_step);
}

double ViewSphereExplorer::seenness(const Viewpoint& v) const {
  double best = 0;
  for (const auto& u : visited_)
    best = std::max(best, 1.0 - angleBetween(v, u) / options_.field_of_view);
  return best;
}

Viewpoint ViewSphereExplorer::next(const Viewpoint& current) const {
  double best = 1e300;
  Viewpoint target = current;
  for (const auto& c : candidates_) {
    const double e =
        options_.alpha * seenness(c) + (1 - options_.alpha) * angleBetween(c, current) / kPi;
    if (e < best) {
      best = e;
      target = c;
    }
  }
  return target;
}

double ViewSphereExplorer::coverage() const {
  if (candidates_.empty()) return 0;
  std::size_t n = 0;
  for (const auto& c : candidates_)
    if (seenness(c) > 0.5) ++n;
  return static_cast<double>(n) / candidates_.size();
}

}  // namespace mop::active
