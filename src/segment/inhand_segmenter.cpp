#include "mop/segment/inhand_segmenter.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"

namespace mop::segment {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

bool finiteIsometry(const Eigen::Isometry3d& T) { return T.matrix().allFinite(); }

// Pixels of `rect` that are drawn as training samples: all of them when few, else a seeded
// random subset of `max_samples` (with replacement, uniform over the region).
cv::Mat sampleRect(const cv::Mat& lab, const cv::Rect& rect, int max_samples, Rng& rng) {
  const int n = rect.area();
  const int m = std::min(n, max_samples);
  cv::Mat s(m, 3, CV_32F);
  for (int i = 0; i < m; ++i) {
    const int idx = (n <= max_samples) ? i : static_cast<int>(rng.uniformInt(0, n - 1));
    const int x = rect.x + idx % rect.width, y = rect.y + idx / rect.width;
    const cv::Vec3f& p = lab.at<cv::Vec3f>(y, x);
    s.at<float>(i, 0) = p[0];
    s.at<float>(i, 1) = p[1];
    s.at<float>(i, 2) = p[2];
  }
  return s;
}

// Up to `m` L*a*b* training samples (m × 3 CV_32F) from the pixels listed in `idx`: all of them
// in order when there are no more than m, else m drawn uniformly with replacement. `pixelOf`
// maps an entry of idx to its cv::Vec3f pixel.
template <class Index, class PixelOf>
cv::Mat drawSamples(const std::vector<Index>& idx, int m, Rng& rng, PixelOf pixelOf) {
  const int n = static_cast<int>(idx.size());
  m = std::min(m, n);
  cv::Mat s(m, 3, CV_32F);
  for (int i = 0; i < m; ++i) {
    const Index& k = n <= m ? idx[static_cast<std::size_t>(i)]
                            : idx[static_cast<std::size_t>(rng.uniformInt(0, n - 1))];
    const cv::Vec3f& p = pixelOf(k);
    for (int c = 0; c < 3; ++c) s.at<float>(i, c) = p[c];
  }
  return s;
}

// Samples from the image minus `hole` (the background region of Fig. 26).
// Pixels where `exclude` (CV_8UC1, optional) is non-zero are not drawn (redrawn up to 8 times,
// skipped when the region is enumerated).
cv::Mat sampleOutside(const cv::Mat& lab, const cv::Rect& hole, int max_samples, Rng& rng,
                      const cv::Mat& exclude = {}) {
  const int W = lab.cols, H = lab.rows;
  const int n = W * H - hole.area();
  const int m = std::min(n, max_samples);
  cv::Mat s(m, 3, CV_32F);
  auto put = [&](int i, int x, int y) {
    const cv::Vec3f& p = lab.at<cv::Vec3f>(y, x);
    s.at<float>(i, 0) = p[0];
    s.at<float>(i, 1) = p[1];
    s.at<float>(i, 2) = p[2];
  };
  // Map index k ∈ [0, n) to the k-th pixel outside the hole in row-major order.
  auto pixel = [&](int k, int& x, int& y) {
    const int above = hole.y * W;
    if (k < above) {
      x = k % W;
      y = k / W;
      return;
    }
    k -= above;
    const int side = W - hole.width;
    const int middle = hole.height * side;
    if (k < middle) {
      y = hole.y + k / side;
      const int c = k % side;
      x = c < hole.x ? c : c + hole.width;
      return;
    }
    k -= middle;
    x = k % W;
    y = hole.y + hole.height + k / W;
  };
  int filled = 0;
  for (int i = 0; i < m; ++i) {
    int x, y;
    if (n <= max_samples) {
      pixel(i, x, y);
      if (!exclude.empty() && exclude.at<std::uint8_t>(y, x)) continue;
    } else {
      bool found = false;
      for (int attempt = 0; attempt < 8 && !found; ++attempt) {
        pixel(static_cast<int>(rng.uniformInt(0, n - 1)), x, y);
        found = exclude.empty() || !exclude.at<std::uint8_t>(y, x);
      }
      if (!found) continue;
    }
    put(filled++, x, y);
  }
  return s.rowRange(0, filled).clone();
}

// Keeps the largest 8-connected non-zero component of a CV_8U mask.
void keepLargestComponent(cv::Mat& labels) {
  cv::Mat cc, stats, centroids;
  const int n = cv::connectedComponentsWithStats(labels, cc, stats, centroids, 8, CV_32S);
  if (n <= 2) return;
  int best = 1;
  for (int i = 2; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
  labels = (cc == best) / 255;
}

}  // namespace

void ObjectBox::validate() const {
  if (!finiteIsometry(T_object_in_camera))
    throw InvalidArgument("ObjectBox.T_object_in_camera: must be finite");
  for (int i = 0; i < 3; ++i)
    requireField(std::isfinite(size[i]) && size[i] > 0, "ObjectBox.size[" + std::to_string(i) + "]",
                 size[i], "must be > 0 [m]");
}

ObjectBox boxFromHandPose(const Eigen::Isometry3d& T_hand_in_camera,
                          const Eigen::Vector3d& offset_in_hand, const Eigen::Vector3d& size) {
  ObjectBox b;
  b.T_object_in_camera = T_hand_in_camera * Eigen::Translation3d(offset_in_hand);
  b.size = size;
  return b;
}

BoxProjection projectBox(const PinholeCamera& camera, const Eigen::Isometry3d& T_object_in_camera,
                         const Eigen::Vector3d& size) {
  BoxProjection p;
  p.in_front = true;
  double u0 = std::numeric_limits<double>::infinity(), v0 = u0, u1 = -u0, v1 = -u0;
  p.z_min = std::numeric_limits<double>::infinity();
  p.z_max = -p.z_min;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner(((c & 1) ? 0.5 : -0.5) * size.x(),
                                 ((c & 2) ? 0.5 : -0.5) * size.y(),
                                 ((c & 4) ? 0.5 : -0.5) * size.z());
    const Eigen::Vector3d pc = T_object_in_camera * corner;
    p.z_min = std::min(p.z_min, pc.z());
    p.z_max = std::max(p.z_max, pc.z());
    const auto px = camera.project(pc);
    if (!px || !px->allFinite()) {
      p.in_front = false;
      continue;
    }
    u0 = std::min(u0, px->x());
    u1 = std::max(u1, px->x());
    v0 = std::min(v0, px->y());
    v1 = std::max(v1, px->y());
  }
  if (!p.in_front) return p;
  p.bounds = cv::Rect2d(u0, v0, u1 - u0, v1 - v0);
  // Pixel centres are integers; pixel i covers [i - 0.5, i + 0.5).
  const double W = camera.width(), H = camera.height();
  const int x0 = static_cast<int>(std::floor(std::clamp(u0 + 0.5, 0.0, W)));
  const int x1 = static_cast<int>(std::ceil(std::clamp(u1 + 0.5, 0.0, W)));
  const int y0 = static_cast<int>(std::floor(std::clamp(v0 + 0.5, 0.0, H)));
  const int y1 = static_cast<int>(std::ceil(std::clamp(v1 + 0.5, 0.0, H)));
  p.rect = cv::Rect(x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0));
  return p;
}

