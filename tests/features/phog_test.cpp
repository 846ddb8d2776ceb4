#include "mop/features/phog.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "mop/core/error.hpp"
#include "texture_support.hpp"

using namespace mop;
using namespace mop::features;

namespace {
// PHOG index of (level-1 cell (cx, cy), bin b); level 0 comes first.
int cellIndex(int level, int cx, int cy, int b, int bins) {
  int offset = 0;
  for (int l = 0; l < level; ++l) offset += (1 << (2 * l)) * bins;
  return offset + (cy * (1 << level) + cx) * bins + b;
}
}  // namespace

TEST(Phog, Has150DimsAndConstantImageIsZero) {
  const Phog p;
  EXPECT_EQ(p.dim(), 150);
  ObjectView v;
  v.color = cv::Mat(120, 100, CV_8UC3, cv::Scalar(90, 120, 30));
  for (float x : p.compute(v)) EXPECT_EQ(x, 0.f);
  v.mask = cv::Mat(120, 100, CV_8UC1, cv::Scalar(0));
  for (float x : p.compute(v)) EXPECT_EQ(x, 0.f);
}

TEST(Phog, StepEdgeFallsInItsOrientationBin) {
  // A vertical step (dark left, bright right): gradient along +x, θ = 0, on the boundary of
  // bins 29 and 0 → split equally between them at level 0.
  cv::Mat g(64, 64, CV_8UC1, cv::Scalar(20));
  g(cv::Rect(32, 0, 32, 64)).setTo(200);
  PhogOptions o;
  o.canny = false;
  const auto h = Phog(o).computeGray(g);
  EXPECT_NEAR(h[0] + h[29], 0.5, 1e-5);  // level 0 holds half of the mass
  EXPECT_NEAR(h[0], h[29], 1e-5);
  // A 45° step (gradient along (1, 1)/√2): θ = 45°, centre of bin 7 (42°..48°).
  cv::Mat d(64, 64, CV_8UC1);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) d.at<std::uint8_t>(y, x) = (x + y > 64) ? 200 : 20;
  const auto h2 = Phog(o).computeGray(d);
  float sum = 0;
  for (int b = 0; b < 30; ++b) sum += h2[b];
  EXPECT_GT(h2[7] / sum, 0.9);
}

TEST(Phog, Rotation90PermutesOrientationBinsAndCells) {
  // Rotating the image by 90° clockwise turns every gradient by +90° (15 bins of 6°) and moves
  // level-1 cell (cx, cy) to (1 − cy, cx).
  const cv::Mat a = test::texturedImage(96, 96, 31, 60);
  cv::Mat b;
  cv::rotate(a, b, cv::ROTATE_90_CLOCKWISE);
  for (bool canny : {false, true}) {
    PhogOptions o;
    o.canny = canny;
    const Phog p(o);
    const auto ha = p.computeGray(a), hb = p.computeGray(b);
    double err = 0, mass = 0;
    for (int level = 0; level < 2; ++level) {
      const int n = 1 << level;
      for (int cy = 0; cy < n; ++cy)
        for (int cx = 0; cx < n; ++cx)
          for (int bin = 0; bin < 30; ++bin) {
            const int rx = n - 1 - cy, ry = cx;
            const float va = ha[cellIndex(level, cx, cy, bin, 30)];
            const float vb = hb[cellIndex(level, rx, ry, (bin + 15) % 30, 30)];
            err += std::fabs(va - vb);
            mass += va;
          }
    }
    EXPECT_NEAR(mass, 1.0, 1e-4);
    // Without Canny the map is exact up to float rounding; Canny's tie-breaking in
    // non-maximum suppression is not rotation symmetric, so allow a little there.
    EXPECT_LT(err, canny ? 0.08 : 1e-4) << "canny " << canny;
  }
}

TEST(Phog, UsesOnlyTheMaskedObject) {
  const cv::Mat g = test::texturedImage(200, 200, 3);
  ObjectView v;
  cv::cvtColor(g, v.color, cv::COLOR_GRAY2BGR);
  v.mask = cv::Mat(200, 200, CV_8UC1, cv::Scalar(0));
  cv::rectangle(v.mask, cv::Rect(50, 60, 80, 70), cv::Scalar(255), cv::FILLED);
  const auto h = Phog().compute(v);
  ObjectView w = v;
  w.color = v.color.clone();
  w.color.setTo(cv::Scalar(0, 0, 255), v.mask == 0);
  const auto h2 = Phog().compute(w);
  for (std::size_t i = 0; i < h.size(); ++i) EXPECT_EQ(h[i], h2[i]);
  PhogOptions o;
  o.levels = 3;
  o.bins = 20;
  EXPECT_EQ(Phog(o).dim(), 21 * 20);
  o.angle_range = 90;
  EXPECT_THROW(Phog{o}, InvalidArgument);
}
