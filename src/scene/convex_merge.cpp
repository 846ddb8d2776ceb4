#include "mop/scene/convex_merge.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdint>
#include <map>
#include <nanoflann.hpp>
#include <numeric>
#include <optional>

#include "bin_lists.hpp"
#include "cloud_index.hpp"
#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/geometry.hpp"

namespace mop::scene {

void ConvexMergeOptions::validate() const {
  requireField(std::isfinite(connect_radius) && connect_radius > 0,
               "ConvexMergeOptions.connect_radius", connect_radius, "must be > 0 [m]");
  requireField(std::isfinite(normal_radius) && normal_radius > 0,
               "ConvexMergeOptions.normal_radius", normal_radius, "must be > 0 [m]");
  requireField(flat_tolerance_deg >= 0 && flat_tolerance_deg < 90,
               "ConvexMergeOptions.flat_tolerance_deg", flat_tolerance_deg, "must be in [0, 90)");
  requireField(std::isfinite(color_tolerance) && color_tolerance >= 0,
               "ConvexMergeOptions.color_tolerance", color_tolerance, "must be >= 0");
  requireField(std::isfinite(color_edge) && color_edge >= 0, "ConvexMergeOptions.color_edge",
               color_edge, "must be >= 0");
  requireField(min_convex_fraction >= 0 && min_convex_fraction <= 1,
               "ConvexMergeOptions.min_convex_fraction", min_convex_fraction, "must be in [0, 1]");
}

using detail::UnionFind;

std::vector<Eigen::Vector3f> binNormals(const std::vector<Eigen::Vector3f>& c,
                                        const std::vector<float>& w,
                                        const Eigen::Vector3f& viewpoint, double radius) {
  return detail::binNormals(c, w, viewpoint, radius, nullptr);
}

std::vector<int> mergeConvexFragments(const std::vector<Eigen::Vector3f>& c,
                                      const std::vector<float>& w, const std::vector<int>& label,
                                      const Eigen::Vector3f& viewpoint, const ConvexMergeOptions& o,
                                      const std::vector<Eigen::Vector3f>& rgb,
                                      const std::vector<Eigen::Vector3f>* normals) {
  return detail::mergeConvexFragments(c, w, label, viewpoint, o, rgb, normals, nullptr);
}

std::vector<Eigen::Vector3f> detail::binNormals(const std::vector<Eigen::Vector3f>& c,
                                                const std::vector<float>& w,
                                                const Eigen::Vector3f& viewpoint, double radius,
                                                const Neighbours* lists) {
  requireField(std::isfinite(radius) && radius > 0, "binNormals radius", radius, "must be > 0 [m]");
  if (w.size() != c.size())
    throw InvalidArgument("binNormals: bin centres and weights differ in size");
  const std::size_t n = c.size();
  std::vector<Eigen::Vector3f> normal(n, Eigen::Vector3f::Zero());
  if (n == 0) return normal;
  std::optional<Neighbours> own;
  const Neighbours& near = lists ? *lists : own.emplace(c, radius, true);
  // Smallest-eigenvalue direction of the weighted neighbourhood covariance, oriented towards
  // the viewpoint; zero when undetermined.
  for (std::size_t i = 0; i < n; ++i) {
    const auto hits = near[i];
    if (hits.size() < 3) continue;
    // One pass over the neighbours, relative to bin i (the offsets are centimetres, so the
    // second moments in double keep their precision), and the closed-form 3 × 3 eigensolver.
    const Eigen::Vector3d ci = c[i].cast<double>();
    Eigen::Vector3d s1 = Eigen::Vector3d::Zero();
    Eigen::Matrix3d s2 = Eigen::Matrix3d::Zero();
    double sw = 0;
    for (std::uint32_t j : hits) {
      const Eigen::Vector3d d = c[j].cast<double>() - ci;
      s1 += w[j] * d;
      s2.noalias() += w[j] * d * d.transpose();
      sw += w[j];
    }
    const Eigen::Vector3d mean = s1 / sw;
    const Eigen::Matrix3d cov = s2 / sw - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(cov);
    Eigen::Vector3f nrm = es.eigenvectors().col(0).cast<float>();
    if (nrm.dot(viewpoint - c[i]) < 0) nrm = -nrm;
    normal[i] = nrm;
  }
  return normal;
}

std::vector<int> detail::mergeConvexFragments(
    const std::vector<Eigen::Vector3f>& c, const std::vector<float>& w,
    const std::vector<int>& label, const Eigen::Vector3f& viewpoint, const ConvexMergeOptions& o,
    const std::vector<Eigen::Vector3f>& rgb, const std::vector<Eigen::Vector3f>* normals,
    const Neighbours* lists) {
  o.validate();
  const std::size_t n = c.size();
  if (w.size() != n || label.size() != n)
    throw InvalidArgument("mergeConvexFragments: bin centres, weights and labels differ in size");
  if (!rgb.empty() && rgb.size() != n)
    throw InvalidArgument("mergeConvexFragments: bin colours and centres differ in size");
  if (normals && normals->size() != n)
    throw InvalidArgument("mergeConvexFragments: bin normals and centres differ in size");
  const bool colour_cue = !rgb.empty() && o.color_tolerance > 0;
  const float col2 = static_cast<float>(o.color_tolerance * o.color_tolerance);
  const bool colour_edge = !rgb.empty() && o.color_edge > 0;
  const float edge2 = static_cast<float>(o.color_edge * o.color_edge);
  auto chroma = [&](std::size_t i) {
    return Eigen::Vector3f(rgb[i] / std::max(1.0f, rgb[i].sum()));
  };
  std::vector<int> out(n, 0);
  if (n == 0) return out;
  // 1. Normals of the bins.
  std::vector<Eigen::Vector3f> own;
  if (!normals) own = scene::binNormals(c, w, viewpoint, o.normal_radius);
  const std::vector<Eigen::Vector3f>& normal = normals ? *normals : own;

  // 2. Fragments: connected components of each mean-shift cluster.
  std::optional<Neighbours> own_lists;
  const Neighbours& neighbours = lists ? *lists : own_lists.emplace(c, o.connect_radius, false);
  UnionFind frag(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t j : neighbours[i])
      if (j > i && label[j] == label[i]) frag.unite(static_cast<int>(i), static_cast<int>(j));

  // 3. Votes on the boundary between adjacent fragments: convex / flat vs concave.
  const float cos_flat = static_cast<float>(std::cos(deg2rad(o.flat_tolerance_deg)));
  std::map<std::pair<int, int>, std::pair<double, double>> votes;  // (convex, total) weights
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t j : neighbours[i]) {
      if (j <= i) continue;
      const int fi = frag.find(static_cast<int>(i)), fj = frag.find(static_cast<int>(j));
      if (fi == fj) continue;
      auto& v = votes[{std::min(fi, fj), std::max(fi, fj)}];
      const double wt = std::min(w[i], w[j]);
      v.second += wt;
      const Eigen::Vector3f &ni = normal[i], &nj = normal[j];
      if (ni.isZero() || nj.isZero()) continue;  // undetermined: counts against merging
      const bool flat = ni.dot(nj) >= cos_flat;
      const bool convex = (ni - nj).dot(c[i] - c[j]) > 0;
      const bool same_colour = colour_cue && (rgb[i] - rgb[j]).squaredNorm() < col2;
      const bool colour_jump = colour_edge && (chroma(i) - chroma(j)).squaredNorm() > edge2;
      if (colour_jump && o.color_edge_veto) continue;
      if ((flat && !colour_jump) || convex || same_colour) v.first += wt;
    }

  // 4. Merge fragments whose boundary is mostly convex.
  UnionFind merged(n);
  for (std::size_t i = 0; i < n; ++i)
    merged.unite(static_cast<int>(i), frag.find(static_cast<int>(i)));
  for (const auto& [pair, v] : votes)
    if (v.second > 0 && v.first >= o.min_convex_fraction * v.second)
      merged.unite(pair.first, pair.second);

  std::map<int, int> dense;
  for (std::size_t i = 0; i < n; ++i) {
    const int root = merged.find(static_cast<int>(i));
    auto it = dense.emplace(root, static_cast<int>(dense.size())).first;
    out[i] = it->second;
  }
  return out;
}

}  // namespace mop::scene
