#include "mop/scene/mean_shift.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <tuple>

#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"

using namespace mop;
using namespace mop::scene;

namespace {
struct Blobs {
  std::vector<Eigen::Vector3f> points;
  std::vector<int> truth;
  std::vector<Eigen::Vector3d> centres;
};

// Isotropic Gaussian blobs (sigma [m]) around the given centres, seeded.
Blobs makeBlobs(const std::vector<Eigen::Vector3d>& centres, int per_blob, double sigma,
                std::uint64_t seed) {
  Blobs b;
  b.centres = centres;
  Rng rng(seed);
  for (std::size_t k = 0; k < centres.size(); ++k)
    for (int i = 0; i < per_blob; ++i) {
      const Eigen::Vector3d p =
          centres[k] + sigma * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
      b.points.push_back(p.cast<float>());
      b.truth.push_back(static_cast<int>(k));
    }
  return b;
}

// Each true blob maps to exactly one mode, and every point got its blob's mode.
void expectRecovered(const Blobs& b, const MeanShiftResult& r, double centre_tol) {
  ASSERT_EQ(r.modes.size(), b.centres.size());
  ASSERT_EQ(r.labels.size(), b.points.size());
  std::vector<int> mode_of_blob(b.centres.size(), -1);
  for (std::size_t i = 0; i < b.points.size(); ++i) {
    int& m = mode_of_blob[b.truth[i]];
    if (m < 0) m = r.labels[i];
    ASSERT_EQ(r.labels[i], m) << "point " << i << " of blob " << b.truth[i];
  }
  std::set<int> distinct(mode_of_blob.begin(), mode_of_blob.end());
  EXPECT_EQ(distinct.size(), b.centres.size());
  for (std::size_t k = 0; k < b.centres.size(); ++k)
    EXPECT_LT((r.modes[mode_of_blob[k]] - b.centres[k]).norm(), centre_tol) << "blob " << k;
}

const std::vector<Eigen::Vector3d> kCentres = {{0.0, 0.0, 1.0}, {0.25, 0.0, 1.1}, {0.1, -0.2, 0.9}};
}  // namespace

TEST(MeanShift, FlatKernelFindsSeededBlobCentres) {
  const Blobs b = makeBlobs(kCentres, 1500, 0.01, 7);
  MeanShiftOptions o;
  o.bandwidth = 0.05;
  o.bin_size = 0.0;  // exact: every point its own bin and seed
  const MeanShiftResult r = meanShift(b.points, o);
  // The sample mean of 1500 points with sigma 1 cm is within ~1 mm of the centre; the flat
  // kernel's mode is the mean of the truncated window, within a few mm.
  expectRecovered(b, r, 0.003);
  for (std::size_t s : r.sizes) EXPECT_EQ(s, 1500u);
}

TEST(MeanShift, GaussianKernelBinnedAndCoarseSeeds) {
  const Blobs b = makeBlobs(kCentres, 2000, 0.012, 11);
  MeanShiftOptions o;
  o.kernel = MeanShiftKernel::kGaussian;
  o.bandwidth = 0.03;
  o.bin_size = 0.005;
  o.seed_spacing = 0.02;
  const MeanShiftResult r = meanShift(b.points, o);
  EXPECT_LT(r.seeds, r.bins);
  EXPECT_LT(r.bins, b.points.size());
  expectRecovered(b, r, 0.004);
}

TEST(MeanShift, TranslationInvariant) {
  const Blobs b = makeBlobs(kCentres, 300, 0.015, 3);
  MeanShiftOptions o;
  o.bin_size = 0.0;
  o.bandwidth = 0.04;
  o.path_cell = 0;  // exact trajectories (shared ones stop on a grid that does not move along)
  const MeanShiftResult r0 = meanShift(b.points, o);
  std::vector<Eigen::Vector3f> moved = b.points;
  const Eigen::Vector3f t(0.5f, -0.25f, 0.125f);  // exactly representable: no rounding change
  for (auto& p : moved) p += t;
  const MeanShiftResult r1 = meanShift(moved, o);
  ASSERT_EQ(r0.modes.size(), r1.modes.size());
  EXPECT_EQ(r0.labels, r1.labels);
  for (std::size_t m = 0; m < r0.modes.size(); ++m)
    EXPECT_LT((r1.modes[m] - r0.modes[m] - t.cast<double>()).norm(), 1e-4);
}

