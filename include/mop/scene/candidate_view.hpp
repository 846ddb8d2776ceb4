#pragma once
//! \file candidate_view.hpp
//! Object candidates as RGB-D views a classifier can label (colour crop, depth, mask, and the
//! organized points), and the annotated scene image of Fig. 23 (boxes and labels drawn on the
//! colour image).

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mop/core/rgbd_frame.hpp"
#include "mop/io/point_cloud.hpp"
#include "mop/scene/table_top.hpp"

namespace mop::scene {

//! Intrinsics of an organized cloud, fitted by least squares to u = fx x/z + cx and
//! v = fy y/z + cy over the valid points of every 4th row and column (all of them when that gives
//! fewer than 1000) (PCL's Kinect clouds carry no camera). Throws DataError
//! when the cloud is not organized or has fewer than 100 valid points, or when the fit residual
//! exceeds `max_rms_px` (the points are not a pinhole projection).
PinholeCamera estimateCamera(const CloudXYZRGBA& organized, double max_rms_px = 1.0);

//! The colour image (CV_8UC3 BGR) of an organized cloud.
cv::Mat cloudColorImage(const CloudXYZRGBA& organized);

//! One candidate as an RGB-D view: the crop around its pixels (plus `margin` pixels).
struct CandidateView {
  RgbdFrame frame;  //!< colour, depth [m], mask (255 = candidate) of the crop; camera shifted
  cv::Mat points;   //!< CV_32FC3 organized x y z [m] of the crop (camera frame); NaN = missing
  cv::Rect crop;    //!< the crop in the full image
};

//! Throws DataError when the cloud is not organized or the candidate has no pixels.
CandidateView makeCandidateView(const CloudXYZRGBA& organized, const PinholeCamera& camera,
                                const SceneCandidate& candidate, int margin = 8);

//! Text drawn next to a candidate's box ("cup (0.83)"); empty text draws the box only.
struct CandidateLabel {
  std::string text;
};

//! The colour image with each candidate's 3D box (projected with `camera`), its pixels tinted
//! and its label drawn, as in Fig. 23. `labels` is empty or one per candidate.
cv::Mat drawCandidates(const cv::Mat& color, const PinholeCamera& camera,
                       const TableTopScene& scene, const std::vector<CandidateLabel>& labels = {});

//! Writes an image as PNG atomically (temporary sibling + rename); IoError names the file.
void writePngAtomic(const std::string& path, const cv::Mat& image);

}  // namespace mop::scene
