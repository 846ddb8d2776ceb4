#pragma once
//! \file cloud_index.hpp
//! Private helpers of the scene module's cluster refinements (convex_merge.cpp, refine.cpp): a
//! nanoflann k-d tree over a vector of points and a union-find over cluster/point indices.

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <nanoflann.hpp>
#include <numeric>
#include <vector>

namespace mop::scene::detail {

//! nanoflann dataset adaptor over points the caller keeps alive.
struct Points {
  const std::vector<Eigen::Vector3f>* pts;
  std::size_t kdtree_get_point_count() const { return pts->size(); }
  float kdtree_get_pt(std::size_t i, std::size_t d) const { return (*pts)[i][static_cast<int>(d)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Points>,
                                                 Points, 3, std::uint32_t>;

//! Disjoint sets with path halving; a set's root is its smallest member.
struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace mop::scene::detail
