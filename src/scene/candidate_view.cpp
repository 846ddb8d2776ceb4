#include "mop/scene/candidate_view.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/image.hpp"

namespace mop::scene {

namespace {
bool finite(const PointXYZRGBA& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && p.z > 0;
}
void requireOrganized(const CloudXYZRGBA& c, const char* what) {
  if (c.height <= 1 || c.width <= 1 || c.size() != std::size_t(c.width) * c.height)
    throw DataError(std::string(what) + ": the cloud is not organized (" + std::to_string(c.width) +
                    "x" + std::to_string(c.height) + ")");
}
}  // namespace

PinholeCamera estimateCamera(const CloudXYZRGBA& cloud, double max_rms_px) {
  requireOrganized(cloud, "estimateCamera");
  // Normal equations of u = fx·(x/z) + cx and v = fy·(y/z) + cy (two independent 2-parameter
  // linear least-squares fits).
  // One pass: the squared residuals follow from the same sums,
  // Σ(s·a - u)² = sᵀ(Σaaᵀ)s - 2 sᵀ(Σa u) + Σu². The fit uses every 4th row and column (a
  // pinhole projection is determined by far fewer points; 1/16 of a 640 × 480 frame is 19 200
  // pixels), all pixels when that leaves fewer than 1000 valid points.
  Eigen::Matrix2d Au, Av;
  Eigen::Vector2d bu, bv;
  double uu = 0, vv = 0;
  std::size_t n = 0;
  for (std::uint32_t step = 4;; step = 1) {
    Au.setZero();
    Av.setZero();
    bu.setZero();
    bv.setZero();
    uu = vv = 0;
    n = 0;
    for (std::uint32_t v = 0; v < cloud.height; v += step)
      for (std::uint32_t u = 0; u < cloud.width; u += step) {
        const auto& p = cloud(u, v);
        if (!finite(p)) continue;
        const Eigen::Vector2d a(p.x / p.z, 1.0), b(p.y / p.z, 1.0);
        Au += a * a.transpose();
        bu += a * u;
        Av += b * b.transpose();
        bv += b * v;
        uu += static_cast<double>(u) * u;
        vv += static_cast<double>(v) * v;
        ++n;
      }
    if (n >= 1000 || step == 1) break;
  }
  if (n < 100)
    throw DataError("estimateCamera: only " + std::to_string(n) + " valid points (need 100)");
  const Eigen::Vector2d su = Au.ldlt().solve(bu), sv = Av.ldlt().solve(bv);
  const double sse = std::max(0.0, su.dot(Au * su) - 2 * su.dot(bu) + uu) +
                     std::max(0.0, sv.dot(Av * sv) - 2 * sv.dot(bv) + vv);
  const double rms = std::sqrt(sse / static_cast<double>(n));
  if (!(rms <= max_rms_px) || !(su[0] > 0) || !(sv[0] > 0))
    throw DataError("estimateCamera: the points are not a pinhole projection (rms " +
                    std::to_string(rms) + " px, fx " + std::to_string(su[0]) + ")");
  Intrinsics k;
  k.fx = su[0];
  k.cx = su[1];
  k.fy = sv[0];
  k.cy = sv[1];
  k.width = static_cast<int>(cloud.width);
  k.height = static_cast<int>(cloud.height);
  return PinholeCamera(k);
}

cv::Mat cloudColorImage(const CloudXYZRGBA& cloud) {
  requireOrganized(cloud, "cloudColorImage");
  cv::Mat img(static_cast<int>(cloud.height), static_cast<int>(cloud.width), CV_8UC3);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const auto& p = cloud(u, v);
      img.at<cv::Vec3b>(v, u) = cv::Vec3b(p.b, p.g, p.r);
    }
  return img;
}

