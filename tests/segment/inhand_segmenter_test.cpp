#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "mop/core/error.hpp"
#include "mop/segment/inhand_segmenter.hpp"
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
  const BoxProjection off =
      projectBox(cam, Eigen::Isometry3d(Eigen::Translation3d(5, 0, 0.5)), Eigen::Vector3d(0.1, 0.1, 0.1));
  EXPECT_TRUE(off.in_front);
  EXPECT_EQ(off.rect.area(), 0);
  const BoxProjection behind =
      projectBox(cam, Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.02)), Eigen::Vector3d(0.1, 0.1, 0.1));
  EXPECT_FALSE(behind.in_front);
}

TEST(ProjectBox, BoxFromHandPoseAddsOffsetInHandFrame) {
  Eigen::Isometry3d T_hand = Eigen::Translation3d(0, 0, 0.4) *
                             Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  const ObjectBox b = boxFromHandPose(T_hand, Eigen::Vector3d(0.05, 0, 0), Eigen::Vector3d(0.1, 0.1, 0.1));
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
  const float d_obj = static_cast<float>(s.camera.intrinsics().fx * s.baseline /
                                         (0.5 * (p.z_min + p.z_max)));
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
    EXPECT_EQ(cv::countNonZero(r.mask(cv::Rect(0, 0, s.left.cols, b))), 0);  // strip stays background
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