void InHandSegmenterOptions::validate() const {
  requireField(std::isfinite(inner_box_scale) && inner_box_scale > 0 && inner_box_scale < 1,
               "InHandSegmenterOptions.inner_box_scale", inner_box_scale, "must be in (0, 1)");
  object_gmm.validate();
  background_gmm.validate();
  requireField(border_fallback >= 0 && border_fallback < 0.5,
               "InHandSegmenterOptions.border_fallback", border_fallback, "must be in [0, 0.5)");
  requireField(self_training_samples >= 0, "InHandSegmenterOptions.self_training_samples",
               self_training_samples, "must be >= 0");
  requireField(reestimate_iterations >= 0 && reestimate_iterations <= 10,
               "InHandSegmenterOptions.reestimate_iterations", reestimate_iterations,
               "must be in [0, 10]");
  requireField(std::isfinite(object_log_prior) && std::abs(object_log_prior) <= 20,
               "InHandSegmenterOptions.object_log_prior", object_log_prior, "must be in [-20, 20]");
  requireField(std::isfinite(edge_log_prior) && edge_log_prior <= 0 && edge_log_prior >= -20,
               "InHandSegmenterOptions.edge_log_prior", edge_log_prior,
               "must be in [-20, 0] [nats]");
  requireField(std::isfinite(background_outlier_log_density) && background_outlier_log_density <= 0,
               "InHandSegmenterOptions.background_outlier_log_density",
               background_outlier_log_density, "must be <= 0 [nats] (0 = off)");
  requireField(std::isfinite(inner_depth_margin) && inner_depth_margin >= 0,
               "InHandSegmenterOptions.inner_depth_margin", inner_depth_margin, "must be >= 0 [m]");
  requireField(self_margin >= 0 && self_margin <= 50, "InHandSegmenterOptions.self_margin",
               self_margin, "must be in [0, 50] [px]");
  requireField(max_cut_nodes >= 0, "InHandSegmenterOptions.max_cut_nodes", max_cut_nodes,
               "must be >= 0 (0 = no cap)");
  requireField(std::isfinite(disparity_scale) && disparity_scale >= 0.25 && disparity_scale <= 1,
               "InHandSegmenterOptions.disparity_scale", disparity_scale, "must be in [0.25, 1]");
  requireField(max_training_samples >= 10, "InHandSegmenterOptions.max_training_samples",
               max_training_samples, "must be >= 10");
  requireField(min_region_pixels >= 1, "InHandSegmenterOptions.min_region_pixels",
               min_region_pixels, "must be >= 1");
  requireField(std::isfinite(max_unary) && max_unary > 0, "InHandSegmenterOptions.max_unary",
               max_unary, "must be > 0");
  requireField(std::isfinite(lambda) && lambda >= 0, "InHandSegmenterOptions.lambda", lambda,
               "must be >= 0");
  requireField(connectivity == Connectivity::k4 || connectivity == Connectivity::k8,
               "InHandSegmenterOptions.connectivity", static_cast<int>(connectivity),
               "must be 4 or 8");
  requireField(std::isfinite(cut_scale) && cut_scale > 0 && cut_scale <= 1,
               "InHandSegmenterOptions.cut_scale", cut_scale, "must be in (0, 1]");
  requireField(refine_band >= 0 && refine_band <= 16, "InHandSegmenterOptions.refine_band",
               refine_band, "must be in [0, 16] [px]");
  requireField(std::isfinite(disparity_bonus) && disparity_bonus >= 0,
               "InHandSegmenterOptions.disparity_bonus", disparity_bonus, "must be >= 0");
  requireField(std::isfinite(far_penalty) && far_penalty >= 0, "InHandSegmenterOptions.far_penalty",
               far_penalty, "must be >= 0");
  requireField(std::isfinite(depth_margin) && depth_margin >= 0,
               "InHandSegmenterOptions.depth_margin", depth_margin, "must be >= 0 [m]");
  requireField(block_size >= 5 && block_size <= 51 && block_size % 2 == 1,
               "InHandSegmenterOptions.block_size", block_size, "must be odd in [5, 51]");
}