TEST(MeanShift, MergesModesCloserThanHalfBandwidth) {
  // Two blobs 3 cm apart, bandwidth 10 cm: their trajectories end within bandwidth/2 → one mode.
  const Blobs b = makeBlobs({{0, 0, 1}, {0.03, 0, 1}}, 500, 0.005, 5);
  MeanShiftOptions o;
  o.bandwidth = 0.1;
  const MeanShiftResult r = meanShift(b.points, o);
  ASSERT_EQ(r.modes.size(), 1u);
  EXPECT_EQ(r.sizes[0], 1000u);
  EXPECT_LT((r.modes[0] - Eigen::Vector3d(0.015, 0, 1)).norm(), 0.003);
}

TEST(MeanShift, DegenerateInputs) {
  EXPECT_TRUE(meanShift({}).modes.empty());
  const MeanShiftResult one = meanShift({Eigen::Vector3f(1, 2, 3)});
  ASSERT_EQ(one.modes.size(), 1u);
  EXPECT_LT((one.modes[0] - Eigen::Vector3d(1, 2, 3)).norm(), 1e-6);
  EXPECT_EQ(one.labels, std::vector<int>{0});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(meanShift({Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(nan, 0, 0)}), DataError);
}

TEST(MeanShift, OptionsValidateNamesTheField) {
  MeanShiftOptions o;
  o.bandwidth = -1;
  try {
    o.validate();
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("MeanShiftOptions.bandwidth = -1"), std::string::npos);
  }
  o = {};
  o.seed_spacing = 1.0;  // > bandwidth
  EXPECT_THROW(o.validate(), InvalidArgument);
  EXPECT_EQ(meanShiftKernelFromString("gaussian"), MeanShiftKernel::kGaussian);
  EXPECT_THROW(meanShiftKernelFromString("box"), InvalidArgument);
}

// Shared trajectories (path_cell > 0) give the partition of the exact algorithm (path_cell = 0)
// on well-separated blobs with far fewer mean-shift steps, and modes within a few convergence
// tolerances of the exact ones.
TEST(MeanShift, SharedTrajectoriesGiveTheExactPartition) {
  const Blobs b = makeBlobs(kCentres, 2000, 0.012, 11);
  MeanShiftOptions exact;
  exact.bandwidth = 0.05;
  exact.bin_size = 0.0;
  exact.seed_spacing = 0.0;  // every point is a trajectory
  exact.path_cell = 0;
  MeanShiftOptions shared = exact;
  shared.path_cell = 0.005;
  const MeanShiftResult r0 = meanShift(b.points, exact), r1 = meanShift(b.points, shared);
  expectRecovered(b, r0, 0.005);
  expectRecovered(b, r1, 0.005);
  ASSERT_EQ(r0.modes.size(), r1.modes.size());
  EXPECT_EQ(r0.labels, r1.labels);
  for (std::size_t m = 0; m < r0.modes.size(); ++m)
    EXPECT_LT((r1.modes[m] - r0.modes[m]).norm(), 1e-3);
  EXPECT_EQ(r0.shared, 0u);
  EXPECT_GT(r1.shared, b.points.size() / 2);
  EXPECT_LT(r1.iterations * 3, r0.iterations);
}

TEST(MeanShift, PathCellIsValidated) {
  MeanShiftOptions o;
  o.bandwidth = 0.04;
  o.path_cell = 0.011;  // > bandwidth / 4
  EXPECT_THROW(o.validate(), InvalidArgument);
  o.path_cell = -0.001;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o.path_cell = 0.01;
  EXPECT_NO_THROW(o.validate());
}

