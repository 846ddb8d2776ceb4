#include "mop/features/shape_context_3d.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <opencv2/core/hal/intrin.hpp>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/features/options_json.hpp"
#include "point_kdtree.hpp"
#include "shape_context_bins.hpp"
#include "surface_points.hpp"

namespace mop::features {

void ShapeContext3DOptions::validate() const {
  requireField(std::isfinite(radius) && radius > 0, "ShapeContext3DOptions.radius", radius,
               "must be a finite distance > 0 [m]");
  requireField(std::isfinite(min_radius) && min_radius > 0 && min_radius < radius,
               "ShapeContext3DOptions.min_radius", min_radius, "must be in (0, radius) [m]");
  requireField(elevation_bins >= 1, "ShapeContext3DOptions.elevation_bins", elevation_bins,
               "must be >= 1");
  requireField(radial_bins >= 1, "ShapeContext3DOptions.radial_bins", radial_bins, "must be >= 1");
  requireField(std::isfinite(normal_radius) && normal_radius > 0,
               "ShapeContext3DOptions.normal_radius", normal_radius,
               "must be a finite distance > 0 [m]");
  requireField(support_step >= 1, "ShapeContext3DOptions.support_step", support_step,
               "must be >= 1");
  requireField(keypoint_step >= 1 && keypoint_step % support_step == 0,
               "ShapeContext3DOptions.keypoint_step", keypoint_step,
               "must be a positive multiple of support_step");
  requireField(min_neighbours >= 1, "ShapeContext3DOptions.min_neighbours", min_neighbours,
               "must be >= 1");
}

Json ShapeContext3DOptions::toJson() const {
  return {{"radius", radius},
          {"min_radius", min_radius},
          {"elevation_bins", elevation_bins},
          {"radial_bins", radial_bins},
          {"normal_radius", normal_radius},
          {"support_step", support_step},
          {"keypoint_step", keypoint_step},
          {"min_neighbours", min_neighbours}};
}

ShapeContext3DOptions ShapeContext3DOptions::fromJson(const Json& j, const std::string& where) {
  rejectUnknownOptions(j,
                       {"radius", "min_radius", "elevation_bins", "radial_bins", "normal_radius",
                        "support_step", "keypoint_step", "min_neighbours"},
                       where);
  ShapeContext3DOptions o;
  readOption(j, "radius", o.radius, where);
  readOption(j, "min_radius", o.min_radius, where);
  readOption(j, "elevation_bins", o.elevation_bins, where);
  readOption(j, "radial_bins", o.radial_bins, where);
  readOption(j, "normal_radius", o.normal_radius, where);
  readOption(j, "support_step", o.support_step, where);
  readOption(j, "keypoint_step", o.keypoint_step, where);
  readOption(j, "min_neighbours", o.min_neighbours, where);
  o.validate();
  return o;
}

ShapeContext3D::ShapeContext3D(ShapeContext3DOptions options) : options_(options) {
  options_.validate();
}

namespace {

//! Fills in.keypoints and in.normals; `tree` indexes in.support.
void prepareWith(const ObjectView& view, const ShapeContext3DOptions& o,
                 const std::vector<int>& pixels, const detail::PointKdTree& tree,
                 ShapeContext3DInput& in) {
  const int cols = view.points.cols;
  std::vector<int> candidates;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const int r = pixels[i] / cols, c = pixels[i] % cols;
    if (r % o.keypoint_step == 0 && c % o.keypoint_step == 0)
      candidates.push_back(static_cast<int>(i));
  }
  const int n = static_cast<int>(candidates.size());
  std::vector<Eigen::Vector3f> normals(static_cast<std::size_t>(n));
  std::vector<char> ok(static_cast<std::size_t>(n), 0);
  const float nr = static_cast<float>(o.normal_radius);
  const std::vector<Eigen::Vector3f>& pts = in.support;
#pragma omp parallel for schedule(dynamic, 8)
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3f& p =
        pts[static_cast<std::size_t>(candidates[static_cast<std::size_t>(k)])];
    // Covariance about the keypoint-relative mean (relative coordinates keep float precise).
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d sq = Eigen::Matrix3d::Zero();
    int count = 0;
    tree.forEachInRadius(p, nr, [&](std::size_t j, float) {
      const Eigen::Vector3d d = (pts[j] - p).cast<double>();
      sum += d;
      sq += d * d.transpose();
      ++count;
    });
    if (count < 3) continue;
    const Eigen::Vector3d mean = sum / count;
    const Eigen::Matrix3d cov = sq / count - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(cov);
    const Eigen::Vector3d ev = es.eigenvalues();
    if (!(ev(1) > 1e-12 * std::max(1e-30, ev(2)))) continue;  // collinear neighbours: no plane
    Eigen::Vector3f nrm = es.eigenvectors().col(0).cast<float>().normalized();
    if (nrm.dot(p) > 0) nrm = -nrm;  // towards the camera at the origin
    if (!nrm.allFinite()) continue;
    normals[static_cast<std::size_t>(k)] = nrm;
    ok[static_cast<std::size_t>(k)] = 1;
  }
  for (int k = 0; k < n; ++k) {
    if (!ok[static_cast<std::size_t>(k)]) continue;
    in.keypoints.push_back(candidates[static_cast<std::size_t>(k)]);
    in.normals.push_back(normals[static_cast<std::size_t>(k)]);
  }
}

