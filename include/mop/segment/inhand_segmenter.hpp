#pragma once
//! \file inhand_segmenter.hpp
//! Figure/ground segmentation of an object held in the robot's hand (sec. 3.1.2, Fig. 26).
//!
//! The hand pose (forward kinematics) plus an offset gives the expected object centre; a 3D box
//! around it, projected into the eye image, bounds the object. Per image, a background GMM is
//! trained on the pixels between the projected outer box and the image border, an object GMM
//! on a smaller inner box (CIE L*a*b* pixels, EM). The two per-pixel log-likelihoods, with the
//! object side raised for pixels that the stereo disparity puts at the box's depth, are the
//! unary terms of an 8-connected, contrast-sensitive graph cut inside the outer box, whose
//! minimum cut (Boykov–Kolmogorov max-flow) is the object mask.

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "mop/core/camera.hpp"
#include "mop/core/options.hpp"
#include "mop/segment/color_gmm.hpp"
#include "mop/segment/graph_cut.hpp"

namespace mop::segment {

//! The expected object: an oriented 3D box in the eye-camera frame.
struct ObjectBox {
  //! Box centre and axes in the (left) eye-camera frame (x right, y down, z forward).
  Eigen::Isometry3d T_object_in_camera = Eigen::Isometry3d::Identity();
  //! Edge lengths along the box's x, y, z axes [m]: the largest object expected (sec. 3.1.2:
  //! "object sizes do not exceed certain limits").
  Eigen::Vector3d size = Eigen::Vector3d(0.16, 0.16, 0.16);

