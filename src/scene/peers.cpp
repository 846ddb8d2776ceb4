#include "mop/scene/peers.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>
// The peers' templates are instantiated here from PCL's implementation headers instead of being
// taken from libpcl_segmentation: that library needs libpcl_ml, whose libsvm copy clashes with
// mop::learn's, and no mop binary loads either (docs/architecture.md, "Links").
#include <cmath>
#include <cstdint>
#include <map>
#include <pcl/segmentation/impl/extract_clusters.hpp>
#include <pcl/segmentation/impl/lccp_segmentation.hpp>
#include <pcl/segmentation/impl/sac_segmentation.hpp>
#include <pcl/segmentation/impl/supervoxel_clustering.hpp>

#include "mop/core/check.hpp"

// supervoxel_clustering.hpp declares, for coloured points, specialisations of the voxel data's
// accumulation that libpcl_segmentation defines. Ours: a voxel's data is the mean position and
// the mean colour (0-255 per channel, as voxelDataDistance expects) of its points.
namespace pcl {
namespace octree {
using MopVoxelData = pcl::SupervoxelClustering<pcl::PointXYZRGBA>::VoxelData;
template <>
void OctreePointCloudAdjacencyContainer<pcl::PointXYZRGBA, MopVoxelData>::addPoint(
    const pcl::PointXYZRGBA& p) {
  ++num_points_;
  data_.xyz_ += p.getVector3fMap();
  data_.rgb_ +=
      Eigen::Vector3f(static_cast<float>(p.r), static_cast<float>(p.g), static_cast<float>(p.b));
}
template <>
void OctreePointCloudAdjacencyContainer<pcl::PointXYZRGBA, MopVoxelData>::computeData() {
  const float n = static_cast<float>(num_points_);
  data_.xyz_ /= n;
  data_.rgb_ /= n;
}
}  // namespace octree
template <>
void SupervoxelClustering<pcl::PointXYZRGBA>::VoxelData::getPoint(pcl::PointXYZRGBA& p) const {
  p.x = xyz_[0];
  p.y = xyz_[1];
  p.z = xyz_[2];
  p.r = static_cast<std::uint8_t>(rgb_[0]);
  p.g = static_cast<std::uint8_t>(rgb_[1]);
  p.b = static_cast<std::uint8_t>(rgb_[2]);
  p.a = 255;
}
}  // namespace pcl

namespace mop::scene {

void EuclideanPeerOptions::validate() const {
  requireField(leaf_size > 0, "EuclideanPeerOptions.leaf_size", leaf_size, "must be > 0 [m]");
  requireField(plane_threshold > 0, "EuclideanPeerOptions.plane_threshold", plane_threshold,
               "must be > 0 [m]");
  requireField(plane_iterations >= 1, "EuclideanPeerOptions.plane_iterations", plane_iterations,
               "must be >= 1");
  requireField(remaining_fraction >= 0 && remaining_fraction <= 1,
               "EuclideanPeerOptions.remaining_fraction", remaining_fraction, "must be in [0, 1]");
  requireField(cluster_tolerance > 0, "EuclideanPeerOptions.cluster_tolerance", cluster_tolerance,
               "must be > 0 [m]");
  requireField(min_cluster_voxels >= 1 && max_cluster_voxels >= min_cluster_voxels,
               "EuclideanPeerOptions.min_cluster_voxels", min_cluster_voxels,
               "must be >= 1 and <= max_cluster_voxels");
}

void LccpPeerOptions::validate() const {
  requireField(voxel_resolution > 0, "LccpPeerOptions.voxel_resolution", voxel_resolution,
               "must be > 0 [m]");
  requireField(seed_resolution > voxel_resolution, "LccpPeerOptions.seed_resolution",
               seed_resolution, "must be > voxel_resolution [m]");
  requireField(concavity_tolerance >= 0, "LccpPeerOptions.concavity_tolerance", concavity_tolerance,
               "must be >= 0 [deg]");
  requireField(plane_threshold > 0, "LccpPeerOptions.plane_threshold", plane_threshold,
               "must be > 0 [m]");
}

namespace {
bool finite(const PointXYZRGBA& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}
CloudXYZRGBA::ConstPtr borrow(const CloudXYZRGBA& cloud) {
  return CloudXYZRGBA::ConstPtr(&cloud, [](const CloudXYZRGBA*) {});
}
}  // namespace

std::vector<std::vector<int>> pclEuclideanSegmentation(const CloudXYZRGBA& cloud,
                                                       const EuclideanPeerOptions& o) {
  o.validate();
  std::vector<std::vector<int>> out;
  if (cloud.empty()) return out;
  auto voxels = std::make_shared<CloudXYZRGBA>();
  pcl::VoxelGrid<PointXYZRGBA> grid;
  grid.setInputCloud(borrow(cloud));
  const float leaf = static_cast<float>(o.leaf_size);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setSaveLeafLayout(true);
  grid.filter(*voxels);
  if (voxels->empty()) return out;

  // Remove planes while more than remaining_fraction of the voxels are left.
  std::vector<bool> removed(voxels->size(), false);
  std::size_t remaining = voxels->size();
  pcl::SACSegmentation<PointXYZRGBA> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setMaxIterations(o.plane_iterations);
  seg.setDistanceThreshold(o.plane_threshold);
  seg.setInputCloud(voxels);
  while (remaining > o.remaining_fraction * static_cast<double>(voxels->size())) {
    auto idx = std::make_shared<pcl::Indices>();
    for (std::size_t i = 0; i < voxels->size(); ++i)
      if (!removed[i]) idx->push_back(static_cast<pcl::index_t>(i));
    if (idx->size() < 3) break;
    seg.setIndices(idx);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coefficients;
    seg.segment(inliers, coefficients);
    if (inliers.indices.empty()) break;
    for (auto i : inliers.indices) removed[i] = true;
    remaining -= inliers.indices.size();
  }
  auto rest = std::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < voxels->size(); ++i)
    if (!removed[i]) rest->push_back(static_cast<pcl::index_t>(i));
  if (rest->empty()) return out;

