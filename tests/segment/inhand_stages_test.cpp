// The stages of InHandSegmenter::segment, each on its own, against analytic values: the regions
// from the pinhole projection, the disparity interval from fx·B/z, the evidence terms from their
// definitions, the cut grid's node cap, and colour models that learn the region they are given.
#include "mop/segment/inhand_stages.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mop/core/rng.hpp"

using namespace mop;
using namespace mop::segment;

namespace {

const PinholeCamera kCamera{Intrinsics{200, 200, 159.5, 119.5, 320, 240}};

ObjectBox boxAt(double x, double y, double z, double edge) {
  ObjectBox b;
  b.T_object_in_camera = Eigen::Isometry3d(Eigen::Translation3d(x, y, z));
  b.size = Eigen::Vector3d::Constant(edge);
  return b;
}

}  // namespace

TEST(InHandStages, RegionsAreTheProjectedBoxesAndFailuresSayWhy) {
  InHandSegmenterOptions o;
  o.inner_box_scale = 0.5;
  const InHandRegions g = findInHandRegions(kCamera, boxAt(0, 0, 0.5, 0.1), o);
  ASSERT_TRUE(g.ok()) << g.failure;
  EXPECT_TRUE(g.note.empty());
  EXPECT_EQ(g.outer, projectBox(kCamera, boxAt(0, 0, 0.5, 0.1).T_object_in_camera,
                                Eigen::Vector3d::Constant(0.1))
                         .rect);
  // The inner box: half the edge, so about half the width (its near face is farther away).
  EXPECT_NEAR(g.inner.width, g.outer.width * 0.5 * 0.45 / 0.475, 2.0);
  EXPECT_EQ(g.inner & g.outer, g.inner);
  EXPECT_EQ(g.background_pixels, 320 * 240 - g.outer.area());
  EXPECT_DOUBLE_EQ(g.outer_box.z_min, 0.45);

  EXPECT_NE(findInHandRegions(kCamera, boxAt(0, 0, 0.02, 0.1), o).failure.find("behind"),
            std::string::npos);
  EXPECT_NE(findInHandRegions(kCamera, boxAt(5, 0, 0.5, 0.1), o).failure.find("outside the image"),
            std::string::npos);
  // A box larger than the view: a border strip of round(0.06 · 240) = 14 px becomes background.
  const InHandRegions close = findInHandRegions(kCamera, boxAt(0, 0, 1.0, 1.0), o);
  ASSERT_TRUE(close.ok()) << close.failure;
  EXPECT_EQ(close.outer, cv::Rect(14, 14, 320 - 28, 240 - 28));
  EXPECT_NE(close.note.find("border strip of 14 px"), std::string::npos);
  o.border_fallback = 0;
  EXPECT_FALSE(findInHandRegions(kCamera, boxAt(0, 0, 1.0, 1.0), o).ok());
}

TEST(InHandStages, DisparityIntervalIsTheBoxsDepthRangeAsFxBOverZ) {
  InHandSegmenterOptions o;
  o.depth_margin = 0.05;
  o.inner_depth_margin = 0.02;
  const InHandRegions g = findInHandRegions(kCamera, boxAt(0, 0, 0.5, 0.1), o);
  StereoInput stereo;
  stereo.baseline = 0.07;
  stereo.disparity = cv::Mat(240, 320, CV_32F, cv::Scalar(7.0));
  const cv::Mat left(240, 320, CV_8UC3, cv::Scalar(0, 0, 0));
  const BoxDisparity d = boxDisparity(left, stereo, kCamera, g, o);
  ASSERT_TRUE(d.used);
  EXPECT_NEAR(d.d_near, 200 * 0.07 / (0.45 - 0.05), 1e-9);
  EXPECT_NEAR(d.d_far, 200 * 0.07 / (0.55 + 0.05), 1e-9);
  EXPECT_NEAR(d.d_inner_near, 200 * 0.07 / (0.475 - 0.02), 1e-9);
  EXPECT_NEAR(d.d_inner_far, 200 * 0.07 / (0.525 + 0.02), 1e-9);
  ASSERT_EQ(d.map.size(), g.outer.size());
  EXPECT_FLOAT_EQ(d.map.at<float>(0, 0), 7.0f);
  // No stereo, or the cue switched off: no disparity.
  EXPECT_FALSE(boxDisparity(left, StereoInput{}, kCamera, g, o).used);
  o.use_disparity = false;
  EXPECT_FALSE(boxDisparity(left, stereo, kCamera, g, o).used);
}

