#include "mop/io/point_cloud.hpp"

#include <cmath>
#include <limits>

#include "mop/core/error.hpp"

namespace mop {

CloudXYZRGBA::Ptr toOrganizedCloud(const RgbdFrame& frame, bool apply_mask) {
  frame.validate();
  auto cloud = std::make_shared<CloudXYZRGBA>(frame.width(), frame.height());
  cloud->is_dense = false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < frame.height(); ++v) {
    const float* d = frame.depth.ptr<float>(v);
    const cv::Vec3b* c = frame.color.ptr<cv::Vec3b>(v);
    const uchar* m = (apply_mask && !frame.mask.empty()) ? frame.mask.ptr<uchar>(v) : nullptr;
    for (int u = 0; u < frame.width(); ++u) {
      PointXYZRGBA& p = (*cloud)(u, v);
      p.b = c[u][0];
      p.g = c[u][1];
      p.r = c[u][2];
      p.a = 255;
      if (isValidDepth(d[u]) && (!m || m[u])) {
        const Eigen::Vector3d X = frame.camera.backProject({u, v}, d[u]);
        p.x = static_cast<float>(X.x());
        p.y = static_cast<float>(X.y());
        p.z = static_cast<float>(X.z());
      } else {
        p.x = p.y = p.z = nan;
      }
    }
  }
  return cloud;
}

RgbdFrame fromOrganizedCloud(const CloudXYZRGBA& cloud, const PinholeCamera& camera) {
  if (cloud.height <= 1) throw DataError("cloud is not organized (height 1)");
  if (static_cast<int>(cloud.width) != camera.width() ||
      static_cast<int>(cloud.height) != camera.height())
    throw DataError("cloud is " + std::to_string(cloud.width) + "x" + std::to_string(cloud.height) +
                    " but the camera is " + std::to_string(camera.width()) + "x" +
                    std::to_string(camera.height()));
  RgbdFrame f;
  f.camera = camera;
  f.color.create(cloud.height, cloud.width, CV_8UC3);
  f.depth.create(cloud.height, cloud.width, CV_32FC1);
  for (int v = 0; v < static_cast<int>(cloud.height); ++v)
    for (int u = 0; u < static_cast<int>(cloud.width); ++u) {
      const PointXYZRGBA& p = cloud(u, v);
      f.color.at<cv::Vec3b>(v, u) = cv::Vec3b(p.b, p.g, p.r);
      const bool ok = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && p.z > 0;
      f.depth.at<float>(v, u) = ok ? p.z : 0.0f;
    }
  return f;
}

std::size_t countFinite(const CloudXYZRGBA& cloud) {
  std::size_t n = 0;
  for (const auto& p : cloud.points)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) ++n;
  return n;
}

}  // namespace mop
