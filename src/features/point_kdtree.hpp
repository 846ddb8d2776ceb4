#pragma once
// Private: a nanoflann k-d tree over a vector of 3D points, with radius visits through a
// callback (no result vectors allocated per query).

#include <Eigen/Core>
#include <nanoflann.hpp>
#include <vector>

namespace mop::features::detail {

class PointKdTree {
 public:
  explicit PointKdTree(const std::vector<Eigen::Vector3f>& points)
      : adaptor_{points}, index_(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}

  //! Calls visit(index, squared_distance) for every point with squared distance < radius².
  template <typename Visit>
  void forEachInRadius(const Eigen::Vector3f& query, float radius, Visit&& visit) const {
    Callback<Visit> cb{radius * radius, visit};
    index_.findNeighbors(cb, query.data(), nanoflann::SearchParams(32, 0.0f, false));
  }

 private:
  struct Adaptor {
    const std::vector<Eigen::Vector3f>& pts;
    std::size_t kdtree_get_point_count() const { return pts.size(); }
    float kdtree_get_pt(std::size_t i, std::size_t d) const { return pts[i][static_cast<int>(d)]; }
    template <class BBox>
    bool kdtree_get_bbox(BBox&) const {
      return false;
    }
  };
  template <typename Visit>
  struct Callback {
    float radius_sq;
    Visit& visit;
    float worstDist() const { return radius_sq; }
    bool full() const { return true; }
    std::size_t size() const { return 0; }
    bool addPoint(float dist_sq, std::size_t index) {
      visit(index, dist_sq);
      return true;
    }
  };
  using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor>,
                                                    Adaptor, 3, std::size_t>;
  Adaptor adaptor_;
  Index index_;
};

}  // namespace mop::features::detail
