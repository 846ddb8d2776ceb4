#include "mop/features/self_similarity.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "../../src/features/self_similarity_kernel.hpp"
#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"
#include "texture_support.hpp"

using namespace mop;
using namespace mop::features;

namespace {
std::vector<float> at(const SelfSimilarity& s, const cv::Mat& g, cv::Point p,
                      bool* informative = nullptr) {
  std::vector<float> d(s.localDim());
  const bool inf = s.describeAt(g, p, d.data());
  if (informative) *informative = inf;
  return d;
}
cv::Mat texture(int w, int h, std::uint64_t seed) {
  cv::Mat t = test::texturedImage(w, h, seed, 150), out;
  t.convertTo(out, CV_8U, 0.7, 20);  // values in [20, 200]: an offset of ±20 never clips
  return out;
}
}  // namespace

TEST(SelfSimilarity, Has91DimsInUnitRange) {
  const SelfSimilarity s;
  EXPECT_EQ(s.localDim(), 91);
  const cv::Mat g = texture(160, 160, 1);
  const auto d = at(s, g, {80, 80});
  float lo = 1, hi = 0;
  for (float x : d) lo = std::min(lo, x), hi = std::max(hi, x);
  EXPECT_FLOAT_EQ(lo, 0.f);
  EXPECT_FLOAT_EQ(hi, 1.f);
}

TEST(SelfSimilarity, InvariantToIntensityOffset) {
  const SelfSimilarity s;
  const cv::Mat g = texture(160, 160, 2);
  cv::Mat brighter = g + 20;  // SSDs of intensity differences do not change
  for (cv::Point p : {cv::Point(80, 80), cv::Point(60, 100), cv::Point(100, 55)}) {
    const auto a = at(s, g, p), b = at(s, brighter, p);
    for (int i = 0; i < s.localDim(); ++i) EXPECT_EQ(a[i], b[i]) << i;
  }
}

TEST(SelfSimilarity, MirrorPermutesAngularBins) {
  // Flipping the image upside down maps the angle θ to −θ: angular bin k ↔ bin −k (mod 13).
  const SelfSimilarity s;
  const cv::Mat g = texture(150, 140, 3);
  cv::Mat f;
  cv::flip(g, f, 0);
  for (cv::Point p : {cv::Point(75, 70), cv::Point(50, 90)}) {
    const auto a = at(s, g, p), b = at(s, f, {p.x, g.rows - 1 - p.y});
    for (int r = 0; r < 7; ++r)
      for (int k = 0; k < 13; ++k) EXPECT_NEAR(a[r * 13 + k], b[r * 13 + (13 - k) % 13], 1e-5);
  }
}

TEST(SelfSimilarity, Rotation90ShiftsAngularBinsWhenTheyDivideByFour) {
  // With 12 angular bins of 30°, a 90° clockwise rotation (θ → θ + 90° with rows pointing
  // down) shifts every angular bin by 3.
  SelfSimilarityOptions o;
  o.angular_bins = 12;
  const SelfSimilarity s(o);
  const cv::Mat g = texture(150, 130, 4);
  cv::Mat r;
  cv::rotate(g, r, cv::ROTATE_90_CLOCKWISE);  // (x, y) -> (H-1-y, x)
  for (cv::Point p : {cv::Point(75, 65), cv::Point(60, 80)}) {
    const auto a = at(s, g, p), b = at(s, r, {g.rows - 1 - p.y, p.x});
    for (int rb = 0; rb < 7; ++rb)
      for (int k = 0; k < 12; ++k) EXPECT_NEAR(a[rb * 12 + k], b[rb * 12 + (k + 3) % 12], 1e-5);
  }
}

TEST(SelfSimilarity, StripesAreSelfSimilarAlongTheirDirection) {
  // Horizontal stripes: the patch recurs exactly for every horizontal displacement (angular
  // bins 0 and 6.5·27.7° = 180°, i.e. bins 0, 6 and 7), so those bins reach the maximum 1.
  cv::Mat g(160, 160, CV_8UC1);
  Rng rng(8);  // random, non-periodic row intensities
  for (int y = 0; y < 160; ++y) g.row(y).setTo(static_cast<int>(rng.uniformInt(0, 255)));
  const SelfSimilarity s;
  bool informative = false;
  const auto d = at(s, g, {80, 80}, &informative);
  EXPECT_TRUE(informative);
  for (int r = 0; r < 7; ++r) {
    EXPECT_FLOAT_EQ(d[r * 13 + 0], 1.f) << r;
    EXPECT_FLOAT_EQ(std::max(d[r * 13 + 6], d[r * 13 + 7]), 1.f) << r;
  }
  EXPECT_LT(d[6 * 13 + 3], 0.5f);  // vertical displacements are dissimilar
}

