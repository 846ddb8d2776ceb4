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
#include "mop/segment/inhand_stages.hpp"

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

namespace {

void checkSegmentInputs(const cv::Mat& bgr, const PinholeCamera& camera, const ObjectBox& box,
                        const StereoInput& stereo, const cv::Mat& self_mask) {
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
  if (!self_mask.empty() && (self_mask.type() != CV_8UC1 || self_mask.size() != bgr.size()))
    throw DataError("InHandSegmenter: self mask must be CV_8UC1 of the image size");
  if ((have_right || have_disp) && !(std::isfinite(stereo.baseline) && stereo.baseline > 0))
    throw DataError("InHandSegmenter: stereo baseline = " + std::to_string(stereo.baseline) +
                    " [m]: must be > 0");
}

// Disparity over `roi` matched on both eyes resized by disparity_scale (disparities shrink with
// them), then brought back to the roi's size and full-resolution pixel units.
cv::Mat scaledDisparity(const cv::Mat& left, const cv::Mat& right, const cv::Rect& roi,
                        double d_near, const InHandSegmenterOptions& o) {
  const double f = o.disparity_scale;
  cv::Mat l, rr;
  cv::resize(left, l, cv::Size(), f, f, cv::INTER_AREA);
  cv::resize(right, rr, cv::Size(), f, f, cv::INTER_AREA);
  const cv::Rect img_s(0, 0, l.cols, l.rows);
  const cv::Rect roi_s =
      cv::Rect(cv::Point(int(std::floor(roi.x * f)), int(std::floor(roi.y * f))),
               cv::Point(int(std::ceil(roi.br().x * f)), int(std::ceil(roi.br().y * f)))) &
      img_s;
  const int max_ds = static_cast<int>(std::ceil(d_near * f)) + 2;
  cv::Mat ds = computeDisparity(l, rr, roi_s, max_ds, o.matcher, o.block_size);
  ds /= f;  // back to full-resolution pixels (NaN stays NaN)
  // The roi's region of the resized grid, resampled to the roi.
  const cv::Rect2d want(roi.x * f - roi_s.x, roi.y * f - roi_s.y, roi.width * f, roi.height * f);
  cv::Mat map_x(roi.size(), CV_32F), map_y(roi.size(), CV_32F);
  for (int y = 0; y < roi.height; ++y)
    for (int x = 0; x < roi.width; ++x) {
      map_x.at<float>(y, x) =
          static_cast<float>(std::clamp(want.x + (x + 0.5) * f - 0.5, 0.0, ds.cols - 1.0));
      map_y.at<float>(y, x) =
          static_cast<float>(std::clamp(want.y + (y + 0.5) * f - 0.5, 0.0, ds.rows - 1.0));
    }
  cv::Mat disp;
  cv::remap(ds, disp, map_x, map_y, cv::INTER_NEAREST);
  return disp;
}

// Known background inside the outer box (background_from_far): pixels with a valid disparity
// behind the box, not on the predicted body, merged into `bg` by one uniform draw over the
// outside region and the far pixels (each keeps its share).
cv::Mat withFarBackground(const cv::Mat& lab, const cv::Rect& roi, const BoxDisparity& disp,
                          const cv::Mat& self_mask, cv::Mat bg, const InHandSegmenterOptions& o,
                          Rng& rng) {
  std::vector<int> far;  // row-major indices into roi
  for (int y = 0; y < roi.height; ++y) {
    const float* d = disp.map.ptr<float>(y);
    const std::uint8_t* sm =
        self_mask.empty() ? nullptr : self_mask.ptr<std::uint8_t>(roi.y + y) + roi.x;
    for (int x = 0; x < roi.width; ++x)
      if (d[x] > 0 && d[x] < disp.d_far && !(sm && sm[x])) far.push_back(y * roi.width + x);
  }
  if (far.empty()) return bg;
  const double outside = std::max(1, lab.cols * lab.rows - roi.area());
  const int total = std::max(bg.rows, o.max_training_samples);
  const int m_far =
      std::min<int>(static_cast<int>(far.size()),
                    static_cast<int>(std::lround(total * far.size() / (far.size() + outside))));
  const int m_out = std::min(bg.rows, total - m_far);
  if (m_far <= 0) return bg;
  cv::Mat merged;
  cv::vconcat(bg.rowRange(0, m_out),
              drawSamples(far, m_far, rng,
                          [&](int k) {
                            return lab.at<cv::Vec3f>(roi.y + k / roi.width, roi.x + k % roi.width);
                          }),
              merged);
  return merged;
}

// The object model's training pixels: the inner box without the predicted body and (with the
// stereo cue and exclude_far_from_object_model) without pixels behind the box; with
// object_model_near_only, only those at the inner box's depth when there are enough of them.
cv::Mat objectSamples(const cv::Mat& lab, const InHandRegions& g, const BoxDisparity& disp,
                      const cv::Mat& self_mask, const InHandSegmenterOptions& o, Rng& rng) {
  const bool have_self = !self_mask.empty();
  const bool drop_far = disp.used && o.exclude_far_from_object_model;
  const bool near_only = disp.used && o.object_model_near_only;
  const cv::Rect& roi = g.outer;
  const cv::Rect& in = g.inner;
  cv::Mat samples;
  if (drop_far || have_self || near_only) {
    std::vector<int> keep, near;  // indices into the inner box, row-major
    keep.reserve(in.area());
    for (int y = 0; y < in.height; ++y)
      for (int x = 0; x < in.width; ++x) {
        float d = 0;
        if (disp.used) d = disp.map.at<float>(in.y - roi.y + y, in.x - roi.x + x);
        if (drop_far && d > 0 && d < disp.d_far) continue;  // behind the box
        if (have_self && self_mask.at<std::uint8_t>(in.y + y, in.x + x)) continue;
        keep.push_back(y * in.width + x);
        if (near_only && d >= disp.d_inner_far && d <= disp.d_inner_near)
          near.push_back(keep.back());
      }
    if (near_only && static_cast<int>(near.size()) >= o.min_region_pixels) keep.swap(near);
    if (static_cast<int>(keep.size()) >= o.min_region_pixels)
      samples = drawSamples(keep, o.max_training_samples, rng, [&](int k) {
        return lab.at<cv::Vec3f>(in.y + k / in.width, in.x + k % in.width);
      });
  }
  if (samples.empty()) samples = sampleRect(lab, in, o.max_training_samples, rng);
  return samples;
}

// log(e^a + e^b) − log 2, the log of an equal mixture of two densities.
float logHalfSum(float a, float b) {
  const float m = std::max(a, b);
  return m + std::log(0.5f * std::exp(a - m) + 0.5f * std::exp(b - m));
}

// The graph cut's unary costs from the clamped log-likelihood ratio `q`; the outer box's edges
// that lie inside the image (`hard_edge`: left, top, right, bottom) forced to background.
struct Unaries {
  cv::Mat object, background;
};
Unaries cutUnaries(const cv::Mat& q_map, float cap, const bool hard_edge[4], bool force_edges) {
  Unaries u;
  u.object.create(q_map.size(), CV_32F);
  u.background.create(q_map.size(), CV_32F);
  for (int y = 0; y < q_map.rows; ++y) {
    const float* q = q_map.ptr<float>(y);
    float* co = u.object.ptr<float>(y);
    float* cb = u.background.ptr<float>(y);
    for (int x = 0; x < q_map.cols; ++x) {
      const float v = std::clamp(q[x], -cap, cap);
      co[x] = v < 0 ? -v : 0.0f;  // −log P_obj + log P_bg when positive
      cb[x] = v > 0 ? v : 0.0f;
    }
  }
  if (!force_edges) return u;
  const float hard = 1e4f;
  const int W = q_map.cols, H = q_map.rows;
  for (int y = 0; y < H; ++y) {
    if (hard_edge[0]) u.object.at<float>(y, 0) = hard;
    if (hard_edge[2]) u.object.at<float>(y, W - 1) = hard;
  }
  for (int x = 0; x < W; ++x) {
    if (hard_edge[1]) u.object.at<float>(0, x) = hard;
    if (hard_edge[3]) u.object.at<float>(H - 1, x) = hard;
  }
  return u;
}

// One segmentation's cut state, carried through the stages after the colour models.
struct CutRun {
  const InHandSegmenterOptions& o;
  const InHandRegions& regions;
  const BoxDisparity& disp;
  const InHandCutGrid& grid;
  const InHandEvidence& evidence;
  InHandColorModels& models;
  Rng& rng;
  InHandSegmentation::Timing& timing;
  InHandEvidenceMaps maps;
  PairwiseWeights weights;
  bool hard_edge[4] = {false, false, false, false};
  cv::Mat labels;  // CV_8U, the cut grid (full resolution after refine())
  double energy = 0;
  cv::Mat self_cut;  // the predicted body at the cut's resolution (empty without a self mask)

