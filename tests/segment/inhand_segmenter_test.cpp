#include "mop/segment/inhand_segmenter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "mop/core/error.hpp"
#include "mop/segment/synthetic_scene.hpp"

using namespace mop;
using namespace mop::segment;

namespace {

ObjectBox expectedBox(const SyntheticInHandScene& s) {
  ObjectBox b;
  b.T_object_in_camera = s.T_expected_in_camera;
  b.size = Eigen::Vector3d(0.19, 0.19, 0.19);  // bounds every object of the generator
  return b;
}

}  // namespace

// An axis-aligned box straight ahead projects to the rectangle the pinhole equations give.
TEST(ProjectBox, AxisAlignedBoxAnalytic) {
  const PinholeCamera cam(Intrinsics{200, 200, 159.5, 119.5, 320, 240});
  const Eigen::Isometry3d T(Eigen::Translation3d(0.01, -0.02, 0.5));
  const BoxProjection p = projectBox(cam, T, Eigen::Vector3d(0.1, 0.2, 0.1));
  ASSERT_TRUE(p.in_front);
  // Widest extent at the near face z = 0.45.
  EXPECT_NEAR(p.bounds.x, 159.5 + 200 * (0.01 - 0.05) / 0.45, 1e-9);
  EXPECT_NEAR(p.bounds.x + p.bounds.width, 159.5 + 200 * (0.01 + 0.05) / 0.45, 1e-9);
  EXPECT_NEAR(p.bounds.y, 119.5 + 200 * (-0.02 - 0.1) / 0.45, 1e-9);
  EXPECT_NEAR(p.z_min, 0.45, 1e-12);
  EXPECT_NEAR(p.z_max, 0.55, 1e-12);
  EXPECT_EQ(p.rect.x, static_cast<int>(std::floor(p.bounds.x + 0.5)));
  EXPECT_EQ(p.rect.br().x, static_cast<int>(std::ceil(p.bounds.br().x + 0.5)));
  // Far off to the side: in front, but nothing of it in the image.
  const BoxProjection off = projectBox(cam, Eigen::Isometry3d(Eigen::Translation3d(5, 0, 0.5)),
                                       Eigen::Vector3d(0.1, 0.1, 0.1));
  EXPECT_TRUE(off.in_front);
  EXPECT_EQ(off.rect.area(), 0);
  const BoxProjection behind = projectBox(cam, Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.02)),
                                          Eigen::Vector3d(0.1, 0.1, 0.1));
  EXPECT_FALSE(behind.in_front);
}

TEST(ProjectBox, BoxFromHandPoseAddsOffsetInHandFrame) {
  Eigen::Isometry3d T_hand =
      Eigen::Translation3d(0, 0, 0.4) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  const ObjectBox b =
      boxFromHandPose(T_hand, Eigen::Vector3d(0.05, 0, 0), Eigen::Vector3d(0.1, 0.1, 0.1));
  // The hand's x axis is the camera's y axis after the 90° turn about z.
  EXPECT_NEAR(b.T_object_in_camera.translation().y(), 0.05, 1e-12);
  EXPECT_NEAR(b.T_object_in_camera.translation().x(), 0.0, 1e-12);
  EXPECT_NEAR(b.T_object_in_camera.translation().z(), 0.4, 1e-12);
}

// The stereo matcher recovers the object's disparity d = fx·B/z on the constructed pair.
TEST(Disparity, MatchesGeometryOnConstructedPair) {
  const SyntheticInHandScene s = makeSyntheticInHandScene(3);
  const BoxProjection p = projectBox(s.camera, s.T_object_in_camera, s.object_size);
  const cv::Mat d = computeDisparity(s.left, s.right, p.rect, 80, StereoMatcher::kBlockMatching, 9);
  ASSERT_EQ(d.size(), p.rect.size());
  const double fx = s.camera.intrinsics().fx;
  int good = 0, valid = 0;
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) {
      if (!s.mask.at<uchar>(p.rect.y + y, p.rect.x + x) || !(d.at<float>(y, x) > 0)) continue;
      ++valid;
      const double z_lo = p.z_min, z_hi = p.z_max;
      const double v = d.at<float>(y, x);
      good += v <= fx * s.baseline / z_lo + 1.5 && v >= fx * s.baseline / z_hi - 1.5;
    }
  ASSERT_GT(valid, 50);
  // Block matching errs on the object's periodic stripes and untextured faces; most valid
  // matches must still be at the geometric disparity.
  EXPECT_GT(double(good) / valid, 0.75);
}