InHandSegmenterOptions extendedOptions() {
  InHandSegmenterOptions o;
  o.inner_box_scale = 0.45;
  o.object_model_near_only = true;
  o.background_from_far = true;
  o.inner_depth_margin = 0.05;
  o.self_color_model = true;
  o.component_by_evidence = true;
  o.max_cut_nodes = 4096;
  return o;
}

cv::Mat computeDisparity(const cv::Mat& left_bgr, const cv::Mat& right_bgr, const cv::Rect& roi,
                         int max_disparity, StereoMatcher matcher, int block_size) {
  if (left_bgr.empty() || left_bgr.type() != CV_8UC3 || right_bgr.type() != CV_8UC3 ||
      right_bgr.size() != left_bgr.size())
    throw DataError("computeDisparity: left and right images must be CV_8UC3 of equal size");
  const cv::Rect img(0, 0, left_bgr.cols, left_bgr.rows);
  if ((roi & img) != roi || roi.empty())
    throw DataError("computeDisparity: roi must be a non-empty rectangle inside the image");
  requireField(max_disparity >= 1, "computeDisparity max_disparity", max_disparity, "must be >= 1");
  const int num = std::min(((max_disparity + 15) / 16) * 16, 16 * 16);
  // Crop so that every roi pixel can search `num` pixels to the left in the right image, plus
  // half a matching window around the roi. Where the crop would leave the image on the left,
  // both images are padded (edge pixels repeated): the matcher then still evaluates pixels near
  // the left border for the disparities that stay inside the image, instead of marking the
  // whole first `num` columns invalid.
  const int half = block_size / 2;
  const int want_x0 = roi.x - num - half;
  const int cx0 = std::max(0, want_x0), cx1 = std::min(img.width, roi.br().x + half);
  const int cy0 = std::max(0, roi.y - half), cy1 = std::min(img.height, roi.br().y + half);
  const cv::Rect crop(cx0, cy0, cx1 - cx0, cy1 - cy0);
  const int pad = cx0 - want_x0;  // columns added on the left
  cv::Mat gl, gr;
  cv::cvtColor(left_bgr(crop), gl, cv::COLOR_BGR2GRAY);
  cv::cvtColor(right_bgr(crop), gr, cv::COLOR_BGR2GRAY);
  if (pad > 0) {
    cv::copyMakeBorder(gl, gl, 0, 0, pad, 0, cv::BORDER_REPLICATE);
    cv::copyMakeBorder(gr, gr, 0, 0, pad, 0, cv::BORDER_REPLICATE);
  }
  cv::Mat d16;
  const bool tiny = gl.cols <= num + block_size || gl.rows < block_size;
  if (tiny) {
    d16 = cv::Mat(gl.size(), CV_16S, cv::Scalar(-16));
  } else if (matcher == StereoMatcher::kBlockMatching) {
    auto bm = cv::StereoBM::create(num, block_size);
    bm->setUniquenessRatio(10);
    bm->setTextureThreshold(10);
    bm->compute(gl, gr, d16);
  } else {
    auto sgbm = cv::StereoSGBM::create(0, num, block_size, 8 * block_size * block_size,
                                       32 * block_size * block_size, 1, 0, 10, 0, 0,
                                       cv::StereoSGBM::MODE_SGBM);
    sgbm->compute(gl, gr, d16);
  }
  cv::Mat out(roi.size(), CV_32F);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < roi.height; ++y) {
    const short* s = d16.ptr<short>(roi.y + y - cy0);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < roi.width; ++x) {
      const short v = s[roi.x + x - cx0 + pad];
      // CV_16S disparities carry 4 fractional bits; a match reaching into the padding (x − d
      // left of the image) is not a measurement.
      const float d = v / 16.0f;
      o[x] = (v > 0 && roi.x + x - d >= 0) ? d : nan;
    }
  }
  return out;
}

InHandSegmenter::InHandSegmenter(InHandSegmenterOptions options) : options_(std::move(options)) {
  options_.validate();
}