  float cap() const { return static_cast<float>(o.max_unary); }
  // The component kept: the largest, or the one with the most evidence for the object.
  void keepComponent() {
    if (o.component_by_evidence)
      keepMostEvidentComponent(labels, maps.ratio, cap());
    else
      keepLargestComponent(labels);
  }
  void cut() {
    const Unaries u = cutUnaries(maps.ratio, cap(), hard_edge, o.outer_edge_is_background);
    GraphCutResult c = graphCut(u.object, u.background, weights);
    energy = c.energy;
    labels = c.labels;
  }
  bool reestimate(int it);
  void refine();
};

// Iterated re-estimation (GrabCut-style, beyond the dissertation): both models are trained
// again from the current labelling of the outer box and the box is cut again. The object model
// learns the pixels labelled object (minus predicted body pixels and pixels the stereo puts
// behind the box); the background model half from its first training set (outside the box,
// body), half from the pixels inside the box labelled background — which teaches it the table
// and wall that a box larger than the object encloses. Returns false, without a cut, when too
// few pixels are labelled object.
bool CutRun::reestimate(int it) {
  auto t0 = Clock::now();
  if (o.keep_largest_component) keepComponent();
  const bool drop_far = disp.used && o.exclude_far_from_object_model;
  std::vector<int> fg, bg;  // row-major indices into the cut grid
  for (int y = 0; y < labels.rows; ++y) {
    const std::uint8_t* l = labels.ptr<std::uint8_t>(y);
    const float* d = disp.used ? grid.disparity.ptr<float>(y) : nullptr;
    const std::uint8_t* sm = self_cut.empty() ? nullptr : self_cut.ptr<std::uint8_t>(y);
    for (int x = 0; x < labels.cols; ++x) {
      if (!l[x]) {
        bg.push_back(y * labels.cols + x);
        continue;
      }
      if (sm && sm[x]) continue;
      if (drop_far && d[x] > 0 && d[x] < disp.d_far) continue;
      fg.push_back(y * labels.cols + x);
    }
  }
  if (static_cast<int>(fg.size()) < o.min_region_pixels) return false;  // nothing left to learn
  auto draw = [&](const std::vector<int>& idx, int m) {
    return drawSamples(idx, m, rng, [&](int k) {
      return grid.lab.at<cv::Vec3f>(k / labels.cols, k % labels.cols);
    });
  };
  const cv::Mat& first = models.background_samples;
  const int half = o.max_training_samples / 2;
  cv::Mat bg_new(std::min(half, first.rows), 3, CV_32F);
  for (int i = 0; i < bg_new.rows; ++i)
    first.row(first.rows <= half ? i : static_cast<int>(rng.uniformInt(0, first.rows - 1)))
        .copyTo(bg_new.row(i));
  if (!bg.empty()) cv::vconcat(bg_new, draw(bg, o.max_training_samples - bg_new.rows), bg_new);
  models.background = ColorGmm::train(bg_new, o.background_gmm, deriveSeed(o.seed, 10 + 2 * it));
  models.object = ColorGmm::train(draw(fg, o.max_training_samples), o.object_gmm,
                                  deriveSeed(o.seed, 11 + 2 * it));
  timing.train_ms += msSince(t0);
  t0 = Clock::now();
  maps = evidence.maps(models, grid);
  timing.likelihood_ms += msSince(t0);
  t0 = Clock::now();
  cut();
  timing.cut_ms += msSince(t0);
  return true;
}

// Coarse-to-fine: the coarse labels brought to full resolution and, with refine_band, the cut
// solved again at full resolution in a band around the coarse boundary (every other pixel
// keeps its coarse label).
void CutRun::refine() {
  const cv::Rect& roi = regions.outer;
  cv::Mat up;
  cv::resize(labels, up, roi.size(), 0, 0, cv::INTER_NEAREST);
  labels = up;
  if (o.refine_band <= 0) return;
  const cv::Mat k = cv::getStructuringElement(
      cv::MORPH_RECT, cv::Size(2 * o.refine_band + 1, 2 * o.refine_band + 1));
  cv::Mat grown, shrunk;
  cv::dilate(labels, grown, k);
  cv::erode(labels, shrunk, k);
  const cv::Mat band = grown != shrunk;
  cv::Mat q_full(roi.size(), CV_32F, cv::Scalar(0));
  for (int y = 0; y < roi.height; ++y) {
    const std::uint8_t* bm = band.ptr<std::uint8_t>(y);
    const cv::Vec3f* px = grid.lab_full.ptr<cv::Vec3f>(y);
    float* q = q_full.ptr<float>(y);
    const float* d = disp.used ? disp.map.ptr<float>(y) : nullptr;
    for (int x = 0; x < roi.width; ++x) {
      if (!bm[x]) continue;
      double lb = models.background.logLikelihood(px[x]);
      if (!models.body.empty() && grid.body_zone_full.at<std::uint8_t>(y, x)) {
        const double h = models.body.logLikelihood(px[x]), m = std::max(lb, h);
        lb = m + std::log(0.5 * std::exp(lb - m) + 0.5 * std::exp(h - m));
      }
      if (o.background_outlier_log_density < 0) {
        const double c = o.background_outlier_log_density, m = std::max(lb, c);
        lb = m + std::log(std::exp(lb - m) + std::exp(c - m));
      }
      q[x] = static_cast<float>(models.object.logLikelihood(px[x]) - lb + o.object_log_prior);
      if (o.edge_log_prior != 0) q[x] += evidence.edgePrior(x, y);
      if (d) q[x] += evidence.disparityCue(d[x]);
    }
  }
  const Unaries u = cutUnaries(q_full, cap(), hard_edge, o.outer_edge_is_background);
  GraphCutResult fine =
      graphCut(u.object, u.background, contrastWeights(grid.lab_full, o.lambda, o.connectivity),
               labels, band);
  labels = fine.labels;
  energy = fine.energy;
}

}  // namespace

