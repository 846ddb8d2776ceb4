#pragma once
//! \file inhand_rig.hpp
//! The in-hand rig of chapter 3 rendered (sec. 3.1, 3.3.1): the iCub holds an object on its
//! right palm (InHandGeometry), the left eye camera (320×240, plus a rectified right partner for
//! disparity) tracks the object, and the scene around it — a table, a wall with posters, the
//! robot's own torso, arm and hand — is drawn with the mop::sim renderer. Given joint angles it
//! returns both eye images with sensor noise, ground-truth object mask and metric depth of the
//! main eye, the joint state (optionally with encoder noise) and the viewpoint (θ, φ).

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>

#include "mop/core/json.hpp"
#include "mop/sim/inhand_geometry.hpp"
#include "mop/sim/model.hpp"

namespace mop::sim {

class Renderer;
struct Scene;

struct InHandRigOptions {
  InHandGeometryOptions geometry;  //!< object_offset_m is set per object (see setObject)
  //! Gap between the palm surface and the object's lowest point along N_z [m].
  double palm_gap_m = 0.004;
  double pixel_noise_sigma = 2.5;  //!< Gaussian colour noise per channel [8-bit levels]
  double blur_sigma_px = 0.6;      //!< optics blur before the noise [px]; 0 = none
  double encoder_noise_deg = 0.0;  //!< Gaussian noise of the reported joint angles [deg]
  bool render_second_eye = true;   //!< also render the stereo partner
  bool draw_robot = true;          //!< torso, arm and hand geometry
  bool draw_environment = true;    //!< table and wall (else a plain dark background)
  void validate() const;
};

//! One rendered in-hand view.
struct InHandView {
  cv::Mat color;                 //!< main eye, CV_8UC3 BGR, with noise
  cv::Mat second_color;          //!< stereo partner (empty unless render_second_eye)
  cv::Mat depth;                 //!< main eye, CV_32FC1 z [m], ground truth; 0 = nothing
  cv::Mat mask;                  //!< main eye, CV_8UC1, 255 = held object (visible pixels)
  cv::Mat robot_mask;            //!< main eye, CV_8UC1, 255 = the robot's own body (visible pixels)
  Eigen::VectorXd q;             //!< commanded (true) joints [rad]
  Eigen::VectorXd q_reported;    //!< encoder readings [rad] (q plus encoder noise)
  InHandState state;             //!< geometry at q (cameras, frames, true viewpoint)
  Viewpoint reported_viewpoint;  //!< Eq. (11)-(12) from q_reported (what the robot believes)
  Eigen::Isometry3d T_model_in_root = Eigen::Isometry3d::Identity();  //!< object model pose
  std::size_t object_pixels = 0;                                      //!< mask area [px]
  //! Per-view metadata for the dataset's view.json "extra" (viewpoints in degrees, joints in
  //! degrees with names, grasp, frames).
  Json extraJson(const DhChain& arm) const;
};

class InHandRig {
 public:
  //! Creates the renderer (UnavailableError without EGL) and the static scene.
  explicit InHandRig(const InHandRigOptions& options = {});
  ~InHandRig();
  InHandRig(const InHandRig&) = delete;
  InHandRig& operator=(const InHandRig&) = delete;

  //! Puts `model` into the hand: its bounding-box centre goes to the origin of N, its up axis
  //! along -N_y (InHandGeometry mount), rotated by the grasp offset; the palm distance follows
  //! from the model's extent along N_z. Rebuilds the fingers around it.
  void setObject(std::shared_ptr<const Model> model);
  const InHandGeometry& geometry() const { return *geometry_; }
  const InHandRigOptions& options() const { return options_; }
  //! Extent-based offset from the palm to the object centre used for the current object [m].
  double objectOffset() const { return geometry_->options().object_offset_m; }

  //! Renders the view at joint angles q [rad]; InvalidArgument naming the joint outside its
  //! limits; DataError without an object. `seed` drives noise (same seed → same images).
  InHandView render(const Eigen::VectorXd& q, std::uint64_t seed);

  //! What the robot predicts of its own body in its main eye at joints q [rad] (e.g. the
  //! encoder readings): its hand and arm models rendered at the forward kinematics of q, seen
  //! from the eye camera of q, without the object or the environment (a self-filter as on a
  //! real robot). CV_8UC1, 255 = body. InvalidArgument for q outside the limits.
  cv::Mat selfMask(const Eigen::VectorXd& q);

  //! Triangles in the current scene (object + robot + environment).
  std::size_t triangleCount() const;

 private:
  void addRobot(Scene& scene, const InHandState& state) const;
  struct Impl;
  InHandRigOptions options_;
  std::unique_ptr<InHandGeometry> geometry_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mop::sim
