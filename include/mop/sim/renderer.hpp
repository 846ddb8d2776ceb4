#pragma once
//! \file renderer.hpp
//! Offscreen OpenGL renderer (EGL, no window: Mesa llvmpipe on machines without a GPU). Renders
//! a scene of posed models through a mop::PinholeCamera into a colour image, metric z-depth and
//! per-pixel object ids. The projection reproduces the pinhole model exactly, including the
//! principal point; lens distortion is applied by rendering an ideal view and resampling it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mop/core/camera.hpp"
#include "mop/sim/model.hpp"

namespace mop::sim {

//! A light source, given in the world frame.
struct Light {
  enum class Type { Directional, Point };
  Type type = Type::Directional;
  //! Directional: direction the light travels (from the light into the scene); point: position [m].
  Eigen::Vector3d vector{0.3, 0.2, -1.0};
  Rgb color{1.0f, 1.0f, 1.0f};
  float intensity = 0.8f;
};

//! Background behind all objects: a colour, or an image stretched over the whole view.
struct Background {
  Rgb color{0.0f, 0.0f, 0.0f};
  cv::Mat image;  //!< optional CV_8UC3 BGR; any size (resized to the view)
};

//! One object instance in a scene.
struct SceneObject {
  std::shared_ptr<const Model> model;
  Eigen::Isometry3d T_model_in_world = Eigen::Isometry3d::Identity();
  std::int32_t id = 1;  //!< written to RenderResult::object_id; > 0 (0 is background)
};

struct Scene {
  std::vector<SceneObject> objects;
  std::vector<Light> lights{Light{}};  //!< at most kMaxLights
  Rgb ambient{0.3f, 0.3f, 0.3f};       //!< ambient light (times the diffuse albedo)
  Background background;
  std::size_t triangleCount() const;
};

constexpr int kMaxLights = 4;

//! What render() returns. Images are in camera pixel layout (row 0 at the top).
struct RenderResult {
  cv::Mat color;      //!< CV_8UC3 BGR
  cv::Mat depth;      //!< CV_32FC1 z in the camera frame [m]; 0 = no surface
  cv::Mat object_id;  //!< CV_32SC1 SceneObject::id of the visible surface; 0 = background
  //! Only when RenderOutputs::surface: CV_32FC4 per pixel (infrared reflectance, |cos| of the
  //! angle between surface normal and viewing ray, tof_specularity, opacity); zero on background.
  cv::Mat surface;
};

struct RenderOutputs {
  bool color = true;
  bool depth = true;
  bool object_id = true;
  bool surface = false;
};

struct RendererOptions {
  //! EGL device index (EGL_EXT_platform_device); -1: the first device that works, then Mesa's
  //! surfaceless platform.
  int device = -1;
  double near_m = 0.01;  //!< near clipping plane [m]
  double far_m = 50.0;   //!< far clipping plane [m]
  void validate() const;
};

//! Owns an EGL context and the GPU copies of meshes and textures (uploaded on first use, kept
//! while the Mesh/Texture objects live). Not thread-safe: use one Renderer per thread.
class Renderer {
 public:
  //! Throws UnavailableError when no EGL display/OpenGL 3.3 context can be created.
  explicit Renderer(const RendererOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  //! Renders `scene` as seen by `camera` (its intrinsics, distortion and T_camera_in_world).
  RenderResult render(const Scene& scene, const PinholeCamera& camera,
                      const RenderOutputs& outputs = {});

  //! "OpenGL <version> / <renderer>" of the context, e.g. "4.5 (Core Profile) Mesa / llvmpipe".
  std::string description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! The 4×4 OpenGL projection (column-vector convention) used by the renderer for a camera with
//! these intrinsics: maps camera-frame points (x right, y down, z forward) to clip space so that
//! the pixel centre (u, v) (OpenCV convention, row v counted from the top) lands at the centre
//! of the window pixel that glReadPixels returns as row v. Exposed for tests.
Eigen::Matrix4d projectionMatrix(const Intrinsics& k, double near_m, double far_m);

}  // namespace mop::sim
