#pragma once
//! \file cloud_index.hpp
//! Private helpers of the scene module's cluster refinements (convex_merge.cpp, refine.cpp): a
//! nanoflann k-d tree over a vector of points, fixed-radius neighbour lists of every point (a
//! hash grid) and a union-find over cluster/point indices.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nanoflann.hpp>
#include <numeric>
#include <unordered_map>
#include <utility>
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

//! The neighbours of every point closer than a radius, in one flat array (CSR): `(*this)[i]`
//! iterates the indices j of the points with squared distance < radius² (float, summed x, y, z:
//! the test of nanoflann's radius search, so the same sets) in increasing order of j; i itself
//! is in its list when `include_self`. With `only`, the lists of the points i with only[i] == 0
//! are left empty (their neighbours are not searched; they still appear in the other lists).
class Neighbours {
 public:
  struct Range {
    const std::uint32_t* b;
    const std::uint32_t* e;
    const std::uint32_t* begin() const { return b; }
    const std::uint32_t* end() const { return e; }
    std::size_t size() const { return static_cast<std::size_t>(e - b); }
  };
  Neighbours() = default;
  Neighbours(const std::vector<Eigen::Vector3f>& p, double radius, bool include_self,
             const std::vector<char>* only = nullptr) {
    const std::size_t n = p.size();
    offset_.assign(n + 1, 0);
    if (n == 0) return;
    const float r2 = static_cast<float>(radius * radius);
    // Cells of edge `radius`: a neighbour is in one of the 27 cells around a point's cell.
    const auto coord = [&](float v) {
      return static_cast<std::int64_t>(std::floor(static_cast<double>(v) / radius));
    };
    const auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
      const auto c = [](std::int64_t i) {
        return static_cast<std::uint64_t>((i + (1 << 20)) & 0x1FFFFF);
      };
      return (c(x) << 42) | (c(y) << 21) | c(z);
    };
    std::vector<std::pair<std::uint64_t, std::uint32_t>> by_cell(n);
    std::vector<std::int64_t> cx(n), cy(n), cz(n);
    for (std::size_t i = 0; i < n; ++i) {
      cx[i] = coord(p[i].x());
      cy[i] = coord(p[i].y());
      cz[i] = coord(p[i].z());
      by_cell[i] = {key(cx[i], cy[i], cz[i]), static_cast<std::uint32_t>(i)};
    }
    std::sort(by_cell.begin(), by_cell.end());  // by cell, then by index
    // Each occupied cell's run [b, e) of by_cell: in a dense table over the cells' bounding box
    // when it is not much larger than the input (a lookup is an index), else in a hash map.
    using Run = std::pair<std::uint32_t, std::uint32_t>;
    std::int64_t lo[3], hi[3];
    lo[0] = *std::min_element(cx.begin(), cx.end());
    hi[0] = *std::max_element(cx.begin(), cx.end());
    lo[1] = *std::min_element(cy.begin(), cy.end());
    hi[1] = *std::max_element(cy.begin(), cy.end());
    lo[2] = *std::min_element(cz.begin(), cz.end());
    hi[2] = *std::max_element(cz.begin(), cz.end());
    const std::int64_t ny = hi[1] - lo[1] + 1, nz = hi[2] - lo[2] + 1;
    const double box =
        static_cast<double>(hi[0] - lo[0] + 1) * static_cast<double>(ny) * static_cast<double>(nz);
    const bool dense = box <= 4.0 * static_cast<double>(n) + 65536.0;  // ≤ 32 bytes per point
    std::vector<Run> table(dense ? static_cast<std::size_t>(box) : 0, Run{0, 0});
    std::unordered_map<std::uint64_t, Run> cell;  // when not dense
    const auto slot = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      return static_cast<std::size_t>(((x - lo[0]) * ny + (y - lo[1])) * nz + (z - lo[2]));
    };
    if (!dense) cell.reserve(n);
    for (std::size_t k = 0; k < n;) {
      std::size_t e = k + 1;
      while (e < n && by_cell[e].first == by_cell[k].first) ++e;
      const Run run{static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(e)};
      const std::uint32_t i = by_cell[k].second;
      if (dense)
        table[slot(cx[i], cy[i], cz[i])] = run;
      else
        cell.emplace(by_cell[k].first, run);
      k = e;
    }
    const auto find = [&](std::int64_t x, std::int64_t y, std::int64_t z) -> const Run* {
      if (!dense) {
        const auto f = cell.find(key(x, y, z));
        return f == cell.end() ? nullptr : &f->second;
      }
      if (x < lo[0] || x > hi[0] || y < lo[1] || y > hi[1] || z < lo[2] || z > hi[2])
        return nullptr;
      const Run& r = table[slot(x, y, z)];
      return r.second > r.first ? &r : nullptr;
    };
    // Per cell: the candidates of its 27 cells once, then every point of the cell against them.
    std::vector<std::uint32_t> flat;  // the lists in cell order
    std::vector<std::size_t> at(n), count(n);
    std::vector<std::uint32_t> cand;
    std::vector<float> qx, qy, qz, dist;  // the candidates' coordinates, contiguous
    for (std::size_t k = 0; k < n;) {
      const std::uint32_t first = by_cell[k].second;
      const auto [b, e] = *find(cx[first], cy[first], cz[first]);
      if (only) {  // a cell without a selected point: nothing to search
        bool any = false;
        for (std::uint32_t m = b; m < e && !any; ++m) any = (*only)[by_cell[m].second] != 0;
        if (!any) {
          for (std::uint32_t m = b; m < e; ++m)
            at[by_cell[m].second] = count[by_cell[m].second] = 0;
          k = e;
          continue;
        }
      }
      cand.clear();
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const Run* f = find(cx[first] + dx, cy[first] + dy, cz[first] + dz);
            if (!f) continue;
            for (std::uint32_t m = f->first; m < f->second; ++m) cand.push_back(by_cell[m].second);
          }
      std::sort(cand.begin(), cand.end());
      const std::size_t nc = cand.size();
      qx.resize(nc);
      qy.resize(nc);
      qz.resize(nc);
      dist.resize(nc);
      for (std::size_t t = 0; t < nc; ++t) {
        qx[t] = p[cand[t]].x();
        qy[t] = p[cand[t]].y();
        qz[t] = p[cand[t]].z();
      }
      for (std::uint32_t m = b; m < e; ++m) {
        const std::uint32_t i = by_cell[m].second;
        if (only && !(*only)[i]) {
          at[i] = count[i] = 0;
          continue;
        }
        const float px = p[i].x(), py = p[i].y(), pz = p[i].z();
        for (std::size_t t = 0; t < nc; ++t) {  // vectorises; the same float operations
          const float d0 = px - qx[t], d1 = py - qy[t], d2 = pz - qz[t];
          float d = 0;
          d += d0 * d0;
          d += d1 * d1;
          d += d2 * d2;
          dist[t] = d;
        }
        at[i] = flat.size();
        flat.resize(at[i] + nc);  // every candidate written, the kept ones advance the end
        std::uint32_t* out = flat.data() + at[i];
        std::size_t kept = 0;
        for (std::size_t t = 0; t < nc; ++t) {
          out[kept] = cand[t];
          kept += static_cast<std::size_t>(dist[t] < r2) &
                  static_cast<std::size_t>(include_self || cand[t] != i);
        }
        flat.resize(at[i] + kept);
        count[i] = kept;
      }
      k = e;
    }
    for (std::size_t i = 0; i < n; ++i) offset_[i + 1] = offset_[i] + count[i];
    index_.resize(offset_[n]);
    for (std::size_t i = 0; i < n; ++i)
      std::copy(flat.begin() + static_cast<std::ptrdiff_t>(at[i]),
                flat.begin() + static_cast<std::ptrdiff_t>(at[i] + count[i]),
                index_.begin() + static_cast<std::ptrdiff_t>(offset_[i]));
  }
  //! The lists of a smaller radius from those of a larger one over the same points (`wider`:
  //! Neighbours(p, R, any) with R >= radius): each pair's d² recomputed as the search computes
  //! it and kept when < radius², so the same lists as Neighbours(p, radius, include_self).
  Neighbours(const Neighbours& wider, const std::vector<Eigen::Vector3f>& p, double radius,
             bool include_self) {
    const std::size_t n = p.size();
    offset_.assign(n + 1, 0);
    const float r2 = static_cast<float>(radius * radius);
    index_.reserve(wider.index_.size());
    for (std::size_t i = 0; i < n; ++i) {
      const float px = p[i].x(), py = p[i].y(), pz = p[i].z();
      for (std::uint32_t j : wider[i]) {
        const float d0 = px - p[j].x(), d1 = py - p[j].y(), d2 = pz - p[j].z();
        float d = 0;
        d += d0 * d0;
        d += d1 * d1;
        d += d2 * d2;
        if (d < r2 && (include_self || j != i)) index_.push_back(j);
      }
      offset_[i + 1] = index_.size();
    }
  }
  Range operator[](std::size_t i) const {
    return {index_.data() + offset_[i], index_.data() + offset_[i + 1]};
  }
  std::size_t size() const { return offset_.empty() ? 0 : offset_.size() - 1; }

 private:
  std::vector<std::size_t> offset_;
  std::vector<std::uint32_t> index_;
};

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