InHandRegions findInHandRegions(const PinholeCamera& camera, const ObjectBox& box,
                                const InHandSegmenterOptions& o) {
  InHandRegions g;
  g.outer_box = projectBox(camera, box.T_object_in_camera, box.size);
  if (!g.outer_box.in_front) {
    g.failure = "object box is (partly) behind the camera";
    return g;
  }
  g.outer = g.outer_box.rect;
  if (g.outer.area() == 0) {
    g.failure = "object box projects outside the image";
    return g;
  }
  g.inner_box = projectBox(camera, box.T_object_in_camera, box.size * o.inner_box_scale);
  g.inner = g.inner_box.rect & g.outer;
  if (g.inner.area() < o.min_region_pixels) {
    g.failure = "inner (object) box covers " + std::to_string(g.inner.area()) +
                " pixels in the image, fewer than min_region_pixels = " +
                std::to_string(o.min_region_pixels);
    return g;
  }
  // An object held close to the eye: the box covers (nearly) the whole image. The gaze keeps
  // the object in the image centre, so a strip along the image border is background instead
  // (beyond the dissertation; border_fallback = 0 fails as before).
  const int W = camera.width(), H = camera.height();
  g.background_pixels = W * H - g.outer.area();
  if (g.background_pixels < o.min_region_pixels * 20 && o.border_fallback > 0) {
    const int b = std::max(2, static_cast<int>(std::lround(o.border_fallback * std::min(W, H))));
    g.outer = g.outer_box.rect & cv::Rect(b, b, W - 2 * b, H - 2 * b);
    g.inner &= g.outer;
    g.background_pixels = W * H - g.outer.area();
    g.note =
        "object box exceeds the image: border strip of " + std::to_string(b) + " px is background";
  }
  if (g.background_pixels < o.min_region_pixels)
    g.failure = "only " + std::to_string(g.background_pixels) +
                " pixels lie outside the object box, fewer than min_region_pixels = " +
                std::to_string(o.min_region_pixels);
  return g;
}