  //! Throws InvalidArgument for non-finite poses or edge lengths <= 0.
  void validate() const;
};

//! The box of sec. 3.1.2: palm pose from forward kinematics, plus an offset given in the hand
//! frame [m] to the expected object centre; the box axes are the hand axes.
ObjectBox boxFromHandPose(const Eigen::Isometry3d& T_hand_in_camera,
                          const Eigen::Vector3d& offset_in_hand, const Eigen::Vector3d& size);

//! Where a box lands in an image.
struct BoxProjection {
  bool in_front = false;        //!< all eight corners have z > 0 in the camera frame
  cv::Rect2d bounds;            //!< bounding rectangle of the projected corners [px], unclipped
  cv::Rect rect;                //!< pixels covered by `bounds`, clipped to the image (may be empty)
  double z_min = 0, z_max = 0;  //!< depth range of the corners [m]
};

//! Projects the eight corners of a box of edge lengths `size` at `T_object_in_camera`.
BoxProjection projectBox(const PinholeCamera& camera, const Eigen::Isometry3d& T_object_in_camera,
                         const Eigen::Vector3d& size);

enum class StereoMatcher {
  kBlockMatching,  //!< cv::StereoBM (fast)
  kSemiGlobal      //!< cv::StereoSGBM (denser, slower)
};

struct InHandSegmenterOptions {
  //! Inner (object-model) box edges as a fraction of the outer box edges, same centre; the
  //! inner box "is supposed to contain little or no background" (sec. 3.1.2).
  double inner_box_scale = 0.5;
  //! Object and background models: K = 3 and 5; diagonal Σ_k (a special case of Eq. (4)) is
  //! 4–5× faster to train with cv::ml::EM than full Σ_k and segmented as well in our
  //! measurements (docs/segment.md); CovarianceShape::kFull gives Eq. (4) in full.
  ColorGmmOptions object_gmm = {3, CovarianceShape::kDiagonal};
  ColorGmmOptions background_gmm = {5, CovarianceShape::kDiagonal};
  //! Training pixels drawn at random (seeded) from each region at most. cv::ml::EM costs about
  //! 25 µs of CPU per sample for K = 5, full Σ, 10 iterations (9 µs diagonal), so this bounds
  //! the training time (sec. 3.1.2 reports ≈ 50 ms for training).
  int max_training_samples = 200;
  //! A region with fewer pixels than this cannot train its model: the result is an empty mask
  //! with a message.
  int min_region_pixels = 30;
  //! Unary costs: the log-likelihood ratio log P_obj − log P_bg clamped to ± this [nats].
  double max_unary = 20.0;
  //! λ of the contrast-sensitive pairwise term (graph_cut.hpp) [nats].
  double lambda = 10.0;
  Connectivity connectivity = Connectivity::k8;  //!< sec. 3.1.2: 8-connected
  //! Pixels on the edge of the outer box (where it is not the image border) are background:
  //! the box bounds the object by construction.
  bool outer_edge_is_background = true;
  //! Graph cut (and likelihoods) on the outer-box crop resized by this factor (≤ 1); the mask
  //! is scaled back up. 1 = full resolution.
  double cut_scale = 0.5;
  //! With cut_scale < 1: the cut is solved again at full resolution in a band of this many
  //! pixels on each side of the coarse boundary, all other pixels keeping their coarse label
  //! (coarse-to-fine). 0 = plain upsampling.
  int refine_band = 2;
  //! The coarse cut grid holds at most this many nodes: for a large projected box the cut
  //! scale drops below cut_scale (beyond the dissertation; 0 = no cap). Bounds the time of the
  //! cut, which grows faster than linearly with the nodes.
  int max_cut_nodes = 0;
  //! Keep only the 8-connected object component with the largest area (beyond the
  //! dissertation; false reproduces sec. 3.1.2 exactly).
  bool keep_largest_component = true;
  //! Iterated re-estimation (GrabCut-style, beyond the dissertation; 0 = its single pass):
  //! after each cut both colour models are trained again from the labelling — the object model
  //! on the pixels labelled object (minus predicted body pixels and, with the stereo cue,
  //! pixels behind the box), the background model half on its first training set, half on the
  //! outer-box pixels labelled background — and the outer box is cut again.
  int reestimate_iterations = 0;
  //! Log prior ratio log P(object) − log P(background) of an outer-box pixel, added to every
  //! unary [nats] (beyond the dissertation, which has none: 0). Negative: pixels neither colour
  //! model explains (a surface seen only inside the box) go to the background.
  double object_log_prior = 0.0;
  //! Spatial prior (beyond the dissertation; 0 = off): a pixel outside the projected inner box
  //! gets this many nats (≤ 0) added to its log ratio in proportion to how far it lies towards
  //! the outer box's edge (0 on the inner box, the full value on the outer edge, per axis the
  //! larger fraction). The object is held at the box centre; surfaces seen only near the box's
  //! edge that neither colour model explains go to the background.
  double edge_log_prior = 0.0;
  //! The background is open (beyond the dissertation): its mixture gets one more component, a
  //! uniform density of this log value over L*a*b* [nats; the L*a*b* cube 100 × 255 × 255 is
  //! ≈ e^14.7, so −14.7 is "uniform with weight 1"], so that a colour the object model explains
  //! worse than this is background even when no background training pixel had it (a surface
  //! seen only inside the box). 0 = off (the dissertation's closed background model).
  double background_outlier_log_density = 0.0;
  //! With the stereo cue: the object model trains only on inner-box pixels whose disparity puts
  //! them inside the 3D inner box (its depth range widened by inner_depth_margin), when at least
  //! min_region_pixels such pixels exist (beyond the dissertation: the projected inner box of a
  //! small object holds table and wall).
  bool object_model_near_only = false;
  double inner_depth_margin = 0.02;  //!< [m]
  //! With keep_largest_component: keep the component with the largest summed log-likelihood
  //! ratio instead of the largest area (beyond the dissertation).
  bool component_by_evidence = false;
  //! With the stereo cue: outer-box pixels whose disparity puts them clearly behind the box
  //! (beyond its far corner + depth_margin, off the self mask) are known background and join the
  //! background model's training set, drawn uniformly over them and the outside region together
  //! (the set's size stays max_training_samples). Beyond the dissertation: when the box covers
  //! most of the image, the table and wall behind the object are seen only inside it.
  bool background_from_far = false;

