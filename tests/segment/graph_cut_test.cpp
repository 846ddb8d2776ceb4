#include "mop/segment/graph_cut.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"

using namespace mop;
using namespace mop::segment;

namespace {

// Independent energy of a labelling given as a bit pattern (bit y*W+x = 1 → object), written
// from the definition in graph_cut.hpp without its helpers.
double bruteEnergy(unsigned bits, const cv::Mat& co, const cv::Mat& cb, const PairwiseWeights& w,
                   bool eight) {
  const int W = co.cols, H = co.rows;
  auto lab = [&](int x, int y) { return (bits >> (y * W + x)) & 1u; };
  double e = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      e += lab(x, y) ? co.at<float>(y, x) : cb.at<float>(y, x);
      if (x + 1 < W && lab(x, y) != lab(x + 1, y)) e += w.right.at<float>(y, x);
      if (y + 1 < H && lab(x, y) != lab(x, y + 1)) e += w.down.at<float>(y, x);
      if (eight) {
        if (x + 1 < W && y + 1 < H && lab(x, y) != lab(x + 1, y + 1))
          e += w.down_right.at<float>(y, x);
        if (x - 1 >= 0 && y + 1 < H && lab(x, y) != lab(x - 1, y + 1))
          e += w.down_left.at<float>(y, x);
      }
    }
  return e;
}

cv::Mat randomMap(Rng& rng, int h, int w, double lo, double hi) {
  cv::Mat m(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<float>(y, x) = static_cast<float>(rng.uniform(lo, hi));
  return m;
}

unsigned toBits(const cv::Mat& labels) {
  unsigned bits = 0;
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x)
      if (labels.at<uchar>(y, x)) bits |= 1u << (y * labels.cols + x);
  return bits;
}

}  // namespace

// The max-flow labelling must reach the minimum of the energy over all 2^12 labellings of a
// 3×4 grid, for random (also negative) unaries and random weights, 4- and 8-connected.
TEST(GraphCut, MatchesBruteForceMinimumOnTinyGrids) {
  for (int eight = 0; eight < 2; ++eight) {
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
      Rng rng(seed * 7 + eight);
      const int H = 3, W = 4;
      const cv::Mat co = randomMap(rng, H, W, -2.0, 3.0), cb = randomMap(rng, H, W, -2.0, 3.0);
      PairwiseWeights w;
      // Strong smoothing in some trials, weak in others, so that both regimes are covered.
      const double scale = (seed % 3 == 0) ? 4.0 : 1.0;
      w.right = randomMap(rng, H, W, 0.0, scale);
      w.down = randomMap(rng, H, W, 0.0, scale);
      if (eight) {
        w.down_right = randomMap(rng, H, W, 0.0, scale);
        w.down_left = randomMap(rng, H, W, 0.0, scale);
      }
      double best = std::numeric_limits<double>::infinity();
      for (unsigned b = 0; b < (1u << (H * W)); ++b)
        best = std::min(best, bruteEnergy(b, co, cb, w, eight));
      const GraphCutResult r = graphCut(co, cb, w);
      const double mine = bruteEnergy(toBits(r.labels), co, cb, w, eight);
      EXPECT_NEAR(mine, best, 1e-4) << "seed " << seed << " eight " << eight;
      EXPECT_NEAR(r.energy, mine, 1e-4);
      EXPECT_NEAR(labelingEnergy(r.labels, co, cb, w), mine, 1e-4);
    }
  }
}

// With some pixels fixed, the restricted cut reaches the minimum over all labellings that keep
// the fixed pixels' labels (brute force over the free pixels only).
TEST(GraphCut, FixedPixelsMatchBruteForce) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    Rng rng(1000 + seed);
    const int H = 3, W = 4;
    const cv::Mat co = randomMap(rng, H, W, -2.0, 3.0), cb = randomMap(rng, H, W, -2.0, 3.0);
    PairwiseWeights w{randomMap(rng, H, W, 0, 2), randomMap(rng, H, W, 0, 2),
                      randomMap(rng, H, W, 0, 2), randomMap(rng, H, W, 0, 2)};
    cv::Mat fixed(H, W, CV_8U), free(H, W, CV_8U);
    unsigned fixed_bits = 0, free_bits = 0;
    for (int i = 0; i < H * W; ++i) {
      const bool is_free = rng.bernoulli(0.6);
      const bool lab = rng.bernoulli(0.5);
      free.at<uchar>(i / W, i % W) = is_free;
      fixed.at<uchar>(i / W, i % W) = lab;
      if (is_free)
        free_bits |= 1u << i;
      else if (lab)
        fixed_bits |= 1u << i;
    }
    double best = std::numeric_limits<double>::infinity();
    for (unsigned b = 0; b < (1u << (H * W)); ++b) {
      if ((b & ~free_bits) != fixed_bits) continue;
      best = std::min(best, bruteEnergy(b, co, cb, w, true));
    }
    const GraphCutResult r = graphCut(co, cb, w, fixed, free);
    const unsigned got = toBits(r.labels);
    EXPECT_EQ(got & ~free_bits, fixed_bits) << "fixed pixels changed, seed " << seed;
    EXPECT_NEAR(bruteEnergy(got, co, cb, w, true), best, 1e-4) << "seed " << seed;
  }
}