TEST(SelfSimilarity, ConstantImageIsDefinedAndDiscarded) {
  const SelfSimilarity s;
  bool informative = true;
  const auto d = at(s, cv::Mat(100, 100, CV_8UC1, cv::Scalar(90)), {50, 50}, &informative);
  EXPECT_FALSE(informative);
  for (float x : d) EXPECT_EQ(x, 0.f);
  ObjectView v;
  v.color = cv::Mat(120, 120, CV_8UC3, cv::Scalar(90, 90, 90));
  const cv::Mat m = s.computeLocal(v);
  EXPECT_EQ(m.rows, 0);
  EXPECT_EQ(m.cols, 91);
}

TEST(SelfSimilarity, DenseGridInsideTheMask) {
  SelfSimilarityOptions o;
  o.homogeneous_threshold = 1.0;  // keep every descriptor
  const SelfSimilarity s(o);
  ObjectView v;
  cv::cvtColor(texture(200, 200, 5), v.color, cv::COLOR_GRAY2BGR);
  v.mask = cv::Mat(200, 200, CV_8UC1, cv::Scalar(0));
  v.mask(cv::Rect(40, 50, 101, 61)).setTo(255);  // grid step 10 → 11 × 7 points
  const cv::Mat d = s.computeLocal(v);
  EXPECT_EQ(d.rows, 77);
  EXPECT_TRUE(cv::checkRange(d));
  o.patch_size = 4;
  EXPECT_THROW(SelfSimilarity{o}, InvalidArgument);
  EXPECT_THROW(s.computeGray(cv::Mat(10, 10, CV_32F)), DataError);
}

TEST(SelfSimilarity, WindowCorrelationGivesTheDirectSsdExactly) {
  // The blocked correlation against the straightforward sums, on seeded random grey values:
  // the same correlations, and Σ patch² + Σ window² − 2·correlation equal to the directly
  // summed SSD, bit for bit (every term is an integer below 2^24).
  Rng rng(17);
  constexpr int kPs = 5, kTaps = kPs * kPs, kCols = 140;
  std::vector<float> image(kPs * kCols);
  for (float& v : image) v = static_cast<float>(rng.uniformInt(0, 255));
  for (int n : {0, 1, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 32, 33, 40, 81, 100}) {
    float patch[kTaps];
    float patch_sq = 0.f;
    for (float& c : patch) {
      c = static_cast<float>(rng.uniformInt(0, 255));
      patch_sq += c * c;
    }
    const int first = static_cast<int>(rng.uniformInt(0, kCols - kPs - n));
    const float* taps[kTaps];
    for (int i = 0; i < kPs; ++i)
      for (int j = 0; j < kPs; ++j) taps[i * kPs + j] = &image[i * kCols + first + j];
    // Every variant this machine can run: the portable one, and the AVX2 one when the CPU has it.
    std::vector<std::vector<float>> outs;
    outs.emplace_back(n + 1, -1.f);
    mop::features::detail::correlateWindowsPortable(patch, taps, kTaps, n, outs.back().data());
#if MOP_HAVE_AVX2_VARIANTS
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
      outs.emplace_back(n + 1, -1.f);
      mop::features::detail::correlateWindowsAvx2(patch, taps, kTaps, n, outs.back().data());
    }
#endif
    outs.emplace_back(n + 1, -1.f);  // the dispatching entry point
    mop::features::detail::correlateWindows(patch, taps, kTaps, n, outs.back().data());
    for (const std::vector<float>& out : outs) {
      EXPECT_EQ(out[n], -1.f) << "wrote past n = " << n;
      for (int k = 0; k < n; ++k) {
        float corr = 0.f, ssd = 0.f, window_sq = 0.f;
        for (int t = 0; t < kTaps; ++t) {
          const float s = taps[t][k], d = patch[t] - s;
          corr += patch[t] * s;
          ssd += d * d;
          window_sq += s * s;
        }
        EXPECT_EQ(out[k], corr) << "n = " << n << ", k = " << k;
        EXPECT_EQ((patch_sq + window_sq) - 2.f * out[k], ssd) << "n = " << n << ", k = " << k;
      }
    }
  }
}
