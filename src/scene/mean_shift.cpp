#include "mop/scene/mean_shift.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nanoflann.hpp>
#include <numeric>
#include <unordered_map>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"

namespace mop::scene {

const char* toString(MeanShiftKernel k) {
  return k == MeanShiftKernel::kFlat ? "flat" : "gaussian";
}

MeanShiftKernel meanShiftKernelFromString(const std::string& s) {
  if (s == "flat") return MeanShiftKernel::kFlat;
  if (s == "gaussian") return MeanShiftKernel::kGaussian;
  throw InvalidArgument("MeanShiftOptions.kernel = " + s + ": must be 'flat' or 'gaussian'");
}

void MeanShiftOptions::validate() const {
  requireField(std::isfinite(bandwidth) && bandwidth > 0, "MeanShiftOptions.bandwidth", bandwidth,
               "must be > 0 [m]");
  requireField(std::isfinite(gaussian_support) && gaussian_support >= 1.0,
               "MeanShiftOptions.gaussian_support", gaussian_support, "must be >= 1 [bandwidths]");
  requireField(std::isfinite(bin_size) && bin_size >= 0 && bin_size <= bandwidth,
               "MeanShiftOptions.bin_size", bin_size, "must be in [0, bandwidth] [m]");
  requireField(std::isfinite(seed_spacing) && seed_spacing >= 0 && seed_spacing <= bandwidth,
               "MeanShiftOptions.seed_spacing", seed_spacing, "must be in [0, bandwidth] [m]");
  requireField(std::isfinite(path_cell) && path_cell >= 0 && path_cell <= bandwidth / 4,
               "MeanShiftOptions.path_cell", path_cell, "must be in [0, bandwidth / 4] [m]");
  requireField(max_iterations >= 1, "MeanShiftOptions.max_iterations", max_iterations,
               "must be >= 1");
  requireField(std::isfinite(convergence) && convergence > 0, "MeanShiftOptions.convergence",
               convergence, "must be > 0 [m]");
  requireField(std::isfinite(merge_distance), "MeanShiftOptions.merge_distance", merge_distance,
               "must be finite (< 0 = bandwidth / 2)");
}

namespace {

//! Weighted 3D points in the layout nanoflann's adaptor interface expects.
struct BinCloud {
  std::vector<Eigen::Vector3f> pts;
  std::vector<float> weight;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return pts[i][static_cast<int>(dim)];
  }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, BinCloud>,
                                                   BinCloud, 3, std::uint32_t>;

//! A nanoflann result set that sums the kernel-weighted bins inside the window while the tree
//! is searched (same bins and order as a radius search, without the list of hits).
struct WindowSum {
  const BinCloud& bins;
  float radius2;
  bool gaussian;
  double inv_two_h2;
  Eigen::Vector3d num = Eigen::Vector3d::Zero();
  double total = 0.0;
  float worstDist() const { return radius2; }
  bool full() const { return true; }
  bool addPoint(float d2, std::uint32_t idx) {
    if (d2 < radius2) {
      const double w =
          bins.weight[idx] * (gaussian ? std::exp(-static_cast<double>(d2) * inv_two_h2) : 1.0);
      num += w * bins.pts[idx].cast<double>();
      total += w;
    }
    return true;
  }
};

//! Integer cell of p for a grid of edge `size`, packed into 64 bits (21 bits per axis).
std::uint64_t cellKey(const Eigen::Vector3f& p, double size) {
  auto c = [&](float v) {
    const auto i = static_cast<std::int64_t>(std::floor(static_cast<double>(v) / size));
    return static_cast<std::uint64_t>((i + (1 << 20)) & 0x1FFFFF);
  };
  return (c(p.x()) << 42) | (c(p.y()) << 21) | c(p.z());
}

//! Groups points into cells of edge `size` (0: one group per point). Returns per-point group
//! index and fills weighted centroids in first-appearance order (deterministic).
std::vector<int> groupIntoCells(const std::vector<Eigen::Vector3f>& pts,
                                const std::vector<float>& w, double size, BinCloud& out) {
  std::vector<int> group(pts.size());
  out.pts.clear();
  out.weight.clear();
  if (size <= 0) {
    out.pts = pts;
    out.weight = w;
    std::iota(group.begin(), group.end(), 0);
    return group;
  }
  std::unordered_map<std::uint64_t, int> index;
  index.reserve(pts.size());
  std::vector<Eigen::Vector3d> sum;
  std::vector<double> wsum;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto [it, inserted] = index.emplace(cellKey(pts[i], size), static_cast<int>(sum.size()));
    if (inserted) {
      sum.emplace_back(Eigen::Vector3d::Zero());
      wsum.push_back(0.0);
    }
    const int g = it->second;
    sum[g] += static_cast<double>(w[i]) * pts[i].cast<double>();
    wsum[g] += w[i];
    group[i] = g;
  }
  out.pts.resize(sum.size());
  out.weight.resize(sum.size());
  for (std::size_t g = 0; g < sum.size(); ++g) {
    out.pts[g] = (sum[g] / wsum[g]).cast<float>();
    out.weight[g] = static_cast<float>(wsum[g]);
  }
  return group;
}

}  // namespace