// Without pairwise terms each pixel independently takes its cheaper label.
TEST(GraphCut, ZeroWeightsGivePixelwiseMinimum) {
  Rng rng(5);
  const cv::Mat co = randomMap(rng, 6, 7, -1, 1), cb = randomMap(rng, 6, 7, -1, 1);
  PairwiseWeights w{cv::Mat::zeros(6, 7, CV_32F), cv::Mat::zeros(6, 7, CV_32F),
                    cv::Mat::zeros(6, 7, CV_32F), cv::Mat::zeros(6, 7, CV_32F)};
  const GraphCutResult r = graphCut(co, cb, w);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 7; ++x)
      EXPECT_EQ(r.labels.at<uchar>(y, x), co.at<float>(y, x) < cb.at<float>(y, x) ? 1 : 0);
}

// Contrast weights follow w = λ/‖p−q‖ exp(−β ΔI²), β = 1/(2⟨ΔI²⟩): check on a 2×2 image.
TEST(GraphCut, ContrastWeightsAnalytic) {
  cv::Mat img = (cv::Mat_<float>(2, 2) << 0, 1, 3, 3);
  const double lambda = 2.0;
  const PairwiseWeights w = contrastWeights(img, lambda, Connectivity::k8);
  // Pairs: right (0,1)=1, (3,3)=0; down (0,3)=9, (1,3)=4; down-right (0→3)=9; down-left (1→3)=4.
  const double mean = (1 + 0 + 9 + 4 + 9 + 4) / 6.0, beta = 1.0 / (2 * mean);
  EXPECT_NEAR(w.right.at<float>(0, 0), lambda * std::exp(-beta * 1), 1e-5);
  EXPECT_NEAR(w.right.at<float>(1, 0), lambda, 1e-5);
  EXPECT_NEAR(w.down.at<float>(0, 0), lambda * std::exp(-beta * 9), 1e-5);
  EXPECT_NEAR(w.down.at<float>(0, 1), lambda * std::exp(-beta * 4), 1e-5);
  EXPECT_NEAR(w.down_right.at<float>(0, 0), lambda / std::sqrt(2.0) * std::exp(-beta * 9), 1e-5);
  EXPECT_NEAR(w.down_left.at<float>(0, 1), lambda / std::sqrt(2.0) * std::exp(-beta * 4), 1e-5);
  const PairwiseWeights w4 = contrastWeights(img, lambda, Connectivity::k4);
  EXPECT_EQ(w4.connectivity(), Connectivity::k4);
  EXPECT_TRUE(w4.down_right.empty());
}

// A two-region image with a noisy unary: the cut removes isolated flips that pixelwise
// decisions would keep (smoothing works in the expected direction).
TEST(GraphCut, SmoothingRemovesIsolatedNoise) {
  const int H = 20, W = 20;
  cv::Mat truth(H, W, CV_8U), co(H, W, CV_32F), cb(H, W, CV_32F);
  Rng rng(11);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const bool obj = x >= 10;
      truth.at<uchar>(y, x) = obj;
      double d = obj ? -1.0 : 1.0;     // log-ratio cost of "object"
      if (rng.bernoulli(0.1)) d = -d;  // 10% flipped pixels
      co.at<float>(y, x) = static_cast<float>(d > 0 ? d : 0);
      cb.at<float>(y, x) = static_cast<float>(d < 0 ? -d : 0);
    }
  const cv::Mat flat = cv::Mat::zeros(H, W, CV_32F);
  const GraphCutResult r = graphCut(co, cb, contrastWeights(flat, 1.0, Connectivity::k8));
  const int cut_errors = cv::countNonZero(r.labels != truth);
  const int pixel_errors = cv::countNonZero((co < cb) != (truth * 255));
  EXPECT_GT(pixel_errors, 20);
  EXPECT_LE(cut_errors * 8, pixel_errors) << cut_errors << " vs " << pixel_errors;
}

TEST(GraphCut, BadInputIsAClearError) {
  const cv::Mat c = cv::Mat::zeros(3, 3, CV_32F);
  PairwiseWeights w{c.clone(), c.clone(), {}, {}};
  EXPECT_THROW(graphCut(cv::Mat(), c, w), DataError);
  EXPECT_THROW(graphCut(c, cv::Mat::zeros(3, 4, CV_32F), w), DataError);
  EXPECT_THROW(graphCut(c, cv::Mat::zeros(3, 3, CV_64F), w), DataError);
  cv::Mat nan = c.clone();
  nan.at<float>(1, 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(graphCut(nan, c, w), DataError);
  PairwiseWeights neg{c.clone(), c.clone(), {}, {}};
  neg.right.at<float>(0, 0) = -1;
  EXPECT_THROW(graphCut(c, c, neg), DataError);
  PairwiseWeights small{cv::Mat::zeros(2, 2, CV_32F), c.clone(), {}, {}};
  EXPECT_THROW(graphCut(c, c, small), DataError);
  EXPECT_THROW(contrastWeights(cv::Mat(), 1.0, Connectivity::k8), DataError);
  EXPECT_THROW(contrastWeights(cv::Mat::zeros(3, 3, CV_8UC3), 1.0, Connectivity::k8), DataError);
  EXPECT_THROW(contrastWeights(c, -1.0, Connectivity::k8), InvalidArgument);
}