BoxDisparity boxDisparity(const cv::Mat& bgr, const StereoInput& stereo,
                          const PinholeCamera& camera, const InHandRegions& g,
                          const InHandSegmenterOptions& o) {
  BoxDisparity b;
  if (!o.use_disparity || stereo.empty()) return b;
  b.used = true;
  const cv::Rect& roi = g.outer;
  const double fx = camera.intrinsics().fx;
  const double z_near = std::max(1e-3, g.outer_box.z_min - o.depth_margin);
  const double z_far = g.outer_box.z_max + o.depth_margin;
  b.d_near = fx * stereo.baseline / z_near;  // largest disparity inside the box [px]
  b.d_far = fx * stereo.baseline / z_far;
  b.d_inner_near = fx * stereo.baseline / std::max(1e-3, g.inner_box.z_min - o.inner_depth_margin);
  b.d_inner_far = fx * stereo.baseline / (g.inner_box.z_max + o.inner_depth_margin);
  if (!stereo.disparity.empty())
    b.map = stereo.disparity(roi).clone();
  else if (o.disparity_scale < 1.0)
    b.map = scaledDisparity(bgr, stereo.right, roi, b.d_near, o);
  else
    b.map = computeDisparity(bgr, stereo.right, roi, static_cast<int>(std::ceil(b.d_near)) + 2,
                             o.matcher, o.block_size);
  return b;
}

