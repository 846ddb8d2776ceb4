#include "mop/features/surf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "../../src/features/surf_layers.hpp"
#include "mop/core/error.hpp"
#include "mop/features/registry.hpp"
#include "texture_support.hpp"

using namespace mop;
using namespace mop::features;

namespace {

using MapFn = std::function<cv::Point2f(cv::Point2f)>;

struct Repeat {
  int considered = 0, repeated = 0;
  std::vector<int> partner;  // index into b for each a (or -1)
};

// Keypoints of `a` mapped into `b` by `map` (scale factor `sf`) that land inside `b` with a
// margin; repeated when a keypoint of `b` lies within max(1.5 px, 0.3 s) and its scale is
// within a factor 1.3 (position and scale overlap of the two regions).
Repeat repeatability(const std::vector<SurfKeypoint>& a, const std::vector<SurfKeypoint>& b,
                     const MapFn& map, float sf, cv::Size b_size, float min_scale_b) {
  Repeat r;
  r.partner.assign(a.size(), -1);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const cv::Point2f p = map({a[i].x, a[i].y});
    const float s = a[i].scale * sf;
    const float margin = 12 * s;
    if (s < min_scale_b || p.x < margin || p.y < margin || p.x > b_size.width - margin ||
        p.y > b_size.height - margin)
      continue;
    ++r.considered;
    float best = 1e9f;
    for (std::size_t j = 0; j < b.size(); ++j) {
      const float d = std::hypot(b[j].x - p.x, b[j].y - p.y);
      const float ratio = b[j].scale / s;
      if (d < std::max(1.5f, 0.3f * s) && ratio < 1.3f && ratio > 1 / 1.3f && d < best) {
        best = d;
        r.partner[i] = static_cast<int>(j);
      }
    }
    if (r.partner[i] >= 0) ++r.repeated;
  }
  return r;
}

// Fraction of repeated keypoints whose nearest descriptor in b is a correct correspondence
// (a keypoint of b within the repeatability tolerance), and the fraction a random pick achieves.
void matching(const cv::Mat& da, const cv::Mat& db, const std::vector<SurfKeypoint>& a,
              const std::vector<SurfKeypoint>& b, const MapFn& map, float sf, const Repeat& rep,
              double& correct, double& chance) {
  int n = 0, ok = 0;
  double chance_sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (rep.partner[i] < 0) continue;
    ++n;
    const cv::Point2f p = map({a[i].x, a[i].y});
    const float tol = std::max(1.5f, 0.3f * a[i].scale * sf);
    int best = -1;
    double best_d = 1e9;
    int near = 0;
    for (int j = 0; j < db.rows; ++j) {
      const double d = cv::norm(da.row(static_cast<int>(i)), db.row(j));
      if (d < best_d) best_d = d, best = j;
      if (std::hypot(b[j].x - p.x, b[j].y - p.y) < tol) ++near;
    }
    if (std::hypot(b[best].x - p.x, b[best].y - p.y) < tol) ++ok;
    chance_sum += static_cast<double>(near) / db.rows;
  }
  correct = n ? static_cast<double>(ok) / n : 0;
  chance = n ? chance_sum / n : 1;
}

}  // namespace

TEST(Surf, GaussianBlobIsDetectedAtItsCentreAndScale) {
  // The scale-normalised determinant of the Hessian of a Gaussian blob of std σ peaks at scale σ
  // (Lindeberg 1998), so the detected scale must be proportional to σ. The constant is not 1:
  // Bay's convention s = 1.2 L / 9 names the 9×9 box filter σ = 1.2, but its lobes (zero
  // crossings at ±L/6) act like a Gaussian derivative of σ ≈ L/6, so blobs come out at
  // s ≈ 0.75 σ.
  std::vector<double> ratios;
  for (double sigma : {3.0, 6.0, 10.0}) {
    cv::Mat img(200, 200, CV_32F);
    for (int y = 0; y < 200; ++y)
      for (int x = 0; x < 200; ++x)
        img.at<float>(y, x) = static_cast<float>(
            40 + 180 * std::exp(-((x - 100.3) * (x - 100.3) + (y - 99.6) * (y - 99.6)) /
                                (2 * sigma * sigma)));
    cv::Mat g;
    img.convertTo(g, CV_8U);
    const auto kps = Surf().detect(g);
    ASSERT_FALSE(kps.empty()) << sigma;
    const auto best = *std::max_element(kps.begin(), kps.end(),
                                        [](auto& a, auto& b) { return a.response < b.response; });
    EXPECT_NEAR(best.x, 100.3, 0.5) << sigma;
    EXPECT_NEAR(best.y, 99.6, 0.5) << sigma;
    ratios.push_back(best.scale / sigma);
    EXPECT_EQ(best.laplacian, -1) << "bright blob: negative trace";
  }
  const double mean = (ratios[0] + ratios[1] + ratios[2]) / 3;
  for (double r : ratios) EXPECT_NEAR(r / mean, 1.0, 0.1);
  EXPECT_NEAR(mean, 0.75, 0.1);
}

