#pragma once
//! \file inhand_stages.hpp
//! The stages of InHandSegmenter::segment (sec. 3.1.2, Fig. 26), each callable and testable on
//! its own: the image regions of the object box, the disparity over the outer box, the per-image
//! colour models, the cut grid, and the per-pixel evidence of the graph cut. segment() runs them
//! in this order; most users only need InHandSegmenter.

#include <opencv2/core.hpp>
#include <string>

#include "mop/core/camera.hpp"
#include "mop/core/rng.hpp"
#include "mop/segment/color_gmm.hpp"
#include "mop/segment/inhand_segmenter.hpp"

namespace mop::segment {

//! Where the object box lies in the image (Fig. 26, left).
struct InHandRegions {
  BoxProjection outer_box, inner_box;  //!< the projections of the box and of the inner box
  //! Outer and inner rectangles, clipped to the image; with border_fallback, the outer one is
  //! also kept off a border strip of the image that is taken as background instead.
  cv::Rect outer, inner;
  int background_pixels = 0;  //!< image pixels outside `outer`
  std::string note;           //!< e.g. that the border strip is background (empty: none)
  std::string failure;        //!< why nothing can be segmented (empty: the regions are usable)
  bool ok() const { return failure.empty(); }
};

//! The outer and inner boxes of `box` in an image of `camera`'s size, with `options`'
//! inner_box_scale, border_fallback and min_region_pixels.
InHandRegions findInHandRegions(const PinholeCamera& camera, const ObjectBox& box,
                                const InHandSegmenterOptions& options);

//! The stereo cue over the outer box: the box's depth range [z_near, z_far] (widened by
//! depth_margin) maps to the disparity interval [d_far, d_near] of "near" pixels.
struct BoxDisparity {
  bool used = false;  //!< use_disparity is on and a right image or a disparity was given
  cv::Mat map;        //!< CV_32F over the outer box [px], NaN or <= 0 = invalid (empty: !used)
  double d_near = 0, d_far = 0;  //!< disparities of the outer box's nearest and farthest depth
  //! the inner box's depth range widened by inner_depth_margin, as disparities
  double d_inner_near = 0, d_inner_far = 0;
};

//! Disparity over `regions.outer` (sec. 3.1.2): the given disparity, or matched from the pair
//! (at disparity_scale of the image size when below 1). `bgr` is the left image.
BoxDisparity boxDisparity(const cv::Mat& bgr, const StereoInput& stereo,
                          const PinholeCamera& camera, const InHandRegions& regions,
                          const InHandSegmenterOptions& options);

//! The per-image colour models (Eq. 4), each trained on a seeded random subset of its region.
struct InHandColorModels {
  ColorGmm object, background;
  ColorGmm body;  //!< the robot's own colours (self_color_model with a self mask), else empty
  cv::Mat background_samples;  //!< the background model's training set (n × 3 CV_32F L*a*b*)
};

//! Trains the models from `lab` (the image in L*a*b*, CV_32FC3): the object model on the inner
//! box (without pixels the robot's `self_mask` covers or the disparity puts behind the box, and
//! with object_model_near_only only at the inner box's depth), the background model on the
//! image outside the outer box (and with background_from_far on box pixels behind it), the
//! body model on the predicted body. Draws the training pixels from `rng`.
InHandColorModels trainInHandColorModels(const cv::Mat& lab, const InHandRegions& regions,
                                         const BoxDisparity& disparity, const cv::Mat& self_mask,
                                         const InHandSegmenterOptions& options, Rng& rng);

//! The outer box at the graph cut's resolution (cut_scale, capped by max_cut_nodes).
struct InHandCutGrid {
  double scale = 1.0;  //!< cut resolution over full resolution
  cv::Size size;       //!< of the cut grid
  cv::Mat lab_full;    //!< the outer box's L*a*b* pixels at full resolution (continuous)
  cv::Mat lab;         //!< … at the cut's resolution
  cv::Mat disparity;   //!< BoxDisparity::map at the cut's resolution (empty without stereo)
  //! where the body model applies (the predicted body dilated by self_margin), at full and at
  //! cut resolution; empty without a body model
  cv::Mat body_zone_full, body_zone;
  bool scaled() const { return scale < 1.0; }
};

InHandCutGrid makeInHandCutGrid(const cv::Mat& lab, const cv::Rect& outer,
                                const BoxDisparity& disparity, const cv::Mat& self_mask,
                                bool body_model, const InHandSegmenterOptions& options);

//! Log-likelihood maps over the cut grid.
struct InHandEvidenceMaps {
  cv::Mat object_ll, background_ll;  //!< log P_obj, log P_bg (CV_32F)
  cv::Mat ratio;                     //!< log P_obj − log P_bg plus the priors and cues [nats]
};

//! The terms of a pixel's evidence beside the colour models: the object prior, the spatial
//! prior towards the outer box's edge and the disparity cue.
class InHandEvidence {
 public:
  InHandEvidence(const InHandRegions& regions, const BoxDisparity& disparity,
                 const InHandSegmenterOptions& options);
  //! The disparity cue of disparity `d` [px]: disparity_bonus at the box's depth, −far_penalty
  //! behind it, 0 in front of it or when invalid.
  float disparityCue(float d) const;
  //! edge_log_prior scaled by how far (x, y) (full-resolution outer-box coordinates, pixel
  //! centres) lies from the inner box towards the outer box's edge: 0 on the inner box.
  float edgePrior(double x, double y) const;
  //! The maps of `models` over `grid`.
  InHandEvidenceMaps maps(const InHandColorModels& models, const InHandCutGrid& grid) const;

 private:
  InHandSegmenterOptions o_;
  cv::Rect outer_, inner_;
  double d_near_, d_far_;
  bool stereo_;
};

}  // namespace mop::segment