cv::Mat describeWith(const ShapeContext3DInput& in, const ShapeContext3DOptions& o) {
  const int E = o.elevation_bins, R = o.radial_bins, dim = E * R;
  // Elevation θ ∈ [0, π] falls in bin floor(θ E / π): the count of the edges k π / E
  // (k = 1..E−1) with cos θ <= cos(k π / E), which needs no acos; radial edges
  // r_j = exp(log r_min + j/R · log(radius / r_min)), j = 1..R−1, compared squared. Both counts
  // by lookup table (shape_context_bins.hpp: the same bins as counting every edge).
  const detail::ShapeContextBins bins(E, R, o.min_radius, o.radius);
  const int n = static_cast<int>(in.keypoints.size());
  cv::Mat hist(n, dim, CV_32F, cv::Scalar(0));
  std::vector<int> counts(static_cast<std::size_t>(n), 0);
  const float radius = static_cast<float>(o.radius);
  const float radius2 = radius * radius;
  const std::vector<Eigen::Vector3f>& pts = in.support;
  // The support is mostly one object no larger than a few radii, so most support points are
  // neighbours of every keypoint: every point is tested (squared distances of a contiguous
  // copy of the coordinates, a loop the compiler vectorises) instead of searching a k-d tree.
  // The test is the k-d tree's (float d² = dx² + dy² + dz² < radius²), so the same neighbours.
  const std::size_t m = pts.size();
  std::vector<float> xs(m), ys(m), zs(m);
  for (std::size_t j = 0; j < m; ++j) {
    xs[j] = pts[j].x();
    ys[j] = pts[j].y();
    zs[j] = pts[j].z();
  }
#pragma omp parallel
  {
    std::vector<float> d2s(m), cs(m);
#pragma omp for schedule(dynamic, 8)
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3f p =
          pts[static_cast<std::size_t>(in.keypoints[static_cast<std::size_t>(k)])];
      const Eigen::Vector3f nrm = in.normals[static_cast<std::size_t>(k)];
      const float px = p.x(), py = p.y(), pz = p.z();
      // d² and cos θ = n·(q − p) / |q − p| of every support point, four at a time: the same
      // float operations in the same order as one point at a time (sqrt and division are
      // correctly rounded either way), so the same bins.
      const cv::v_float32x4 px4 = cv::v_setall_f32(px), py4 = cv::v_setall_f32(py),
                            pz4 = cv::v_setall_f32(pz), nx4 = cv::v_setall_f32(nrm.x()),
                            ny4 = cv::v_setall_f32(nrm.y()), nz4 = cv::v_setall_f32(nrm.z());
      std::size_t j = 0;
      for (; j + 4 <= m; j += 4) {
        const cv::v_float32x4 x = cv::v_load(xs.data() + j), y = cv::v_load(ys.data() + j),
                              z = cv::v_load(zs.data() + j);
        const cv::v_float32x4 dx = px4 - x, dy = py4 - y, dz = pz4 - z;
        const cv::v_float32x4 d2 = dx * dx + dy * dy + dz * dz;
        cv::v_store(d2s.data() + j, d2);
        const cv::v_float32x4 dot = nx4 * (x - px4) + ny4 * (y - py4) + nz4 * (z - pz4);
        cv::v_store(cs.data() + j, dot / cv::v_sqrt(d2));
      }
      for (; j < m; ++j) {
        const float dx = px - xs[j], dy = py - ys[j], dz = pz - zs[j];
        d2s[j] = dx * dx + dy * dy + dz * dz;
        cs[j] = nrm.dot(pts[j] - p) / std::sqrt(d2s[j]);
      }
      float* h = hist.ptr<float>(k);
      int count = 0;
      for (j = 0; j < m; ++j) {
        const float d2 = d2s[j];
        if (!(d2 < radius2) || !(d2 > 0.0f)) continue;  // outside; the keypoint itself
        h[bins.elevation(cs[j]) * R + bins.radial(d2)] += 1.0f;
        ++count;
      }
      counts[static_cast<std::size_t>(k)] = count;
      if (count > 0) {
        const float inv = 1.0f / static_cast<float>(count);
        for (int b = 0; b < dim; ++b) h[b] *= inv;
      }
    }
  }
  cv::Mat out(0, dim, CV_32F);
  for (int k = 0; k < n; ++k)
    if (counts[static_cast<std::size_t>(k)] >= o.min_neighbours) out.push_back(hist.row(k));
  return out;
}

}  // namespace

