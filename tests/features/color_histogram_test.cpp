#include "mop/features/color_histogram.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mop/core/error.hpp"

using namespace mop;
using namespace mop::features;

namespace {
// CIE L*a*b* (D65) of an sRGB colour, from the published formulas (IEC 61966-2-1, CIE 15).
void analyticLab(double r8, double g8, double b8, double& L, double& a, double& b) {
  auto lin = [](double c) {
    c /= 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
  };
  const double R = lin(r8), G = lin(g8), B = lin(b8);
  const double X = 0.4124564 * R + 0.3575761 * G + 0.1804375 * B;
  const double Y = 0.2126729 * R + 0.7151522 * G + 0.0721750 * B;
  const double Z = 0.0193339 * R + 0.1191920 * G + 0.9503041 * B;
  auto f = [](double t) {
    return t > 216.0 / 24389.0 ? std::cbrt(t) : (24389.0 / 27.0 * t + 16) / 116;
  };
  const double fx = f(X / 0.950456), fy = f(Y), fz = f(Z / 1.088754);
  L = 116 * fy - 16;
  a = 500 * (fx - fy);
  b = 200 * (fy - fz);
}
}  // namespace

TEST(ColorHistogram, FlatColourPeaksInItsAnalyticBin) {
  ColorHistogram h;
  ASSERT_EQ(h.dim(), 225);
  const std::vector<cv::Vec3b> colours = {{30, 40, 200},   {200, 60, 20},  {40, 180, 60},
                                          {128, 128, 128}, {20, 220, 240}, {180, 40, 160}};
  for (const auto& bgr : colours) {
    ObjectView v;
    v.color = cv::Mat(40, 50, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2]));
    double L, a, b;
    analyticLab(bgr[2], bgr[1], bgr[0], L, a, b);
    const auto hist = h.compute(v);
    ASSERT_EQ(hist.size(), 225u);
    EXPECT_FLOAT_EQ(hist[h.binOf(a, b)], 1.0f) << "a*=" << a << " b*=" << b;
  }
}

TEST(ColorHistogram, CountsOnlyMaskedPixelsAndNormalises) {
  ObjectView v;
  v.color = cv::Mat(20, 20, CV_8UC3, cv::Scalar(200, 60, 20));
  v.color(cv::Rect(0, 0, 10, 20)).setTo(cv::Scalar(30, 40, 200));
  v.mask = cv::Mat(20, 20, CV_8UC1, cv::Scalar(0));
  v.mask(cv::Rect(5, 0, 10, 20)).setTo(255);  // half of each colour
  const auto hist = ColorHistogram().compute(v);
  std::vector<float> sorted = hist;
  std::sort(sorted.rbegin(), sorted.rend());
  EXPECT_FLOAT_EQ(sorted[0], 0.5f);
  EXPECT_FLOAT_EQ(sorted[1], 0.5f);
  EXPECT_FLOAT_EQ(sorted[2], 0.0f);
  v.mask.setTo(0);  // no object pixel: a defined all-zero vector
  for (float x : ColorHistogram().compute(v)) EXPECT_EQ(x, 0.f);
}

TEST(ColorHistogram, BadInput) {
  ObjectView v;
  EXPECT_THROW(ColorHistogram().compute(v), DataError);
  v.color = cv::Mat(10, 10, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(ColorHistogram().compute(v), DataError);
  v.color = cv::Mat(10, 10, CV_8UC3, cv::Scalar(0));
  v.mask = cv::Mat(5, 5, CV_8UC1, cv::Scalar(255));
  EXPECT_THROW(ColorHistogram().compute(v), DataError);
  ColorHistogramOptions o;
  o.ab_min = 200;
  EXPECT_THROW(ColorHistogram{o}, InvalidArgument);
}
