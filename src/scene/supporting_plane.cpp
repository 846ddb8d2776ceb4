#include "mop/scene/supporting_plane.hpp"

#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include <cmath>
#include <opencv2/core/hal/intrin.hpp>
#include <vector>

#include "mop/core/check.hpp"

namespace mop::scene {

void PlaneOptions::validate() const {
  requireField(std::isfinite(distance_threshold) && distance_threshold > 0,
               "PlaneOptions.distance_threshold", distance_threshold, "must be > 0 [m]");
  requireField(max_iterations >= 1, "PlaneOptions.max_iterations", max_iterations, "must be >= 1");
  requireField(probability > 0 && probability < 1, "PlaneOptions.probability", probability,
               "must be in (0, 1)");
  requireField(max_sample_points >= 3, "PlaneOptions.max_sample_points", max_sample_points,
               "must be >= 3");
  requireField(min_inlier_fraction >= 0 && min_inlier_fraction <= 1,
               "PlaneOptions.min_inlier_fraction", min_inlier_fraction, "must be in [0, 1]");
  requireField(min_inliers >= 3, "PlaneOptions.min_inliers", min_inliers, "must be >= 3");
}

namespace {

//! PCL's plane model with its sampler seeded from our seed (PCL otherwise uses a fixed seed or
//! the clock), and RANSAC's hypothesis scoring over a contiguous copy of the sample: PCL's
//! countWithinDistance, compiled without SSE4.1, reads each point through its index and 32-byte
//! record and takes a 4-vector dot product per point (a third of the plane stage on a Kinect
//! frame); here four points at a time from x, y, z arrays, the same test |n·p + d| < threshold.
class SeededPlaneModel : public pcl::SampleConsensusModelPlane<PointXYZRGBA> {
 public:
  SeededPlaneModel(const CloudXYZRGBA::ConstPtr& cloud, const pcl::Indices& indices,
                   std::uint64_t seed)
      : pcl::SampleConsensusModelPlane<PointXYZRGBA>(cloud, indices) {
    rng_alg_.seed(static_cast<unsigned>(seed ^ (seed >> 32)));
    x_.reserve(indices.size());
    y_.reserve(indices.size());
    z_.reserve(indices.size());
    for (const pcl::index_t i : indices) {
      const auto& p = (*cloud)[static_cast<std::size_t>(i)];
      x_.push_back(p.x);
      y_.push_back(p.y);
      z_.push_back(p.z);
    }
  }

  std::size_t countWithinDistance(const Eigen::VectorXf& coeff, double threshold) const override {
    if (!isModelValid(coeff)) return 0;
    const float a = coeff[0], b = coeff[1], c = coeff[2], d = coeff[3];
    const float t = static_cast<float>(threshold);
    const std::size_t n = x_.size();
    const cv::v_float32x4 a4 = cv::v_setall_f32(a), b4 = cv::v_setall_f32(b),
                          c4 = cv::v_setall_f32(c), d4 = cv::v_setall_f32(d),
                          t4 = cv::v_setall_f32(t);
    cv::v_int32x4 count = cv::v_setzero_s32();
    std::size_t k = 0;
    for (; k + 4 <= n; k += 4) {
      const cv::v_float32x4 dist =
          cv::v_abs(a4 * cv::v_load(x_.data() + k) + b4 * cv::v_load(y_.data() + k) +
                    c4 * cv::v_load(z_.data() + k) + d4);
      count = count - cv::v_reinterpret_as_s32(dist < t4);  // a true lane is −1
    }
    std::size_t inside = static_cast<std::size_t>(cv::v_reduce_sum(count));
    for (; k < n; ++k) inside += std::abs(a * x_[k] + b * y_[k] + c * z_[k] + d) < t;
    return inside;
  }

