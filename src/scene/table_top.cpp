#include "mop/scene/table_top.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>

#include "bin_lists.hpp"
#include "mop/core/check.hpp"
#include "mop/core/error.hpp"

namespace mop::scene {

void RegionOfInterest::validate() const {
  requireField(std::isfinite(size_x) && size_x > 0, "RegionOfInterest.size_x", size_x,
               "must be > 0 [m]");
  requireField(std::isfinite(size_y) && size_y > 0, "RegionOfInterest.size_y", size_y,
               "must be > 0 [m]");
  requireField(std::isfinite(min_height) && min_height >= 0, "RegionOfInterest.min_height",
               min_height, "must be >= 0 [m]");
  requireField(std::isfinite(max_height) && max_height > min_height, "RegionOfInterest.max_height",
               max_height, "must be > min_height [m]");
  requireField(center.allFinite(), "RegionOfInterest.center", center.transpose(),
               "must be finite [m]");
}

bool RegionOfInterest::contains(const Eigen::Vector3d& p) const {
  return std::abs(p.x() - center.x()) <= size_x / 2 && std::abs(p.y() - center.y()) <= size_y / 2 &&
         p.z() > min_height && p.z() <= max_height;
}

TableTopOptions TableTopOptions::dissertation() {
  TableTopOptions o;
  o.mean_shift = MeanShiftOptions{};      // 8 cm
  o.convex_merge = ConvexMergeOptions{};  // off, and without the colour edge when turned on
  o.support_split.enabled = o.container_merge.enabled = o.footprint_split.enabled = false;
  return o;
}

TableTopOptions applyPlainAndCues(TableTopOptions o, bool plain, bool cues,
                                  const std::function<bool(const std::string&)>& given) {
  if (plain) {
    const TableTopOptions d = TableTopOptions::dissertation();
    if (!given("bandwidth")) o.mean_shift.bandwidth = d.mean_shift.bandwidth;
    if (!given("color-edge")) o.convex_merge.color_edge = d.convex_merge.color_edge;
    if (!cues && !given("convex-merge")) o.convex_merge.enabled = false;
    if (!cues && !given("support-split")) o.support_split.enabled = false;
    if (!cues && !given("container-merge")) o.container_merge.enabled = false;
    if (!given("footprint-split")) o.footprint_split.enabled = false;
  }
  if (cues) o.convex_merge.enabled = o.support_split.enabled = o.container_merge.enabled = true;
  return o;
}

void TableTopOptions::validate() const {
  plane.validate();
  roi.validate();
  mean_shift.validate();
  convex_merge.validate();
  support_split.validate();
  container_merge.validate();
  footprint_split.validate();
  requireField(min_cluster_points >= 1, "TableTopOptions.min_cluster_points", min_cluster_points,
               "must be >= 1");
}

Json toJson(const TableTopOptions& o) {
  return {{"bandwidth", o.mean_shift.bandwidth},
          {"kernel", toString(o.mean_shift.kernel)},
          {"bin_size", o.mean_shift.bin_size},
          {"seed_spacing", o.mean_shift.seed_spacing},
          {"min_points", o.min_cluster_points},
          {"plane_threshold", o.plane.distance_threshold},
          {"roi", {o.roi.size_x, o.roi.size_y, o.roi.min_height, o.roi.max_height}},
          {"seed", o.plane.seed},
          {"convex_merge", o.convex_merge.enabled},
          {"color_tolerance", o.convex_merge.color_tolerance},
          {"connect_radius", o.convex_merge.connect_radius},
          {"normal_radius", o.convex_merge.normal_radius},
          {"flat_tolerance_deg", o.convex_merge.flat_tolerance_deg},
          {"min_convex_fraction", o.convex_merge.min_convex_fraction},
          {"color_edge", o.convex_merge.color_edge},
          {"color_edge_veto", o.convex_merge.color_edge_veto},
          {"support_split", o.support_split.enabled},
          {"support_min_height", o.support_split.min_support_height},
          {"container_merge", o.container_merge.enabled},
          {"container_gap", o.container_merge.bridge_radius},
          {"footprint_split", o.footprint_split.enabled},
          {"footprint_neck", o.footprint_split.neck_ratio},
          {"footprint_neck_concave", o.footprint_split.neck_min_concave}};
}

TableTopOptions tableTopOptionsFromJson(const Json& j, const std::string& where) {
  TableTopOptions o;
  o.mean_shift.bandwidth = requireJson<double>(j, "bandwidth", where);
  try {
    o.mean_shift.kernel = meanShiftKernelFromString(requireJson<std::string>(j, "kernel", where));
  } catch (const InvalidArgument& e) {
    throw IoError(where, std::string("field 'kernel': ") + e.what());
  }
  o.mean_shift.bin_size = requireJson<double>(j, "bin_size", where);
  o.mean_shift.seed_spacing = requireJson<double>(j, "seed_spacing", where);
  o.min_cluster_points = requireJson<std::size_t>(j, "min_points", where);
  o.plane.distance_threshold = requireJson<double>(j, "plane_threshold", where);
  const auto roi = requireJson<std::vector<double>>(j, "roi", where);
  if (roi.size() != 4) throw IoError(where, "field 'roi': expected 4 numbers");
  o.roi.size_x = roi[0];
  o.roi.size_y = roi[1];
  o.roi.min_height = roi[2];
  o.roi.max_height = roi[3];
  o.plane.seed = requireJson<std::uint64_t>(j, "seed", where);
  o.convex_merge.enabled = requireJson<bool>(j, "convex_merge", where);
  o.convex_merge.color_tolerance = requireJson<double>(j, "color_tolerance", where);
  o.convex_merge.connect_radius = requireJson<double>(j, "connect_radius", where);
  o.convex_merge.normal_radius = requireJson<double>(j, "normal_radius", where);
  o.convex_merge.flat_tolerance_deg = requireJson<double>(j, "flat_tolerance_deg", where);
  o.convex_merge.min_convex_fraction = requireJson<double>(j, "min_convex_fraction", where);
  o.convex_merge.color_edge = requireJson<double>(j, "color_edge", where);
  o.convex_merge.color_edge_veto = requireJson<bool>(j, "color_edge_veto", where);
  o.support_split.enabled = requireJson<bool>(j, "support_split", where);
  o.support_split.min_support_height = requireJson<double>(j, "support_min_height", where);
  o.container_merge.enabled = requireJson<bool>(j, "container_merge", where);
  o.container_merge.bridge_radius = requireJson<double>(j, "container_gap", where);
  o.footprint_split.enabled = requireJson<bool>(j, "footprint_split", where);
  o.footprint_split.neck_ratio = requireJson<double>(j, "footprint_neck", where);
  o.footprint_split.neck_min_concave = requireJson<double>(j, "footprint_neck_concave", where);
  return o;
}

namespace {
bool finite(const PointXYZRGBA& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point& t) {
  const auto now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}
}  // namespace

namespace {

// The cloud's points above the plane and inside the region of interest (table coordinates):
// their indices and camera-frame positions; `above` counts every point above the plane.
void pointsInRegion(const CloudXYZRGBA& cloud, const Eigen::Isometry3d& T_camera_in_table,
                    const RegionOfInterest& roi, std::vector<int>& index,
                    std::vector<Eigen::Vector3f>& points, std::size_t& above) {
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!finite(p)) continue;
    const Eigen::Vector3d q = T_camera_in_table * p.getVector3fMap().cast<double>();
    if (q.z() <= roi.min_height) continue;
    ++above;
    if (!roi.contains(q)) continue;
    index.push_back(static_cast<int>(i));
    points.push_back(p.getVector3fMap());
  }
}