namespace {

// Where mean shift from every seed converges, and the kernel mass there (step 3).
struct ClimbedSeeds {
  std::vector<Eigen::Vector3d> converged;
  std::vector<double> support;
};

// Mean-shift iterations from every seed over the weighted bins:
// x <- sum_i w_i K(x - x_i) x_i / sum_i w_i K(..). With path_cell, a trajectory that enters a
// cell an earlier one passed through ends there with the earlier one's mode. Counts the
// iterations in `r`.
ClimbedSeeds climbFromSeeds(const BinCloud& bins, const BinCloud& seeds, const MeanShiftOptions& o,
                            MeanShiftResult& r) {
  KdTree tree(3, bins, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  const bool gaussian = o.kernel == MeanShiftKernel::kGaussian;
  const double radius = gaussian ? o.gaussian_support * o.bandwidth : o.bandwidth;
  const float radius2 = static_cast<float>(radius * radius);
  const double inv_two_h2 = 1.0 / (2.0 * o.bandwidth * o.bandwidth);
  nanoflann::SearchParams params;
  params.sorted = false;
  ClimbedSeeds c;
  std::vector<Eigen::Vector3d>& converged = c.converged;
  std::vector<double>& support = c.support;
  converged.resize(seeds.pts.size());
  support.assign(seeds.pts.size(), 0.0);
  // Cells of the trajectories run so far -> the seed whose trajectory passed there.
  const bool share = o.path_cell > 0;
  std::unordered_map<std::uint64_t, std::uint32_t> visited;
  std::vector<std::uint64_t> path;
  const auto cellOf = [&](const Eigen::Vector3d& x) {
    return cellKey(x.cast<float>(), o.path_cell);
  };
  for (std::size_t s = 0; s < seeds.pts.size(); ++s) {
    Eigen::Vector3d x = seeds.pts[s].cast<double>();
    double total = 0.0;
    int it = 0;
    int joined = -1;  // the earlier trajectory this one ran into
    path.clear();
    if (share) {
      const std::uint64_t key = cellOf(x);
      const auto f = visited.find(key);
      if (f != visited.end())
        joined = static_cast<int>(f->second);
      else
        path.push_back(key);
    }
    for (; joined < 0 && it < o.max_iterations; ++it) {
      const float q[3] = {static_cast<float>(x.x()), static_cast<float>(x.y()),
                          static_cast<float>(x.z())};
      WindowSum window{bins, radius2, gaussian, inv_two_h2};
      tree.findNeighbors(window, q, params);
      total = window.total;
      if (total <= 0) break;  // empty window: the seed stays where it is
      const Eigen::Vector3d m = window.num / total;
      const double shift = (m - x).norm();
      x = m;
      if (shift < o.convergence) {
        ++it;
        break;
      }
      if (share) {
        const std::uint64_t key = cellOf(x);
        const auto f = visited.find(key);
        if (f != visited.end()) {
          joined = static_cast<int>(f->second);
          ++it;
          break;
        }
        if (path.empty() || path.back() != key) path.push_back(key);
      }
    }
    r.max_iterations_used = std::max(r.max_iterations_used, it);
    r.iterations += static_cast<std::size_t>(it);
    if (joined >= 0) {
      ++r.shared;
      converged[s] = converged[static_cast<std::size_t>(joined)];
      support[s] = support[static_cast<std::size_t>(joined)];
    } else {
      converged[s] = x;
      support[s] = total;
    }
    const auto owner = static_cast<std::uint32_t>(joined >= 0 ? joined : static_cast<int>(s));
    for (std::uint64_t key : path) visited.emplace(key, owner);
  }

  return c;
}

// Merges the converged seeds into modes closer than merge_distance, the seed with more support
// first (step 4); returns the mode of every seed.
std::vector<int> mergeModes(const ClimbedSeeds& c, const MeanShiftOptions& o,
                            std::vector<Eigen::Vector3d>& modes) {
  const std::vector<Eigen::Vector3d>& converged = c.converged;
  const std::vector<double>& support = c.support;
  std::vector<std::size_t> order(converged.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return support[a] > support[b]; });
  const double merge2 = o.effectiveMergeDistance() * o.effectiveMergeDistance();
  std::vector<int> mode_of_seed(converged.size(), -1);
  for (std::size_t s : order) {
    int found = -1;
    for (std::size_t m = 0; m < modes.size(); ++m)
      if ((modes[m] - converged[s]).squaredNorm() <= merge2) {
        found = static_cast<int>(m);
        break;
      }
    if (found < 0) {
      found = static_cast<int>(modes.size());
      modes.push_back(converged[s]);
    }
    mode_of_seed[s] = found;
  }
  return mode_of_seed;
}

}  // namespace