CandidateView makeCandidateView(const CloudXYZRGBA& cloud, const PinholeCamera& camera,
                                const SceneCandidate& c, int margin) {
  requireOrganized(cloud, "makeCandidateView");
  if (c.indices.empty()) throw DataError("makeCandidateView: the candidate has no points");
  const int W = static_cast<int>(cloud.width), H = static_cast<int>(cloud.height);
  int u0 = W, v0 = H, u1 = -1, v1 = -1;
  for (int i : c.indices) {
    if (i < 0 || i >= W * H) throw DataError("makeCandidateView: point index outside the cloud");
    u0 = std::min(u0, i % W);
    u1 = std::max(u1, i % W);
    v0 = std::min(v0, i / W);
    v1 = std::max(v1, i / W);
  }
  CandidateView view;
  view.crop = cv::Rect(cv::Point(std::max(0, u0 - margin), std::max(0, v0 - margin)),
                       cv::Point(std::min(W, u1 + margin + 1), std::min(H, v1 + margin + 1)));
  const cv::Rect& r = view.crop;
  RgbdFrame& f = view.frame;
  f.color.create(r.height, r.width, CV_8UC3);
  f.depth.create(r.height, r.width, CV_32FC1);
  f.mask = cv::Mat::zeros(r.height, r.width, CV_8UC1);
  view.points.create(r.height, r.width, CV_32FC3);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) {
      const auto& p = cloud(r.x + x, r.y + y);
      f.color.at<cv::Vec3b>(y, x) = cv::Vec3b(p.b, p.g, p.r);
      const bool ok = finite(p);
      f.depth.at<float>(y, x) = ok ? p.z : 0.0f;
      view.points.at<cv::Vec3f>(y, x) = ok ? cv::Vec3f(p.x, p.y, p.z) : cv::Vec3f(nan, nan, nan);
    }
  for (int i : c.indices) f.mask.at<uchar>(i / W - r.y, i % W - r.x) = 255;
  Intrinsics k = camera.intrinsics();
  k.cx -= r.x;
  k.cy -= r.y;
  k.width = r.width;
  k.height = r.height;
  f.camera = PinholeCamera(k, camera.distortion(), camera.T_camera_in_world());
  return view;
}

cv::Mat drawCandidates(const cv::Mat& color, const PinholeCamera& camera,
                       const TableTopScene& scene, const std::vector<CandidateLabel>& labels) {
  if (color.empty() || color.type() != CV_8UC3)
    throw DataError("drawCandidates: the colour image must be 8-bit 3-channel");
  if (!labels.empty() && labels.size() != scene.candidates.size())
    throw InvalidArgument("drawCandidates: " + std::to_string(labels.size()) + " labels for " +
                          std::to_string(scene.candidates.size()) + " candidates");
  cv::Mat out = color.clone();
  static const cv::Scalar palette[] = {{0, 200, 255}, {255, 120, 0}, {60, 220, 60}, {220, 60, 220},
                                       {0, 80, 255},  {255, 255, 0}, {120, 0, 255}, {0, 255, 160}};
  const bool same_grid = camera.width() == out.cols && camera.height() == out.rows;
  for (std::size_t k = 0; k < scene.candidates.size(); ++k) {
    const SceneCandidate& c = scene.candidates[k];
    const cv::Scalar col = palette[k % (sizeof palette / sizeof palette[0])];
    if (same_grid) {  // tint the candidate's pixels
      for (int i : c.indices) {
        const int u = i % out.cols, v = i / out.cols;
        if (v >= out.rows) continue;
        cv::Vec3b& px = out.at<cv::Vec3b>(v, u);
        for (int ch = 0; ch < 3; ++ch)
          px[ch] = cv::saturate_cast<uchar>(0.6 * px[ch] + 0.4 * col[ch]);
      }
    }
    // The 3D box, projected (edges between corners differing in one bit).
    const auto corners = boxCornersInCamera(c, scene.plane.T_table_in_camera);
    std::vector<std::optional<Eigen::Vector2d>> px;
    for (const auto& q : corners) px.push_back(camera.project(q));
    cv::Point text_at(out.cols, out.rows);
    for (int a = 0; a < static_cast<int>(px.size()); ++a) {
      if (px[a]) {
        const cv::Point pa(static_cast<int>(std::lround(px[a]->x())),
                           static_cast<int>(std::lround(px[a]->y())));
        if (pa.y < text_at.y) text_at = pa;
      }
      for (int bit = 1; bit < 8; bit <<= 1) {
        const int b = a | bit;
        if (b == a || !px[a] || !px[b]) continue;
        cv::line(out, cv::Point2d(px[a]->x(), px[a]->y()), cv::Point2d(px[b]->x(), px[b]->y()), col,
                 2, cv::LINE_AA);
      }
    }
    std::string text = labels.empty() ? "#" + std::to_string(k) : labels[k].text;
    if (!text.empty() && text_at.x < out.cols) {
      text_at.y = std::max(14, text_at.y - 6);
      text_at.x = std::clamp(text_at.x, 0, std::max(0, out.cols - 80));
      cv::putText(out, text, text_at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3,
                  cv::LINE_AA);
      cv::putText(out, text, text_at, cv::FONT_HERSHEY_SIMPLEX, 0.5, col, 1, cv::LINE_AA);
    }
  }
  return out;
}

void writePngAtomic(const std::string& path, const cv::Mat& image) {
  if (std::filesystem::path(path).extension() != ".png")
    throw IoError(path, "not a .png file name");
  io::writeImageAtomic(path, image, std::vector<int>{});  // OpenCV's default PNG settings
}

}  // namespace mop::scene