namespace {
// The straightforward mean shift the grid search replaces: bins and seeds grouped through a
// map keyed by cell, every window summed over every bin in index order (the float test
// d² < h² of a k-d tree radius search), shared trajectories and mode merging as documented.
MeanShiftResult straightforwardMeanShift(const std::vector<Eigen::Vector3f>& pts,
                                         const MeanShiftOptions& o) {
  using Key = std::tuple<long long, long long, long long>;
  const auto key = [](const Eigen::Vector3f& p, double size) {
    return Key{static_cast<long long>(std::floor(static_cast<double>(p.x()) / size)),
               static_cast<long long>(std::floor(static_cast<double>(p.y()) / size)),
               static_cast<long long>(std::floor(static_cast<double>(p.z()) / size))};
  };
  const auto group = [&](const std::vector<Eigen::Vector3f>& p, const std::vector<double>& w,
                         double size, std::vector<Eigen::Vector3f>& c, std::vector<double>& cw) {
    std::map<Key, int> id;
    std::vector<Eigen::Vector3d> sum;
    std::vector<int> g(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto it = id.emplace(key(p[i], size), static_cast<int>(sum.size())).first;
      if (it->second == static_cast<int>(sum.size())) {
        sum.emplace_back(Eigen::Vector3d::Zero());
        cw.push_back(0);
      }
      sum[it->second] += w[i] * p[i].cast<double>();
      cw[it->second] += w[i];
      g[i] = it->second;
    }
    for (std::size_t k = 0; k < sum.size(); ++k) c.push_back((sum[k] / cw[k]).cast<float>());
    return g;
  };
  std::vector<Eigen::Vector3f> bins, seeds;
  std::vector<double> bw, sw;
  const std::vector<int> bin_of =
      group(pts, std::vector<double>(pts.size(), 1.0), o.bin_size, bins, bw);
  const std::vector<int> seed_of = group(bins, bw, o.seed_spacing, seeds, sw);
  const double radius =
      o.kernel == MeanShiftKernel::kGaussian ? o.gaussian_support * o.bandwidth : o.bandwidth;
  const float r2 = static_cast<float>(radius * radius);
  std::map<Key, int> visited;
  std::vector<Eigen::Vector3d> end(seeds.size());
  std::vector<double> support(seeds.size());
  MeanShiftResult r;
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    Eigen::Vector3d x = seeds[s].cast<double>();
    double total = 0;
    int joined = -1, it = 0;
    std::vector<Key> path;
    const auto f0 = visited.find(key(x.cast<float>(), o.path_cell));
    if (f0 != visited.end())
      joined = f0->second;
    else
      path.push_back(key(x.cast<float>(), o.path_cell));
    for (; joined < 0 && it < o.max_iterations; ++it) {
      Eigen::Vector3d num = Eigen::Vector3d::Zero();
      total = 0;
      const Eigen::Vector3f q = x.cast<float>();
      for (std::size_t b = 0; b < bins.size(); ++b) {
        float d2 = 0;
        for (int d = 0; d < 3; ++d) d2 += (q[d] - bins[b][d]) * (q[d] - bins[b][d]);
        if (!(d2 < r2)) continue;
        const double w =
            bw[b] * (o.kernel == MeanShiftKernel::kGaussian
                         ? std::exp(-static_cast<double>(d2) / (2.0 * o.bandwidth * o.bandwidth))
                         : 1.0);
        num += w * bins[b].cast<double>();
        total += w;
      }
      if (total <= 0) break;
      const Eigen::Vector3d previous = x;
      x = num / total;
      ++it;
      if ((x - previous).norm() < o.convergence) break;
      const Key k = key(x.cast<float>(), o.path_cell);
      const auto f = visited.find(k);
      if (f != visited.end()) {
        joined = f->second;
        break;
      }
      if (path.empty() || path.back() != k) path.push_back(k);
      --it;  // counted by the loop
    }
    r.iterations += static_cast<std::size_t>(it);
    end[s] = joined >= 0 ? end[static_cast<std::size_t>(joined)] : x;
    support[s] = joined >= 0 ? support[static_cast<std::size_t>(joined)] : total;
    r.shared += joined >= 0;
    for (const Key& k : path) visited.emplace(k, joined >= 0 ? joined : static_cast<int>(s));
  }
  std::vector<std::size_t> order(seeds.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return support[a] > support[b]; });
  std::vector<int> mode_of(seeds.size());
  const double merge2 = o.effectiveMergeDistance() * o.effectiveMergeDistance();
  for (std::size_t s : order) {
    int m = 0;
    while (m < static_cast<int>(r.modes.size()) && (r.modes[m] - end[s]).squaredNorm() > merge2)
      ++m;
    if (m == static_cast<int>(r.modes.size())) r.modes.push_back(end[s]);
    mode_of[s] = m;
  }
  for (std::size_t i = 0; i < pts.size(); ++i) r.labels.push_back(mode_of[seed_of[bin_of[i]]]);
  return r;
}
}  // namespace

