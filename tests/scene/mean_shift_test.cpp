#include "mop/scene/mean_shift.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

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