ShapeContext3DInput ShapeContext3D::prepare(const ObjectView& view) const {
  detail::checkPointView(view, "sc3d");
  std::vector<int> pixels;
  ShapeContext3DInput in;
  in.support = detail::collectObjectPoints(view, options_.support_step, &pixels);
  if (in.support.size() < 3) return in;
  const detail::PointKdTree tree(in.support);  // indexes in.support by reference
  prepareWith(view, options_, pixels, tree, in);
  return in;
}

cv::Mat ShapeContext3D::describe(const ShapeContext3DInput& input) const {
  if (input.keypoints.size() != input.normals.size())
    throw DataError("sc3d: " + std::to_string(input.keypoints.size()) + " keypoints but " +
                    std::to_string(input.normals.size()) + " normals");
  for (int k : input.keypoints)
    if (k < 0 || static_cast<std::size_t>(k) >= input.support.size())
      throw DataError("sc3d: keypoint index " + std::to_string(k) + " outside the " +
                      std::to_string(input.support.size()) + " support points");
  if (input.keypoints.empty()) return cv::Mat(0, localDim(), CV_32F);
  return describeWith(input, options_);
}

cv::Mat ShapeContext3D::computeLocal(const ObjectView& view) const {
  detail::checkPointView(view, "sc3d");
  std::vector<int> pixels;
  ShapeContext3DInput in;
  in.support = detail::collectObjectPoints(view, options_.support_step, &pixels);
  if (in.support.size() < 3) return cv::Mat(0, localDim(), CV_32F);
  const detail::PointKdTree tree(in.support);  // the normals' neighbours
  prepareWith(view, options_, pixels, tree, in);
  if (in.keypoints.empty()) return cv::Mat(0, localDim(), CV_32F);
  return describeWith(in, options_);
}

}  // namespace mop::features