// The cluster of every voxel bin after the optional cues beyond mean shift: convex fragments
// merged (camera frame), then support faces split, container parts merged and footprints split
// at their necks (table frame). Bin normals are computed once per radius and shared.
std::vector<int> refinedBinLabels(const CloudXYZRGBA& cloud, const MeanShiftResult& ms,
                                  const std::vector<int>& roi_index,
                                  const Eigen::Isometry3d& T_camera_in_table,
                                  const TableTopOptions& o) {
  std::vector<int> bin_label = ms.bin_labels;
  // Neighbour lists are built once per frame and radius: the camera frame's at the normal
  // radius (the normals; the convex merge's smaller radius filtered from them), the table
  // frame's at the connect radius (support split and container merge).
  const Eigen::Vector3f viewpoint = cloud.sensor_origin_.head<3>();
  std::optional<detail::Neighbours> camera_lists;
  std::vector<Eigen::Vector3f> camera_normals;
  double camera_normals_radius = -1;
  const auto normalsInCamera = [&](double radius) -> const std::vector<Eigen::Vector3f>& {
    if (radius != camera_normals_radius) {
      camera_lists.emplace(ms.bin_centres, radius, true);
      camera_normals =
          detail::binNormals(ms.bin_centres, ms.bin_weights, viewpoint, radius, &*camera_lists);
      camera_normals_radius = radius;
    }
    return camera_normals;
  };
  if (o.convex_merge.enabled) {
    std::vector<Eigen::Vector3f> rgb;
    if (o.convex_merge.color_tolerance > 0 ||
        o.convex_merge.color_edge > 0) {  // mean colour of every bin
      rgb.assign(ms.bin_centres.size(), Eigen::Vector3f::Zero());
      for (std::size_t k = 0; k < roi_index.size(); ++k) {
        const auto& p = cloud[roi_index[k]];
        rgb[ms.bin_of_point[k]] += Eigen::Vector3f(p.r, p.g, p.b);
      }
      for (std::size_t b = 0; b < rgb.size(); ++b) rgb[b] /= ms.bin_weights[b];
    }
    const std::vector<Eigen::Vector3f>& normals = normalsInCamera(o.convex_merge.normal_radius);
    std::optional<detail::Neighbours> connect;
    if (o.convex_merge.connect_radius <= camera_normals_radius)
      connect.emplace(*camera_lists, ms.bin_centres, o.convex_merge.connect_radius, false);
    bin_label =
        detail::mergeConvexFragments(ms.bin_centres, ms.bin_weights, bin_label, viewpoint,
                                     o.convex_merge, rgb, &normals, connect ? &*connect : nullptr);
  }
  if (!o.support_split.enabled && !o.container_merge.enabled && !o.footprint_split.enabled)
    return bin_label;
  const std::size_t nb = ms.bin_centres.size();
  const Eigen::Affine3f T = T_camera_in_table.cast<float>();
  std::vector<Eigen::Vector3f> c_table(nb);
  for (std::size_t b = 0; b < nb; ++b) c_table[b] = T * ms.bin_centres[b];
  const auto normalsInTable = [&](double radius) {
    std::vector<Eigen::Vector3f> n_table = normalsInCamera(radius);
    for (auto& nrm : n_table) nrm = T.linear() * nrm;
    return n_table;
  };
  std::optional<detail::Neighbours> table_lists;
  double table_lists_radius = -1;
  const auto listsInTable = [&](double radius) -> const detail::Neighbours* {
    if (radius != table_lists_radius) {
      // The table frame is the camera frame moved rigidly, so the camera lists of a wider
      // radius hold every table-frame pair closer than `radius` (the margin covers float
      // rounding); filtering them gives the lists a search in the table frame would build.
      if (camera_lists && radius < camera_normals_radius * (1 - 1e-3))
        table_lists.emplace(*camera_lists, c_table, radius, false);
      else
        table_lists.emplace(c_table, radius, false);
      table_lists_radius = radius;
    }
    return &*table_lists;
  };
  std::vector<Eigen::Vector3f> n_table;
  double n_radius = -1;
  if (o.support_split.enabled) {
    n_table = normalsInTable(n_radius = o.support_split.normal_radius);
    bin_label =
        detail::splitAtSupportFaces(c_table, n_table, ms.bin_weights, bin_label, o.support_split,
                                    listsInTable(o.support_split.connect_radius));
  }
  if (o.container_merge.enabled) {
    if (n_radius != o.container_merge.normal_radius)
      n_table = normalsInTable(n_radius = o.container_merge.normal_radius);
    bin_label =
        detail::mergeContainerParts(c_table, n_table, ms.bin_weights, bin_label, o.container_merge,
                                    listsInTable(o.container_merge.connect_radius));
  }
  if (o.footprint_split.enabled) {
    const FootprintSplitOptions& f = o.footprint_split;
    if (f.neck_ratio > 0 && f.neck_min_concave > 0 && n_radius != f.normal_radius)
      n_table = normalsInTable(n_radius = f.normal_radius);
    bin_label = splitAtFootprintNecks(
        c_table, bin_label, f,
        f.neck_ratio > 0 && f.neck_min_concave > 0 ? n_table : std::vector<Eigen::Vector3f>{});
  }
  return bin_label;
}

