#include "mop/segment/color_gmm.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>

#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"

using namespace mop;
using namespace mop::segment;

namespace {

// Samples from a Gaussian N(mu, diag(sd²)) rotated by a fixed matrix (correlated channels).
cv::Mat gaussianSamples(Rng& rng, int n, const Eigen::Vector3d& mu, const Eigen::Vector3d& sd,
                        const Eigen::Matrix3d& R) {
  cv::Mat s(n, 3, CV_32F);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d z(rng.normal(0, sd[0]), rng.normal(0, sd[1]), rng.normal(0, sd[2]));
    const Eigen::Vector3d v = mu + R * z;
    for (int c = 0; c < 3; ++c) s.at<float>(i, c) = static_cast<float>(v[c]);
  }
  return s;
}

double logNormal(const Eigen::Vector3d& x, const Eigen::Vector3d& mu, const Eigen::Matrix3d& S) {
  const Eigen::Vector3d d = x - mu;
  return -0.5 * d.dot(S.inverse() * d) - 0.5 * std::log((2 * M_PI * S).determinant());
}

}  // namespace

// Eq. (4) against a direct evaluation of the mixture density with Eigen.
TEST(ColorGmm, LogLikelihoodMatchesEquationFour) {
  Eigen::Matrix3d S1, S2;
  S1 << 9, 2, 1, 2, 4, 0.5, 1, 0.5, 6;
  S2 << 25, -3, 0, -3, 16, 2, 0, 2, 10;
  const Eigen::Vector3d m1(50, 10, -5), m2(30, -20, 40);
  auto toCv = [](const Eigen::Matrix3d& S) {
    cv::Matx33d c;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) c(r, k) = S(r, k);
    return c;
  };
  const ColorGmm g = ColorGmm::fromParameters(
      {0.3, 0.7}, {cv::Vec3d(50, 10, -5), cv::Vec3d(30, -20, 40)}, {toCv(S1), toCv(S2)});
  Rng rng(3);
  cv::Mat img(4, 5, CV_32FC3);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d x(rng.uniform(20, 60), rng.uniform(-30, 20), rng.uniform(-10, 50));
    const double expect =
        std::log(0.3 * std::exp(logNormal(x, m1, S1)) + 0.7 * std::exp(logNormal(x, m2, S2)));
    EXPECT_NEAR(g.logLikelihood(cv::Vec3f(x[0], x[1], x[2])), expect, 1e-4);
    img.at<cv::Vec3f>(i / 5, i % 5) = cv::Vec3f(x[0], x[1], x[2]);
  }
  const cv::Mat ll = g.logLikelihood(img);
  for (int i = 0; i < 20; ++i)
    EXPECT_NEAR(ll.at<float>(i / 5, i % 5), g.logLikelihood(img.at<cv::Vec3f>(i / 5, i % 5)), 1e-3);
  // Far from both components the log-sum-exp form stays finite (no underflow to -inf).
  EXPECT_TRUE(std::isfinite(g.logLikelihood(cv::Vec3f(1e4f, -1e4f, 1e4f))));
}

// Trained with min_variance = 0, our model must agree with OpenCV's own EM evaluation
// (predict2 returns the log-likelihood) of an EM trained on the same data with the same seed.
TEST(ColorGmm, AgreesWithOpenCvEmPrediction) {
  Rng rng(9);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  cv::Mat a = gaussianSamples(rng, 400, {60, 5, 5}, {6, 3, 2}, R);
  cv::Mat b = gaussianSamples(rng, 400, {30, -20, 30}, {4, 5, 3}, R);
  cv::Mat data;
  cv::vconcat(a, b, data);
  ColorGmmOptions opt;
  opt.components = 2;
  opt.min_variance = 0;
  const ColorGmm g = ColorGmm::train(data, opt, 42);
  ASSERT_EQ(g.components(), 2);
  // The two recovered means are the true ones (in some order).
  const bool first_is_a = g.mean(0)[0] > g.mean(1)[0];
  const cv::Vec3d ma = g.mean(first_is_a ? 0 : 1), mb = g.mean(first_is_a ? 1 : 0);
  EXPECT_NEAR(ma[0], 60, 1.5);
  EXPECT_NEAR(mb[1], -20, 1.5);
  EXPECT_NEAR(g.weight(0), 0.5, 0.05);

  // OpenCV EM on the same samples, same K: its log-likelihood at test points.
  cv::Mat d64;
  data.convertTo(d64, CV_64F);
  auto em = cv::ml::EM::create();
  em->setClustersNumber(2);
  em->setCovarianceMatrixType(cv::ml::EM::COV_MAT_GENERIC);
  em->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 1e-3));
  em->trainEM(d64);
  for (int i = 0; i < 10; ++i) {
    const cv::Vec3f x(rng.uniform(25, 65), rng.uniform(-25, 10), rng.uniform(0, 35));
    const cv::Mat s = (cv::Mat_<double>(1, 3) << x[0], x[1], x[2]);
    const double theirs = em->predict2(s, cv::noArray())[0];
    // Both models come from EM on the same data; with well-separated clusters they converge to
    // the same optimum up to EM's stopping tolerance.
    EXPECT_NEAR(g.logLikelihood(x), theirs, 0.05 * std::abs(theirs) + 0.1);
  }
}