// End to end on constructed scenes (textured box held over a textured background, with a grey
// hand below it): mean IoU with the exact ground-truth mask.
TEST(InHandSegmenter, SegmentsConstructedScenes) {
  InHandSegmenter seg;
  double sum = 0, sum_mono = 0;
  InHandSegmenterOptions mono_opt;
  mono_opt.use_disparity = false;
  InHandSegmenter mono(mono_opt);
  const int n = 6;
  for (int i = 0; i < n; ++i) {
    const SyntheticInHandScene s = makeSyntheticInHandScene(100 + i);
    StereoInput st;
    st.right = s.right;
    st.baseline = s.baseline;
    const InHandSegmentation r = seg.segment(s.left, s.camera, expectedBox(s), st);
    ASSERT_TRUE(r.ok) << r.message;
    const double iou = maskIoU(r.mask, s.mask);
    sum += iou;
    const InHandSegmentation m = mono.segment(s.left, s.camera, expectedBox(s));
    sum_mono += maskIoU(m.mask, s.mask);
    EXPECT_GT(iou, 0.7) << "scene " << i;
  }
  EXPECT_GT(sum / n, 0.85);
  EXPECT_GT(sum_mono / n, 0.75);
  // The disparity cue helps (or at least does not hurt) on average.
  EXPECT_GE(sum / n, sum_mono / n - 0.01);
}

TEST(InHandSegmenter, SameSeedSameMask) {
  const SyntheticInHandScene s = makeSyntheticInHandScene(7);
  InHandSegmenter seg;
  const auto a = seg.segment(s.left, s.camera, expectedBox(s));
  const auto b = seg.segment(s.left, s.camera, expectedBox(s));
  EXPECT_EQ(cv::countNonZero(a.mask != b.mask), 0);
}

// A precomputed disparity map is used like the one computed from the pair: handing the
// segmenter the exact disparity of the ground truth lifts the object probability on the
// object's pixels only.
TEST(InHandSegmenter, PrecomputedDisparityIsUsed) {
  const SyntheticInHandScene s = makeSyntheticInHandScene(8);
  cv::Mat disp(s.left.size(), CV_32F, cv::Scalar(1.0f));  // far background everywhere
  const BoxProjection p = projectBox(s.camera, s.T_object_in_camera, s.object_size);
  const float d_obj =
      static_cast<float>(s.camera.intrinsics().fx * s.baseline / (0.5 * (p.z_min + p.z_max)));
  disp.setTo(d_obj, s.mask);
  InHandSegmenterOptions opt;
  opt.keep_maps = true;
  opt.far_penalty = 3.0;
  StereoInput st;
  st.disparity = disp;
  st.baseline = s.baseline;
  const auto r = InHandSegmenter(opt).segment(s.left, s.camera, expectedBox(s), st);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.disparity.size(), r.outer.size());
  EXPECT_GT(maskIoU(r.mask, s.mask), 0.9);
}

TEST(InHandSegmenter, DownsampledCutStaysClose) {
  InHandSegmenterOptions opt;
  opt.cut_scale = 0.5;
  InHandSegmenter half(opt), full;
  double a = 0, b = 0;
  for (int i = 0; i < 3; ++i) {
    const auto s = makeSyntheticInHandScene(200 + i);
    StereoInput st{s.right, {}, s.baseline};
    a += maskIoU(half.segment(s.left, s.camera, expectedBox(s), st).mask, s.mask);
    b += maskIoU(full.segment(s.left, s.camera, expectedBox(s), st).mask, s.mask);
  }
  EXPECT_GT(a / 3, b / 3 - 0.05);
}

