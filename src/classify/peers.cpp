#include "mop/classify/peers.hpp"

#include <pcl/features/esf.h>
#include <pcl/features/normal_3d.h>
#include <pcl/features/vfh.h>
#include <pcl/filters/filter.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"

namespace mop::classify {

namespace {

//! The object's finite points (mask > 0, or every finite point without a mask) [m, colour
//! camera frame].
pcl::PointCloud<pcl::PointXYZ>::Ptr objectCloud(const features::ObjectView& view) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  if (view.points.empty()) return cloud;
  if (view.points.type() != CV_32FC3)
    throw DataError("PCL peer descriptor: points are not CV_32FC3");
  const bool masked = !view.mask.empty();
  if (masked && view.mask.size() != view.points.size())
    throw DataError("PCL peer descriptor: mask and points differ in size");
  for (int y = 0; y < view.points.rows; ++y)
    for (int x = 0; x < view.points.cols; ++x) {
      if (masked && !view.mask.at<std::uint8_t>(y, x)) continue;
      const cv::Vec3f p = view.points.at<cv::Vec3f>(y, x);
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
      cloud->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
    }
  return cloud;
}

std::vector<float> finiteOrZero(const float* h, int n) {
  std::vector<float> out(h, h + n);
  for (float& v : out)
    if (!std::isfinite(v)) v = 0.0f;
  return out;
}

class EsfDescriptor : public features::Descriptor {
 public:
  explicit EsfDescriptor(const PclEsfOptions& o) : o_(o) {}
  std::string name() const override { return kPeerEsf; }
  features::Modality modality() const override { return features::Modality::k3D; }
  int dim() const override { return 640; }
  std::vector<float> compute(const features::ObjectView& view) const override {
    const auto cloud = objectCloud(view);
    if (static_cast<int>(cloud->size()) < o_.min_points) return std::vector<float>(640, 0.0f);
    pcl::ESFEstimation<pcl::PointXYZ, pcl::ESFSignature640> est;
    est.setInputCloud(cloud);
    pcl::PointCloud<pcl::ESFSignature640> out;
    est.compute(out);
    if (out.size() != 1) return std::vector<float>(640, 0.0f);
    return finiteOrZero(out[0].histogram, 640);
  }

 private:
  PclEsfOptions o_;
};

class VfhDescriptor : public features::Descriptor {
 public:
  explicit VfhDescriptor(const PclVfhOptions& o) : o_(o) {}
  std::string name() const override { return kPeerVfh; }
  features::Modality modality() const override { return features::Modality::k3D; }
  int dim() const override { return 308; }
  std::vector<float> compute(const features::ObjectView& view) const override {
    const auto cloud = objectCloud(view);
    auto down = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cloud);
    const auto leaf = static_cast<float>(o_.voxel_m);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.filter(*down);
    if (static_cast<int>(down->size()) < o_.min_points) return std::vector<float>(308, 0.0f);
    auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
    auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
    ne.setInputCloud(down);
    ne.setSearchMethod(tree);
    ne.setRadiusSearch(o_.normal_radius_m);
    ne.setViewPoint(0.0f, 0.0f, 0.0f);  // the colour camera centre (points are in its frame)
    ne.compute(*normals);
    // Points whose neighbourhood was too small for a normal are left out of the VFH.
    auto pts = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    auto nrm = std::make_shared<pcl::PointCloud<pcl::Normal>>();
    for (std::size_t i = 0; i < down->size(); ++i) {
      const auto& n = (*normals)[i];
      if (!std::isfinite(n.normal_x) || !std::isfinite(n.normal_y) || !std::isfinite(n.normal_z))
        continue;
      pts->push_back((*down)[i]);
      nrm->push_back(n);
    }
    if (static_cast<int>(pts->size()) < o_.min_points) return std::vector<float>(308, 0.0f);
    pcl::VFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::VFHSignature308> vfh;
    vfh.setInputCloud(pts);
    vfh.setInputNormals(nrm);
    vfh.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
    vfh.setViewPoint(0.0f, 0.0f, 0.0f);
    pcl::PointCloud<pcl::VFHSignature308> out;
    vfh.compute(out);
    if (out.size() != 1) return std::vector<float>(308, 0.0f);
    return finiteOrZero(out[0].histogram, 308);
  }

 private:
  PclVfhOptions o_;
};

std::string viewKey(const ViewFeatures& v) {
  return v.category + "/" + v.instance + "/" + std::to_string(v.view);
}

}  // namespace

Json PclEsfOptions::toJson() const { return {{"min_points", min_points}}; }
void PclEsfOptions::validate() const {
  requireField(min_points >= 3, "PclEsfOptions.min_points", min_points, "must be >= 3");
}
Json PclVfhOptions::toJson() const {
  return {{"voxel_m", voxel_m}, {"normal_radius_m", normal_radius_m}, {"min_points", min_points}};
}
void PclVfhOptions::validate() const {
  requireField(voxel_m > 0 && std::isfinite(voxel_m), "PclVfhOptions.voxel_m", voxel_m,
               "must be > 0");
  requireField(normal_radius_m > 0 && std::isfinite(normal_radius_m),
               "PclVfhOptions.normal_radius_m", normal_radius_m, "must be > 0");
  requireField(min_points >= 3, "PclVfhOptions.min_points", min_points, "must be >= 3");
}

