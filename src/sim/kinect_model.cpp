#include "mop/sim/kinect_model.hpp"

#include <cmath>
#include <limits>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/geometry.hpp"
#include "mop/core/rng.hpp"
#include "sensor_noise.hpp"

namespace mop::sim {

void KinectOptions::validate() const {
  intrinsics.validate();
  requireField(baseline_m > 0, "KinectOptions.baseline_m", baseline_m, "must be > 0");
  requireField(disparity_step_px >= 0, "KinectOptions.disparity_step_px", disparity_step_px,
               "must be >= 0");
  requireField(disparity_noise_px >= 0, "KinectOptions.disparity_noise_px", disparity_noise_px,
               "must be >= 0");
  requireField(std::abs(projector_x_m) <= 0.5, "KinectOptions.projector_x_m", projector_x_m,
               "must be in [-0.5, 0.5]");
  requireField(std::abs(ir_camera_x_m) <= 0.5, "KinectOptions.ir_camera_x_m", ir_camera_x_m,
               "must be in [-0.5, 0.5]");
  requireField(min_range_m >= 0, "KinectOptions.min_range_m", min_range_m, "must be >= 0");
  requireField(max_range_m > min_range_m, "KinectOptions.max_range_m", max_range_m,
               "must be > min_range_m");
  requireField(min_ir_reflectance >= 0 && min_ir_reflectance < 1,
               "KinectOptions.min_ir_reflectance", min_ir_reflectance, "must be in [0, 1)");
  requireField(min_opacity > 0 && min_opacity <= 1, "KinectOptions.min_opacity", min_opacity,
               "must be in (0, 1]");
  requireField(max_incidence_deg > 0 && max_incidence_deg <= 90, "KinectOptions.max_incidence_deg",
               max_incidence_deg, "must be in (0, 90]");
  requireField(specular_lobe_deg >= 0 && specular_lobe_deg <= 90, "KinectOptions.specular_lobe_deg",
               specular_lobe_deg, "must be in [0, 90]");
  requireField(min_specularity >= 0 && min_specularity <= 1, "KinectOptions.min_specularity",
               min_specularity, "must be in [0, 1]");
  requireField(edge_dropout >= 0 && edge_dropout <= 1, "KinectOptions.edge_dropout", edge_dropout,
               "must be in [0, 1]");
  requireField(edge_jump_m > 0, "KinectOptions.edge_jump_m", edge_jump_m, "must be > 0");
  for (const auto& [name, v] : {std::pair<const char*, int>{"KinectOptions.border_top", border_top},
                                {"KinectOptions.border_bottom", border_bottom},
                                {"KinectOptions.border_left", border_left},
                                {"KinectOptions.border_right", border_right}})
    requireField(v >= 0, name, v, "must be >= 0");
  requireField(border_top + border_bottom < intrinsics.height &&
                   border_left + border_right < intrinsics.width,
               "KinectOptions.border_top", border_top, "borders leave no image");
  requireField(depth_unit_m >= 0, "KinectOptions.depth_unit_m", depth_unit_m, "must be >= 0");
  requireField(color_noise >= 0, "KinectOptions.color_noise", color_noise, "must be >= 0");
}

double kinectDisparity(double z, const KinectOptions& o) {
  const double d = o.intrinsics.fx * o.baseline_m / z;
  return o.disparity_step_px > 0 ? std::round(d / o.disparity_step_px) * o.disparity_step_px : d;
}

double kinectDepthFromDisparity(double d, const KinectOptions& o) {
  return o.intrinsics.fx * o.baseline_m / d;
}

cv::Mat occludedFrom(const cv::Mat& depth, double fx, double offset) {
  if (depth.type() != CV_32FC1) throw InvalidArgument("occludedFrom: depth must be CV_32FC1");
  cv::Mat hidden(depth.size(), CV_8UC1, cv::Scalar(0));
  if (offset == 0) return hidden;
  constexpr double kTolerance = 0.5;  // [px] of the source's view
  const double f_off = fx * std::abs(offset);
  const int W = depth.cols;
  for (int v = 0; v < depth.rows; ++v) {
    const float* z = depth.ptr<float>(v);
    std::uint8_t* h = hidden.ptr<std::uint8_t>(v);
    // Source at +x: its column is u − f·o/z; scan from the right keeping the smallest column
    // seen; a pixel whose column is beyond it lies behind a nearer surface. Source at −x:
    // the mirror image (u + f·|o|/z, scan from the left keeping the largest).
    double extreme = offset > 0 ? std::numeric_limits<double>::infinity()
                                : -std::numeric_limits<double>::infinity();
    for (int k = 0; k < W; ++k) {
      const int u = offset > 0 ? W - 1 - k : k;
      if (!(z[u] > 0)) continue;
      if (offset > 0) {
        const double p = u - f_off / z[u];
        if (p > extreme + kTolerance) h[u] = 255;
        extreme = std::min(extreme, p);
      } else {
        const double p = u + f_off / z[u];
        if (p < extreme - kTolerance) h[u] = 255;
        extreme = std::max(extreme, p);
      }
    }
  }
  return hidden;
}

KinectSensor::KinectSensor(const KinectOptions& o) : options_(o) { o.validate(); }

PinholeCamera KinectSensor::camera(const Eigen::Isometry3d& T) const {
  return PinholeCamera(options_.intrinsics, Distortion{}, T);
}

KinectImage KinectSensor::render(Renderer& renderer, const Scene& scene, const Eigen::Isometry3d& T,
                                 std::uint64_t seed) const {
  RenderOutputs outs;
  outs.surface = true;
  return simulate(renderer.render(scene, camera(T), outs), seed);
}

KinectImage KinectSensor::simulate(const RenderResult& r, std::uint64_t seed) const {
  const KinectOptions& o = options_;
  const int W = o.intrinsics.width, H = o.intrinsics.height;
  if (r.depth.type() != CV_32FC1 || r.depth.cols != W || r.depth.rows != H ||
      r.surface.type() != CV_32FC4 || r.surface.size() != r.depth.size())
    throw InvalidArgument("KinectSensor::simulate: needs a " + std::to_string(W) + "x" +
                          std::to_string(H) + " rendering with depth and surface outputs");
  KinectImage out;
  out.ideal_depth = r.depth.clone();
  out.object_id =
      r.object_id.empty() ? cv::Mat(H, W, CV_32SC1, cv::Scalar(0)) : r.object_id.clone();
  const cv::Mat shadow = occludedFrom(r.depth, o.intrinsics.fx, o.projector_x_m);
  const cv::Mat ir_hidden = occludedFrom(r.depth, o.intrinsics.fx, o.ir_camera_x_m);
  const double cos_grazing = std::cos(deg2rad(o.max_incidence_deg));
  const double cos_lobe = std::cos(deg2rad(o.specular_lobe_deg));
  const double fb = o.intrinsics.fx * o.baseline_m;  // disparity × depth [px·m]
  Rng rng(seed);
  out.depth = cv::Mat(H, W, CV_32FC1, cv::Scalar(0));
  for (int v = o.border_top; v < H - o.border_bottom; ++v) {
    const float* z = r.depth.ptr<float>(v);
    const cv::Vec4f* s = r.surface.ptr<cv::Vec4f>(v);
    float* d = out.depth.ptr<float>(v);
    for (int u = o.border_left; u < W - o.border_right; ++u) {
      const double z0 = z[u];
      if (!(z0 > 0) || z0 < o.min_range_m || z0 > o.max_range_m) continue;
      if (shadow.at<std::uint8_t>(v, u) || ir_hidden.at<std::uint8_t>(v, u)) continue;
      const double ir = s[u][0], cos_i = s[u][1], spec = s[u][2], opacity = s[u][3];
      if (opacity < o.min_opacity || ir < o.min_ir_reflectance || cos_i < cos_grazing) continue;
      if (spec >= o.min_specularity && cos_i < cos_lobe) continue;
      // Depth edge: the correlation window sees two surfaces.
      bool edge = false;
      for (const auto& [du, dv] : {std::pair<int, int>{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int uu = u + du, vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= W || vv >= H) continue;
        const float zn = r.depth.at<float>(vv, uu);
        edge |= !(zn > 0) || std::abs(zn - z0) > o.edge_jump_m;
      }
      if (edge && o.edge_dropout > 0 && rng.bernoulli(o.edge_dropout)) continue;
      // Disparity measured with noise, reported in 1/8 px steps (Khoshelham & Elberink 2012).
      double disparity =
          fb / z0 + (o.disparity_noise_px > 0 ? rng.normal(0.0, o.disparity_noise_px) : 0.0);
      if (o.disparity_step_px > 0)
        disparity = std::round(disparity / o.disparity_step_px) * o.disparity_step_px;
      if (!(disparity > 0)) continue;
      double zm = fb / disparity;
      if (o.depth_unit_m > 0) zm = std::round(zm / o.depth_unit_m) * o.depth_unit_m;
      d[u] = static_cast<float>(zm);
    }
  }
  out.color = r.color.empty() ? cv::Mat(H, W, CV_8UC3, cv::Scalar::all(0)) : r.color.clone();
  addColorNoise(out.color, o.color_noise, seed ^ 0x9E3779B97F4A7C15ull);
  return out;
}

}  // namespace mop::sim