// Geometry that leaves nothing to segment gives a defined result, never a crash.
TEST(InHandSegmenter, UnusableBoxGivesEmptyMaskAndMessage) {
  const SyntheticInHandScene s = makeSyntheticInHandScene(1);
  InHandSegmenter seg;
  ObjectBox box = expectedBox(s);
  auto check = [&](const ObjectBox& b, const std::string& words) {
    const InHandSegmentation r = seg.segment(s.left, s.camera, b);
    EXPECT_FALSE(r.ok) << words << " / " << r.outer << " " << r.inner;
    EXPECT_NE(r.message.find(words), std::string::npos) << r.message;
    ASSERT_EQ(r.mask.size(), s.left.size());
    EXPECT_EQ(cv::countNonZero(r.mask), 0);
  };
  box.T_object_in_camera = Eigen::Translation3d(3.0, 0, 0.4);  // far to the right
  check(box, "outside the image");
  box.T_object_in_camera = Eigen::Translation3d(0, 0, -0.5);  // behind the eye
  check(box, "behind the camera");
  box.T_object_in_camera = Eigen::Translation3d(0, 0, 0.12);  // fills the whole image
  box.size = Eigen::Vector3d(0.2, 0.2, 0.02);
  {
    // Default: the image border strip becomes the background region.
    const InHandSegmentation r = seg.segment(s.left, s.camera, box);
    EXPECT_TRUE(r.ok) << r.message;
    EXPECT_NE(r.message.find("border strip"), std::string::npos) << r.message;
    const int b = static_cast<int>(std::lround(0.06 * std::min(s.left.cols, s.left.rows)));
    EXPECT_EQ(r.outer, cv::Rect(b, b, s.left.cols - 2 * b, s.left.rows - 2 * b));
    EXPECT_EQ(cv::countNonZero(r.mask(cv::Rect(0, 0, s.left.cols, b))),
              0);  // strip stays background
  }
  InHandSegmenterOptions no_fallback;
  no_fallback.border_fallback = 0;
  seg = InHandSegmenter(no_fallback);
  check(box, "outside the object box");
  box = expectedBox(s);
  // Only a sliver of the outer box at the right border is visible, the inner box is not.
  box.T_object_in_camera = Eigen::Translation3d(0.35, 0, 0.35);
  check(box, "inner (object) box");
}

TEST(InHandSegmenter, BadInputIsAClearError) {
  const SyntheticInHandScene s = makeSyntheticInHandScene(2);
  InHandSegmenter seg;
  const ObjectBox box = expectedBox(s);
  EXPECT_THROW(seg.segment(cv::Mat(), s.camera, box), DataError);
  cv::Mat grey;
  cv::extractChannel(s.left, grey, 0);
  EXPECT_THROW(seg.segment(grey, s.camera, box), DataError);
  cv::Mat small = s.left(cv::Rect(0, 0, 100, 100)).clone();
  try {
    seg.segment(small, s.camera, box);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("camera is 320×240"), std::string::npos) << e.what();
  }
  ObjectBox bad = box;
  bad.size.y() = 0;
  EXPECT_THROW(seg.segment(s.left, s.camera, bad), InvalidArgument);
  bad = box;
  bad.T_object_in_camera.translation().x() = std::nan("");
  EXPECT_THROW(seg.segment(s.left, s.camera, bad), InvalidArgument);
  StereoInput st{small, {}, 0.07};
  EXPECT_THROW(seg.segment(s.left, s.camera, box, st), DataError);
  StereoInput nobase{s.right, {}, 0.0};
  EXPECT_THROW(seg.segment(s.left, s.camera, box, nobase), DataError);
  StereoInput wrongdisp{{}, cv::Mat::zeros(240, 320, CV_16S), 0.07};
  EXPECT_THROW(seg.segment(s.left, s.camera, box, wrongdisp), DataError);

  InHandSegmenterOptions o;
  o.inner_box_scale = 1.5;
  try {
    InHandSegmenter x(o);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("inner_box_scale = 1.5"), std::string::npos) << e.what();
  }
  InHandSegmenterOptions o2;
  o2.block_size = 4;
  EXPECT_THROW(InHandSegmenter{o2}, InvalidArgument);
  InHandSegmenterOptions o3;
  o3.object_gmm.components = -2;
  EXPECT_THROW(InHandSegmenter{o3}, InvalidArgument);
  EXPECT_THROW(maskIoU(cv::Mat::zeros(3, 3, CV_8U), cv::Mat::zeros(3, 4, CV_8U)), DataError);
}

TEST(MaskIoU, Analytic) {
  cv::Mat a = cv::Mat::zeros(10, 10, CV_8U), b = a.clone();
  a(cv::Rect(0, 0, 6, 10)).setTo(255);
  b(cv::Rect(4, 0, 6, 10)).setTo(255);
  EXPECT_DOUBLE_EQ(maskIoU(a, b), 20.0 / 100.0);
  EXPECT_DOUBLE_EQ(maskIoU(cv::Mat::zeros(3, 3, CV_8U), cv::Mat::zeros(3, 3, CV_8U)), 1.0);
}

// ---- Options beyond the dissertation (docs/segment.md, "rendered rig") ----