TEST(Surf, KeypointsRepeatableUnder90DegreeRotation) {
  const cv::Mat a = test::texturedImage(360, 300, 17);
  cv::Mat b;
  cv::rotate(a, b, cv::ROTATE_90_CLOCKWISE);  // (x, y) -> (H-1-y, x)
  const Surf surf;
  std::vector<SurfKeypoint> ka, kb;
  const cv::Mat da = surf.detectAndDescribe(a, &ka), db = surf.detectAndDescribe(b, &kb);
  ASSERT_GT(ka.size(), 100u);
  const MapFn map = [&](cv::Point2f p) { return cv::Point2f(a.rows - 1 - p.y, p.x); };
  const Repeat rep = repeatability(ka, kb, map, 1.f, b.size(), 0.f);
  ASSERT_GT(rep.considered, 50);
  const double r = static_cast<double>(rep.repeated) / rep.considered;
  EXPECT_GE(r, 0.7) << rep.repeated << "/" << rep.considered;
  double correct, chance;
  matching(da, db, ka, kb, map, 1.f, rep, correct, chance);
  EXPECT_GE(correct, 0.6);
  EXPECT_GE(correct, 20 * chance) << "chance " << chance;
  // Orientations turn by +90° with the image.
  int turned = 0, n = 0;
  for (std::size_t i = 0; i < ka.size(); ++i) {
    if (rep.partner[i] < 0) continue;
    ++n;
    double d = kb[rep.partner[i]].orientation - ka[i].orientation - CV_PI / 2;
    d = std::remainder(d, 2 * CV_PI);
    if (std::fabs(d) < 0.15) ++turned;
  }
  EXPECT_GE(static_cast<double>(turned) / n, 0.7);
}

TEST(Surf, KeypointsRepeatableUnder2xScaling) {
  const cv::Mat a = test::texturedImage(480, 400, 23);
  cv::Mat b;
  cv::resize(a, b, cv::Size(a.cols / 2, a.rows / 2), 0, 0, cv::INTER_AREA);
  const Surf surf;
  std::vector<SurfKeypoint> ka, kb;
  const cv::Mat da = surf.detectAndDescribe(a, &ka), db = surf.detectAndDescribe(b, &kb);
  // Pixel centres: x_b = (x_a + 0.5) / 2 - 0.5.
  const MapFn map = [](cv::Point2f p) {
    return cv::Point2f((p.x + 0.5f) / 2 - 0.5f, (p.y + 0.5f) / 2 - 0.5f);
  };
  // Only keypoints whose halved scale the detector can find in b (smallest s = 2.0 px).
  const Repeat rep = repeatability(ka, kb, map, 0.5f, b.size(), 2.2f);
  ASSERT_GT(rep.considered, 30);
  const double r = static_cast<double>(rep.repeated) / rep.considered;
  EXPECT_GE(r, 0.7) << rep.repeated << "/" << rep.considered;
  double correct, chance;
  matching(da, db, ka, kb, map, 0.5f, rep, correct, chance);
  EXPECT_GE(correct, 0.6);
  EXPECT_GE(correct, 20 * chance) << "chance " << chance;
}

