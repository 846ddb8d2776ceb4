#include "mop/sim/tof_model.hpp"

#include <cmath>

#include "mop/core/check.hpp"
#include "mop/core/geometry.hpp"
#include "mop/core/rng.hpp"

namespace mop::sim {

namespace {
constexpr double kSpeedOfLight = 299792458.0;  // [m/s]
}

void TofOptions::validate() const {
  requireField(relative_noise >= 0 && relative_noise < 1, "TofOptions.relative_noise",
               relative_noise, "must be in [0, 1)");
  requireField(modulation_frequency_hz > 0, "TofOptions.modulation_frequency_hz",
               modulation_frequency_hz, "must be > 0");
  requireField(min_amplitude >= 0, "TofOptions.min_amplitude", min_amplitude, "must be >= 0");
  requireField(reference_distance_m > 0, "TofOptions.reference_distance_m", reference_distance_m,
               "must be > 0");
  requireField(amplitude_jitter >= 0 && amplitude_jitter < 1, "TofOptions.amplitude_jitter",
               amplitude_jitter, "must be in [0, 1)");
  requireField(min_opacity > 0 && min_opacity <= 1, "TofOptions.min_opacity", min_opacity,
               "must be in (0, 1]");
  requireField(specular_lobe_deg >= 0 && specular_lobe_deg < 90, "TofOptions.specular_lobe_deg",
               specular_lobe_deg, "must be in [0, 90)");
  requireField(supersample >= 1 && supersample <= 9 && supersample % 2 == 1,
               "TofOptions.supersample", supersample, "must be odd, 1..9");
}

TofSensor::TofSensor(const Intrinsics& k, const Distortion& d, const TofOptions& o)
    : k_(k), d_(d), options_(o) {
  k.validate();
  o.validate();
  const int S = o.supersample;
  const PinholeCamera hi(k.scaled(S), d);
  sub_ray_length_.create(k.height * S, k.width * S, CV_32FC1);
  for (int v = 0; v < k.height * S; ++v)
    for (int u = 0; u < k.width * S; ++u) {
      const Eigen::Vector3d r = hi.ray(Eigen::Vector2d(u, v));
      sub_ray_length_.at<float>(v, u) = static_cast<float>(1.0 / r.z());
    }
  const PinholeCamera native(k, d);
  ray_z_.create(k.height, k.width, CV_32FC1);
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u)
      ray_z_.at<float>(v, u) = static_cast<float>(native.ray(Eigen::Vector2d(u, v)).z());
}

PinholeCamera TofSensor::camera(const Eigen::Isometry3d& T) const {
  return PinholeCamera(k_, d_, T);
}

TofImage TofSensor::simulate(const RenderResult& ss, std::uint64_t seed) const {
  const TofOptions& o = options_;
  const int S = o.supersample, W = k_.width, H = k_.height;
  if (ss.depth.type() != CV_32FC1 || ss.surface.type() != CV_32FC4 || ss.depth.cols != W * S ||
      ss.depth.rows != H * S || ss.surface.size() != ss.depth.size())
    throw DataError("simulateTof: expected a " + std::to_string(W * S) + "x" +
                    std::to_string(H * S) + " rendering with depth and surface outputs");
  const double k = 4.0 * M_PI * o.modulation_frequency_hz / kSpeedOfLight;  // phase per metre
  const double cos_lobe = std::cos(deg2rad(o.specular_lobe_deg));
  TofImage out;
  out.depth = cv::Mat::zeros(H, W, CV_32FC1);
  out.amplitude = cv::Mat::zeros(H, W, CV_32FC1);
  out.object_id = cv::Mat::zeros(H, W, CV_32SC1);
  Rng rng(seed);
  const double inv_n = 1.0 / (S * S);
  const double r_ref2 = o.reference_distance_m * o.reference_distance_m;
  const bool have_ids = ss.object_id.type() == CV_32SC1 && ss.object_id.size() == ss.depth.size();
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      double re = 0, im = 0;
      for (int sv = 0; sv < S; ++sv) {
        const int y = v * S + sv;
        const float* zrow = ss.depth.ptr<float>(y);
        const cv::Vec4f* srow = ss.surface.ptr<cv::Vec4f>(y);
        const float* lrow = sub_ray_length_.ptr<float>(y);
        for (int su = 0; su < S; ++su) {
          const int x = u * S + su;
          const float z = zrow[x];
          if (!(z > 0)) continue;
          const cv::Vec4f& s = srow[x];           // (ρ_ir, |cos θ|, specularity, opacity)
          if (s[3] < o.min_opacity) continue;     // transparent: no return
          const double r = z * lrow[x];           // radial distance of the sub-ray [m]
          double a = s[0] * s[1] * (1.0 - s[2]);  // Lambertian part
          if (s[1] >= cos_lobe) a += s[2];        // mirror part near normal incidence
          a *= r_ref2 / (r * r) * inv_n;          // inverse-square fall-off
          re += a * std::cos(k * r);              // phasor sum: mixed pixels at depth edges
          im += a * std::sin(k * r);
        }
      }
      if (have_ids)
        out.object_id.at<int>(v, u) = ss.object_id.at<int>(v * S + S / 2, u * S + S / 2);
      const double amp = std::hypot(re, im);
      // Draw the noise for every pixel so the random stream does not depend on the scene.
      const double jitter = 1.0 + o.amplitude_jitter * rng.normal();
      const double noise = rng.normal();
      out.amplitude.at<float>(v, u) = static_cast<float>(amp);
      if (amp <= 0 || amp * jitter < o.min_amplitude) continue;
      double phase = std::atan2(im, re);
      if (phase < 0) phase += 2 * M_PI;
      const double r = phase / k * (1.0 + o.relative_noise * noise);  // σ = relative_noise · r
      out.depth.at<float>(v, u) = static_cast<float>(r * ray_z_.at<float>(v, u));
    }
  return out;
}

TofImage TofSensor::render(Renderer& renderer, const Scene& scene,
                           const Eigen::Isometry3d& T_camera_in_world, std::uint64_t seed) const {
  const PinholeCamera hi(k_.scaled(options_.supersample), d_, T_camera_in_world);
  RenderOutputs outs;
  outs.color = false;
  outs.depth = true;
  outs.object_id = true;
  outs.surface = true;
  return simulate(renderer.render(scene, hi, outs), seed);
}

TofImage simulateTof(const RenderResult& ss, const PinholeCamera& camera, const TofOptions& options,
                     std::uint64_t seed) {
  return TofSensor(camera.intrinsics(), camera.distortion(), options).simulate(ss, seed);
}

TofImage renderTof(Renderer& renderer, const Scene& scene, const PinholeCamera& camera,
                   const TofOptions& options, std::uint64_t seed) {
  return TofSensor(camera.intrinsics(), camera.distortion(), options)
      .render(renderer, scene, camera.T_camera_in_world(), seed);
}

}  // namespace mop::sim