namespace {

// A constructed 320×240 view for the extended options: camera fx = 257 px, an expected box of
// edge 16 cm at 35 cm straight ahead, a seeded colour-noise texture (σ = 3 levels) on flat
// colours. Colours are BGR.
struct Constructed {
  PinholeCamera camera{Intrinsics{257, 257, 159.5, 119.5, 320, 240}};
  ObjectBox box;
  cv::Mat image, truth, self, disparity;
  double baseline = 0.068;
  Constructed() {
    box.T_object_in_camera = Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.35));
    box.size = Eigen::Vector3d::Constant(0.16);
    image = cv::Mat(240, 320, CV_8UC3);
    truth = cv::Mat::zeros(240, 320, CV_8U);
    self = cv::Mat::zeros(240, 320, CV_8U);
    disparity = cv::Mat(240, 320, CV_32F, cv::Scalar(257 * 0.068 / 1.5));  // wall 1.5 m away
  }
  void addNoise(std::uint64_t seed) {
    cv::Mat n(image.size(), CV_16SC3);
    cv::theRNG().state = seed;
    cv::randn(n, 0, 3);
    cv::Mat f;
    image.convertTo(f, CV_16SC3);
    f += n;
    f.convertTo(image, CV_8UC3);
  }
  float disparityAt(double z) const { return static_cast<float>(257 * baseline / z); }
};

}  // namespace

// The robot's own colour model: a white object held away from a white arm. Without it the arm's
// pixels (outside the inner box) teach the background model white, so the object's pixels are
// only weakly object; with it, white is background only near the predicted body, so the
// object's evidence rises by several nats. The arm has the object's colour, so by colour alone
// its pixels stay ambiguous (evidence about log 2 for an equal-weight scene/body mixture), and
// the mask must still leave them out.
TEST(InHandSegmenterExtended, BodyColourModelSeparatesWhiteObjectFromWhiteArm) {
  Constructed c;
  c.image.setTo(cv::Scalar(150, 110, 60));  // blue-grey wall
  const cv::Rect object(135, 95, 50, 50);
  c.image(object).setTo(cv::Scalar(235, 235, 235));
  c.truth(object).setTo(255);
  // The arm: a white bar from the object's lower right to the image border.
  std::vector<cv::Point> arm = {{185, 140}, {200, 125}, {320, 215}, {320, 240}, {300, 240}};
  cv::fillConvexPoly(c.image, arm, cv::Scalar(235, 235, 235));
  cv::fillConvexPoly(c.self, arm, cv::Scalar(255));
  c.image(object).setTo(cv::Scalar(235, 235, 235));
  c.addNoise(11);
  const StereoInput st{{}, c.disparity, c.baseline};

  auto evidence = [&](bool body_model, cv::Mat* mask) {
    InHandSegmenterOptions o;
    o.inner_box_scale = 0.35;
    o.self_color_model = body_model;
    o.keep_maps = true;
    o.cut_scale = 1.0;  // maps on the full-resolution grid of the outer box
    const InHandSegmentation r = InHandSegmenter(o).segment(c.image, c.camera, c.box, st, c.self);
    EXPECT_TRUE(r.ok) << r.message;
    const cv::Mat q = r.object_log_likelihood - r.background_log_likelihood;
    auto meanOver = [&](const cv::Mat& m) { return cv::mean(q, m(r.outer))[0]; };
    cv::Mat arm_far = c.self.clone();
    arm_far(cv::Rect(0, 0, 215, 240)).setTo(0);  // arm pixels well away from the object
    if (mask) *mask = r.mask & arm_far;
    return std::make_pair(meanOver(c.truth), meanOver(arm_far));
  };
  cv::Mat arm_in_mask;
  const auto without = evidence(false, nullptr);
  const auto with = evidence(true, &arm_in_mask);
  EXPECT_GT(with.first, without.first + 3.0);   // object pixels: more evidence for the object
  EXPECT_LT(with.second, std::log(2.0) + 0.5);  // arm pixels: no more than colour allows
  EXPECT_EQ(cv::countNonZero(arm_in_mask), 0);
}