MeanShiftResult meanShift(const std::vector<Eigen::Vector3f>& points, const MeanShiftOptions& o) {
  o.validate();
  MeanShiftResult r;
  if (points.empty()) return r;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw DataError("meanShift: point " + std::to_string(i) + " is not finite");

  // 1. Bin the points; mean shift runs on weighted bin centroids.
  BinCloud bins;
  const std::vector<float> unit(points.size(), 1.0f);
  const std::vector<int> bin_of_point = groupIntoCells(points, unit, o.bin_size, bins);
  r.bins = bins.pts.size();

  // 2. Seeds: the bins themselves or centroids of a coarser grid over the bins.
  BinCloud seeds;
  std::vector<int> seed_of_bin;
  if (o.seed_spacing > o.bin_size) {
    seed_of_bin = groupIntoCells(bins.pts, bins.weight, o.seed_spacing, seeds);
  } else {
    seeds = bins;
    seed_of_bin.resize(bins.pts.size());
    std::iota(seed_of_bin.begin(), seed_of_bin.end(), 0);
  }
  r.seeds = seeds.pts.size();

  // 3. Mean-shift iterations from every seed; 4. modes closer than merge_distance merged.
  const ClimbedSeeds climbed = climbFromSeeds(bins, seeds, o, r);
  const std::vector<int> mode_of_seed = mergeModes(climbed, o, r.modes);

  // 5. Bins and points inherit the mode of their seed.
  r.bin_labels.resize(bins.pts.size());
  for (std::size_t b = 0; b < bins.pts.size(); ++b) r.bin_labels[b] = mode_of_seed[seed_of_bin[b]];
  r.labels.resize(points.size());
  r.sizes.assign(r.modes.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int m = mode_of_seed[seed_of_bin[bin_of_point[i]]];
    r.labels[i] = m;
    ++r.sizes[m];
  }
  r.bin_centres = std::move(bins.pts);
  r.bin_weights = std::move(bins.weight);
  r.bin_of_point = bin_of_point;
  return r;
}

}  // namespace mop::scene