InHandColorModels trainInHandColorModels(const cv::Mat& lab, const InHandRegions& g,
                                         const BoxDisparity& disp, const cv::Mat& self_mask,
                                         const InHandSegmenterOptions& o, Rng& rng) {
  const bool have_self = !self_mask.empty();
  const bool body_model = have_self && o.self_color_model;
  cv::Mat bg =
      sampleOutside(lab, g.outer, o.max_training_samples, rng, body_model ? self_mask : cv::Mat());
  if (bg.rows < o.min_region_pixels)  // (nearly) all of the outside is the robot
    bg = sampleOutside(lab, g.outer, o.max_training_samples, rng);
  if (disp.used && o.background_from_far)
    bg = withFarBackground(lab, g.outer, disp, self_mask, bg, o, rng);
  cv::Mat body_samples;
  if (have_self && o.self_training_samples > 0) {
    // The robot's predicted body outside the inner box: its colours belong to the background.
    std::vector<cv::Point> body;
    for (int y = 0; y < self_mask.rows; ++y) {
      const std::uint8_t* m = self_mask.ptr<std::uint8_t>(y);
      for (int x = 0; x < self_mask.cols; ++x)
        if (m[x] && !g.inner.contains(cv::Point(x, y))) body.emplace_back(x, y);
    }
    const cv::Mat extra = drawSamples(body, o.self_training_samples, rng,
                                      [&](const cv::Point& pt) { return lab.at<cv::Vec3f>(pt); });
    if (extra.rows > 0) {
      if (body_model)
        body_samples = extra;
      else
        cv::vconcat(bg, extra, bg);
    }
  }
  const cv::Mat obj = objectSamples(lab, g, disp, self_mask, o, rng);
  InHandColorModels m;
  m.background = ColorGmm::train(bg, o.background_gmm, deriveSeed(o.seed, 2));
  m.object = ColorGmm::train(obj, o.object_gmm, deriveSeed(o.seed, 3));
  // The robot's own colour model (self_color_model): trained on its predicted body pixels,
  // it explains background only near where the body is predicted.
  if (body_samples.rows >= o.min_region_pixels)
    m.body = ColorGmm::train(body_samples, o.object_gmm, deriveSeed(o.seed, 4));
  m.background_samples = bg;
  return m;
}