// Point labels and cluster modes after the bins were relabelled: a merged cluster's mode is the
// point-weighted mean of the modes of its points.
void relabelPoints(const MeanShiftResult& ms, const std::vector<int>& bin_label,
                   std::vector<int>& label, std::vector<Eigen::Vector3d>& mode) {
  int k = 0;
  for (int m : bin_label) k = std::max(k, m + 1);
  std::vector<Eigen::Vector3d> sum(k, Eigen::Vector3d::Zero());
  std::vector<double> cnt(k, 0);
  for (std::size_t i = 0; i < label.size(); ++i) {
    const int m = bin_label[ms.bin_of_point[i]];
    sum[m] += ms.modes[label[i]];
    cnt[m] += 1;
    label[i] = m;
  }
  mode.assign(k, Eigen::Vector3d::Zero());
  for (int m = 0; m < k; ++m)
    if (cnt[m] > 0) mode[m] = sum[m] / cnt[m];
}

// A candidate from a cluster's point indices: centroid, box in table coordinates and, for an
// organised cloud, the image rectangle.
SceneCandidate candidateOf(const CloudXYZRGBA& cloud, std::vector<int> indices,
                           const Eigen::Vector3d& mode,
                           const Eigen::Isometry3d& T_camera_in_table) {
  const bool organized = cloud.height > 1;
  SceneCandidate c;
  c.indices = std::move(indices);
  c.mode = mode;
  int u0 = 1 << 30, v0 = 1 << 30, u1 = -1, v1 = -1;
  for (int i : c.indices) {
    const Eigen::Vector3d p = cloud[i].getVector3fMap().cast<double>();
    c.centroid += p;
    c.box_in_table.extend(T_camera_in_table * p);
    if (organized) {
      const int u = i % static_cast<int>(cloud.width), v = i / static_cast<int>(cloud.width);
      u0 = std::min(u0, u);
      v0 = std::min(v0, v);
      u1 = std::max(u1, u);
      v1 = std::max(v1, v);
    }
  }
  c.centroid /= static_cast<double>(c.indices.size());
  if (organized) c.image_box = cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1);
  return c;
}

}  // namespace

