#include "mop/scene/footprint_split.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "cloud_index.hpp"
#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/geometry.hpp"

namespace mop::scene {

void FootprintSplitOptions::validate() const {
  requireField(cell > 0 && cell < 0.1, "FootprintSplitOptions.cell", cell, "must be in (0, 0.1)");
  requireField(min_defect_depth > 0, "FootprintSplitOptions.min_defect_depth", min_defect_depth,
               "must be > 0");
  requireField(max_solidity > 0 && max_solidity <= 1, "FootprintSplitOptions.max_solidity",
               max_solidity, "must be in (0, 1]");
  requireField(neck_ratio >= 0 && neck_ratio < 1, "FootprintSplitOptions.neck_ratio", neck_ratio,
               "must be in [0, 1)");
  requireField(neck_min_concave >= 0 && neck_min_concave <= 1,
               "FootprintSplitOptions.neck_min_concave", neck_min_concave, "must be in [0, 1]");
  requireField(neck_max_part_concave > 0 && neck_max_part_concave <= 1,
               "FootprintSplitOptions.neck_max_part_concave", neck_max_part_concave,
               "must be in (0, 1]");
  requireField(std::isfinite(connect_radius) && connect_radius > 0,
               "FootprintSplitOptions.connect_radius", connect_radius, "must be > 0 [m]");
  requireField(std::isfinite(normal_radius) && normal_radius > 0,
               "FootprintSplitOptions.normal_radius", normal_radius, "must be > 0 [m]");
  requireField(flat_tolerance_deg >= 0 && flat_tolerance_deg < 90,
               "FootprintSplitOptions.flat_tolerance_deg", flat_tolerance_deg,
               "must be in [0, 90) [deg]");
  requireField(min_part_bins >= 1, "FootprintSplitOptions.min_part_bins", min_part_bins,
               "must be >= 1");
}

namespace {

//! The neck along the footprint's major axis: slices of `cell` across the principal axis of the
//! bins' (x, y); the width of a slice is its extent along the minor axis. Returns the slice
//! position of an interior minimum narrower than `ratio` × the smaller of the widest slices on
//! either side, with `min_bins` on both sides, or NaN. (Two touching cans: their footprint is
//! two discs, widest at the centres, a point at the contact.)
float neckAlongMajorAxis(const std::vector<Eigen::Vector2f>& p, float cell, float ratio,
                         int min_bins, Eigen::Vector2f& mean, Eigen::Vector2f& axis) {
  mean = Eigen::Vector2f::Zero();
  for (const auto& q : p) mean += q;
  mean /= static_cast<float>(p.size());
  Eigen::Matrix2f cov = Eigen::Matrix2f::Zero();
  for (const auto& q : p) cov += (q - mean) * (q - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2f> es(cov);
  axis = es.eigenvectors().col(1);
  const Eigen::Vector2f minor = es.eigenvectors().col(0);
  float t0 = 1e9f, t1 = -1e9f;
  for (const auto& q : p)
    t0 = std::min(t0, (q - mean).dot(axis)), t1 = std::max(t1, (q - mean).dot(axis));
  const int n = static_cast<int>((t1 - t0) / cell) + 1;
  if (n < 5) return std::numeric_limits<float>::quiet_NaN();
  std::vector<float> lo(n, 1e9f), hi(n, -1e9f);
  std::vector<int> count(n, 0);
  for (const auto& q : p) {
    const int k = std::min(n - 1, static_cast<int>(((q - mean).dot(axis) - t0) / cell));
    const float m = (q - mean).dot(minor);
    lo[k] = std::min(lo[k], m), hi[k] = std::max(hi[k], m);
    ++count[k];
  }
  std::vector<float> width(n, 0);
  for (int k = 0; k < n; ++k) width[k] = count[k] ? hi[k] - lo[k] : 0;
  int best = -1;
  float best_ratio = ratio;
  int before = 0;
  for (int k = 1; k + 1 < n; ++k) {
    before += count[k - 1];
    const float left = *std::max_element(width.begin(), width.begin() + k);
    const float right = *std::max_element(width.begin() + k + 1, width.end());
    const int after = static_cast<int>(p.size()) - before - count[k];
    if (before < min_bins || after < min_bins || count[k] == 0)
      continue;  // an empty slice is sampling, not a neck
    const float r = width[k] / std::max(1e-6f, std::min(left, right));
    if (r < best_ratio) best_ratio = r, best = k;
  }
  return best < 0 ? std::numeric_limits<float>::quiet_NaN() : t0 + (best + 0.5f) * cell;
}

//! The LCCP view of a neck cut (side[k]: bin k's side of the cut): the share of concave pairs
//! among the bin pairs closer than `radius` across the cut (`across`), and, for each side, the
//! share of concave pairs among its own curved (non-flat) pairs (`inside[0|1]`). 0 without pairs.
struct CutConcavity {
  double across = 0;
  double inside[2] = {0, 0};
};
CutConcavity cutConcavity(const std::vector<Eigen::Vector3f>& c,
                          const std::vector<Eigen::Vector3f>& normal,
                          const std::vector<std::size_t>& bins, const std::vector<char>& side,
                          double radius, double flat_tolerance_deg) {
  std::vector<Eigen::Vector3f> pts;
  for (std::size_t i : bins) pts.push_back(c[i]);
  detail::Points adaptor{&pts};
  detail::Tree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  nanoflann::SearchParams params;
  params.sorted = false;
  std::vector<std::pair<std::uint32_t, float>> hits;
  const float r2 = static_cast<float>(radius * radius);
  const float cos_flat = static_cast<float>(std::cos(deg2rad(flat_tolerance_deg)));
  double concave[3] = {0, 0, 0}, total[3] = {0, 0, 0};  // side 0, side 1, across
  for (std::size_t a = 0; a < pts.size(); ++a) {
    hits.clear();
    tree.radiusSearch(pts[a].data(), r2, hits, params);
    for (const auto& h : hits) {
      if (h.first <= a) continue;
      const Eigen::Vector3f &na = normal[bins[a]], &nb = normal[bins[h.first]];
      if (na.isZero() || nb.isZero()) continue;
      const bool flat = na.dot(nb) >= cos_flat;
      const bool is_concave = !flat && (na - nb).dot(pts[a] - pts[h.first]) < 0;
      const int k = side[a] != side[h.first] ? 2 : side[a];
      if (flat && k < 2) continue;  // within a side only the curved pairs tell its shape
      total[k] += 1;
      concave[k] += is_concave;
    }
  }
  CutConcavity r;
  r.across = total[2] > 0 ? concave[2] / total[2] : 0.0;
  for (int k = 0; k < 2; ++k) r.inside[k] = total[k] > 0 ? concave[k] / total[k] : 0.0;
  return r;
}

}  // namespace

std::vector<int> splitAtFootprintNecks(const std::vector<Eigen::Vector3f>& c,
                                       const std::vector<int>& label,
                                       const FootprintSplitOptions& o,
                                       const std::vector<Eigen::Vector3f>& normal) {
  o.validate();
  if (c.size() != label.size())
    throw InvalidArgument("splitAtFootprintNecks: bin centres and labels differ in size");
  const bool concave_check = o.neck_ratio > 0 && o.neck_min_concave > 0;
  if (concave_check && normal.size() != c.size())
    throw InvalidArgument(
        "splitAtFootprintNecks: neck_min_concave > 0 needs a normal for every bin centre");
  std::vector<int> out = label;
  int next = 0;
  for (int l : label) next = std::max(next, l + 1);
  std::vector<std::vector<std::size_t>> members(static_cast<std::size_t>(next));
  for (std::size_t i = 0; i < label.size(); ++i)
    members[static_cast<std::size_t>(label[i])].push_back(i);
  for (const auto& bins : members) {
    if (static_cast<int>(bins.size()) < 2 * o.min_part_bins) continue;
    if (o.neck_ratio > 0) {  // a neck across the major axis (touching round objects)
      std::vector<Eigen::Vector2f> p;
      for (std::size_t i : bins) p.push_back(c[i].head<2>());
      Eigen::Vector2f mean, axis;
      const float t =
          neckAlongMajorAxis(p, static_cast<float>(o.cell), static_cast<float>(o.neck_ratio),
                             o.min_part_bins, mean, axis);
      if (std::isfinite(t)) {
        std::vector<char> side(bins.size());
        for (std::size_t k = 0; k < bins.size(); ++k)
          side[k] = (c[bins[k]].head<2>() - mean).dot(axis) > t;
        bool cut = true;
        if (concave_check) {
          const CutConcavity cc =
              cutConcavity(c, normal, bins, side, o.connect_radius, o.flat_tolerance_deg);
          // A concave crease between two convex parts, not a concave part (a cup's inside).
          cut = cc.across >= o.neck_min_concave && cc.inside[0] < o.neck_max_part_concave &&
                cc.inside[1] < o.neck_max_part_concave;
        }
        if (cut) {
          for (std::size_t k = 0; k < bins.size(); ++k)
            if (side[k]) out[bins[k]] = next;
          ++next;
          continue;
        }
      }
    }
    // Rasterise the footprint (table x, y), closed by one cell.
    float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
    for (std::size_t i : bins) {
      x0 = std::min(x0, c[i].x()), y0 = std::min(y0, c[i].y());
      x1 = std::max(x1, c[i].x()), y1 = std::max(y1, c[i].y());
    }
    const float cell = static_cast<float>(o.cell);
    const int W = static_cast<int>((x1 - x0) / cell) + 5,
              H = static_cast<int>((y1 - y0) / cell) + 5;
    if (W * H > 400 * 400) continue;
    cv::Mat img(H, W, CV_8UC1, cv::Scalar(0));
    auto cellOf = [&](const Eigen::Vector3f& p) {
      return cv::Point(static_cast<int>((p.x() - x0) / cell) + 2,
                       static_cast<int>((p.y() - y0) / cell) + 2);
    };
    for (std::size_t i : bins) img.at<std::uint8_t>(cellOf(c[i])) = 255;
    cv::morphologyEx(img, img, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(img, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    if (contours.empty()) continue;
    const auto& outline = *std::max_element(
        contours.begin(), contours.end(),
        [](const auto& a, const auto& b) { return cv::contourArea(a) < cv::contourArea(b); });
    if (outline.size() < 8) continue;
    std::vector<int> hull;
    cv::convexHull(outline, hull, false, false);
    std::vector<cv::Point> hull_points;
    for (int h : hull) hull_points.push_back(outline[static_cast<std::size_t>(h)]);
    const double hull_area = cv::contourArea(hull_points);
    if (hull_area <= 0 || cv::contourArea(outline) / hull_area >= o.max_solidity) continue;
    std::sort(hull.begin(), hull.end());  // convexityDefects wants a monotonic hull
    std::vector<cv::Vec4i> defects;
    try {
      cv::convexityDefects(outline, hull, defects);
    } catch (const cv::Exception&) {
      continue;  // self-intersecting outline: leave the cluster alone
    }
    std::sort(defects.begin(), defects.end(),
              [](const cv::Vec4i& a, const cv::Vec4i& b) { return a[3] > b[3]; });
    const double min_depth =
        o.min_defect_depth / o.cell * 256.0;  // convexityDefects: depth × 256 [px]
    if (defects.size() < 2 || defects[1][3] < min_depth) continue;
    const cv::Point a = outline[static_cast<std::size_t>(defects[0][2])],
                    b = outline[static_cast<std::size_t>(defects[1][2])];
    // The two necks must face each other: the cut is shorter than the footprint is wide.
    const double cut = cv::norm(a - b);
    if (cut < 1.0 || cut > 0.8 * std::max(W, H)) continue;
    std::vector<std::size_t> side;
    for (std::size_t i : bins) {
      const cv::Point p = cellOf(c[i]);
      const double cross = double(b.x - a.x) * (p.y - a.y) - double(b.y - a.y) * (p.x - a.x);
      if (cross > 0) side.push_back(i);
    }
    if (static_cast<int>(side.size()) < o.min_part_bins ||
        static_cast<int>(bins.size() - side.size()) < o.min_part_bins)
      continue;
    for (std::size_t i : side) out[i] = next;
    ++next;
  }
  return out;
}

}  // namespace mop::scene
