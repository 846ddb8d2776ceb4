#pragma once
//! \file sim_environment.hpp
//! The rendered in-hand environment of chapter 3: the simulated iCub (mop::sim::InHandRig) holds
//! one object of a set, the arm is driven to viewpoints through the viewpoint → joint table
//! (sec. 3.3.1, Eq. 13-14), every observation is a rendered eye image that is segmented from
//! its background (mop::segment, sec. 3.1.2: box from forward kinematics of the *reported*
//! joints, Lab GMMs, graph cut, disparity) and described by a colour histogram of the object
//! pixels in CIE L*a*b*, a* × b* only (sec. 3.2: "100 bins for a* and b*", here 10 × 10).
//! The viewpoint the robot measures comes from the encoder readings (Eq. 11-12), not from the
//! true pose, so proprioceptive noise reaches the recogniser as on the robot.

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mop/active/recognition_trial.hpp"
#include "mop/sim/object_set.hpp"

namespace mop::sim {
class InHandGeometry;
}

namespace mop::active {

struct SimEnvironmentOptions {
  //! Grasp offset (rotation about the hand axes) [deg]: the grasp-change study (sec. 3.6.1.2).
  Eigen::Vector3d grasp_rotation_deg = Eigen::Vector3d::Zero();
  double encoder_noise_deg = 0.5;  //!< Gaussian noise of the reported joints [deg]
  double pixel_noise_sigma = 2.5;  //!< colour noise per channel [8-bit levels]
  //! true: the object pixels come from mop::segment (stereo + GMMs + graph cut); false: from
  //! the renderer's ground-truth mask (isolates recognition from segmentation errors).
  bool segment = true;
  bool stereo = true;  //!< disparity cue of the segmenter (renders the second eye)
  //! Edge of the expected-object box (sec. 3.1.2) [m]; 0 = from the set: 1.15 × the largest
  //! bounding-box edge of its objects + 2 cm (the robot knows the size limit of what it holds).
  double box_size_m = 0;
  //! The robot predicts its own hand and arm at the encoder readings (InHandRig::selfMask) for
  //! the segmenter's colour models (beyond the dissertation; measured in docs/segment.md).
  bool self_model = true;
  //! The segmenter: segment::extendedOptions() (true: the configuration that segmented the rig
  //! best, docs/segment.md) or the dissertation's pipeline with the self mask and inner box 0.35
  //! (false: the configuration of the earlier rig results).
  bool extended_segmentation = true;
  //! Inner (object-model) box fraction; 0 = the segmenter configuration's own (0.45 extended,
  //! 0.35 otherwise).
  double inner_box_scale = 0;
  int histogram_bins = 10;  //!< bins per axis a*, b* (10 × 10 = 100, sec. 3.2)
  //! Observe √h instead of the histogram h: Euclidean distances between observations become
  //! Hellinger distances (≤ √2), which weigh a few percent of mass moved between neighbouring
  //! bins by shading less than the plain difference does (docs/active.md, measured on office8).
  bool sqrt_histogram = true;
  std::size_t table_samples = 20000;  //!< joint samples of each object's viewpoint table
  std::uint64_t table_seed = 11;
  //! Viewpoints reset() and moveTo() use (the band the dissertation's robot reached, sec. 3.6).
  ViewRegion region;
  void validate() const;
};

class SimInHandEnvironment : public InHandEnvironment {
 public:
  //! Creates the renderer (UnavailableError without EGL). The set must have objects.
  SimInHandEnvironment(sim::ObjectSet set, const SimEnvironmentOptions& options = {});
  ~SimInHandEnvironment() override;
  SimInHandEnvironment(const SimInHandEnvironment&) = delete;
  SimInHandEnvironment& operator=(const SimInHandEnvironment&) = delete;

  int objectCount() const override;
  //! Puts object `object` into the hand and the arm at a random viewpoint of the region.
  void reset(int object, std::uint64_t seed) override;
  Viewpoint measuredViewpoint() const override;
  //! Renders the current view, segments the object and returns its 100-bin histogram (sum 1),
  //! or its element-wise square root with sqrt_histogram (unit norm); all zero when nothing
  //! was segmented.
  Eigen::VectorXf observe() override;
  void moveTo(const Viewpoint& target) override;
  ViewRegion reachable() const override { return options_.region; }
  Eigen::VectorXd joints() const override;
  //! Moves to q clamped to the limits; a configuration in which the eye cannot see the object
  //! (distance, gaze angle, torso in the way) is refused and the arm stays where it was.
  void moveJoints(const Eigen::VectorXd& q) override;
  Eigen::VectorXd jointMin() const override;
  Eigen::VectorXd jointMax() const override;
  cv::Mat lastImage() const override;
  Eigen::VectorXf lastKeyframeFeature() const override;
  //! The object mask (CV_8UC1, 255 = object) the last observation was described by: the
  //! segmenter's, or the renderer's with segment = false. Empty before the first observation.
  cv::Mat lastMask() const;
  //! Distance from the palm to the held object's centre along the hand's z axis [m] (the rig's
  //! InHandGeometryOptions::object_offset_m for the object in the hand).
  double objectOffset() const;

  //! The true viewpoint of the current configuration (in the object's hand frame) [rad].
  Viewpoint trueViewpoint() const;
  //! Names of the set's objects, in index order.
  std::vector<std::string> objectNames() const;
  //! Object pixels of the last observation, and the IoU of its mask with the truth.
  int lastObjectPixels() const;
  double lastMaskIoU() const;
  const SimEnvironmentOptions& options() const { return options_; }

 private:
  struct Impl;
  SimEnvironmentOptions options_;
  std::unique_ptr<Impl> impl_;
};

//! Edge of the expected-object box for a set [m]: 1.15 × the largest bounding-box edge of its
//! objects + 2 cm (room for the grasp and the forward-kinematics error). The robot knows the
//! size limit of the objects it is handed (sec. 3.1.2).
double expectedBoxEdge(const sim::ObjectSet& set);

//! Colour histogram of the masked pixels of a BGR image (mop::features::ColorHistogram: CIE
//! L*a*b*, bins × bins over a*, b* ∈ [-110, 110]), normalised to sum 1 (all zero for an
//! empty mask). Shared by the rendered environment and the learning of real recordings.
Eigen::VectorXf abHistogram(const cv::Mat& bgr, const cv::Mat& mask, int bins);

//! The observation of the rendered environment from an eye image (BGR) and the object mask:
//! abHistogram with `bins`, or its element-wise square root with `sqrt_histogram` (unit norm).
Eigen::VectorXf inHandObservation(const cv::Mat& bgr, const cv::Mat& mask, int bins,
                                  bool sqrt_histogram);

//! The viewpoint (Eq. 11-12) [rad] the rig's kinematics give for the joints q [rad]: what the
//! robot measures from its encoder readings (InvalidArgument naming a joint outside its limits).
Viewpoint rigViewpoint(const sim::InHandGeometry& geometry, const Eigen::VectorXd& q);

}  // namespace mop::active