  // Disparity cue (sec. 3.1.2): near pixels get their object probability raised.
  bool use_disparity = true;
  //! Added to log P_obj of pixels whose stereo depth lies within the box's depth range widened
  //! by depth_margin [nats].
  double disparity_bonus = 1.5;
  //! Subtracted from log P_obj of pixels whose stereo depth is clearly behind the box (beyond
  //! the far corner + depth_margin) [nats] (beyond the dissertation; 0 = only its near-pixel
  //! boost).
  double far_penalty = 3.0;
  double depth_margin = 0.05;  //!< [m]
  //! Inner-box pixels whose disparity puts them behind the box do not train the object model
  //! (beyond the dissertation: the inner box of a small object holds background too).
  bool exclude_far_from_object_model = true;
  //! When the projected outer box leaves fewer than 20 × min_region_pixels of the image (an
  //! object held close to the eye), a strip of this fraction of the shorter image side along
  //! the border becomes the background region (beyond the dissertation; 0 = fail instead).
  double border_fallback = 0.06;
  //! Background training samples drawn from the self mask (see segment()) at most.
  int self_training_samples = 150;
  //! With a self mask: the robot's body gets a colour model of its own (trained on the predicted
  //! body pixels outside the inner box, K and Σ as object_gmm) that explains background only
  //! within self_margin pixels of the predicted body; the scene background model then trains
  //! on outside pixels off the body (beyond the dissertation; false: the body pixels join the
  //! background model's training set). A white object away from a white arm is then not
  //! explained by the background.
  bool self_color_model = false;
  int self_margin = 6;  //!< [px] at full resolution
  //! The stereo pair is matched at this fraction of the image size (disparities scaled back;
  //! beyond the dissertation; 1 = full resolution). The cut is coarse anyway.
  double disparity_scale = 1.0;
  StereoMatcher matcher = StereoMatcher::kBlockMatching;
  int block_size = 9;  //!< stereo matching window [px], odd

  std::uint64_t seed = 0;  //!< training-pixel sampling and EM initialisation
  bool keep_maps = false;  //!< return the probability maps (Fig. 26) in the result

  //! Throws InvalidArgument naming the field and its value.
  void validate() const;

  //! The options a user sets by flag (`mop experiment segmentation`); validate() checks them.
  //! Where extendedOptions() differs from the default, the help says so.
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.inner_box_scale, field("--inner-scale",
                               "inner (object-model) box edges as a fraction of "
                               "the outer box (0.45 in extendedOptions())"));
    v(o.reestimate_iterations,
      field("--iterations",
            "re-estimate both colour models from the cut and cut again this many times "
            "(GrabCut-style, beyond the dissertation; 0 = its single pass)"));
    v(o.matcher, field("--matcher", "stereo matcher: bm (cv::StereoBM) or sgbm (cv::StereoSGBM)"),
      options::Names<StereoMatcher>{{"bm", StereoMatcher::kBlockMatching},
                                    {"sgbm", StereoMatcher::kSemiGlobal}});
    v(o.object_log_prior,
      field("--object-prior",
            "log P(object) - log P(background) added to every box pixel's unary [nats] "
            "(beyond the dissertation; 0 = none)"));
    v(o.background_outlier_log_density,
      field("--bg-outlier",
            "log density of a uniform outlier component added to the background model [nats], "
            "e.g. -16 (beyond the dissertation; 0 = off)"));
    v(o.object_model_near_only,
      field("--near-object-model",
            "train the object model only on inner-box pixels at the box's depth (stereo)"));
    v(o.inner_depth_margin,
      field("--inner-depth-margin",
            "with --near-object-model: margin around the inner box's depth range [m] (0.05 in "
            "extendedOptions())"));
    v(o.edge_log_prior,
      field("--edge-prior",
            "log prior [nats, <= 0] added towards the outer box's edge (0 on the inner box; 0 = "
            "off)"));
    v(o.background_from_far, field("--far-background",
                                   "with stereo: box pixels that the disparity puts behind the box "
                                   "train the background model"));
    v(o.component_by_evidence,
      field("--component-by-evidence",
            "keep the mask component with the most object evidence instead of the largest"));
    v(o.self_color_model, field("--self-color-model",
                                "with a self mask: a colour model of the robot's body, used only "
                                "near its predicted pixels"));
    v(o.self_margin, field("--self-margin",
                           "with --self-color-model: where the body model "
                           "applies, px around the predicted body"));
    v(o.max_training_samples, field("--train-samples", "training pixels per colour model at most"));
    v(o.max_cut_nodes, field("--max-cut-nodes",
                             "cap on the coarse cut grid's nodes (0 = none; "
                             "4096 in extendedOptions())"));
    v(o.disparity_scale,
      field("--disparity-scale", "match the stereo pair at this fraction of the image size"));
    v(o.disparity_bonus,
      field("--disparity-bonus", "nats added to log P_obj of pixels at the box's depth"));
    v(o.far_penalty,
      field("--far-penalty", "nats subtracted from log P_obj of pixels behind the box"));
    v(o.depth_margin,
      field("--depth-margin", "margin around the box's depth range for the disparity cue [m]"));
  }
};