InHandCutGrid makeInHandCutGrid(const cv::Mat& lab, const cv::Rect& roi, const BoxDisparity& disp,
                                const cv::Mat& self_mask, bool body_model,
                                const InHandSegmenterOptions& o) {
  InHandCutGrid g;
  g.lab_full = lab(roi).clone();  // continuous memory for the per-pixel loops
  g.scale = o.cut_scale;
  if (o.max_cut_nodes > 0 && g.scale * g.scale * roi.area() > o.max_cut_nodes)
    g.scale = std::sqrt(double(o.max_cut_nodes) / roi.area());
  g.size = roi.size();
  g.lab = g.lab_full;
  g.disparity = disp.map;
  if (g.scaled()) {
    g.size = cv::Size(std::max(1, int(std::lround(roi.width * g.scale))),
                      std::max(1, int(std::lround(roi.height * g.scale))));
    cv::resize(g.lab_full, g.lab, g.size, 0, 0, cv::INTER_AREA);
    if (disp.used) cv::resize(disp.map, g.disparity, g.size, 0, 0, cv::INTER_NEAREST);
  }
  if (body_model) {
    // Where the body model applies: the predicted body dilated by self_margin (forward-
    // kinematics error).
    const int k = 2 * o.self_margin + 1;
    cv::dilate(self_mask(roi), g.body_zone_full,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
    g.body_zone = g.body_zone_full;
    if (g.scaled()) cv::resize(g.body_zone_full, g.body_zone, g.size, 0, 0, cv::INTER_NEAREST);
  }
  return g;
}

InHandEvidence::InHandEvidence(const InHandRegions& regions, const BoxDisparity& disparity,
                               const InHandSegmenterOptions& options)
    : o_(options),
      outer_(regions.outer),
      inner_(regions.inner),
      d_near_(disparity.d_near),
      d_far_(disparity.d_far),
      stereo_(disparity.used) {}

float InHandEvidence::disparityCue(float d) const {
  if (!(d > 0)) return 0.0f;  // invalid disparity: no cue
  if (d >= d_far_ && d <= d_near_) return static_cast<float>(o_.disparity_bonus);
  if (d < d_far_) return -static_cast<float>(o_.far_penalty);
  return 0.0f;
}

float InHandEvidence::edgePrior(double x, double y) const {
  const double in_x0 = inner_.x - outer_.x, in_x1 = inner_.br().x - outer_.x;
  const double in_y0 = inner_.y - outer_.y, in_y1 = inner_.br().y - outer_.y;
  auto frac = [](double v, double lo, double hi, double lo_edge, double hi_edge) {
    if (v < lo) return lo > lo_edge ? (lo - v) / (lo - lo_edge) : 1.0;
    if (v > hi) return hi_edge > hi ? (v - hi) / (hi_edge - hi) : 1.0;
    return 0.0;
  };
  const double t = std::max(frac(x + 0.5, in_x0, in_x1, 0.0, outer_.width),
                            frac(y + 0.5, in_y0, in_y1, 0.0, outer_.height));
  return static_cast<float>(o_.edge_log_prior * std::min(1.0, t));
}

InHandEvidenceMaps InHandEvidence::maps(const InHandColorModels& models,
                                        const InHandCutGrid& grid) const {
  InHandEvidenceMaps e;
  e.object_ll = models.object.logLikelihood(grid.lab);
  e.background_ll = models.background.logLikelihood(grid.lab);
  cv::Mat& ll_bg = e.background_ll;
  if (!models.body.empty()) {
    // Near the predicted body the background is the scene or the robot (equal weights).
    const cv::Mat ll_body = models.body.logLikelihood(grid.lab);
    for (int y = 0; y < ll_bg.rows; ++y) {
      float* b = ll_bg.ptr<float>(y);
      const float* h = ll_body.ptr<float>(y);
      const std::uint8_t* z = grid.body_zone.ptr<std::uint8_t>(y);
      for (int x = 0; x < ll_bg.cols; ++x)
        if (z[x]) b[x] = logHalfSum(b[x], h[x]);
    }
  }
  if (o_.background_outlier_log_density < 0) {
    // log(p_bg + e^c) in log-sum-exp form.
    const float c = static_cast<float>(o_.background_outlier_log_density);
    for (int y = 0; y < ll_bg.rows; ++y) {
      float* b = ll_bg.ptr<float>(y);
      for (int x = 0; x < ll_bg.cols; ++x) {
        const float m = std::max(b[x], c);
        b[x] = m + std::log(std::exp(b[x] - m) + std::exp(c - m));
      }
    }
  }
  cv::Mat& ratio = e.ratio;
  ratio = e.object_ll - ll_bg;  // log P_obj − log P_bg
  if (o_.object_log_prior != 0) ratio += o_.object_log_prior;
  if (o_.edge_log_prior != 0) {
    const double sx = double(outer_.width) / ratio.cols, sy = double(outer_.height) / ratio.rows;
    for (int y = 0; y < ratio.rows; ++y) {
      float* q = ratio.ptr<float>(y);
      for (int x = 0; x < ratio.cols; ++x)
        q[x] += edgePrior((x + 0.5) * sx - 0.5, (y + 0.5) * sy - 0.5);
    }
  }
  if (!stereo_) return e;
  for (int y = 0; y < ratio.rows; ++y) {
    float* q = ratio.ptr<float>(y);
    const float* d = grid.disparity.ptr<float>(y);
    for (int x = 0; x < ratio.cols; ++x) q[x] += disparityCue(d[x]);
  }
  return e;
}

InHandSegmentation InHandSegmenter::segment(const cv::Mat& bgr, const PinholeCamera& camera,
                                            const ObjectBox& box, const StereoInput& stereo,
                                            const cv::Mat& self_mask) const {
  const auto t_start = Clock::now();
  const InHandSegmenterOptions& o = options_;
  checkSegmentInputs(bgr, camera, box, stereo, self_mask);
  InHandSegmentation r;
  r.mask = cv::Mat::zeros(bgr.size(), CV_8U);
  const InHandRegions regions = findInHandRegions(camera, box, o);
  r.outer = regions.outer;
  r.inner = regions.inner;
  r.message = regions.note;
  if (!regions.ok()) {
    r.ok = false;
    r.message = regions.failure;
    r.timing.total_ms = msSince(t_start);
    return r;
  }
  const cv::Rect& roi = regions.outer;

  auto t0 = Clock::now();
  const cv::Mat lab = bgrToLab(bgr);
  r.timing.lab_ms = msSince(t0);

  t0 = Clock::now();
  const BoxDisparity disp = boxDisparity(bgr, stereo, camera, regions, o);
  if (disp.used && o.keep_maps) r.disparity = disp.map.clone();
  if (!disp.used && !stereo.empty()) r.message = "disparity given but use_disparity is off";
  r.timing.disparity_ms = msSince(t0);

  t0 = Clock::now();
  Rng rng(deriveSeed(o.seed, 1));
  InHandColorModels models = trainInHandColorModels(lab, regions, disp, self_mask, o, rng);
  r.timing.train_ms = msSince(t0);

  // Likelihood maps over the outer box, Eq. (4), at the (coarse) cut resolution.
  t0 = Clock::now();
  const InHandCutGrid grid = makeInHandCutGrid(lab, roi, disp, self_mask, !models.body.empty(), o);
  const InHandEvidence evidence(regions, disp, o);
  CutRun run{o, regions, disp, grid, evidence, models, rng, r.timing, {}, {}, {}, {}, 0, {}};
  run.maps = evidence.maps(models, grid);
  // Kept for keep_maps: the maps of the first (dissertation) pass.
  const InHandEvidenceMaps first = run.maps;
  r.timing.likelihood_ms = msSince(t0);

  t0 = Clock::now();
  run.hard_edge[0] = roi.x > 0;
  run.hard_edge[1] = roi.y > 0;
  run.hard_edge[2] = roi.br().x < bgr.cols;
  run.hard_edge[3] = roi.br().y < bgr.rows;
  run.weights = contrastWeights(grid.lab, o.lambda, o.connectivity);
  run.cut();
  r.timing.cut_ms = msSince(t0);

  if (o.reestimate_iterations > 0) {
    if (!self_mask.empty())
      cv::resize(self_mask(roi), run.self_cut, grid.size, 0, 0, cv::INTER_NEAREST);
    for (int it = 0; it < o.reestimate_iterations && run.reestimate(it); ++it) {
    }
  }
  t0 = Clock::now();
  if (grid.scaled()) run.refine();
  if (o.keep_largest_component) run.keepComponent();
  r.mask(roi).setTo(255, run.labels);
  r.energy = run.energy;
  r.timing.cut_ms += msSince(t0);

  if (o.keep_maps) {
    r.object_log_likelihood = first.object_ll;
    r.background_log_likelihood = first.background_ll;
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
