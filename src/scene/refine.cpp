#include "mop/scene/refine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <nanoflann.hpp>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>

#include "bin_lists.hpp"
#include "cloud_index.hpp"
#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/geometry.hpp"

namespace mop::scene {

void SupportSplitOptions::validate() const {
  requireField(std::isfinite(min_support_height) && min_support_height >= 0,
               "SupportSplitOptions.min_support_height", min_support_height, "must be >= 0 [m]");
  requireField(horizontal_tolerance_deg > 0 && horizontal_tolerance_deg < 90,
               "SupportSplitOptions.horizontal_tolerance_deg", horizontal_tolerance_deg,
               "must be in (0, 90) [deg]");
  requireField(std::isfinite(face_thickness) && face_thickness > 0,
               "SupportSplitOptions.face_thickness", face_thickness, "must be > 0 [m]");
  requireField(std::isfinite(connect_radius) && connect_radius > 0,
               "SupportSplitOptions.connect_radius", connect_radius, "must be > 0 [m]");
  requireField(std::isfinite(normal_radius) && normal_radius > 0,
               "SupportSplitOptions.normal_radius", normal_radius, "must be > 0 [m]");
  requireField(std::isfinite(clearance) && clearance >= 0, "SupportSplitOptions.clearance",
               clearance, "must be >= 0 [m]");
  requireField(min_face_bins >= 3, "SupportSplitOptions.min_face_bins", min_face_bins,
               "must be >= 3");
  requireField(min_part_bins >= 1, "SupportSplitOptions.min_part_bins", min_part_bins,
               "must be >= 1");
  requireField(min_inside_fraction > 0 && min_inside_fraction <= 1,
               "SupportSplitOptions.min_inside_fraction", min_inside_fraction, "must be in (0, 1]");
}

void ContainerMergeOptions::validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  requireField(positive(connect_radius), "ContainerMergeOptions.connect_radius", connect_radius,
               "must be > 0 [m]");
  requireField(positive(normal_radius), "ContainerMergeOptions.normal_radius", normal_radius,
               "must be > 0 [m]");
  requireField(flat_tolerance_deg >= 0 && flat_tolerance_deg < 90,
               "ContainerMergeOptions.flat_tolerance_deg", flat_tolerance_deg,
               "must be in [0, 90) [deg]");
  requireField(min_concave_fraction > 0 && min_concave_fraction <= 1,
               "ContainerMergeOptions.min_concave_fraction", min_concave_fraction,
               "must be in (0, 1]");
  requireField(min_curved_pairs >= 1, "ContainerMergeOptions.min_curved_pairs", min_curved_pairs,
               "must be >= 1");
  requireField(positive(bridge_radius), "ContainerMergeOptions.bridge_radius", bridge_radius,
               "must be > 0 [m]");
  requireField(min_bridge_pairs >= 1, "ContainerMergeOptions.min_bridge_pairs", min_bridge_pairs,
               "must be >= 1");
  requireField(positive(rim_tolerance), "ContainerMergeOptions.rim_tolerance", rim_tolerance,
               "must be > 0 [m]");
  requireField(std::isfinite(span_tolerance) && span_tolerance >= 0,
               "ContainerMergeOptions.span_tolerance", span_tolerance, "must be >= 0 [m]");
  requireField(std::isfinite(min_points) && min_points >= 0, "ContainerMergeOptions.min_points",
               min_points, "must be >= 0 [points]");
}

namespace {

using detail::Points;
using detail::Tree;
using detail::UnionFind;

//! Labels renumbered 0..k-1 in order of first appearance.
std::vector<int> dense(const std::vector<int>& labels) {
  std::map<int, int> id;
  std::vector<int> out(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i)
    out[i] = id.emplace(labels[i], static_cast<int>(id.size())).first->second;
  return out;
}

void checkSizes(const char* fn, std::size_t n, std::size_t a, std::size_t b) {
  if (a != n || b != n)
    throw InvalidArgument(std::string(fn) + ": per-bin inputs differ in size (" +
                          std::to_string(n) + " centres, " + std::to_string(a) + ", " +
                          std::to_string(b) + ")");
}

}  // namespace

std::vector<int> splitAtSupportFaces(const std::vector<Eigen::Vector3f>& c,
                                     const std::vector<Eigen::Vector3f>& normal,
                                     const std::vector<float>& w, const std::vector<int>& labels,
                                     const SupportSplitOptions& o) {
  return detail::splitAtSupportFaces(c, normal, w, labels, o, nullptr);
}

std::vector<int> mergeContainerParts(const std::vector<Eigen::Vector3f>& c,
                                     const std::vector<Eigen::Vector3f>& normal,
                                     const std::vector<float>& w, const std::vector<int>& labels,
                                     const ContainerMergeOptions& o) {
  return detail::mergeContainerParts(c, normal, w, labels, o, nullptr);
}

