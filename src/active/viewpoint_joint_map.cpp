#include "mop/active/viewpoint_joint_map.hpp"

#include <nanoflann.hpp>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"

namespace mop::active {

void ViewpointJointMapOptions::validate() const {
  requireField(neighbours >= 1, "ViewpointJointMapOptions.neighbours", neighbours, "must be >= 1");
  requireField(w_view > 0, "ViewpointJointMapOptions.w_view", w_view, "must be > 0");
  requireField(w_joint >= 0, "ViewpointJointMapOptions.w_joint", w_joint, "must be >= 0");
}

// k-d tree over the unit viewing directions (chordal distance is monotonic in the angle).
struct ViewpointJointMap::Index {
  struct Adaptor {
    const std::vector<Eigen::Vector3d>* pts;
    size_t kdtree_get_point_count() const { return pts->size(); }
    double kdtree_get_pt(size_t i, size_t d) const { return (*pts)[i][static_cast<int>(d)]; }
    template <class B>
    bool kdtree_get_bbox(B&) const {
      return false;
    }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>,
                                                   Adaptor, 3, std::size_t>;
  std::vector<Eigen::Vector3d> dirs;
  Adaptor adaptor{&dirs};
  std::unique_ptr<Tree> tree;
};

ViewpointJointMap::ViewpointJointMap(const ViewpointJointMapOptions& options) : options_(options) {
  options_.validate();
}
ViewpointJointMap::~ViewpointJointMap() = default;
ViewpointJointMap::ViewpointJointMap(ViewpointJointMap&&) noexcept = default;
ViewpointJointMap& ViewpointJointMap::operator=(ViewpointJointMap&&) noexcept = default;

void ViewpointJointMap::addSample(const Viewpoint& v, const Eigen::VectorXd& q) {
  if (!joints_.empty() && q.size() != joints_.front().size())
    throw InvalidArgument("ViewpointJointMap: sample has " + std::to_string(q.size()) +
                          " joints, earlier samples " + std::to_string(joints_.front().size()));
  views_.push_back(v);
  joints_.push_back(q);
  index_.reset();
}

void ViewpointJointMap::rebuild() const {
  index_ = std::make_unique<Index>();
  index_->dirs.reserve(views_.size());
  for (const auto& v : views_) index_->dirs.push_back(v.direction());
  index_->adaptor.pts = &index_->dirs;
  index_->tree = std::make_unique<Index::Tree>(3, index_->adaptor,
                                               nanoflann::KDTreeSingleIndexAdaptorParams(10));
  index_->tree->buildIndex();
}

Eigen::VectorXd ViewpointJointMap::joints(const Viewpoint& target,
                                          const Eigen::VectorXd& current) const {
  if (views_.empty()) throw DataError("ViewpointJointMap: no samples");
  if (!index_) rebuild();
  const std::size_t k = std::min<std::size_t>(options_.neighbours, views_.size());
  std::vector<std::size_t> idx(k);
  std::vector<double> d2(k);
  const Eigen::Vector3d q = target.direction();
  const std::size_t found = index_->tree->knnSearch(q.data(), k, idx.data(), d2.data());
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(joints_.front().size());
  double wsum = 0;
  for (std::size_t i = 0; i < found; ++i) {
    double cost = options_.w_view * angleBetween(views_[idx[i]], target);
    if (options_.w_joint > 0 && current.size() == sum.size())
      cost += options_.w_joint * (joints_[idx[i]] - current).norm();
    const double w = 1.0 / (cost + 1e-6);
    sum += w * joints_[idx[i]];
    wsum += w;
  }
  return sum / wsum;
}

}  // namespace mop::active