TEST(InHandStages, EvidenceTermsFollowTheirDefinitions) {
  InHandSegmenterOptions o;
  o.disparity_bonus = 1.5;
  o.far_penalty = 3.0;
  o.edge_log_prior = -4.0;
  InHandRegions g;
  g.outer = cv::Rect(100, 50, 100, 80);
  g.inner = cv::Rect(125, 70, 50, 40);  // 25 px from the left edge, 20 px from the top
  BoxDisparity d;
  d.used = true;
  d.d_near = 40;
  d.d_far = 20;
  const InHandEvidence e(g, d, o);
  EXPECT_FLOAT_EQ(e.disparityCue(30), 1.5f);   // at the box's depth
  EXPECT_FLOAT_EQ(e.disparityCue(10), -3.0f);  // behind it
  EXPECT_FLOAT_EQ(e.disparityCue(50), 0.0f);   // in front of it
  EXPECT_FLOAT_EQ(e.disparityCue(std::nanf("")), 0.0f);
  EXPECT_FLOAT_EQ(e.disparityCue(0), 0.0f);
  // Outer-box coordinates of pixel centres: the inner box spans x ∈ [25, 75), y ∈ [20, 60).
  EXPECT_FLOAT_EQ(e.edgePrior(49.5, 39.5), 0.0f);
  EXPECT_FLOAT_EQ(e.edgePrior(-0.5, 39.5), -4.0f);                     // on the left edge
  EXPECT_NEAR(e.edgePrior(12.0 - 0.5, 39.5), -4.0 * 13 / 25.0, 1e-6);  // half-way, x + 0.5 = 12
  EXPECT_FLOAT_EQ(e.edgePrior(49.5, 79.5), -4.0f);                     // bottom edge
}

TEST(InHandStages, CutGridHonoursTheNodeCap) {
  InHandSegmenterOptions o;
  o.cut_scale = 0.5;
  const cv::Mat lab(240, 320, CV_32FC3, cv::Scalar(50, 0, 0));
  const cv::Rect roi(20, 20, 200, 160);
  const InHandCutGrid a = makeInHandCutGrid(lab, roi, {}, {}, false, o);
  EXPECT_EQ(a.size, cv::Size(100, 80));
  EXPECT_EQ(a.lab_full.size(), roi.size());
  EXPECT_TRUE(a.disparity.empty());
  EXPECT_TRUE(a.body_zone.empty());
  o.max_cut_nodes = 2000;  // 0.5² · 32000 = 8000 nodes > 2000: scale √(2000/32000) = 0.25
  const InHandCutGrid b = makeInHandCutGrid(lab, roi, {}, {}, false, o);
  EXPECT_NEAR(b.scale, 0.25, 1e-12);
  EXPECT_EQ(b.size, cv::Size(50, 40));
  EXPECT_LE(b.size.area(), 2000);
  o.max_cut_nodes = 0;
  o.cut_scale = 1.0;
  EXPECT_FALSE(makeInHandCutGrid(lab, roi, {}, {}, false, o).scaled());
}

TEST(InHandStages, ColourModelsLearnTheirRegions) {
  // A red object on a blue wall, the box around the object: the object model prefers red, the
  // background model blue, and the seeded draws repeat.
  cv::Mat bgr(240, 320, CV_8UC3, cv::Scalar(200, 60, 30));
  const InHandSegmenterOptions o;
  const InHandRegions g = findInHandRegions(kCamera, boxAt(0, 0, 0.5, 0.1), o);
  ASSERT_TRUE(g.ok());
  bgr(g.inner).setTo(cv::Scalar(30, 40, 210));
  cv::Mat noise(bgr.size(), CV_8UC3);
  cv::theRNG().state = 7;
  cv::randu(noise, 0, 6);
  bgr += noise;
  const cv::Mat lab = bgrToLab(bgr);
  const cv::Vec3f red = lab.at<cv::Vec3f>(g.inner.y + 2, g.inner.x + 2),
                  blue = lab.at<cv::Vec3f>(2, 2);
  Rng rng(1), rng2(1);
  const InHandColorModels m = trainInHandColorModels(lab, g, {}, {}, o, rng);
  EXPECT_GT(m.object.logLikelihood(red), m.object.logLikelihood(blue) + 5);
  EXPECT_GT(m.background.logLikelihood(blue), m.background.logLikelihood(red) + 5);
  EXPECT_TRUE(m.body.empty());
  EXPECT_EQ(m.background_samples.rows, o.max_training_samples);
  const InHandColorModels again = trainInHandColorModels(lab, g, {}, {}, o, rng2);
  EXPECT_EQ(cv::norm(m.background_samples, again.background_samples, cv::NORM_INF), 0.0);
}