// Object model from the 3D inner box: a small red object whose projected inner box also holds a
// table surface 10 cm behind it — inside the outer box's depth range (so the dissertation's
// "far" exclusion keeps it) but outside the inner box's. Trained on all inner-box pixels the
// object model learns the table and the cut takes it; trained on the pixels inside the 3D inner
// box only, the mask is the object.
TEST(InHandSegmenterExtended, ObjectModelFromInnerBoxDepthDropsTableBehind) {
  Constructed c;
  c.image.setTo(cv::Scalar(150, 110, 60));  // wall outside the box
  const BoxProjection outer = projectBox(c.camera, c.box.T_object_in_camera, c.box.size);
  const cv::Rect table = outer.rect & cv::Rect(0, 60, 320, 180);
  c.image(table).setTo(cv::Scalar(150, 150, 140));  // grey table behind the object
  c.disparity(table).setTo(c.disparityAt(0.45));
  const cv::Rect object(145, 105, 30, 30);
  c.image(object).setTo(cv::Scalar(40, 40, 200));
  c.truth(object).setTo(255);
  c.disparity(object).setTo(c.disparityAt(0.34));
  c.addNoise(12);
  const StereoInput st{{}, c.disparity, c.baseline};
  InHandSegmenterOptions o;
  o.inner_box_scale = 0.35;
  const double plain =
      maskIoU(InHandSegmenter(o).segment(c.image, c.camera, c.box, st).mask, c.truth);
  o.object_model_near_only = true;
  const double near =
      maskIoU(InHandSegmenter(o).segment(c.image, c.camera, c.box, st).mask, c.truth);
  EXPECT_LT(plain, 0.5);
  EXPECT_GT(near, 0.9);
}

// Background from pixels behind the box: an orange surface 1 m away, seen only inside the outer
// box, touches a red object. Neither colour model was trained on orange, which lies nearer the
// object's red than the wall's blue-grey, so the plain cut takes it despite the far penalty;
// with background_from_far its pixels (valid disparity behind the box) train the background
// model and the mask is the object.
TEST(InHandSegmenterExtended, BackgroundFromFarPixelsDropsSurfaceSeenOnlyInsideTheBox) {
  Constructed c;
  c.image.setTo(cv::Scalar(150, 110, 60));  // wall outside the box
  const BoxProjection outer = projectBox(c.camera, c.box.T_object_in_camera, c.box.size);
  const cv::Rect surface = outer.rect & cv::Rect(0, 0, 320, 120);  // upper half of the box
  c.image(surface).setTo(cv::Scalar(40, 130, 210));
  c.disparity(surface).setTo(c.disparityAt(1.0));
  const cv::Rect object(145, 105, 30, 30);
  c.image(object).setTo(cv::Scalar(40, 40, 200));
  c.truth(object).setTo(255);
  c.disparity(object).setTo(c.disparityAt(0.34));
  c.addNoise(13);
  const StereoInput st{{}, c.disparity, c.baseline};
  InHandSegmenterOptions o;
  o.inner_box_scale = 0.35;
  o.object_model_near_only = true;
  const double plain =
      maskIoU(InHandSegmenter(o).segment(c.image, c.camera, c.box, st).mask, c.truth);
  o.background_from_far = true;
  const double far =
      maskIoU(InHandSegmenter(o).segment(c.image, c.camera, c.box, st).mask, c.truth);
  EXPECT_LT(plain, 0.5);
  EXPECT_GT(far, 0.9);
  // Without stereo the option has nothing to act on: the same mask as without it.
  o.use_disparity = false;
  const cv::Mat mono_far = InHandSegmenter(o).segment(c.image, c.camera, c.box, st).mask;
  o.background_from_far = false;
  EXPECT_EQ(
      cv::countNonZero(mono_far != InHandSegmenter(o).segment(c.image, c.camera, c.box, st).mask),
      0);
}

// The spatial prior lowers the log ratio towards the outer box's edge only: 0 on the inner
// box, the full value on the outer edge (checked on the maps' difference with and without it).
TEST(InHandSegmenterExtended, EdgePriorIsZeroOnTheInnerBoxAndFullAtTheEdge) {
  // One colour everywhere: both models learn it, the log ratio is noise around 0 and, with no
  // smoothing, about half the pixels are object anywhere in the box without the prior.
  Constructed c;
  c.image.setTo(cv::Scalar(120, 120, 120));
  c.addNoise(14);
  InHandSegmenterOptions o;
  o.cut_scale = 1.0;
  o.use_disparity = false;
  o.lambda = 0;
  o.keep_largest_component = false;
  const InHandSegmentation a = InHandSegmenter(o).segment(c.image, c.camera, c.box);
  o.edge_log_prior = -20;
  const InHandSegmentation b = InHandSegmenter(o).segment(c.image, c.camera, c.box);
  ASSERT_TRUE(a.ok && b.ok);
  // Inside the inner box the masks agree; near the outer edge nothing is object with the prior.
  EXPECT_EQ(cv::countNonZero(a.mask(a.inner) != b.mask(b.inner)), 0);
  cv::Mat rim = cv::Mat::zeros(c.image.size(), CV_8U);
  rim(b.outer).setTo(255);
  rim(cv::Rect(b.outer.x + 3, b.outer.y + 3, b.outer.width - 6, b.outer.height - 6)).setTo(0);
  EXPECT_GT(cv::countNonZero(a.mask & rim), cv::countNonZero(rim) / 4);
  EXPECT_EQ(cv::countNonZero(b.mask & rim), 0);
  o.edge_log_prior = 0.5;
  EXPECT_THROW(InHandSegmenter{o}, InvalidArgument);
}