namespace {
// The weight-averaged height of the bins [m].
double weightedHeight(const std::vector<int>& bins, const std::vector<Eigen::Vector3f>& c,
                      const std::vector<float>& w) {
  double zw = 0, sw = 0;
  for (int b : bins) {
    zw += w[b] * c[b].z();
    sw += w[b];
  }
  return zw / sw;
}
}  // namespace

std::vector<int> detail::splitAtSupportFaces(const std::vector<Eigen::Vector3f>& c,
                                             const std::vector<Eigen::Vector3f>& normal,
                                             const std::vector<float>& w,
                                             const std::vector<int>& labels,
                                             const SupportSplitOptions& o,
                                             const Neighbours* lists) {
  o.validate();
  const std::size_t n = c.size();
  checkSizes("splitAtSupportFaces", n, normal.size(), w.size());
  checkSizes("splitAtSupportFaces", n, labels.size(), n);
  std::vector<int> out = labels;
  if (n == 0) return out;
  std::optional<Neighbours> own;
  const Neighbours& nb = lists ? *lists : own.emplace(c, o.connect_radius, false);
  const float cos_h = static_cast<float>(std::cos(deg2rad(o.horizontal_tolerance_deg)));
  std::vector<char> horizontal(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    horizontal[i] =
        !normal[i].isZero() && std::abs(normal[i].z()) >= cos_h && c[i].z() >= o.min_support_height;

  // 1. Support faces: connected horizontal bins of one cluster at one height.
  UnionFind face(n);
  for (std::size_t i = 0; i < n; ++i)
    if (horizontal[i])
      for (std::uint32_t j : nb[i])
        if (horizontal[j] && labels[j] == labels[i] &&
            std::abs(c[j].z() - c[i].z()) <= o.face_thickness)
          face.unite(static_cast<int>(i), static_cast<int>(j));
  std::map<int, std::vector<int>> faces;
  for (std::size_t i = 0; i < n; ++i)
    if (horizontal[i]) faces[face.find(static_cast<int>(i))].push_back(static_cast<int>(i));
  struct Face {
    double height;
    std::vector<int> bins;
  };
  std::vector<Face> pieces;
  for (auto& [root, bins] : faces) {
    if (bins.size() < 3) continue;  // single horizontal bins: noise
    pieces.push_back({weightedHeight(bins, c, w), std::move(bins)});
  }
  // A face that an object stands on is seen in pieces (left and right of it, a ring around
  // it): the pieces of one cluster at one height are one support face.
  UnionFind same_face(pieces.size());
  for (std::size_t a = 0; a < pieces.size(); ++a)
    for (std::size_t b = a + 1; b < pieces.size(); ++b)
      if (labels[pieces[a].bins.front()] == labels[pieces[b].bins.front()] &&
          std::abs(pieces[a].height - pieces[b].height) <= o.face_thickness)
        same_face.unite(static_cast<int>(a), static_cast<int>(b));
  std::map<int, Face> grouped;
  for (std::size_t a = 0; a < pieces.size(); ++a) {
    Face& g = grouped[same_face.find(static_cast<int>(a))];
    g.bins.insert(g.bins.end(), pieces[a].bins.begin(), pieces[a].bins.end());
  }
  std::vector<Face> list;
  for (auto& [root, g] : grouped) {
    if (static_cast<int>(g.bins.size()) < o.min_face_bins) continue;
    list.push_back({weightedHeight(g.bins, c, w), std::move(g.bins)});
  }
  // Highest first: a stack of three splits off its top object, then the middle one.
  std::stable_sort(list.begin(), list.end(),
                   [](const Face& a, const Face& b) { return a.height > b.height; });

  int next_label = *std::max_element(out.begin(), out.end()) + 1;
  for (std::size_t f = 0; f < list.size(); ++f) {
    const Face& F = list[f];
    const int L = out[F.bins.front()];
    std::vector<cv::Point2f> xy, hull;
    for (int b : F.bins) xy.emplace_back(c[b].x(), c[b].y());
    cv::convexHull(xy, hull);
    // 2. Connected parts of the cluster above the face.
    std::vector<int> upper;
    for (std::size_t i = 0; i < n; ++i)
      if (out[i] == L && c[i].z() > F.height + o.clearance) upper.push_back(static_cast<int>(i));
    if (upper.empty()) continue;
    UnionFind part(n);
    std::vector<char> is_upper(n, 0);
    for (int i : upper) is_upper[i] = 1;
    for (int i : upper)
      for (std::uint32_t j : nb[i])
        if (is_upper[j]) part.unite(i, static_cast<int>(j));
    std::map<int, std::vector<int>> parts;
    for (int i : upper) parts[part.find(i)].push_back(i);
    for (auto& [root, bins] : parts) {
      if (static_cast<int>(bins.size()) < o.min_part_bins) continue;
      // 3. Mostly over the face (its convex hull, widened by one neighbour distance)?
      double inside = 0, total = 0;
      for (int b : bins) {
        total += w[b];
        if (cv::pointPolygonTest(hull, cv::Point2f(c[b].x(), c[b].y()), true) >= -o.connect_radius)
          inside += w[b];
      }
      if (inside < o.min_inside_fraction * total) continue;
      const int id = next_label++;
      for (int b : bins) out[b] = id;
      // 4. Its lowest part: non-horizontal bins between the face and the clearance, reached from
      //    the part through neighbours.
      std::vector<int> frontier = bins;
      while (!frontier.empty()) {
        std::vector<int> next;
        for (int i : frontier)
          for (std::uint32_t j : nb[i])
            if (out[j] == L && !horizontal[j] && c[j].z() > F.height + o.face_thickness / 2 &&
                c[j].z() <= F.height + o.clearance) {
              out[j] = id;
              next.push_back(static_cast<int>(j));
            }
        frontier.swap(next);
      }
    }
  }
  return dense(out);
}

using Vectors = std::vector<Eigen::Vector3f>;

std::vector<int> detail::mergeContainerParts(const Vectors& c, const Vectors& normal,
                                             const std::vector<float>& w,
                                             const std::vector<int>& labels,
                                             const ContainerMergeOptions& o,
                                             const Neighbours* lists) {
  o.validate();
  const std::size_t n = c.size();
  checkSizes("mergeContainerParts", n, normal.size(), w.size());
  checkSizes("mergeContainerParts", n, labels.size(), n);
  if (n == 0) return {};
  const std::vector<int> l = dense(labels);
  const int k = *std::max_element(l.begin(), l.end()) + 1;
  std::vector<float> top(k, -std::numeric_limits<float>::infinity());
  std::vector<float> xmin(k, std::numeric_limits<float>::infinity()),
      xmax(k, -std::numeric_limits<float>::infinity());
  std::vector<double> size(k, 0), concave(k, 0), convex(k, 0), ysum(k, 0);
  for (std::size_t i = 0; i < n; ++i) {
    top[l[i]] = std::max(top[l[i]], c[i].z());
    xmin[l[i]] = std::min(xmin[l[i]], c[i].x());
    xmax[l[i]] = std::max(xmax[l[i]], c[i].x());
    size[l[i]] += w[i];
    ysum[l[i]] += w[i] * c[i].y();
  }
  // 1. Curvature sign of every cluster: concave vs convex non-flat neighbour pairs.
  const float cos_flat = static_cast<float>(std::cos(deg2rad(o.flat_tolerance_deg)));
  std::optional<Neighbours> own;
  const Neighbours& near = lists ? *lists : own.emplace(c, o.connect_radius, false);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t j : near[i]) {
      if (j <= i || l[j] != l[i] || normal[i].isZero() || normal[j].isZero()) continue;
      if (normal[i].dot(normal[j]) >= cos_flat) continue;
      ((normal[i] - normal[j]).dot(c[i] - c[j]) < 0 ? concave : convex)[l[i]] += 1;
    }
  // 2. Bin pairs across the gap between clusters, counted from the bins of the clusters that
  // can be an inside (curved, concave, large enough): the only pairs (a, b) looked up below.
  std::vector<char> inside(static_cast<std::size_t>(k), 0);
  for (int a = 0; a < k; ++a) {
    const double curved = concave[a] + convex[a];
    inside[a] = !(size[a] < o.min_points || curved < o.min_curved_pairs ||
                  concave[a] < o.min_concave_fraction * curved);
  }
  UnionFind merged(static_cast<std::size_t>(k));
  if (std::find(inside.begin(), inside.end(), 1) == inside.end()) return l;  // nothing merges
  std::vector<char> from(n, 0);
  for (std::size_t i = 0; i < n; ++i) from[i] = inside[l[i]];
  const detail::Neighbours bridge(c, o.bridge_radius, false, &from);
  std::map<std::pair<int, int>, int> across;
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t j : bridge[i])
      if (l[j] != l[i]) ++across[{l[i], l[j]}];
  for (int a = 0; a < k; ++a) {
    if (!inside[a]) continue;
    int best = -1, best_pairs = o.min_bridge_pairs - 1;
    for (const auto& [ab, count] : across) {
      if (ab.first != a || size[ab.second] < o.min_points) continue;
      const int b = ab.second;
      if (std::abs(top[b] - top[a]) > o.rim_tolerance) continue;
      // The outside is in front (smaller table y) and spans the inside across the view.
      if (ysum[b] / size[b] >= ysum[a] / size[a]) continue;
      if (xmin[b] > xmin[a] + o.span_tolerance || xmax[b] < xmax[a] - o.span_tolerance) continue;
      if (count > best_pairs) {
        best = ab.second;
        best_pairs = count;
      }
    }
    if (best >= 0) merged.unite(a, best);
  }
  std::vector<int> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = merged.find(l[i]);
  return dense(out);
}

}  // namespace mop::scene