InHandSegmentation InHandSegmenter::segment(const cv::Mat& bgr, const PinholeCamera& camera,
                                            const ObjectBox& box, const StereoInput& stereo,
                                            const cv::Mat& self_mask) const {
  const auto t_start = Clock::now();
  const InHandSegmenterOptions& o = options_;
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw DataError("InHandSegmenter: image must be a non-empty CV_8UC3 BGR image (got " +
                    std::to_string(bgr.cols) + "×" + std::to_string(bgr.rows) + ", type " +
                    std::to_string(bgr.type()) + ")");
  if (bgr.cols != camera.width() || bgr.rows != camera.height())
    throw DataError("InHandSegmenter: image is " + std::to_string(bgr.cols) + "×" +
                    std::to_string(bgr.rows) + " but the camera is " +
                    std::to_string(camera.width()) + "×" + std::to_string(camera.height()));
  box.validate();
  const bool have_right = !stereo.right.empty(), have_disp = !stereo.disparity.empty();
  if (have_right && (stereo.right.type() != CV_8UC3 || stereo.right.size() != bgr.size()))
    throw DataError("InHandSegmenter: right image must be CV_8UC3 of the left image's size");
  if (have_disp && (stereo.disparity.type() != CV_32FC1 || stereo.disparity.size() != bgr.size()))
    throw DataError("InHandSegmenter: disparity must be CV_32FC1 of the image size");
  const bool have_self = !self_mask.empty();
  if (have_self && (self_mask.type() != CV_8UC1 || self_mask.size() != bgr.size()))
    throw DataError("InHandSegmenter: self mask must be CV_8UC1 of the image size");
  if ((have_right || have_disp) && !(std::isfinite(stereo.baseline) && stereo.baseline > 0))
    throw DataError("InHandSegmenter: stereo baseline = " + std::to_string(stereo.baseline) +
                    " [m]: must be > 0");

  InHandSegmentation r;
  r.mask = cv::Mat::zeros(bgr.size(), CV_8U);
  auto fail = [&](const std::string& why) {
    r.ok = false;
    r.message = why;
    r.timing.total_ms = msSince(t_start);
    return r;
  };

  // Outer and inner boxes (Fig. 26, left).
  const BoxProjection outer = projectBox(camera, box.T_object_in_camera, box.size);
  if (!outer.in_front) return fail("object box is (partly) behind the camera");
  r.outer = outer.rect;
  if (outer.rect.area() == 0) return fail("object box projects outside the image");
  const BoxProjection inner =
      projectBox(camera, box.T_object_in_camera, box.size * o.inner_box_scale);
  r.inner = inner.rect & outer.rect;
  if (r.inner.area() < o.min_region_pixels)
    return fail("inner (object) box covers " + std::to_string(r.inner.area()) +
                " pixels in the image, fewer than min_region_pixels = " +
                std::to_string(o.min_region_pixels));
  // An object held close to the eye: the box covers (nearly) the whole image. The gaze keeps
  // the object in the image centre, so a strip along the image border is background instead
  // (beyond the dissertation; border_fallback = 0 fails as before).
  const cv::Rect image_rect(0, 0, bgr.cols, bgr.rows);
  int background_pixels = bgr.cols * bgr.rows - outer.rect.area();
  if (background_pixels < o.min_region_pixels * 20 && o.border_fallback > 0) {
    const int b = std::max(
        2, static_cast<int>(std::lround(o.border_fallback * std::min(bgr.cols, bgr.rows))));
    r.outer = outer.rect & cv::Rect(b, b, bgr.cols - 2 * b, bgr.rows - 2 * b);
    r.inner &= r.outer;
    background_pixels = bgr.cols * bgr.rows - r.outer.area();
    r.message =
        "object box exceeds the image: border strip of " + std::to_string(b) + " px is background";
  }
  if (background_pixels < o.min_region_pixels)
    return fail("only " + std::to_string(background_pixels) +
                " pixels lie outside the object box, fewer than min_region_pixels = " +
                std::to_string(o.min_region_pixels));

  // L*a*b* pixels: all of the outer box, and the background samples.
  auto t0 = Clock::now();
  const cv::Mat lab = bgrToLab(bgr);
  r.timing.lab_ms = msSince(t0);

  // Disparity over the outer box (sec. 3.1.2): the box's depth range [z_near, z_far] maps
  // to the disparity interval [d_far, d_near] of "near" pixels.
  t0 = Clock::now();
  const cv::Rect roi = r.outer;
  const bool stereo_cue = o.use_disparity && (have_right || have_disp);
  cv::Mat disp;  // CV_32F over roi, NaN = invalid
  double d_near = 0, d_far = 0;
  if (stereo_cue) {
    const double fx = camera.intrinsics().fx;
    const double z_near = std::max(1e-3, outer.z_min - o.depth_margin);
    const double z_far = outer.z_max + o.depth_margin;
    d_near = fx * stereo.baseline / z_near;  // largest disparity inside the box [px]
    d_far = fx * stereo.baseline / z_far;
    if (have_disp) {
      disp = stereo.disparity(roi).clone();
    } else {
      const int max_d = static_cast<int>(std::ceil(d_near)) + 2;
      if (o.disparity_scale < 1.0) {
        // Matched on both eyes resized by disparity_scale (disparities shrink with them),
        // then brought back to the roi's size and pixel units.
        const double f = o.disparity_scale;
        cv::Mat l, rr;
        cv::resize(bgr, l, cv::Size(), f, f, cv::INTER_AREA);
        cv::resize(stereo.right, rr, cv::Size(), f, f, cv::INTER_AREA);
        const cv::Rect img_s(0, 0, l.cols, l.rows);
        const cv::Rect roi_s =
            cv::Rect(cv::Point(int(std::floor(roi.x * f)), int(std::floor(roi.y * f))),
                     cv::Point(int(std::ceil(roi.br().x * f)), int(std::ceil(roi.br().y * f)))) &
            img_s;
        const int max_ds = static_cast<int>(std::ceil(d_near * f)) + 2;
        cv::Mat ds = computeDisparity(l, rr, roi_s, max_ds, o.matcher, o.block_size);
        ds /= f;         // back to full-resolution pixels (NaN stays NaN)
        cv::Mat full_s;  // the roi's region of the resized grid, resampled to the roi
        const cv::Rect2d want(roi.x * f - roi_s.x, roi.y * f - roi_s.y, roi.width * f,
                              roi.height * f);
        cv::Mat map_x(roi.size(), CV_32F), map_y(roi.size(), CV_32F);
        for (int y = 0; y < roi.height; ++y)
          for (int x = 0; x < roi.width; ++x) {
            map_x.at<float>(y, x) =
                static_cast<float>(std::clamp(want.x + (x + 0.5) * f - 0.5, 0.0, ds.cols - 1.0));
            map_y.at<float>(y, x) =
                static_cast<float>(std::clamp(want.y + (y + 0.5) * f - 0.5, 0.0, ds.rows - 1.0));
          }
        cv::remap(ds, disp, map_x, map_y, cv::INTER_NEAREST);
      } else {
        disp = computeDisparity(bgr, stereo.right, roi, max_d, o.matcher, o.block_size);
      }
    }
    if (o.keep_maps) r.disparity = disp.clone();
  } else if (have_right || have_disp) {
    r.message = "disparity given but use_disparity is off";
  }
  r.timing.disparity_ms = msSince(t0);

  // Per-image GMMs, trained on seeded random subsets of each region. With the stereo cue and
  // exclude_far_from_object_model, inner-box pixels that the disparity puts behind the box are
  // left out of the object model's training set.
  t0 = Clock::now();
  Rng rng(deriveSeed(o.seed, 1));
  const bool body_model = have_self && o.self_color_model;
  cv::Mat bg_samples =
      sampleOutside(lab, r.outer, o.max_training_samples, rng, body_model ? self_mask : cv::Mat());
  if (bg_samples.rows < o.min_region_pixels)  // (nearly) all of the outside is the robot
    bg_samples = sampleOutside(lab, r.outer, o.max_training_samples, rng);
  if (stereo_cue && o.background_from_far) {
    // Known background inside the outer box: valid disparity behind the box (background_from_far).
    std::vector<int> far;  // row-major indices into roi
    for (int y = 0; y < roi.height; ++y) {
      const float* d = disp.ptr<float>(y);
      const std::uint8_t* sm = have_self ? self_mask.ptr<std::uint8_t>(roi.y + y) + roi.x : nullptr;
      for (int x = 0; x < roi.width; ++x)
        if (d[x] > 0 && d[x] < d_far && !(sm && sm[x])) far.push_back(y * roi.width + x);
    }
    if (!far.empty()) {
      // One uniform draw over the outside region and the far pixels: each keeps its share.
      const double outside = std::max(1, bgr.cols * bgr.rows - roi.area());
      const int total = std::max(bg_samples.rows, o.max_training_samples);
      const int m_far =
          std::min<int>(static_cast<int>(far.size()),
                        static_cast<int>(std::lround(total * far.size() / (far.size() + outside))));
      const int m_out = std::min(bg_samples.rows, total - m_far);
      if (m_far > 0) {
        cv::Mat merged;
        cv::vconcat(bg_samples.rowRange(0, m_out),
                    drawSamples(far, m_far, rng,
                                [&](int k) {
                                  return lab.at<cv::Vec3f>(roi.y + k / roi.width,
                                                           roi.x + k % roi.width);
                                }),
                    merged);
        bg_samples = merged;
      }
    }
  }
  cv::Mat body_samples;
  if (have_self && o.self_training_samples > 0) {
    // The robot's predicted body outside the inner box: its colours belong to the background.
    std::vector<cv::Point> body;
    for (int y = 0; y < self_mask.rows; ++y) {
      const std::uint8_t* m = self_mask.ptr<std::uint8_t>(y);
      for (int x = 0; x < self_mask.cols; ++x)
        if (m[x] && !r.inner.contains(cv::Point(x, y))) body.emplace_back(x, y);
    }
    const cv::Mat extra = drawSamples(body, o.self_training_samples, rng,
                                      [&](const cv::Point& pt) { return lab.at<cv::Vec3f>(pt); });
    if (extra.rows > 0) {
      if (body_model)
        body_samples = extra;
      else
        cv::vconcat(bg_samples, extra, bg_samples);
    }
  }
  cv::Mat obj_samples;
  const bool drop_far = stereo_cue && o.exclude_far_from_object_model;
  const bool near_only = stereo_cue && o.object_model_near_only;
  // The inner box's own depth range, widened by inner_depth_margin: pixels in its projection
  // but in front of or behind it are not inside the 3D inner box.
  double d_inner_near = 0, d_inner_far = 0;
  if (near_only) {
    const double fx = camera.intrinsics().fx;
    d_inner_near = fx * stereo.baseline / std::max(1e-3, inner.z_min - o.inner_depth_margin);
    d_inner_far = fx * stereo.baseline / (inner.z_max + o.inner_depth_margin);
  }
  if (drop_far || have_self || near_only) {
    std::vector<int> keep, near;  // indices into r.inner, row-major
    keep.reserve(r.inner.area());
    for (int y = 0; y < r.inner.height; ++y)
      for (int x = 0; x < r.inner.width; ++x) {
        float d = 0;
        if (stereo_cue) d = disp.at<float>(r.inner.y - roi.y + y, r.inner.x - roi.x + x);
        if (drop_far && d > 0 && d < d_far) continue;  // behind the box
        if (have_self && self_mask.at<std::uint8_t>(r.inner.y + y, r.inner.x + x)) continue;
        keep.push_back(y * r.inner.width + x);
        if (near_only && d >= d_inner_far && d <= d_inner_near) near.push_back(keep.back());
      }
    if (near_only && static_cast<int>(near.size()) >= o.min_region_pixels) keep.swap(near);
    if (static_cast<int>(keep.size()) >= o.min_region_pixels)
      obj_samples = drawSamples(keep, o.max_training_samples, rng, [&](int k) {
        return lab.at<cv::Vec3f>(r.inner.y + k / r.inner.width, r.inner.x + k % r.inner.width);
      });
  }
  if (obj_samples.empty()) obj_samples = sampleRect(lab, r.inner, o.max_training_samples, rng);
  ColorGmm bg_gmm = ColorGmm::train(bg_samples, o.background_gmm, deriveSeed(o.seed, 2));
  ColorGmm obj_gmm = ColorGmm::train(obj_samples, o.object_gmm, deriveSeed(o.seed, 3));
  // The robot's own colour model (self_color_model): trained on its predicted body pixels,
  // it explains background only near where the body is predicted.
  ColorGmm body_gmm;
  if (body_samples.rows >= o.min_region_pixels)
    body_gmm = ColorGmm::train(body_samples, o.object_gmm, deriveSeed(o.seed, 4));
  r.timing.train_ms = msSince(t0);

  // Likelihood maps over the outer box, Eq. (4), at the (coarse) cut resolution.
  t0 = Clock::now();
  const cv::Mat lab_full = lab(roi).clone();  // continuous memory for the per-pixel loops
  double cut_scale = o.cut_scale;
  if (o.max_cut_nodes > 0 && cut_scale * cut_scale * roi.area() > o.max_cut_nodes)
    cut_scale = std::sqrt(double(o.max_cut_nodes) / roi.area());
  const bool scaled = cut_scale < 1.0;
  cv::Size cut_size = roi.size();
  cv::Mat lab_cut = lab_full, disp_cut = disp;
  if (scaled) {
    cut_size = cv::Size(std::max(1, int(std::lround(roi.width * cut_scale))),
                        std::max(1, int(std::lround(roi.height * cut_scale))));
    cv::resize(lab_full, lab_cut, cut_size, 0, 0, cv::INTER_AREA);
    if (stereo_cue) cv::resize(disp, disp_cut, cut_size, 0, 0, cv::INTER_NEAREST);
  }
  cv::Mat ll_obj, ll_bg, ratio;
  // Where the body model applies: the predicted body dilated by self_margin (forward-kinematics
  // error), at full and at cut resolution.
  cv::Mat body_zone, body_zone_cut;
  if (!body_gmm.empty()) {
    const int k = 2 * o.self_margin + 1;
    cv::dilate(self_mask(roi), body_zone,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
    body_zone_cut = body_zone;
    if (scaled) cv::resize(body_zone, body_zone_cut, cut_size, 0, 0, cv::INTER_NEAREST);
  }
  // Disparity cue: raise the object log-likelihood of near pixels (and, with far_penalty,
  // lower it for pixels clearly behind the box).
  auto disparityCue = [&](float d) -> float {
    if (!(d > 0)) return 0.0f;  // invalid disparity: no cue
    if (d >= d_far && d <= d_near) return static_cast<float>(o.disparity_bonus);
    if (d < d_far) return -static_cast<float>(o.far_penalty);
    return 0.0f;
  };
  // Spatial prior (edge_log_prior) at full-resolution roi coordinates (x, y).
  const double in_x0 = r.inner.x - roi.x, in_x1 = r.inner.br().x - roi.x;
  const double in_y0 = r.inner.y - roi.y, in_y1 = r.inner.br().y - roi.y;
  auto edgePrior = [&](double x, double y) -> float {
    auto frac = [](double v, double lo, double hi, double lo_edge, double hi_edge) {
      if (v < lo) return lo > lo_edge ? (lo - v) / (lo - lo_edge) : 1.0;
      if (v > hi) return hi_edge > hi ? (v - hi) / (hi_edge - hi) : 1.0;
      return 0.0;
    };
    const double t = std::max(frac(x + 0.5, in_x0, in_x1, 0.0, roi.width),
                              frac(y + 0.5, in_y0, in_y1, 0.0, roi.height));
    return static_cast<float>(o.edge_log_prior * std::min(1.0, t));
  };
  auto ratioMap = [&]() {
    ll_obj = obj_gmm.logLikelihood(lab_cut);
    ll_bg = bg_gmm.logLikelihood(lab_cut);
    if (!body_gmm.empty()) {
      // Near the predicted body the background is the scene or the robot (equal weights).
      const cv::Mat ll_body = body_gmm.logLikelihood(lab_cut);
      for (int y = 0; y < ll_bg.rows; ++y) {
        float* b = ll_bg.ptr<float>(y);
        const float* h = ll_body.ptr<float>(y);
        const std::uint8_t* z = body_zone_cut.ptr<std::uint8_t>(y);
        for (int x = 0; x < ll_bg.cols; ++x) {
          if (!z[x]) continue;
          const float m = std::max(b[x], h[x]);
          b[x] = m + std::log(0.5f * std::exp(b[x] - m) + 0.5f * std::exp(h[x] - m));
        }
      }
    }
    if (o.background_outlier_log_density < 0) {
      // log(p_bg + e^c) in log-sum-exp form.
      const float c = static_cast<float>(o.background_outlier_log_density);
      for (int y = 0; y < ll_bg.rows; ++y) {
        float* b = ll_bg.ptr<float>(y);
        for (int x = 0; x < ll_bg.cols; ++x) {
          const float m = std::max(b[x], c);
          b[x] = m + std::log(std::exp(b[x] - m) + std::exp(c - m));
        }
      }
    }
    ratio = ll_obj - ll_bg;  // log P_obj − log P_bg
    if (o.object_log_prior != 0) ratio += o.object_log_prior;
    if (o.edge_log_prior != 0) {
      const double sx = double(roi.width) / ratio.cols, sy = double(roi.height) / ratio.rows;
      for (int y = 0; y < ratio.rows; ++y) {
        float* q = ratio.ptr<float>(y);
        for (int x = 0; x < ratio.cols; ++x)
          q[x] += edgePrior((x + 0.5) * sx - 0.5, (y + 0.5) * sy - 0.5);
      }
    }
    if (!stereo_cue) return;
    for (int y = 0; y < ratio.rows; ++y) {
      float* q = ratio.ptr<float>(y);
      const float* d = disp_cut.ptr<float>(y);
      for (int x = 0; x < ratio.cols; ++x) q[x] += disparityCue(d[x]);
    }
  };
  ratioMap();
  // Kept for keep_maps: the maps of the first (dissertation) pass.
  const cv::Mat ll_obj_first = ll_obj, ll_bg_first = ll_bg;
  r.timing.likelihood_ms = msSince(t0);

  // Unary costs from the clamped log-likelihood ratio; outer-box edge forced to background.
  t0 = Clock::now();
  const float cap = static_cast<float>(o.max_unary);
  const bool edge_left = roi.x > 0, edge_top = roi.y > 0;
  const bool edge_right = roi.br().x < bgr.cols, edge_bottom = roi.br().y < bgr.rows;
  auto unaries = [&](const cv::Mat& q_map, cv::Mat& cost_obj, cv::Mat& cost_bg) {
    cost_obj.create(q_map.size(), CV_32F);
    cost_bg.create(q_map.size(), CV_32F);
    for (int y = 0; y < q_map.rows; ++y) {
      const float* q = q_map.ptr<float>(y);
      float* co = cost_obj.ptr<float>(y);
      float* cb = cost_bg.ptr<float>(y);
      for (int x = 0; x < q_map.cols; ++x) {
        const float v = std::clamp(q[x], -cap, cap);
        co[x] = v < 0 ? -v : 0.0f;  // −log P_obj + log P_bg when positive
        cb[x] = v > 0 ? v : 0.0f;
      }
    }
    if (!o.outer_edge_is_background) return;
    const float hard = 1e4f;
    const int W = q_map.cols, H = q_map.rows;
    for (int y = 0; y < H; ++y) {
      if (edge_left) cost_obj.at<float>(y, 0) = hard;
      if (edge_right) cost_obj.at<float>(y, W - 1) = hard;
    }
    for (int x = 0; x < W; ++x) {
      if (edge_top) cost_obj.at<float>(0, x) = hard;
      if (edge_bottom) cost_obj.at<float>(H - 1, x) = hard;
    }
  };
  // The component kept: the largest, or the one with the most evidence for the object.
  auto keepComponent = [&](cv::Mat& l) {
    if (o.component_by_evidence)
      keepMostEvidentComponent(l, ratio, cap);
    else
      keepLargestComponent(l);
  };
  const PairwiseWeights weights_cut = contrastWeights(lab_cut, o.lambda, o.connectivity);
  cv::Mat cost_obj, cost_bg;
  unaries(ratio, cost_obj, cost_bg);
  GraphCutResult cut = graphCut(cost_obj, cost_bg, weights_cut);
  r.energy = cut.energy;
  cv::Mat labels = cut.labels;
  r.timing.cut_ms = msSince(t0);

  // Iterated re-estimation (GrabCut-style, beyond the dissertation): both models are trained
  // again from the current labelling of the outer box and the box is cut again. The object
  // model learns the pixels labelled object (minus predicted body pixels and pixels the stereo
  // puts behind the box); the background model half from its first training set (outside the
  // box, body), half from the pixels inside the box labelled background — which teaches it the
  // table and wall that a box larger than the object encloses.
  if (o.reestimate_iterations > 0) {
    cv::Mat self_cut;
    if (have_self) cv::resize(self_mask(roi), self_cut, cut_size, 0, 0, cv::INTER_NEAREST);
    for (int it = 0; it < o.reestimate_iterations; ++it) {
      t0 = Clock::now();
      if (o.keep_largest_component) keepComponent(labels);
      std::vector<int> fg, bg;  // row-major indices into the cut grid
      for (int y = 0; y < labels.rows; ++y) {
        const std::uint8_t* l = labels.ptr<std::uint8_t>(y);
        const float* d = stereo_cue ? disp_cut.ptr<float>(y) : nullptr;
        const std::uint8_t* sm = have_self ? self_cut.ptr<std::uint8_t>(y) : nullptr;
        for (int x = 0; x < labels.cols; ++x) {
          if (!l[x]) {
            bg.push_back(y * labels.cols + x);
            continue;
          }
          if (sm && sm[x]) continue;
          if (drop_far && d[x] > 0 && d[x] < d_far) continue;
          fg.push_back(y * labels.cols + x);
        }
      }
      if (static_cast<int>(fg.size()) < o.min_region_pixels) break;  // nothing left to learn
      auto draw = [&](const std::vector<int>& idx, int m) {
        return drawSamples(idx, m, rng, [&](int k) {
          return lab_cut.at<cv::Vec3f>(k / labels.cols, k % labels.cols);
        });
      };
      const int half = o.max_training_samples / 2;
      cv::Mat bg_new;
      {
        cv::Mat keep(std::min(half, bg_samples.rows), 3, CV_32F);
        for (int i = 0; i < keep.rows; ++i)
          bg_samples
              .row(bg_samples.rows <= half
                       ? i
                       : static_cast<int>(rng.uniformInt(0, bg_samples.rows - 1)))
              .copyTo(keep.row(i));
        bg_new = keep;
        if (!bg.empty()) cv::vconcat(bg_new, draw(bg, o.max_training_samples - keep.rows), bg_new);
      }
      bg_gmm = ColorGmm::train(bg_new, o.background_gmm, deriveSeed(o.seed, 10 + 2 * it));
      obj_gmm = ColorGmm::train(draw(fg, o.max_training_samples), o.object_gmm,
                                deriveSeed(o.seed, 11 + 2 * it));
      r.timing.train_ms += msSince(t0);
      t0 = Clock::now();
      ratioMap();
      r.timing.likelihood_ms += msSince(t0);
      t0 = Clock::now();
      unaries(ratio, cost_obj, cost_bg);
      cut = graphCut(cost_obj, cost_bg, weights_cut);
      r.energy = cut.energy;
      labels = cut.labels;
      r.timing.cut_ms += msSince(t0);
    }
  }
  t0 = Clock::now();
  if (scaled) {
    cv::Mat up;
    cv::resize(labels, up, roi.size(), 0, 0, cv::INTER_NEAREST);
    labels = up;
    if (o.refine_band > 0) {
      // Coarse-to-fine: re-solve at full resolution in a band around the coarse boundary,
      // every other pixel keeping its coarse label.
      const cv::Mat k = cv::getStructuringElement(
          cv::MORPH_RECT, cv::Size(2 * o.refine_band + 1, 2 * o.refine_band + 1));
      cv::Mat grown, shrunk;
      cv::dilate(labels, grown, k);
      cv::erode(labels, shrunk, k);
      const cv::Mat band = grown != shrunk;
      cv::Mat q_full(roi.size(), CV_32F, cv::Scalar(0));
      for (int y = 0; y < roi.height; ++y) {
        const std::uint8_t* bm = band.ptr<std::uint8_t>(y);
        const cv::Vec3f* px = lab_full.ptr<cv::Vec3f>(y);
        float* q = q_full.ptr<float>(y);
        const float* d = stereo_cue ? disp.ptr<float>(y) : nullptr;
        for (int x = 0; x < roi.width; ++x) {
          if (!bm[x]) continue;
          double lb = bg_gmm.logLikelihood(px[x]);
          if (!body_gmm.empty() && body_zone.at<std::uint8_t>(y, x)) {
            const double h = body_gmm.logLikelihood(px[x]), m = std::max(lb, h);
            lb = m + std::log(0.5 * std::exp(lb - m) + 0.5 * std::exp(h - m));
          }
          if (o.background_outlier_log_density < 0) {
            const double c = o.background_outlier_log_density, m = std::max(lb, c);
            lb = m + std::log(std::exp(lb - m) + std::exp(c - m));
          }
          q[x] = static_cast<float>(obj_gmm.logLikelihood(px[x]) - lb + o.object_log_prior);
          if (o.edge_log_prior != 0) q[x] += edgePrior(x, y);
          if (d) q[x] += disparityCue(d[x]);
        }
      }
      cv::Mat co_full, cb_full;
      unaries(q_full, co_full, cb_full);
      GraphCutResult fine = graphCut(
          co_full, cb_full, contrastWeights(lab_full, o.lambda, o.connectivity), labels, band);
      labels = fine.labels;
      r.energy = fine.energy;
    }
  }
  if (o.keep_largest_component) keepComponent(labels);
  r.mask(roi).setTo(255, labels);
  r.timing.cut_ms += msSince(t0);

  if (o.keep_maps) {
    r.object_log_likelihood = ll_obj_first;
    r.background_log_likelihood = ll_bg_first;
  }
  r.object_pixels = cv::countNonZero(r.mask);
  r.ok = true;
  if (r.object_pixels == 0 && r.message.empty()) r.message = "no pixel labelled object";
  r.timing.total_ms = msSince(t_start);
  return r;
}

// Keeps the 8-connected non-zero component of `labels` with the largest summed evidence: the
// log-likelihood ratio `q` (CV_32F, the cut grid, clamped to ±cap), looked up at the pixel's
// place in q's grid when labels is finer.
void keepMostEvidentComponent(cv::Mat& labels, const cv::Mat& q, float cap) {
  if (labels.type() != CV_8UC1 || q.type() != CV_32FC1 || q.empty())
    throw DataError(
        "keepMostEvidentComponent: labels must be CV_8UC1, evidence non-empty CV_32FC1");
  cv::Mat cc;
  const int n = cv::connectedComponents(labels, cc, 8, CV_32S);
  if (n <= 2) return;
  std::vector<double> sum(static_cast<std::size_t>(n), 0.0);
  const double sx = double(q.cols) / labels.cols, sy = double(q.rows) / labels.rows;
  for (int y = 0; y < labels.rows; ++y) {
    const int* c = cc.ptr<int>(y);
    const float* qr = q.ptr<float>(std::min(q.rows - 1, static_cast<int>(y * sy)));
    for (int x = 0; x < labels.cols; ++x)
      if (c[x] > 0)
        sum[static_cast<std::size_t>(c[x])] +=
            std::clamp(qr[std::min(q.cols - 1, static_cast<int>(x * sx))], -cap, cap);
  }
  int best = 1;
  for (int i = 2; i < n; ++i)
    if (sum[static_cast<std::size_t>(i)] > sum[static_cast<std::size_t>(best)]) best = i;
  labels = (cc == best) / 255;
}

double maskIoU(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != CV_8UC1 || b.type() != CV_8UC1)
    throw DataError("maskIoU: masks must be CV_8UC1 of equal size");
  const int inter = cv::countNonZero(a & b);
  const int uni = cv::countNonZero(a | b);
  return uni == 0 ? 1.0 : double(inter) / double(uni);
}

}  // namespace mop::segment
