#include "mop/scene/mean_shift.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <opencv2/core/hal/intrin.hpp>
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

//! Weighted 3D points.
struct BinCloud {
  std::vector<Eigen::Vector3f> pts;
  std::vector<float> weight;
};

//! The bins sorted into a dense grid of cubic cells over their bounding box (coordinates and
//! weights contiguous per cell, cells in x, y, z order with z fastest), for the window sums of
//! mean shift: the cells around a ball are visited as one contiguous run of bins per x slab
//! (its (y, z) box of cells), and every bin of the run is tested with the float test of a k-d tree
//! radius search, d² = dx² + dy² + dz² < radius², so a window holds the same bins as before (when
//! it was a nanoflann k-d tree); only the order in which they are summed differs.
class BinGrid {
 public:
  BinGrid(const BinCloud& bins, double cell) {
    const std::size_t n = bins.pts.size();
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    for (const auto& p : bins.pts) {
      lo = lo.cwiseMin(p.cast<double>());
      hi = hi.cwiseMax(p.cast<double>());
    }
    // Cells of edge `cell`, coarser when the box would need far more cells than there are bins.
    cell_ = cell;
    const double budget = 64.0 * static_cast<double>(n) + 4096.0;
    for (;;) {
      const Eigen::Vector3d span = (hi - lo) / cell_;
      if ((span.x() + 1) * (span.y() + 1) * (span.z() + 1) <= budget) break;
      cell_ *= 2;
    }
    origin_ = lo;
    inv_cell_ = 1.0 / cell_;
    for (int d = 0; d < 3; ++d)
      dims_[d] = static_cast<int>(std::floor((hi[d] - lo[d]) / cell_)) + 1;
    const std::size_t cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
    std::vector<std::uint32_t> id(n);
    start_.assign(cells + 1, 0);
    for (std::size_t b = 0; b < n; ++b) {
      int c[3];
      for (int d = 0; d < 3; ++d) c[d] = clampCell(bins.pts[b][d], d);
      id[b] = static_cast<std::uint32_t>(index(c[0], c[1], c[2]));
      ++start_[id[b] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
    std::vector<std::uint32_t> at(start_.begin(), start_.end() - 1);
    x_.resize(n);
    y_.resize(n);
    z_.resize(n);
    w_.resize(n);
    for (std::size_t b = 0; b < n; ++b) {  // stable: bins of a cell in index order
      const std::uint32_t k = at[id[b]]++;
      x_[k] = bins.pts[b].x();
      y_[k] = bins.pts[b].y();
      z_[k] = bins.pts[b].z();
      w_[k] = bins.weight[b];
    }
    // The flat kernel's terms w p (exact in double: a float times a point count).
    wx_.resize(n);
    wy_.resize(n);
    wz_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      wx_[k] = w_[k] * static_cast<double>(x_[k]);
      wy_[k] = w_[k] * static_cast<double>(y_[k]);
      wz_[k] = w_[k] * static_cast<double>(z_[k]);
    }
  }

  //! Σ w K(q - p) p and Σ w K(q - p) over the bins with float d² < radius2, K = 1 (flat) or
  //! exp(-d² / (2 h²)) (Gaussian, inv_two_h2 = 1 / (2 h²)).
  void windowSum(const Eigen::Vector3d& x, double radius, float radius2, bool gaussian,
                 double inv_two_h2, Eigen::Vector3d& num, double& total) const {
    const float q[3] = {static_cast<float>(x.x()), static_cast<float>(x.y()),
                        static_cast<float>(x.z())};
    // Visit every cell that may hold a bin passing the float test: a margin above the radius
    // covers the rounding of d² and of the cell bounds.
    const double r = radius * (1 + 1e-5) + 1e-9;
    const double qx = q[0], qy = q[1], qz = q[2];
    const int x0 = clampCell(qx - r, 0), x1 = clampCell(qx + r, 0);
    const int y0 = clampCell(qy - r, 1), y1 = clampCell(qy + r, 1);
    // One run of bins per x slab of cells: from cell (cx, y0, z0) to cell (cx, y1, z1), i.e. the
    // ball's (y, z) box and the cells between its columns. Testing the extra bins (they fail the
    // distance test and add 0) costs less than cutting the run per column: the per-column
    // bookkeeping (and before that a square root per column) sat on the loop's critical path.
    const int z0 = clampCell(qz - r, 2), z1 = clampCell(qz + r, 2);
    const cv::v_float32x4 qx4 = cv::v_setall_f32(q[0]), qy4 = cv::v_setall_f32(q[1]),
                          qz4 = cv::v_setall_f32(q[2]), r2x4 = cv::v_setall_f32(radius2);
    double sx = 0, sy = 0, sz = 0, sw = 0;
    const cv::v_float32x4 one4 = cv::v_setall_f32(1.f), zero4 = cv::v_setzero_f32();
    cv::v_float64x2 ax = cv::v_setzero_f64(), ay = ax, az = ax, aw = ax;
    for (int cx = x0; cx <= x1; ++cx) {
      if (gap(qx, cx, 0) > r) continue;  // the slab misses the ball
      const std::uint32_t b = start_[index(cx, y0, z0)], e = start_[index(cx, y1, z1) + 1];
      if (gaussian) {
        for (std::uint32_t k = b; k < e; ++k) {
          const float d2 = squaredDistance(q, k);
          if (!(d2 < radius2)) continue;
          const double w = w_[k] * std::exp(-static_cast<double>(d2) * inv_two_h2);
          sx += w * static_cast<double>(x_[k]);
          sy += w * static_cast<double>(y_[k]);
          sz += w * static_cast<double>(z_[k]);
          sw += w;
        }
        continue;
      }
      // Four bins at a time (the same float operations as the scalar test, lane by lane),
      // summed branch-free: every bin's terms times its 0/1 test, in double lane pairs.
      std::uint32_t k = b;
      for (; k + 4 <= e; k += 4) {
        const cv::v_float32x4 ex = qx4 - cv::v_load(x_.data() + k);
        const cv::v_float32x4 ey = qy4 - cv::v_load(y_.data() + k);
        const cv::v_float32x4 ez = qz4 - cv::v_load(z_.data() + k);
        const cv::v_float32x4 d2 = ex * ex + ey * ey + ez * ez;
        const cv::v_float32x4 in = cv::v_select(d2 < r2x4, one4, zero4);
        const cv::v_float64x2 lo = cv::v_cvt_f64(in), hi = cv::v_cvt_f64_high(in);
        ax = ax + lo * cv::v_load(wx_.data() + k) + hi * cv::v_load(wx_.data() + k + 2);
        ay = ay + lo * cv::v_load(wy_.data() + k) + hi * cv::v_load(wy_.data() + k + 2);
        az = az + lo * cv::v_load(wz_.data() + k) + hi * cv::v_load(wz_.data() + k + 2);
        aw = aw + lo * cv::v_load(w_.data() + k) + hi * cv::v_load(w_.data() + k + 2);
      }
      for (; k < e; ++k) {  // the last 0-3 bins, also without a branch (+0 is exact)
        const double in = squaredDistance(q, k) < radius2 ? 1.0 : 0.0;
        sx += in * wx_[k];
        sy += in * wy_[k];
        sz += in * wz_[k];
        sw += in * w_[k];
      }
    }
    const auto total2 = [](const cv::v_float64x2& v) {
      double t[2];
      cv::v_store(t, v);
      return t[0] + t[1];
    };
    sx += total2(ax);
    sy += total2(ay);
    sz += total2(az);
    sw += total2(aw);
    num = Eigen::Vector3d(sx, sy, sz);
    total = sw;
  }

 private:
  //! d² = dx² + dy² + dz², summed as nanoflann's L2_Simple_Adaptor sums it.
  float squaredDistance(const float* q, std::uint32_t k) const {
    const float ex = q[0] - x_[k], ey = q[1] - y_[k], ez = q[2] - z_[k];
    float d = 0;
    d += ex * ex;
    d += ey * ey;
    d += ez * ez;
    return d;
  }
  //! floor((v - origin) / cell) clamped to the grid (truncation is floor for t > 0).
  int clampCell(double v, int d) const {
    const double t = (v - origin_[d]) * inv_cell_;
    if (!(t > 0)) return 0;
    if (t >= dims_[d] - 1) return dims_[d] - 1;
    return static_cast<int>(t);
  }
  std::size_t index(int cx, int cy, int cz) const {
    return (static_cast<std::size_t>(cx) * static_cast<std::size_t>(dims_[1]) +
            static_cast<std::size_t>(cy)) *
               static_cast<std::size_t>(dims_[2]) +
           static_cast<std::size_t>(cz);
  }
  //! Distance from v to the slab of cell c along axis d (0 inside).
  double gap(double v, int c, int d) const {
    const double a = origin_[d] + c * cell_, b = a + cell_;
    return v < a ? a - v : (v > b ? v - b : 0.0);
  }
  double cell_ = 0, inv_cell_ = 0;
  Eigen::Vector3d origin_;
  int dims_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_;
  std::vector<float> x_, y_, z_;
  std::vector<double> w_, wx_, wy_, wz_;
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
  std::vector<Eigen::Vector3d> sum;
  std::vector<double> wsum;
  const auto add = [&](std::size_t i, int& slot) {  // point i into the group in `slot`
    if (slot < 0) {
      slot = static_cast<int>(sum.size());
      sum.emplace_back(Eigen::Vector3d::Zero());
      wsum.push_back(0.0);
    }
    const int g = slot;
    sum[g] += static_cast<double>(w[i]) * pts[i].cast<double>();
    wsum[g] += w[i];
    group[i] = g;
  };
  // The integer cells of the points (as cellKey computes them); a dense table of the cells'
  // groups over their bounding box when it is not much larger than the input, else a hash map.
  const std::size_t n = pts.size();
  std::vector<std::int64_t> cell(3 * n);
  std::int64_t lo[3], hi[3];
  for (int d = 0; d < 3; ++d) {
    lo[d] = std::numeric_limits<std::int64_t>::max();
    hi[d] = std::numeric_limits<std::int64_t>::min();
  }
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) {
      const auto c = static_cast<std::int64_t>(std::floor(static_cast<double>(pts[i][d]) / size));
      cell[3 * i + static_cast<std::size_t>(d)] = c;
      lo[d] = std::min(lo[d], c);
      hi[d] = std::max(hi[d], c);
    }
  double cells = 1;
  for (int d = 0; d < 3; ++d) cells *= static_cast<double>(hi[d] - lo[d] + 1);
  if (cells <= 16.0 * static_cast<double>(n) + 65536.0 && hi[0] - lo[0] < (1 << 20) &&
      hi[1] - lo[1] < (1 << 20) && hi[2] - lo[2] < (1 << 20)) {
    const std::int64_t ny = hi[1] - lo[1] + 1, nz = hi[2] - lo[2] + 1;
    std::vector<int> slot(static_cast<std::size_t>(cells), -1);
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t* c = &cell[3 * i];
      add(i, slot[static_cast<std::size_t>(((c[0] - lo[0]) * ny + (c[1] - lo[1])) * nz +
                                           (c[2] - lo[2]))]);
    }
  } else {
    std::unordered_map<std::uint64_t, int> index;
    index.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
      add(i, index.emplace(cellKey(pts[i], size), -1).first->second);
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
  const bool gaussian = o.kernel == MeanShiftKernel::kGaussian;
  const double radius = gaussian ? o.gaussian_support * o.bandwidth : o.bandwidth;
  const float radius2 = static_cast<float>(radius * radius);
  const double inv_two_h2 = 1.0 / (2.0 * o.bandwidth * o.bandwidth);
  const BinGrid grid(bins, std::max(o.bin_size, radius / 2));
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
      Eigen::Vector3d num;
      grid.windowSum(x, radius, radius2, gaussian, inv_two_h2, num, total);
      if (total <= 0) break;  // empty window: the seed stays where it is
      const Eigen::Vector3d m = num / total;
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