 private:
  std::vector<float> x_, y_, z_;
};

bool finite(const PointXYZRGBA& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

//! The points of `indices` closer to the plane than `threshold`: PCL's selectWithinDistance
//! (|n·p + d| < threshold, in float) in one tight loop, without its per-inlier error list.
void selectInliers(const CloudXYZRGBA& cloud, const pcl::Indices& indices,
                   const Eigen::VectorXf& coeff, double threshold, pcl::Indices& inliers) {
  const float a = coeff[0], b = coeff[1], c = coeff[2], d = coeff[3];
  const float t = static_cast<float>(threshold);
  inliers.clear();
  inliers.reserve(indices.size());
  for (const pcl::index_t i : indices) {
    const auto& p = cloud[static_cast<std::size_t>(i)];
    if (std::abs(a * p.x + b * p.y + c * p.z + d) < t) inliers.push_back(i);
  }
}

}  // namespace

SupportingPlane findSupportingPlane(const CloudXYZRGBA& cloud, const PlaneOptions& o) {
  o.validate();
  SupportingPlane result;
  pcl::Indices valid;
  valid.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (finite(cloud[i])) valid.push_back(static_cast<pcl::index_t>(i));
  result.valid_points = valid.size();
  if (valid.size() < 3) {
    result.message = "cloud has no valid points (" + std::to_string(valid.size()) + " finite)";
    return result;
  }
  // RANSAC on a uniform stride of the valid points.
  pcl::Indices sample;
  const std::size_t stride = (valid.size() + o.max_sample_points - 1) / o.max_sample_points;
  for (std::size_t i = 0; i < valid.size(); i += stride) sample.push_back(valid[i]);

  // PCL's model keeps a shared pointer; wrap the caller's cloud without copying.
  CloudXYZRGBA::ConstPtr view(&cloud, [](const CloudXYZRGBA*) {});
  auto model = std::make_shared<SeededPlaneModel>(view, sample, o.seed);
  pcl::RandomSampleConsensus<PointXYZRGBA> ransac(model, o.distance_threshold);
  ransac.setMaxIterations(o.max_iterations);
  ransac.setProbability(o.probability);
  if (!ransac.computeModel()) {
    result.message = "RANSAC found no plane among " + std::to_string(valid.size()) + " points";
    return result;
  }
  Eigen::VectorXf coeff;
  ransac.getModelCoefficients(coeff);
  if (coeff.size() != 4) {
    result.message = "RANSAC returned no plane model";
    return result;
  }
  // Inliers over all valid points, then an optional least-squares refit on them.
  pcl::Indices inliers;
  selectInliers(cloud, valid, coeff, o.distance_threshold, inliers);
  if (o.refine && inliers.size() >= 3) {
    Eigen::VectorXf refined;
    model->optimizeModelCoefficients(inliers, coeff, refined);
    if (refined.size() == 4 && refined.allFinite()) {
      coeff = refined;
      selectInliers(cloud, valid, coeff, o.distance_threshold, inliers);
    }
  }
  const double need = std::max<double>(static_cast<double>(o.min_inliers),
                                       o.min_inlier_fraction * static_cast<double>(valid.size()));
  if (static_cast<double>(inliers.size()) < need) {
    result.message = "no supporting plane: the largest plane has " +
                     std::to_string(inliers.size()) + " inliers of " +
                     std::to_string(valid.size()) + " valid points (need " +
                     std::to_string(static_cast<std::size_t>(std::ceil(need))) + ")";
    return result;
  }

  Eigen::Vector4d c = coeff.cast<double>();
  c /= c.head<3>().norm();
  if (c[3] < 0) c = -c;  // the camera (origin) lies on the positive side
  result.found = true;
  result.coefficients = c;
  result.inliers.assign(inliers.begin(), inliers.end());

  // Table frame.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i : result.inliers) centroid += cloud[i].getVector3fMap().cast<double>();
  centroid /= static_cast<double>(result.inliers.size());
  const Eigen::Vector3d n = c.head<3>();
  const Eigen::Vector3d origin = centroid - result.signedDistance(centroid) * n;
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - n * n.x();
  if (x.norm() < 1e-3) x = Eigen::Vector3d::UnitZ() - n * n.z();
  x.normalize();
  const Eigen::Vector3d y = n.cross(x);
  result.T_table_in_camera.setIdentity();
  result.T_table_in_camera.linear().col(0) = x;
  result.T_table_in_camera.linear().col(1) = y;
  result.T_table_in_camera.linear().col(2) = n;
  result.T_table_in_camera.translation() = origin;
  return result;
}

}  // namespace mop::scene