// keepMostEvidentComponent against a direct count: of two blobs, the one with the larger
// summed (clamped) evidence survives, even when it is the smaller one.
TEST(InHandSegmenterExtended, MostEvidentComponentIsKept) {
  cv::Mat labels = cv::Mat::zeros(40, 60, CV_8U);
  labels(cv::Rect(2, 2, 20, 20)).setTo(1);       // large, weak evidence: 400 × 0.5 = 200
  labels(cv::Rect(40, 10, 10, 10)).setTo(1);     // small, strong: 100 × min(30, cap 5) = 500
  cv::Mat ev(20, 30, CV_32F, cv::Scalar(0.5f));  // a coarser grid: 2 × 2 pixels per entry
  ev(cv::Rect(20, 5, 5, 5)).setTo(30.0f);
  cv::Mat keep = labels.clone();
  keepMostEvidentComponent(keep, ev, 5.0f);
  EXPECT_EQ(cv::countNonZero(keep), 100);
  EXPECT_EQ(keep.at<uchar>(15, 45), 1);
  // With the cap at 1, the strong blob sums to 100 < 200: the large one wins.
  keep = labels.clone();
  keepMostEvidentComponent(keep, ev, 1.0f);
  EXPECT_EQ(cv::countNonZero(keep), 400);
  cv::Mat bad(3, 3, CV_32F);
  EXPECT_THROW(keepMostEvidentComponent(bad, ev, 1.0f), DataError);
}

// Iterated re-estimation: the result is deterministic and stays at the single pass's quality on
// the procedural scenes (a weak property: no constructed case where it must recover a missed
// object is checked — on the rendered rig it did not raise the IoU, docs/segment.md).
TEST(InHandSegmenterExtended, ReestimationIsDeterministicAndKeepsQuality) {
  InHandSegmenterOptions o0, o2;
  o2.reestimate_iterations = 2;
  double a = 0, b = 0;
  for (int i = 0; i < 3; ++i) {
    const auto s = makeSyntheticInHandScene(300 + i);
    const StereoInput st{s.right, {}, s.baseline};
    const auto r0 = InHandSegmenter(o0).segment(s.left, s.camera, expectedBox(s), st);
    const auto r2 = InHandSegmenter(o2).segment(s.left, s.camera, expectedBox(s), st);
    const auto r2b = InHandSegmenter(o2).segment(s.left, s.camera, expectedBox(s), st);
    EXPECT_EQ(cv::countNonZero(r2.mask != r2b.mask), 0);
    a += maskIoU(r0.mask, s.mask);
    b += maskIoU(r2.mask, s.mask);
  }
  EXPECT_GT(b / 3, 0.85);
  EXPECT_GT(b / 3, a / 3 - 0.05);
  InHandSegmenterOptions bad;
  bad.reestimate_iterations = -1;
  EXPECT_THROW(bad.validate(), InvalidArgument);
  bad = extendedOptions();
  EXPECT_NO_THROW(bad.validate());
  bad.max_cut_nodes = -5;
  EXPECT_THROW(bad.validate(), InvalidArgument);
}

// A cap on the coarse cut's nodes keeps the mask close to the uncapped one.
TEST(InHandSegmenterExtended, CutNodeCapStaysClose) {
  InHandSegmenterOptions capped;
  capped.max_cut_nodes = 1500;
  double a = 0, b = 0;
  for (int i = 0; i < 3; ++i) {
    const auto s = makeSyntheticInHandScene(400 + i);
    const StereoInput st{s.right, {}, s.baseline};
    a += maskIoU(InHandSegmenter().segment(s.left, s.camera, expectedBox(s), st).mask, s.mask);
    b +=
        maskIoU(InHandSegmenter(capped).segment(s.left, s.camera, expectedBox(s), st).mask, s.mask);
  }
  EXPECT_GT(b / 3, a / 3 - 0.05);
}
