#include "mop/features/depth_buffer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "mop/core/check.hpp"
#include "mop/features/options_json.hpp"
#include "surface_points.hpp"

namespace mop::features {

void DepthBufferOptions::validate() const {
  requireField(image_size >= 4 && image_size % 2 == 0, "DepthBufferOptions.image_size", image_size,
               "must be even and >= 4");
  requireField(window >= 2 && window % 2 == 0 && window <= image_size, "DepthBufferOptions.window",
               window, "must be even, >= 2 and <= image_size");
  requireField(std::isfinite(extent) && extent >= 0, "DepthBufferOptions.extent", extent,
               "must be 0 (fit the object) or a side > 0 [m]");
}

cv::Mat renderDepthBuffer(const ObjectView& view, const DepthBufferOptions& options) {
  options.validate();
  detail::checkPointView(view, "depth_buffer");
  const int N = options.image_size;
  cv::Mat img(N, N, CV_32F, cv::Scalar(0));
  const std::vector<Eigen::Vector3f> pts = detail::collectObjectPoints(view, 1);
  if (pts.size() < 3) return img;

  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : pts) centroid += p.cast<double>();
  centroid /= static_cast<double>(pts.size());
  // View frame: z' along the ray to the centroid, x' the camera x made orthogonal to it.
  Eigen::Vector3d zf = centroid.norm() > 1e-9 ? centroid.normalized() : Eigen::Vector3d::UnitZ();
  Eigen::Vector3d xf = Eigen::Vector3d::UnitX() - zf.x() * zf;
  if (xf.norm() < 1e-6) xf = Eigen::Vector3d::UnitY() - zf.y() * zf;
  xf.normalize();
  const Eigen::Vector3d yf = zf.cross(xf);
  Eigen::Matrix3f R;  // rows: x', y', z'
  R.row(0) = xf.cast<float>().transpose();
  R.row(1) = yf.cast<float>().transpose();
  R.row(2) = zf.cast<float>().transpose();
  const Eigen::Vector3f c = centroid.cast<float>();

  std::vector<Eigen::Vector3f> q(pts.size());
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    q[i] = R * (pts[i] - c);
    lo = lo.cwiseMin(q[i]);
    hi = hi.cwiseMax(q[i]);
  }
  const float fit = std::max(hi.x() - lo.x(), hi.y() - lo.y());  // [m]
  if (!(fit > 1e-9f) || !std::isfinite(fit)) return img;
  const bool metric = options.extent > 0;
  const float L = metric ? static_cast<float>(options.extent) : fit;
  const float u0 = 0.5f * (lo.x() + hi.x()) - 0.5f * L, v0 = 0.5f * (lo.y() + hi.y()) - 0.5f * L;
  const float to_px = N / L, inv_depth = 1.0f / (2.0f * L);
  cv::Mat filled(N, N, CV_8U, cv::Scalar(0));
  for (const auto& p : q) {
    const float fu = (p.x() - u0) * to_px, fv = (p.y() - v0) * to_px;
    if (metric && (fu < 0 || fv < 0 || fu >= N || fv >= N)) continue;  // outside the square
    const int u = std::clamp(static_cast<int>(fu), 0, N - 1);
    const int v = std::clamp(static_cast<int>(fv), 0, N - 1);
    const float val = std::clamp(1.0f - (p.z() - lo.z()) * inv_depth, 0.0f, 1.0f);
    float& dst = img.at<float>(v, u);
    dst = std::max(dst, val);  // z-buffer: the nearest point wins
    filled.at<uchar>(v, u) = 255;
  }
  // Fill isolated empty pixels inside the object (sparse or small objects) by a grey closing.
  cv::Mat closed;
  cv::morphologyEx(img, closed, cv::MORPH_CLOSE, cv::Mat::ones(3, 3, CV_8U));
  closed.copyTo(img, filled == 0);
  return img;
}

Json DepthBufferOptions::toJson() const {
  return {{"image_size", image_size}, {"window", window}, {"extent", extent}};
}

DepthBufferOptions DepthBufferOptions::fromJson(const Json& j, const std::string& where) {
  rejectUnknownOptions(j, {"image_size", "window", "extent"}, where);
  DepthBufferOptions o;
  readOption(j, "image_size", o.image_size, where);
  readOption(j, "window", o.window, where);
  readOption(j, "extent", o.extent, where);
  o.validate();
  return o;
}

DepthBuffer::DepthBuffer(DepthBufferOptions options) : options_(options) { options_.validate(); }

std::vector<float> DepthBuffer::compute(const ObjectView& view) const {
  const cv::Mat img = renderDepthBuffer(view, options_);
  const int N = options_.image_size, W = options_.window;
  std::vector<float> out(static_cast<std::size_t>(W * W), 0.0f);
  cv::Mat spectrum;
  cv::dft(img, spectrum, cv::DFT_COMPLEX_OUTPUT);
  // Frequencies (ky, kx) with −W/2 <= k < W/2 sit at index (k mod N): the centre of the
  // spectrum after an fftshift.
  double sum = 0;
  for (int i = 0; i < W; ++i) {
    const int ky = (i - W / 2 + N) % N;
    const cv::Vec2f* row = spectrum.ptr<cv::Vec2f>(ky);
    for (int j = 0; j < W; ++j) {
      const int kx = (j - W / 2 + N) % N;
      const float a = std::hypot(row[kx][0], row[kx][1]);
      out[static_cast<std::size_t>(i * W + j)] = a;
      sum += a;
    }
  }
  if (!(sum > 0) || !std::isfinite(sum)) return std::vector<float>(out.size(), 0.0f);
  for (float& a : out) a = static_cast<float>(a / sum);
  return out;
}

}  // namespace mop::features