TEST(Surf, ConstantAndTinyImagesGiveNoKeypointsAndNoNaN) {
  const Surf surf;
  EXPECT_TRUE(surf.detect(cv::Mat(200, 200, CV_8UC1, cv::Scalar(77))).empty());
  EXPECT_TRUE(surf.detect(cv::Mat(5, 5, CV_8UC1, cv::Scalar(0))).empty());
  ObjectView v;
  v.color = cv::Mat(100, 100, CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat d = surf.computeLocal(v);
  EXPECT_EQ(d.rows, 0);
  EXPECT_EQ(d.cols, 64);
  // A keypoint placed on a flat image describes as the zero vector, not NaN.
  std::vector<SurfKeypoint> kps(1);
  kps[0].x = 50;
  kps[0].y = 50;
  kps[0].scale = 2;
  const cv::Mat z = surf.describe(cv::Mat(100, 100, CV_8UC1, cv::Scalar(5)), kps);
  EXPECT_TRUE(cv::checkRange(z));
  EXPECT_EQ(cv::norm(z), 0.0);
  v.mask = cv::Mat(100, 100, CV_8UC1, cv::Scalar(0));  // empty mask
  EXPECT_EQ(surf.computeLocal(v).rows, 0);
  EXPECT_THROW(surf.detect(cv::Mat(10, 10, CV_32F)), DataError);
}

TEST(Surf, DescriptorsAreUnitLengthAndMaskIsRespected) {
  const cv::Mat g = test::texturedImage(300, 300, 5);
  ObjectView v;
  cv::cvtColor(g, v.color, cv::COLOR_GRAY2BGR);
  v.mask = cv::Mat(300, 300, CV_8UC1, cv::Scalar(0));
  cv::circle(v.mask, {150, 150}, 80, cv::Scalar(255), cv::FILLED);
  const cv::Mat d = Surf().computeLocal(v);
  ASSERT_GT(d.rows, 10);
  for (int r = 0; r < d.rows; ++r) EXPECT_NEAR(cv::norm(d.row(r)), 1.0, 1e-4);
  // The background is not seen: changing it leaves the descriptors unchanged.
  ObjectView w = v;
  w.color = v.color.clone();
  cv::Mat noise(300, 300, CV_8UC3);
  cv::randu(noise, 0, 255);
  noise.copyTo(w.color, v.mask == 0);
  EXPECT_EQ(cv::norm(Surf().computeLocal(w), d, cv::NORM_INF), 0.0);
}

TEST(Surf, UprightHasZeroOrientationAndOptionsValidate) {
  SurfOptions o;
  o.upright = true;
  std::vector<SurfKeypoint> k;
  Surf(o).detectAndDescribe(test::texturedImage(200, 200, 2), &k);
  ASSERT_FALSE(k.empty());
  for (const auto& p : k) EXPECT_EQ(p.orientation, 0.f);
  o.octaves = 0;
  EXPECT_THROW(Surf{o}, InvalidArgument);
  o = SurfOptions{};
  o.max_keypoints = 20;
  Surf(o).detectAndDescribe(test::texturedImage(200, 200, 2), &k);
  EXPECT_EQ(k.size(), 20u);
  const auto reg = builtinRegistry().create("surf");
  EXPECT_TRUE(reg.isBagOfWords());
  EXPECT_EQ(reg.dim(), 64);
}

TEST(Surf, ResponseLayersEqualTheStraightforwardBoxSums) {
  // computeLayer (corner pointers per row, vectorised at step 1) and subsampleLayer (a filter
  // size shared by two octaves) against Bay's box filters summed one sample at a time, on a
  // seeded random image: identical responses and Laplacian signs.
  cv::Mat gray(83, 97, CV_8U);
  cv::RNG(18).fill(gray, cv::RNG::UNIFORM, 0, 256);
  const mop::features::detail::Integral I(gray);
  for (const int L : {9, 15, 21, 27, 39, 51, 75, 99})
    for (const int step : {1, 2, 4}) {
      mop::features::detail::Layer fast;
      fast.L = L;
      fast.step = step;
      mop::features::detail::computeLayer(I, fast);
      const int l = L / 3, b = (L - 1) / 2, m = (l - 1) / 2;
      const float norm = (1.0f / 255.0f) / static_cast<float>(L * L);
      for (int sy = 0; sy < fast.ny; ++sy)
        for (int sx = 0; sx < fast.nx; ++sx) {
          const int r = sy * step, c = sx * step;
          float det = 0.f;
          signed char lap = 0;
          if (r >= b && c >= b && r + b < gray.rows && c + b < gray.cols) {
            const int dyy = I.box(r - b, c - l + 1, r + b + 1, c + l) -
                            3 * I.box(r - m, c - l + 1, r + m + 1, c + l);
            const int dxx = I.box(r - l + 1, c - b, r + l, c + b + 1) -
                            3 * I.box(r - l + 1, c - m, r + l, c + m + 1);
            const int dxy = I.box(r - l, c - l, r, c) + I.box(r + 1, c + 1, r + l + 1, c + l + 1) -
                            I.box(r - l, c + 1, r, c + l + 1) - I.box(r + 1, c - l, r + l + 1, c);
            const float fxx = dxx * norm, fyy = dyy * norm, fxy = dxy * norm;
            det = fxx * fyy - 0.81f * fxy * fxy;
            lap = (fxx + fyy) >= 0 ? 1 : -1;
          }
          ASSERT_EQ(fast.at(sx, sy), det)
              << "L " << L << " step " << step << " at " << sx << ", " << sy;
          ASSERT_EQ(fast.lap[static_cast<std::size_t>(sy) * fast.nx + sx], lap);
        }
      mop::features::detail::Layer coarse;
      mop::features::detail::subsampleLayer(I, fast, coarse);
      mop::features::detail::Layer direct;
      direct.L = L;
      direct.step = 2 * step;
      mop::features::detail::computeLayer(I, direct);
      EXPECT_EQ(coarse.det, direct.det) << "L " << L << " step " << step;
      EXPECT_EQ(coarse.lap, direct.lap) << "L " << L << " step " << step;
      EXPECT_EQ(coarse.x1, direct.x1);
      EXPECT_EQ(coarse.y1, direct.y1);
    }
}
