#include "mop/fusion/tof_to_color.hpp"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"

namespace mop::fusion {

void TofToColorOptions::validate() const {
  requireField(upsample_factor >= 1 && upsample_factor <= 16, "TofToColorOptions.upsample_factor",
               upsample_factor, "must be in 1..16");
  requireField(std::isfinite(min_depth_m) && min_depth_m >= 0, "TofToColorOptions.min_depth_m",
               min_depth_m, "must be >= 0");
  requireField(std::isfinite(max_depth_m) && max_depth_m > min_depth_m,
               "TofToColorOptions.max_depth_m", max_depth_m, "must be > min_depth_m");
}

std::size_t FusedView::validCount() const {
  return valid.empty() ? 0 : static_cast<std::size_t>(cv::countNonZero(valid));
}

TofToColorRegistration::TofToColorRegistration(const io::TofColorCalibration& calibration,
                                               TofToColorOptions options)
    : calibration_(calibration), options_(options) {
  options_.validate();
  calibration_.color.intrinsics().validate();
  calibration_.tof.intrinsics().validate();
  const Intrinsics up = calibration_.tof.intrinsics().scaled(options_.upsample_factor);
  tof_up_ = PinholeCamera(up, calibration_.tof.distortion(), calibration_.T_tof_in_color);
  // Undistorted normalized coordinates of every upsampled pixel centre.
  rays_.resize(static_cast<std::size_t>(up.width) * up.height * 2);
  for (int v = 0; v < up.height; ++v)
    for (int u = 0; u < up.width; ++u) {
      const Eigen::Vector3d r = tof_up_.backProject({u, v}, 1.0);
      const std::size_t i = (static_cast<std::size_t>(v) * up.width + u) * 2;
      rays_[i] = static_cast<float>(r.x());
      rays_[i + 1] = static_cast<float>(r.y());
    }
}

cv::Mat TofToColorRegistration::upsampleDepth(const cv::Mat& d) const {
  if (d.type() != CV_32FC1) throw DataError("ToF depth must be CV_32FC1 metres");
  const int f = options_.upsample_factor;
  const float lo = static_cast<float>(options_.min_depth_m);
  const float hi = static_cast<float>(options_.max_depth_m);
  cv::Mat depth0(d.size(), CV_32FC1), valid(d.size(), CV_32FC1);
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) {
      const float z = d.at<float>(y, x);
      const bool ok = std::isfinite(z) && z >= lo && z <= hi && z > 0;
      depth0.at<float>(y, x) = ok ? z : 0.0f;
      valid.at<float>(y, x) = ok ? 1.0f : 0.0f;
    }
  if (f == 1) return depth0;
  // Bilinear resize (cv::resize, pixel-centre convention, replicated border). Interpolating the
  // validity indicator tells which outputs mixed in a missing pixel: those become missing, so
  // no point is interpolated between a surface and "no measurement".
  cv::Mat up, vup;
  const cv::Size size(d.cols * f, d.rows * f);
  cv::resize(depth0, up, size, 0, 0, cv::INTER_LINEAR);
  cv::resize(valid, vup, size, 0, 0, cv::INTER_LINEAR);
  for (int y = 0; y < up.rows; ++y) {
    float* u = up.ptr<float>(y);
    const float* w = vup.ptr<float>(y);
    for (int x = 0; x < up.cols; ++x)
      if (w[x] < 1.0f - 1e-5f) u[x] = 0.0f;
  }
  return up;
}