// mop's EM and cv::ml::EM (the peer) start from the same k-means++ partition and run the same
// steps: on seeded mixtures, for full and diagonal covariances and several K and seeds, they
// must give the same weights, means and covariances up to rounding, and so the same
// likelihoods. (Spherical components are left out: OpenCV 4.6 counts log σ² once in log|Σ_k|
// instead of three times, so its E step weighs spherical components differently.)
TEST(ColorGmm, MopEmMatchesOpenCvEm) {
  Rng rng(31);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(2, -1, 1).normalized()).matrix();
  std::vector<cv::Mat> parts = {gaussianSamples(rng, 90, {60, 5, 5}, {6, 3, 2}, R),
                                gaussianSamples(rng, 60, {30, -20, 30}, {4, 5, 3}, R),
                                gaussianSamples(rng, 50, {45, 10, -15}, {9, 2, 4}, R)};
  cv::Mat data;
  cv::vconcat(parts, data);
  int compared = 0;
  for (CovarianceShape shape : {CovarianceShape::kFull, CovarianceShape::kDiagonal})
    for (int k : {2, 3, 5})
      for (std::uint64_t seed : {1u, 2u, 3u}) {
        ColorGmmOptions a;
        a.components = k;
        a.covariance = shape;
        a.min_variance = 0;
        ColorGmmOptions b = a;
        b.trainer = GmmTrainer::kOpenCv;
        SCOPED_TRACE("shape " + std::to_string(static_cast<int>(shape)) + " K " +
                     std::to_string(k) + " seed " + std::to_string(seed));
        const ColorGmm ours = ColorGmm::train(data, a, seed), peer = ColorGmm::train(data, b, seed);
        ASSERT_EQ(ours.components(), peer.components()) << "K " << k << " seed " << seed;
        for (int c = 0; c < ours.components(); ++c) {
          EXPECT_NEAR(ours.weight(c), peer.weight(c), 1e-6);
          for (int d = 0; d < 3; ++d) EXPECT_NEAR(ours.mean(c)[d], peer.mean(c)[d], 1e-5);
          for (int r = 0; r < 3; ++r)
            for (int d = 0; d < 3; ++d)
              EXPECT_NEAR(ours.covariance(c)(r, d), peer.covariance(c)(r, d),
                          1e-5 * (1 + std::abs(peer.covariance(c)(r, d))));
        }
        for (int i = 0; i < data.rows; i += 17) {
          const cv::Vec3f x(data.at<float>(i, 0), data.at<float>(i, 1), data.at<float>(i, 2));
          EXPECT_NEAR(ours.logLikelihood(x), peer.logLikelihood(x), 1e-6);
        }
        ++compared;
      }
  EXPECT_EQ(compared, 18);
}

// Two constructed colour distributions (a reddish object, a greyish-blue background): the
// per-pixel likelihood ratio of models trained on each separates held-out samples almost as
// well as the true densities do (Bayes classifier).
TEST(ColorGmm, SeparatesTwoColourDistributions) {
  Rng rng(21);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  auto draw = [&](int n, bool obj) {
    // Object: two clusters (a two-coloured print); background: three clusters.
    cv::Mat out;
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d mu, sd;
      if (obj) {
        const bool k = rng.bernoulli(0.6);
        mu = k ? Eigen::Vector3d(55, 45, 30) : Eigen::Vector3d(70, 20, 60);
        sd = Eigen::Vector3d(8, 6, 6);
      } else {
        const int k = static_cast<int>(rng.uniformInt(0, 2));
        mu = k == 0 ? Eigen::Vector3d(40, 0, -10)
                    : (k == 1 ? Eigen::Vector3d(75, 2, 5) : Eigen::Vector3d(55, 10, 15));
        sd = Eigen::Vector3d(10, 4, 5);
      }
      out.push_back(gaussianSamples(rng, 1, mu, sd, I));
    }
    return out;
  };
  const cv::Mat obj_train = draw(800, true), bg_train = draw(1500, false);
  ColorGmmOptions oo;
  oo.components = 3;
  ColorGmmOptions bo;
  bo.components = 5;
  const ColorGmm go = ColorGmm::train(obj_train, oo, 1), gb = ColorGmm::train(bg_train, bo, 2);
  int correct = 0, total = 0;
  for (int i = 0; i < 2000; ++i) {
    const bool obj = i % 2 == 0;
    const cv::Mat s = draw(1, obj);
    const cv::Vec3f x(s.at<float>(0, 0), s.at<float>(0, 1), s.at<float>(0, 2));
    const bool says_obj = go.logLikelihood(x) > gb.logLikelihood(x);
    correct += says_obj == obj;
    ++total;
  }
  // The Bayes classifier with the true densities on fresh samples is the reference; the
  // trained models must come within a few percent of its accuracy.
  int bayes_correct = 0;
  auto logMix = [&](const Eigen::Vector3d& x, bool obj) {
    auto ln = [&](const Eigen::Vector3d& mu, const Eigen::Vector3d& sd) {
      return std::exp(logNormal(x, mu, sd.cwiseAbs2().asDiagonal().toDenseMatrix()));
    };
    if (obj) return std::log(0.6 * ln({55, 45, 30}, {8, 6, 6}) + 0.4 * ln({70, 20, 60}, {8, 6, 6}));
    return std::log(
        (ln({40, 0, -10}, {10, 4, 5}) + ln({75, 2, 5}, {10, 4, 5}) + ln({55, 10, 15}, {10, 4, 5})) /
        3);
  };
  for (int i = 0; i < 2000; ++i) {
    const bool obj = i % 2 == 0;
    const cv::Mat s = draw(1, obj);
    const Eigen::Vector3d x(s.at<float>(0, 0), s.at<float>(0, 1), s.at<float>(0, 2));
    bayes_correct += (logMix(x, true) > logMix(x, false)) == obj;
  }
  const double acc = double(correct) / total, bayes = bayes_correct / 2000.0;
  EXPECT_GT(acc, 0.9);
  EXPECT_GT(acc, bayes - 0.03) << "trained " << acc << " vs Bayes " << bayes;
}