TableTopScene segmentTableTop(const CloudXYZRGBA& cloud, const TableTopOptions& o) {
  o.validate();
  TableTopScene s;
  auto t = Clock::now();
  // 1. Supporting plane (RANSAC); it counts the valid points on the way.
  s.plane = findSupportingPlane(cloud, o.plane);
  s.plane_ms = msSince(t);
  s.valid_points = s.plane.valid_points;
  if (s.valid_points == 0) {
    s.message = "cloud has no valid points";
    return s;
  }
  if (!s.plane.found) {
    s.message = s.plane.message;
    return s;
  }
  // 2. Points above the plane and inside the region of interest (table coordinates).
  const Eigen::Isometry3d T_camera_in_table = s.plane.T_table_in_camera.inverse();
  std::vector<int> roi_index;
  std::vector<Eigen::Vector3f> roi_points;
  pointsInRegion(cloud, T_camera_in_table, o.roi, roi_index, roi_points, s.above_table_points);
  s.roi_points = roi_points.size();
  s.roi_ms = msSince(t);
  if (s.above_table_points == 0) {
    s.message = "no points above the supporting plane (everything lies on the plane)";
    return s;
  }
  if (roi_points.empty()) {
    s.message = "the region of interest is empty (" + std::to_string(s.above_table_points) +
                " points above the table, none inside the box)";
    return s;
  }
  // 3. Mean shift in Euclidean space; every mode is a candidate (after the optional cues).
  const MeanShiftResult ms = meanShift(roi_points, o.mean_shift);
  std::vector<int> label = ms.labels;
  std::vector<Eigen::Vector3d> mode = ms.modes;
  if (o.convex_merge.enabled || o.support_split.enabled || o.container_merge.enabled ||
      o.footprint_split.enabled)
    relabelPoints(ms, refinedBinLabels(cloud, ms, roi_index, T_camera_in_table, o), label, mode);
  s.clusters = mode.size();
  std::vector<std::vector<int>> members(mode.size());
  for (std::size_t k = 0; k < roi_index.size(); ++k) members[label[k]].push_back(roi_index[k]);
  std::size_t empty = 0;
  for (const auto& m : members) empty += m.empty();
  s.clusters -= empty;
  s.cluster_ms = msSince(t);
  // 4. Candidates: the clusters with enough points, largest first.
  for (std::size_t m = 0; m < members.size(); ++m) {
    if (members[m].empty()) continue;
    if (members[m].size() < o.min_cluster_points) {
      ++s.dropped_clusters;
      continue;
    }
    s.candidates.push_back(candidateOf(cloud, std::move(members[m]), mode[m], T_camera_in_table));
  }
  std::stable_sort(s.candidates.begin(), s.candidates.end(),
                   [](const SceneCandidate& a, const SceneCandidate& b) {
                     return a.indices.size() > b.indices.size();
                   });
  s.candidates_ms = msSince(t);
  if (s.candidates.empty())
    s.message = "all " + std::to_string(s.clusters) + " clusters have fewer than " +
                std::to_string(o.min_cluster_points) + " points";
  return s;
}

std::vector<Eigen::Vector3d> boxCornersInCamera(const SceneCandidate& c,
                                                const Eigen::Isometry3d& T_table_in_camera) {
  std::vector<Eigen::Vector3d> out;
  if (c.box_in_table.isEmpty()) return out;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d q((k & 1) ? c.box_in_table.max().x() : c.box_in_table.min().x(),
                            (k & 2) ? c.box_in_table.max().y() : c.box_in_table.min().y(),
                            (k & 4) ? c.box_in_table.max().z() : c.box_in_table.min().z());
    out.push_back(T_table_in_camera * q);
  }
  return out;
}

}  // namespace mop::scene