//! The options beyond the dissertation that segmented the rendered iCub rig best in mop's
//! measurements (docs/segment.md, "rendered rig"): the defaults (the dissertation's pipeline)
//! plus inner box 0.45, object model from the 3D inner box's depth, background from pixels behind
//! the box, the body colour model near the self mask and the component with the most evidence. The
//! self-mask options act only when segment() gets a self mask, the depth ones only with stereo.
InHandSegmenterOptions extendedOptions();

//! Optional second eye. The pair must be rectified with the right camera displaced by
//! `baseline` along +x of the left camera and the same intrinsics (a point at depth z [m]
//! appears d = fx · baseline / z pixels further left in the right image).
struct StereoInput {
  cv::Mat right;        //!< CV_8UC3 BGR right-eye image, the size of the left image; or empty
  cv::Mat disparity;    //!< or a precomputed CV_32FC1 left-image disparity [px] (≤ 0/NaN invalid)
  double baseline = 0;  //!< [m]
  bool empty() const { return right.empty() && disparity.empty(); }
};

struct InHandSegmentation {
  //! CV_8UC1, the image size: 255 object, 0 background. All zero when !ok.
  cv::Mat mask;
  bool ok = false;      //!< false: nothing segmented, `message` says why
  std::string message;  //!< why !ok, or notes (e.g. "disparity ignored: …")
  cv::Rect outer;       //!< projected outer box, clipped to the image
  cv::Rect inner;       //!< projected inner box, clipped
  int object_pixels = 0;
  double energy = 0;  //!< graph-cut energy of the mask (of the last cut solved)
  //! With keep_maps: log P_obj, log P_bg (CV_32F over `outer` at the coarse cut resolution,
  //! before the disparity cue) and the disparity over `outer` [px] (empty without stereo).
  cv::Mat object_log_likelihood, background_log_likelihood, disparity;
  struct Timing {
    double lab_ms = 0, train_ms = 0, likelihood_ms = 0, disparity_ms = 0, cut_ms = 0, total_ms = 0;
  } timing;  //!< wall-clock per stage [ms]
};

class InHandSegmenter {
 public:
  explicit InHandSegmenter(InHandSegmenterOptions options = {});
  const InHandSegmenterOptions& options() const { return options_; }

  //! Segments the object in `bgr` (CV_8UC3, the camera's image size). Unusable geometry (box
  //! behind the camera or outside the image, regions too small to train a model) gives
  //! ok = false, an all-zero mask and a message. Wrong image type/size or invalid stereo input
  //! throws DataError.
  //!
  //! `self_mask` (optional, CV_8UC1 of the image size, non-zero = pixel the robot's own body is
  //! predicted at: its model rendered at the forward kinematics of the encoder readings, beyond
  //! the dissertation) tells the robot's hand and arm apart from the object without hard
  //! constraints: predicted body pixels do not train the object model, and those outside the
  //! inner box train the background model too (up to self_training_samples). Body pixels that
  //! the object occludes are still free to be labelled object by the cut.
  InHandSegmentation segment(const cv::Mat& bgr, const PinholeCamera& camera, const ObjectBox& box,
                             const StereoInput& stereo = {}, const cv::Mat& self_mask = {}) const;

 private:
  InHandSegmenterOptions options_;
};

//! Disparity of a rectified pair (cv::StereoBM or cv::StereoSGBM) over `roi` of the left image
//! [px], CV_32FC1 of roi's size; invalid pixels are NaN. `max_disparity` [px] bounds the search.
cv::Mat computeDisparity(const cv::Mat& left_bgr, const cv::Mat& right_bgr, const cv::Rect& roi,
                         int max_disparity, StereoMatcher matcher, int block_size);

//! Keeps the 8-connected non-zero component of `labels` (CV_8UC1, set to 0/1) with the largest
//! sum of `evidence` (CV_32FC1, each value clamped to ±cap; it may be a coarser grid than
//! labels, looked up at the pixel's relative position). Used with component_by_evidence.
void keepMostEvidentComponent(cv::Mat& labels, const cv::Mat& evidence, float cap);

//! Intersection over union of two binary masks (non-zero = set) of equal size; 1 when both
//! are empty. Throws DataError on size/type mismatch.
double maskIoU(const cv::Mat& a, const cv::Mat& b);

}  // namespace mop::segment