// The grid-searched windows give the straightforward mean shift: the same partition, the same
// trajectories and, with the flat kernel, the same modes bit for bit (coordinates away from 0,
// where the window sums of counts times float coordinates are exact in double in any order);
// the Gaussian kernel's weighted sums agree to rounding.
TEST(MeanShift, GridWindowsEqualTheStraightforwardMeanShift) {
  const std::vector<Eigen::Vector3d> centres = {
      {0.30, 0.40, 0.80}, {0.42, 0.40, 0.82}, {0.70, 0.55, 0.90}, {0.35, 0.75, 1.10}};
  for (const std::uint64_t seed : {3u, 4u}) {
    Blobs b = makeBlobs(centres, 700, 0.03, seed);
    Rng rng(seed + 10);
    for (int i = 0; i < 600; ++i)  // clutter between the blobs
      b.points.emplace_back(static_cast<float>(rng.uniform(0.25, 0.8)),
                            static_cast<float>(rng.uniform(0.3, 0.8)),
                            static_cast<float>(rng.uniform(0.75, 1.15)));
    for (const bool gaussian : {false, true})
      for (const double bandwidth : {0.06, 0.08}) {
        MeanShiftOptions o;
        o.bandwidth = bandwidth;
        if (gaussian) {
          o.kernel = MeanShiftKernel::kGaussian;
          o.bandwidth = bandwidth / 2;
        }
        const MeanShiftResult got = meanShift(b.points, o);
        const MeanShiftResult want = straightforwardMeanShift(b.points, o);
        ASSERT_EQ(got.modes.size(), want.modes.size());
        EXPECT_GT(got.modes.size(), 1u);
        EXPECT_EQ(got.labels, want.labels);
        EXPECT_EQ(got.iterations, want.iterations);
        EXPECT_EQ(got.shared, want.shared);
        EXPECT_GT(got.shared, 0u);
        for (std::size_t m = 0; m < got.modes.size(); ++m) {
          if (gaussian) {
            EXPECT_LT((got.modes[m] - want.modes[m]).norm(), 1e-12);
          } else {
            EXPECT_EQ(got.modes[m], want.modes[m]) << "mode " << m;
          }
        }
      }
  }
}

// Points far apart (a sparse bounding box): the grid coarsens and still gives the
// straightforward result.
TEST(MeanShift, GridWindowsOnASparseBoundingBox) {
  Blobs b = makeBlobs({{0.5, 0.5, 1.0}, {300.0, 0.5, 1.0}, {0.5, -200.0, 80.0}}, 300, 0.02, 8);
  const MeanShiftResult got = meanShift(b.points);
  const MeanShiftResult want = straightforwardMeanShift(b.points, MeanShiftOptions{});
  ASSERT_EQ(got.modes.size(), 3u);
  ASSERT_EQ(want.modes.size(), 3u);
  EXPECT_EQ(got.labels, want.labels);
  for (std::size_t m = 0; m < 3; ++m) EXPECT_EQ(got.modes[m], want.modes[m]);
  expectRecovered(b, got, 0.01);
}
