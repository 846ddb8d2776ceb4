#pragma once
//! \file tof_model.hpp
//! Time-of-flight camera model (PMD CamCube 2.0-like, sec. 2.3): phase-measuring, with the
//! illumination at the camera. Each ToF pixel integrates `supersample`² sub-rays rendered by
//! the OpenGL renderer; their returns are summed as phasors a·exp(i·4πf·r/c), so pixels that see
//! two surfaces at a depth edge measure a mixture ("flying pixels"), as real ToF pixels do.
//! Return amplitude a = ρ_ir · |cos θ| / (r / r_ref)² for the diffuse part (ρ_ir: infrared
//! reflectance of the material), plus a mirror part that only returns near normal incidence.
//! No return from transparent surfaces (opacity below a threshold), almost none from specular
//! surfaces seen obliquely or very dark surfaces: those pixels are missing (0). The measured
//! radial distance gets Gaussian noise of σ = relative_noise · r (the "±1 % of the measured
//! distance" of the CamCube 2.0). Output is z-depth, like every depth image in mop.

#include <cstdint>
#include <opencv2/core.hpp>

#include "mop/core/camera.hpp"
#include "mop/sim/renderer.hpp"

namespace mop::sim {

struct TofOptions {
  double relative_noise = 0.01;  //!< σ of the radial distance / distance (±1 %, sec. 2.3)
  double modulation_frequency_hz = 20e6;  //!< CamCube 2.0 default: 7.5 m unambiguous range
  //! Minimum return amplitude (relative to a white Lambertian surface at reference_distance_m,
  //! normal incidence = 1) for a valid measurement; below it the pixel is missing.
  double min_amplitude = 0.04;
  double reference_distance_m =
      1.0;                        //!< distance at which amplitude 1 = white, normal incidence [m]
  double amplitude_jitter = 0.1;  //!< relative per-pixel amplitude noise (soft missing threshold)
  double min_opacity = 0.9;       //!< surfaces less opaque than this give no return
  double specular_lobe_deg =
      12.0;             //!< mirror returns only within this angle of normal incidence [deg]
  int supersample = 3;  //!< sub-rays per pixel along each axis (odd: centre = pixel centre)
  void validate() const;
};

struct TofImage {
  cv::Mat depth;      //!< CV_32FC1 z-depth [m], 0 = missing return
  cv::Mat amplitude;  //!< CV_32FC1 return amplitude (see TofOptions::min_amplitude)
  cv::Mat object_id;  //!< CV_32SC1 id seen by the pixel's centre sub-ray (ground truth)
};

//! A ToF camera (intrinsics, distortion, model options) with its per-pixel ray tables cached,
//! for rendering many views quickly. The free functions below build one per call.
class TofSensor {
 public:
  TofSensor(const Intrinsics& intrinsics, const Distortion& distortion,
            const TofOptions& options = {});
  const TofOptions& options() const { return options_; }
  //! Native-resolution camera at pose T_camera_in_world.
  PinholeCamera camera(
      const Eigen::Isometry3d& T_camera_in_world = Eigen::Isometry3d::Identity()) const;
  //! Renders the `supersample`² sub-rays with `renderer` and simulates the sensor.
  TofImage render(Renderer& renderer, const Scene& scene,
                  const Eigen::Isometry3d& T_camera_in_world, std::uint64_t seed) const;
  //! Simulates the sensor from a rendering with depth + surface outputs at the supersampled size.
  TofImage simulate(const RenderResult& supersampled, std::uint64_t seed) const;

 private:
  Intrinsics k_;
  Distortion d_;
  TofOptions options_;
  cv::Mat sub_ray_length_;  // radial distance per unit z of every sub-ray (CV_32FC1)
  cv::Mat ray_z_;           // z component of the unit ray of every native pixel (CV_32FC1)
};

//! Turns a supersampled rendering (depth + surface outputs at `camera.intrinsics().scaled(
//! supersample)`) into a ToF image for `camera` (native resolution, no distortion applied —
//! render the distorted ToF camera with Renderer and the distortion is in the sub-rays).
TofImage simulateTof(const RenderResult& supersampled, const PinholeCamera& camera,
                     const TofOptions& options, std::uint64_t seed);

//! Renders `scene` with the ToF camera `camera` (its pose and intrinsics) and simulates it.
TofImage renderTof(Renderer& renderer, const Scene& scene, const PinholeCamera& camera,
                   const TofOptions& options, std::uint64_t seed);

}  // namespace mop::sim
