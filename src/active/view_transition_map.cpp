#include "mop/active/view_transition_map.hpp"

#include <algorithm>
#include <limits>
#include <tuple>

#include "mop/core/error.hpp"

namespace mop::active {

ViewTransitionMap::ViewTransitionMap(const ObjectModel& model)
    : name_(model.name), keyframes_(model.keyframes) {
  const int n = size();
  if (n == 0) throw InvalidArgument("ViewTransitionMap " + name_ + ": no keyframes");
  const auto dof = keyframes_[0].joints.size();
  for (const auto& k : keyframes_)
    if (k.joints.size() != dof || dof == 0)
      throw InvalidArgument("ViewTransitionMap " + name_ +
                            ": every keyframe needs a joint state of the same size");
  vtm_.assign(n, std::vector<Eigen::VectorXd>(n, Eigen::VectorXd::Zero(dof)));
  // Eq. (5): recorded transitions between consecutive keyframes, stored at VTM(i-1, i).
  for (int i = 1; i < n; ++i) vtm_[i - 1][i] = keyframes_[i].joints - keyframes_[i - 1].joints;
  // Eq. (6): VTM(k, l) = VTM(k, l-1) + VTM(l-1, l), filling the upper triangle by span length.
  // (The printed recurrence writes VTM(k+1, l) for the second term, which double-counts the
  // middle; composing with the last single step is the concatenation the text describes.)
  for (int span = 2; span < n; ++span)
    for (int k = 0; k + span < n; ++k) {
      const int l = k + span;
      vtm_[k][l] = vtm_[k][l - 1] + vtm_[l - 1][l];
    }
}

Eigen::VectorXd ViewTransitionMap::transition(int i, int j) const {
  if (i < 0 || j < 0 || i >= size() || j >= size())
    throw InvalidArgument("ViewTransitionMap::transition: index out of range");
  if (i == j) return Eigen::VectorXd::Zero(vtm_[0][0].size());
  return i < j ? vtm_[i][j] : Eigen::VectorXd(-vtm_[j][i]);
}

std::pair<int, double> ViewTransitionMap::match(const Eigen::VectorXf& f) const {
  int best = -1;
  double bd = std::numeric_limits<double>::infinity();
  for (int i = 0; i < size(); ++i) {
    const double d = (keyframes_[i].feature - f).norm();  // Eq. (7)
    if (d < bd) {
      bd = d;
      best = i;
    }
  }
  return {best, bd};
}

std::optional<VtmQuery> queryVtm(const std::vector<ViewTransitionMap>& maps,
                                 const Eigen::VectorXf& feature, const Eigen::VectorXd& joints,
                                 const JointLimits& limits, double match_threshold,
                                 double min_motion, Rng& rng, int exclude_object) {
  // Candidates ordered by match distance; the first one with a valid transition wins.
  std::vector<std::tuple<double, int, int>> cands;
  for (int o = 0; o < static_cast<int>(maps.size()); ++o) {
    if (o == exclude_object) continue;
    const auto [kf, d] = maps[o].match(feature);
    if (d <= match_threshold) cands.emplace_back(d, o, kf);
  }
  std::sort(cands.begin(), cands.end());
  for (const auto& [d, o, kf] : cands) {
    std::vector<int> targets;
    for (int t = 0; t < maps[o].size(); ++t) {
      if (t == kf) continue;
      const Eigen::VectorXd m = maps[o].transition(kf, t);
      if (m.norm() >= min_motion && limits.contains(joints + m)) targets.push_back(t);
    }
    if (targets.empty()) continue;
    VtmQuery q;
    q.object = o;
    q.matched = kf;
    q.target = targets[rng.uniformInt(0, static_cast<int>(targets.size()) - 1)];
    q.match_distance = d;
    q.motion = maps[o].transition(kf, q.target);
    return q;
  }
  return std::nullopt;
}

}  // namespace mop::active