TEST(ColorGmm, SameSeedSameModel) {
  Rng rng(4);
  cv::Mat data = gaussianSamples(rng, 500, {50, 0, 0}, {10, 10, 10}, Eigen::Matrix3d::Identity());
  ColorGmmOptions opt;
  opt.components = 4;
  const ColorGmm a = ColorGmm::train(data, opt, 7), b = ColorGmm::train(data, opt, 7);
  ASSERT_EQ(a.components(), b.components());
  for (int k = 0; k < a.components(); ++k) {
    EXPECT_EQ(a.weight(k), b.weight(k));
    EXPECT_EQ(a.mean(k), b.mean(k));
  }
}

// Flat colour (one value, zero variance) and fewer samples than components still give a
// finite model thanks to min_variance; its density peaks at the colour.
TEST(ColorGmm, DegenerateSamplesGiveFiniteModel) {
  cv::Mat flat(200, 3, CV_32F, cv::Scalar(42.0f));
  ColorGmmOptions opt;
  opt.components = 5;
  const ColorGmm g = ColorGmm::train(flat, opt, 1);
  ASSERT_FALSE(g.empty());
  const double at = g.logLikelihood(cv::Vec3f(42, 42, 42));
  const double off = g.logLikelihood(cv::Vec3f(52, 42, 42));
  EXPECT_TRUE(std::isfinite(at));
  EXPECT_GT(at, off);
  cv::Mat two = (cv::Mat_<float>(2, 3) << 10, 0, 0, 20, 0, 0);
  const ColorGmm g2 = ColorGmm::train(two, opt, 1);
  EXPECT_LE(g2.components(), 2);
  EXPECT_TRUE(std::isfinite(g2.logLikelihood(cv::Vec3f(15, 0, 0))));
}

TEST(ColorGmm, BadInputIsAClearError) {
  ColorGmmOptions opt;
  EXPECT_THROW(ColorGmm::train(cv::Mat(), opt, 0), DataError);
  EXPECT_THROW(ColorGmm::train(cv::Mat::zeros(10, 2, CV_32F), opt, 0), DataError);
  EXPECT_THROW(ColorGmm::train(cv::Mat::zeros(10, 3, CV_8U), opt, 0), DataError);
  cv::Mat nan = cv::Mat::zeros(10, 3, CV_32F);
  nan.at<float>(3, 1) = std::nanf("");
  EXPECT_THROW(ColorGmm::train(nan, opt, 0), DataError);
  ColorGmmOptions bad;
  bad.components = 0;
  try {
    bad.validate();
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("ColorGmmOptions.components"), std::string::npos);
  }
  EXPECT_THROW(ColorGmm().logLikelihood(cv::Vec3f(0, 0, 0)), DataError);
  EXPECT_THROW(bgrToLab(cv::Mat::zeros(3, 3, CV_8UC1)), DataError);
  EXPECT_THROW(ColorGmm::fromParameters({0.5, 0.4}, {cv::Vec3d(), cv::Vec3d()},
                                        {cv::Matx33d::eye(), cv::Matx33d::eye()}),
               InvalidArgument);
}

// Our L*a*b* conversion agrees with OpenCV's float conversion (to 8-bit quantisation).
TEST(ColorGmm, LabConversionMatchesOpenCvFloat) {
  cv::Mat bgr(8, 8, CV_8UC3);
  cv::randu(bgr, 0, 256);
  const cv::Mat lab = bgrToLab(bgr);
  cv::Mat f, ref;
  bgr.convertTo(f, CV_32FC3, 1.0 / 255);
  cv::cvtColor(f, ref, cv::COLOR_BGR2Lab);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(lab.at<cv::Vec3f>(y, x)[c], ref.at<cv::Vec3f>(y, x)[c], 1.5);
}