  auto tree = std::make_shared<pcl::search::KdTree<PointXYZRGBA>>();
  tree->setInputCloud(voxels, rest);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<PointXYZRGBA> ec;
  ec.setClusterTolerance(o.cluster_tolerance);
  ec.setMinClusterSize(o.min_cluster_voxels);
  ec.setMaxClusterSize(o.max_cluster_voxels);
  ec.setSearchMethod(tree);
  ec.setInputCloud(voxels);
  ec.setIndices(rest);
  ec.extract(clusters);

  // Back to the input points through the voxel layout.
  std::vector<int> cluster_of_voxel(voxels->size(), -1);
  for (std::size_t c = 0; c < clusters.size(); ++c)
    for (auto i : clusters[c].indices) cluster_of_voxel[i] = static_cast<int>(c);
  out.resize(clusters.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!finite(cloud[i])) continue;
    const int v = grid.getCentroidIndex(cloud[i]);
    if (v < 0 || static_cast<std::size_t>(v) >= voxels->size()) continue;
    const int c = cluster_of_voxel[v];
    if (c >= 0) out[c].push_back(static_cast<int>(i));
  }
  return out;
}

std::vector<std::vector<int>> pclLccpSegmentation(const CloudXYZRGBA& cloud,
                                                  const LccpPeerOptions& o) {
  o.validate();
  std::vector<std::vector<int>> out;
  std::size_t n_valid = 0;
  for (const auto& p : cloud.points) n_valid += finite(p);
  if (n_valid < 10) return out;
  const auto input = borrow(cloud);

  pcl::SupervoxelClustering<PointXYZRGBA> super(static_cast<float>(o.voxel_resolution),
                                                static_cast<float>(o.seed_resolution));
  super.setUseSingleCameraTransform(o.single_camera_transform);
  super.setInputCloud(input);
  super.setColorImportance(static_cast<float>(o.color_importance));
  super.setSpatialImportance(static_cast<float>(o.spatial_importance));
  super.setNormalImportance(static_cast<float>(o.normal_importance));
  std::map<std::uint32_t, pcl::Supervoxel<PointXYZRGBA>::Ptr> supervoxels;
  super.extract(supervoxels);
  if (supervoxels.empty()) return out;
  std::multimap<std::uint32_t, std::uint32_t> adjacency;
  super.getSupervoxelAdjacency(adjacency);

  pcl::LCCPSegmentation<PointXYZRGBA> lccp;
  lccp.setConcavityToleranceThreshold(static_cast<float>(o.concavity_tolerance));
  lccp.setSanityCheck(false);
  lccp.setSmoothnessCheck(true, static_cast<float>(o.voxel_resolution),
                          static_cast<float>(o.seed_resolution),
                          static_cast<float>(o.smoothness_threshold));
  lccp.setKFactor(0);
  lccp.setInputSupervoxels(supervoxels, adjacency);
  lccp.setMinSegmentSize(0);
  lccp.segment();
  pcl::PointCloud<pcl::PointXYZL>::Ptr labeled = super.getLabeledCloud();
  lccp.relabelCloud(*labeled);

  // The dominant plane (PCL RANSAC) to tell the table segments from object segments.
  auto valid = std::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (finite(cloud[i])) valid->push_back(static_cast<pcl::index_t>(i));
  pcl::SACSegmentation<PointXYZRGBA> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setMaxIterations(200);
  seg.setDistanceThreshold(o.plane_threshold);
  seg.setInputCloud(input);
  seg.setIndices(valid);
  pcl::PointIndices plane;
  pcl::ModelCoefficients coefficients;
  seg.segment(plane, coefficients);
  std::vector<bool> on_plane(cloud.size(), false);
  for (auto i : plane.indices) on_plane[i] = true;

  std::map<std::uint32_t, std::vector<int>> off;
  std::map<std::uint32_t, std::size_t> total;
  for (std::size_t i = 0; i < labeled->size(); ++i) {
    if (!finite(cloud[i])) continue;
    const std::uint32_t l = (*labeled)[i].label;
    if (l == 0) continue;
    ++total[l];
    if (!on_plane[i]) off[l].push_back(static_cast<int>(i));
  }
  for (auto& [label, pts] : off)
    if (2 * pts.size() >= total[label] && pts.size() >= o.min_segment_points)
      out.push_back(std::move(pts));
  return out;
}

}  // namespace mop::scene