FusedView TofToColorRegistration::fuse(const cv::Mat& color, const cv::Mat& tof_depth) const {
  const PinholeCamera& ccam = calibration_.color;
  const PinholeCamera& tcam = calibration_.tof;
  auto sizeText = [](int w, int h) { return std::to_string(w) + "x" + std::to_string(h); };
  if (color.empty() || color.type() != CV_8UC3)
    throw DataError("colour image must be 8-bit 3-channel (CV_8UC3)");
  if (tof_depth.empty() || tof_depth.type() != CV_32FC1)
    throw DataError("ToF depth must be 32-bit float metres (CV_32FC1)");
  if (color.cols != ccam.width() || color.rows != ccam.height())
    throw DataError("colour image is " + sizeText(color.cols, color.rows) +
                    " but the calibration's colour camera is " +
                    sizeText(ccam.width(), ccam.height()));
  if (tof_depth.cols != tcam.width() || tof_depth.rows != tcam.height())
    throw DataError("ToF depth is " + sizeText(tof_depth.cols, tof_depth.rows) +
                    " but the calibration's ToF camera is " +
                    sizeText(tcam.width(), tcam.height()));

  const cv::Mat depth = upsampleDepth(tof_depth);
  if (cv::countNonZero(depth) == 0)
    throw DataError("ToF depth has no valid pixel (all zero, NaN or outside [" +
                    std::to_string(options_.min_depth_m) + ", " +
                    std::to_string(options_.max_depth_m) + "] m)");

  const int W = depth.cols, H = depth.rows;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  FusedView out;
  out.camera = tof_up_;
  out.points.create(H, W, CV_32FC3);
  out.valid = cv::Mat::zeros(H, W, CV_8UC1);
  out.color_coords.create(H, W, CV_32FC2);
  cv::Mat map(H, W, CV_32FC2);  // sampling positions for cv::remap (invalid → outside)

  const Eigen::Matrix3f R = calibration_.T_tof_in_color.linear().cast<float>();
  const Eigen::Vector3f T = calibration_.T_tof_in_color.translation().cast<float>();
  const Intrinsics& M = ccam.intrinsics();
  const Distortion& dist = ccam.distortion();
  const bool distorted = !dist.isZero();
  const double umax = M.width - 0.5, vmax = M.height - 0.5;

  for (int v = 0; v < H; ++v) {
    const float* d = depth.ptr<float>(v);
    cv::Vec3f* P = out.points.ptr<cv::Vec3f>(v);
    cv::Vec2f* C = out.color_coords.ptr<cv::Vec2f>(v);
    cv::Vec2f* m = map.ptr<cv::Vec2f>(v);
    uchar* ok = out.valid.ptr<uchar>(v);
    for (int u = 0; u < W; ++u) {
      P[u] = cv::Vec3f(nan, nan, nan);
      C[u] = cv::Vec2f(nan, nan);
      m[u] = cv::Vec2f(-1e6f, -1e6f);
      if (!(d[u] > 0)) continue;
      const std::size_t i = (static_cast<std::size_t>(v) * W + u) * 2;
      const Eigen::Vector3f ray(rays_[i], rays_[i + 1], 1.0f);
      // z along the optical axis; a radial distance r gives z = r / |ray| (ray has z = 1).
      const float z = options_.radial_depth ? d[u] / ray.norm() : d[u];
      const Eigen::Vector3f x_tof = ray * z;
      const Eigen::Vector3f x_col = R * x_tof + T;  // Eq. (1)
      if (!(x_col.z() > 0)) continue;
      // Eq. (2): normalise by z, apply the lens distortion, then the intrinsic matrix M.
      Eigen::Vector2d xn(x_col.x() / x_col.z(), x_col.y() / x_col.z());
      if (distorted) xn = dist.distort(xn);
      const double uc = M.fx * xn.x() + M.cx, vc = M.fy * xn.y() + M.cy;
      if (!(uc >= -0.5 && vc >= -0.5 && uc < umax && vc < vmax)) continue;
      P[u] = cv::Vec3f(x_col.x(), x_col.y(), x_col.z());
      C[u] = cv::Vec2f(static_cast<float>(uc), static_cast<float>(vc));
      m[u] = C[u];
      ok[u] = 255;
    }
  }
  if (cv::countNonZero(out.valid) == 0)
    throw DataError("no valid ToF pixel projects into the " + sizeText(M.width, M.height) +
                    " colour image (does T_tof_in_color fit these cameras?)");
  // Bilinear colour sampling at u_col; border pixels within half a pixel replicate the edge.
  cv::remap(color, out.color, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  out.color.setTo(cv::Scalar::all(0), out.valid == 0);
  return out;
}

}  // namespace mop::fusion