features::DescriptorInstance pclEsfDescriptor(const PclEsfOptions& options) {
  options.validate();
  features::DescriptorInstance d;
  d.name = kPeerEsf;
  d.modality = features::Modality::k3D;
  d.options = options.toJson();
  d.global = std::make_shared<EsfDescriptor>(options);
  return d;
}

features::DescriptorInstance pclVfhDescriptor(const PclVfhOptions& options) {
  options.validate();
  features::DescriptorInstance d;
  d.name = kPeerVfh;
  d.modality = features::Modality::k3D;
  d.options = options.toJson();
  d.global = std::make_shared<VfhDescriptor>(options);
  return d;
}

std::vector<features::DescriptorInstance> peerDescriptors() {
  return {pclEsfDescriptor(), pclVfhDescriptor()};
}

void PeerOptions::validate() const {
  svm.validate();
  knn.validate();
}

std::vector<int> peerRows(const FeatureTable& table, const FeatureTable& peers,
                          const std::vector<int>& views) {
  std::map<std::string, int> peer_row;
  for (std::size_t i = 0; i < peers.views.size(); ++i)
    peer_row.emplace(viewKey(peers.views[i]), static_cast<int>(i));
  std::vector<int> rows;
  for (int v : views) {
    const std::string key = viewKey(table.views[static_cast<std::size_t>(v)]);
    const auto it = peer_row.find(key);
    if (it == peer_row.end())
      throw DataError(peers.source + ": no PCL peer descriptors for view " + key +
                      " (peer features from another dataset?)");
    rows.push_back(it->second);
  }
  return rows;
}

namespace {

FeatureMatrix peerMatrix(const FeatureTable& peers, int col, const std::vector<int>& rows) {
  FeatureMatrix m(static_cast<Eigen::Index>(rows.size()),
                  peers.columns[static_cast<std::size_t>(col)].dim);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& g =
        peers.views[static_cast<std::size_t>(rows[i])].global[static_cast<std::size_t>(col)];
    for (int j = 0; j < m.cols(); ++j)
      m(static_cast<Eigen::Index>(i), j) = g[static_cast<std::size_t>(j)];
  }
  return m;
}

}  // namespace

SvmBank trainEsfSvm(const FeatureTable& peers, const std::vector<int>& rows,
                    const std::vector<int>& labels, const std::vector<int>& groups,
                    const std::vector<std::string>& class_names, const PeerOptions& options,
                    std::uint64_t seed) {
  options.validate();
  const int esf = peers.columnIndex(kPeerEsf);
  if (esf < 0) throw DataError(peers.source + ": no '" + kPeerEsf + "' column");
  TrainingSet ts;
  ts.class_names = class_names;
  ts.descriptor_names = {kPeerEsf};
  ts.features = {peerMatrix(peers, esf, rows)};
  ts.labels = labels;
  ts.groups = groups;
  SvmBankOptions bo = options.svm;
  bo.seed = deriveSeed(seed, 11);
  return SvmBank::train(ts, bo, nullptr);
}

int esfSvmPredict(const SvmBank& bank, const float* esf) {
  const std::vector<double> d = bank.decisions(0, esf);
  return static_cast<int>(std::max_element(d.begin(), d.end()) - d.begin());
}

PeerSplitResult runPeerSplit(const FeatureTable& table, const FeatureTable& peers,
                             const Split& split, const PeerOptions& options, std::uint64_t seed) {
  options.validate();
  const std::vector<int> train = peerRows(table, peers, split.train_views),
                         test = peerRows(table, peers, split.test_views);
  const auto matrix = [&](int col, const std::vector<int>& rows) {
    return peerMatrix(peers, col, rows);
  };
  std::vector<int> train_labels, train_groups, test_labels;
  for (int v : split.train_views) {
    train_labels.push_back(split.view_label[static_cast<std::size_t>(v)]);
    train_groups.push_back(split.view_object[static_cast<std::size_t>(v)]);
  }
  for (int v : split.test_views)
    test_labels.push_back(split.view_label[static_cast<std::size_t>(v)]);
  const int n = static_cast<int>(split.class_names.size());
  PeerSplitResult r;

  const int esf = peers.columnIndex(kPeerEsf);
  if (esf >= 0) {
    const SvmBank bank =
        trainEsfSvm(peers, train, train_labels, train_groups, split.class_names, options, seed);
    const Eigen::MatrixXd dec = bank.decisions(0, matrix(esf, test));
    learn::ConfusionMatrix cm(n);
    for (Eigen::Index i = 0; i < dec.rows(); ++i) {
      Eigen::Index best = 0;
      dec.row(i).maxCoeff(&best);
      cm.add(test_labels[static_cast<std::size_t>(i)], static_cast<int>(best));
    }
    r.peer.emplace("pcl_esf_svm", cm);
  }
  const int vfh = peers.columnIndex(kPeerVfh);
  if (vfh >= 0) {
    const learn::KnnClassifier knn =
        learn::KnnClassifier::train(matrix(vfh, train), train_labels, options.knn);
    const std::vector<int> pred = knn.predict(matrix(vfh, test));
    learn::ConfusionMatrix cm(n);
    for (std::size_t i = 0; i < pred.size(); ++i) cm.add(test_labels[i], pred[i]);
    r.peer.emplace("pcl_vfh_knn", cm);
  }
  return r;
}

}  // namespace mop::classify
