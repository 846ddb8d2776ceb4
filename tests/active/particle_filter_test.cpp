#include "mop/active/particle_filter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mop/active/box_world.hpp"
#include "mop/active/gaussian_sampler.hpp"
#include "mop/core/error.hpp"

using namespace mop;
using namespace mop::active;

namespace {
struct World {
  BoxWorld world{24, 6, 2024};
  ViewRegion region;
  ObjectMemory memory = world.learn(80, region, 1);
};
}  // namespace

TEST(ParticleFilter, ConvergesToTheTrueObjectWithRandomActions) {
  World w;
  const ViewEstimateMap map(w.memory);
  int correct = 0, entropy_dropped = 0;
  const int trials = 24;
  for (int t = 0; t < trials; ++t) {
    BoxWorldEnvironment env(w.world, w.region, 0.01);
    env.reset(t, deriveSeed(77, t));
    ParticleFilterOptions o;
    o.seed = deriveSeed(78, t);
    ParticleFilter pf(map, o);
    pf.initialize(env.observe());
    const double h0 = pf.entropy();
    Rng rng(deriveSeed(79, t));
    for (int i = 0; i < 12; ++i) {
      const Viewpoint before = env.measuredViewpoint();
      env.moveTo(w.region.sample(rng));
      const Viewpoint after = env.measuredViewpoint();
      pf.update(after.theta - before.theta, wrapAngle(after.phi - before.phi), env.observe());
    }
    const Eigen::VectorXd p = pf.objectProbabilities();
    EXPECT_NEAR(p.sum(), 1.0, 1e-9);
    if (pf.mostProbableObject() == t) ++correct;
    if (pf.entropy() < h0) ++entropy_dropped;
  }
  EXPECT_GE(correct, trials * 0.85) << correct << "/" << trials;
  EXPECT_GE(entropy_dropped, trials * 0.9);
}

TEST(ParticleFilter, RejectsWrongDimensionsAndKeepsWeightsNormalised) {
  World w;
  const ViewEstimateMap map(w.memory);
  ParticleFilter pf(map);
  EXPECT_THROW(pf.initialize(Eigen::VectorXf::Zero(3)), DataError);
  pf.initialize(w.world.observe(0, {0.5, 3.5}));
  EXPECT_EQ(pf.particles().size(), static_cast<std::size_t>(150 * 24));
  pf.update(0.1, 0.0, w.world.observe(0, {0.6, 3.5}));
  double s = 0;
  for (const auto& p : pf.particles()) s += p.weight;
  EXPECT_NEAR(s, 1.0, 1e-9);
  ParticleFilterOptions bad;
  bad.likelihood_sigma = -1;
  EXPECT_THROW(ParticleFilter(map, bad), InvalidArgument);
  EXPECT_DOUBLE_EQ(entropyOf(Eigen::Vector2d(0.5, 0.5)), std::log(2.0));
  EXPECT_DOUBLE_EQ(entropyOf(Eigen::Vector2d(1.0, 0.0)), 0.0);
}

TEST(AppearanceClusters, FavourObjectsThatShowTheObservedColours) {
  // Two objects of one colour each and one mixed: an observation of pure colour 0 must favour
  // the single-colour object 0.
  std::vector<BoxWorldObject> objs(3);
  objs[0].side_colors = {0, 0, 0, 0, 0, 0};
  objs[1].side_colors = {1, 1, 1, 1, 1, 1};
  objs[2].side_colors = {0, 1, 2, 3, 2, 1};
  const BoxWorld world(objs, 4);
  const ObjectMemory mem = world.learn(40, ViewRegion{}, 3);
  AppearanceClusterOptions o;
  o.clusters = 6;
  const AppearanceClusters clusters(mem, o);
  const Eigen::VectorXd p = clusters.objectProbabilities(world.observe(0, {0.7, 3.6}));
  EXPECT_NEAR(p.sum(), 1.0, 1e-12);
  EXPECT_GT(p[0], p[1]);
  EXPECT_GT(p[0], p[2]);
}

TEST(KnnRecognizer, VotesForTheObjectWhoseKeyframesAreSeen) {
  World w;
  KnnRecognizer knn(w.memory, 3);
  for (int i = 0; i < 5; ++i) knn.observe(w.memory.objects()[7].keyframes[i].feature);
  EXPECT_EQ(knn.mostProbableObject(), 7);
  const Eigen::VectorXd p = knn.objectProbabilities();
  EXPECT_NEAR(p.sum(), 1.0, 1e-12);
  EXPECT_GT(p.minCoeff(), 0.0);
}

TEST(ObservationSpread, LearnedWidthMatchesTheSpreadOfAWorldWithKnownNoise) {
  // Keyframes observed with per-bin noise; the width learned by leave-one-out must match the
  // distance between fresh observations (same noise) and V_est at their true viewpoints.
  for (double noise : {0.02, 0.05}) {
    const BoxWorld world(12, 6, 31);
    const ViewRegion region;
    const ObjectMemory memory = world.learn(150, region, 4, noise);
    const ViewEstimateMap map(memory);
    Rng rng(9);
    double sum = 0;
    const int n = 3000;
    for (int i = 0; i < n; ++i) {
      const int o = static_cast<int>(rng.uniformInt(0, world.objectCount() - 1));
      const Viewpoint v = region.sample(rng);
      const Eigen::VectorXf z = world.observe(o, v, noise, &rng);
      sum += map.squaredDistance(o, v, z);
    }
    const double measured = std::sqrt(sum / n);
    const double learned = map.observationSpread().rms;
    EXPECT_EQ(map.observationSpread().samples, 12 * 150);
    EXPECT_NEAR(learned / measured, 1.0, 0.25)
        << "noise " << noise << ": learned " << learned << ", measured " << measured;
    // A filter left at likelihood_sigma = 0 uses it (interpolated-view model) or the mixture's.
    ParticleFilterOptions po;
    po.observation = ObservationModel::kInterpolatedView;
    po.tail_dof = 0;  // Gaussian: the width is the rms
    EXPECT_DOUBLE_EQ(ParticleFilter(map, po).sigma(), learned);
    const ParticleFilter learned_tail(map);
    EXPECT_DOUBLE_EQ(learned_tail.sigma(), map.mixtureSpread().scale(learned_tail.tailDof()));
    // The mixture's width: fresh observations against their nearest keyframe within the
    // neighbourhood of the true viewpoint.
    double msum = 0;
    const double radius = ViewEstimateOptions{}.neighbourhood;
    for (int i = 0; i < 600; ++i) {
      const int o = static_cast<int>(rng.uniformInt(0, world.objectCount() - 1));
      const Viewpoint v = region.sample(rng);
      const Eigen::VectorXf z = world.observe(o, v, noise, &rng);
      double best = 1e300;
      for (const auto& kf : memory.objects()[o].keyframes)
        if (angleBetween(kf.viewpoint, v) <= radius)
          best = std::min(best, static_cast<double>((kf.feature - z).squaredNorm()));
      msum += best;
    }
    EXPECT_NEAR(map.mixtureSpread().rms / std::sqrt(msum / 600), 1.0, 0.25) << "noise " << noise;
  }
}

TEST(ObservationSpread, StudentScaleIsRecoveredFromSamples) {
  // |t_ν| σ0 samples (t = N / √(χ²_ν / ν)); the fitted scale must recover σ0, and the
  // Gaussian case (ν = 0) is the rms.
  Rng rng(21);
  for (double nu : {2.0, 3.0, 6.0}) {
    ObservationSpread s;
    const double sigma0 = 0.07;
    double sum2 = 0;
    for (int i = 0; i < 20000; ++i) {
      double chi2 = 0;
      for (int k = 0; k < static_cast<int>(nu); ++k) chi2 += std::pow(rng.normal(), 2);
      const double d = std::abs(sigma0 * rng.normal() / std::sqrt(chi2 / nu));
      s.distances.push_back(static_cast<float>(d));
      sum2 += d * d;
    }
    s.rms = std::sqrt(sum2 / s.distances.size());
    EXPECT_NEAR(s.scale(nu) / sigma0, 1.0, 0.05) << "nu " << nu;
    EXPECT_DOUBLE_EQ(s.scale(0), s.rms);
  }
}

namespace {
// n samples of |t_ν| σ0 (t = N / √(χ²_ν / ν), integer ν), or of |N| σ0 for ν = 0.
ObservationSpread halfStudentSamples(Rng& rng, int nu, double sigma0, int n) {
  ObservationSpread s;
  for (int i = 0; i < n; ++i) {
    double chi2 = 0;
    for (int k = 0; k < nu; ++k) chi2 += std::pow(rng.normal(), 2);
    const double t = nu > 0 ? rng.normal() / std::sqrt(chi2 / nu) : rng.normal();
    s.distances.push_back(static_cast<float>(std::abs(sigma0 * t)));
  }
  return s;
}
}  // namespace

TEST(ObservationSpread, LogLikelihoodIsANormalisedDensityOverTheDistance) {
  // exp(logLikelihood) of a single distance, integrated over d in [0, ∞), is 1 for every tail.
  ObservationSpread one;
  one.distances = {0.0f};
  const double sigma = 0.2;
  for (double nu : {0.0, 0.5, 1.0, 1.5, 3.0, 30.0}) {
    // d = σ tan(u) maps [0, π/2) onto [0, ∞); dd = σ / cos²(u) du.
    double integral = 0;
    const int steps = 200000;
    for (int i = 0; i < steps; ++i) {
      const double u = (i + 0.5) * (kPi / 2) / steps;
      one.distances[0] = static_cast<float>(sigma * std::tan(u));
      if (!std::isfinite(one.distances[0])) continue;
      integral += std::exp(one.logLikelihood(nu, sigma)) * sigma / std::pow(std::cos(u), 2) *
                  (kPi / 2) / steps;
    }
    EXPECT_NEAR(integral, 1.0, 2e-3) << "nu " << nu;
  }
  EXPECT_THROW(one.logLikelihood(1.0, 0.0), InvalidArgument);
}

TEST(ObservationSpread, FittedTailIsTheTailOfTheSamples) {
  // Distances drawn from a half-Student-t (ν = 1, 3) or a half-normal: the profile-likelihood
  // fit over the default candidates names the tail they were drawn with (for the half-normal the
  // lightest candidate, 30).
  Rng rng(33);
  const auto& candidates = defaultTailDofCandidates();
  for (int nu : {1, 3}) {
    const ObservationSpread s = halfStudentSamples(rng, nu, 0.05, 20000);
    EXPECT_EQ(s.fitTailDof(candidates), static_cast<double>(nu)) << "nu " << nu;
  }
  const ObservationSpread g = halfStudentSamples(rng, 0, 0.05, 20000);
  const double fitted = g.fitTailDof(candidates);
  EXPECT_TRUE(fitted == 0 || fitted >= 30) << fitted;
  ObservationSpread empty;
  EXPECT_THROW(empty.fitTailDof(candidates), InvalidArgument);
  EXPECT_THROW(g.fitTailDof({}), InvalidArgument);
  EXPECT_THROW(g.fitTailDof({-2.0}), InvalidArgument);
}

TEST(ParticleFilter, LearnedTailIsTheFitOnTheMemorysOwnDistances) {
  World w;
  const ViewEstimateMap map(w.memory);
  ParticleFilterOptions o;
  o.tail_dof = ParticleFilterOptions::kLearnedTailDof;
  const ParticleFilter pf(map, o);
  const double nu =
      o.learned_tail_scale * map.mixtureSpread().fitTailDof(defaultTailDofCandidates());
  EXPECT_EQ(pf.tailDof(), nu);
  EXPECT_GT(nu, 0.0);  // never Gaussian
  EXPECT_DOUBLE_EQ(pf.sigma(), map.mixtureSpread().scale(nu));
  // A given tail is used as given.
  o.tail_dof = 7.5;
  EXPECT_EQ(ParticleFilter(map, o).tailDof(), 7.5);
  o.tail_dof = -2;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o.tail_dof = ParticleFilterOptions::kLearnedTailDof;
  o.learned_tail_scale = 0;
  EXPECT_THROW(o.validate(), InvalidArgument);
}

TEST(ObservationSpread, GrowsWithTheNoiseOfTheWorld) {
  const BoxWorld world(8, 6, 5);
  double last = 0;
  for (double noise : {0.0, 0.02, 0.05, 0.1}) {
    const double s = estimateObservationSpread(world.learn(100, ViewRegion{}, 2, noise)).rms;
    EXPECT_GT(s, last) << "noise " << noise;
    last = s;
  }
}

TEST(ParticleFilter, RecoversAnObjectWhoseParticlesWereAllLost) {
  // The true object's hypotheses are removed by views of another object (a bad segmentation,
  // say); then the true object is seen. Re-drawing a share of the belief brings it back; with
  // re-drawing off it cannot come back.
  World w;
  const ViewEstimateMap map(w.memory);
  const int truth = 5, other = 11;
  for (double redraw : {0.02, 0.0}) {
    ParticleFilterOptions o;
    o.redraw_fraction = redraw;
    o.seed = 3;
    ParticleFilter pf(map, o);
    Rng rng(4);
    Viewpoint v = w.region.sample(rng);
    pf.initialize(w.world.observe(other, v));
    for (int i = 0; i < 6; ++i) pf.update(0, 0, w.world.observe(other, v));
    int left = 0;
    for (const auto& p : pf.particles()) left += p.object == truth ? 1 : 0;
    if (redraw == 0) {
      EXPECT_EQ(left, 0) << "the test needs the true object's particles gone";
    }
    for (int i = 0; i < 12; ++i) {
      const Viewpoint next = w.region.sample(rng);
      pf.update(next.theta - v.theta, wrapAngle(next.phi - v.phi),
                w.world.observe(truth, next, 0.01, &rng));
      v = next;
    }
    if (redraw > 0) {
      EXPECT_EQ(pf.mostProbableObject(), truth) << "P(truth) " << pf.objectProbabilities()[truth];
    } else {
      EXPECT_NE(pf.mostProbableObject(), truth);
    }
  }
}

TEST(ParticleFilter, OutsideTheRegionIsNeverMoreLikelyThanInside) {
  World w;
  const ViewEstimateMap map(w.memory);
  const ParticleFilter pf(map);
  const Eigen::VectorXf z = w.world.observe(0, {0.5, 3.5});
  const double outside = pf.likelihood(0, {0.5, 0.0}, z);  // φ = 0 is outside 160..270°
  Rng rng(2);
  for (int i = 0; i < 500; ++i) {
    const int o = static_cast<int>(rng.uniformInt(0, 23));
    EXPECT_GE(pf.likelihood(o, w.region.sample(rng), z), outside);
  }
  // The heavy tail: a view far from every hypothesis still leaves likelihood ratios bounded
  // polynomially (Student-t), far wider than a Gaussian of the same width.
  EXPECT_GT(pf.likelihoodOfDistance(6 * pf.sigma()) / pf.likelihoodOfDistance(3 * pf.sigma()),
            std::exp(-0.5 * (36 - 9)) * 1e4);
}

TEST(ParticleFilter, StudentTLikelihoodMatchesItsDensityForEveryTail) {
  // (1 + d²/(νσ²))^(−(ν+1)/2), the Student-t kernel, for the tails with their own code path
  // (1, 1.5, 2.5, 3, 5, 15) and others; ν = 0 is the Gaussian exp(−d²/(2σ²)).
  World w;
  const ViewEstimateMap map(w.memory);
  for (double nu : {0.0, 1.0, 1.5, 2.0, 2.5, 3.0, 5.0, 7.5, 15.0}) {
    ParticleFilterOptions o;
    o.tail_dof = nu;
    const ParticleFilter pf(map, o);
    const double s = pf.sigma();
    for (double d : {0.0, 0.3 * s, s, 2.5 * s, 10 * s}) {
      const double expect = nu > 0 ? std::pow(1 + d * d / (nu * s * s), -0.5 * (nu + 1))
                                   : std::exp(-0.5 * d * d / (s * s));
      EXPECT_NEAR(pf.likelihoodOfDistance(d), expect, 1e-12 * std::max(1.0, expect)) << nu;
    }
  }
}

TEST(ViewRegion, GrownWidensEverySideWithinTheSphere) {
  const ViewRegion r;  // θ 0…90°, φ 160…270°
  const ViewRegion g = r.grown(deg2rad(20));
  EXPECT_DOUBLE_EQ(g.theta_min, 0.0);  // θ cannot go below the pole
  EXPECT_NEAR(g.theta_max, deg2rad(110), 1e-12);
  EXPECT_NEAR(g.phi_min, deg2rad(140), 1e-12);
  EXPECT_NEAR(g.phi_max, deg2rad(290), 1e-12);
  EXPECT_TRUE(g.contains({deg2rad(100), deg2rad(285)}));
  EXPECT_FALSE(g.contains({deg2rad(100), deg2rad(295)}));
  // A φ span near 2π grows only up to the full circle.
  ViewRegion wide;
  wide.phi_min = 0;
  wide.phi_max = deg2rad(350);
  const ViewRegion gw = wide.grown(deg2rad(20));
  EXPECT_NEAR(gw.phi_max - gw.phi_min, 2 * kPi, 1e-12);
  EXPECT_EQ(r.grown(0).phi_min, r.phi_min);
}

// With outside_margin, a hypothesis just outside the learned region is rated as the nearest
// edge of the region (the map clamps), one farther out still gets outside_distance; without it
// both get outside_distance.
TEST(ParticleFilter, OutsideMarginRatesNearHypothesesByTheEdge) {
  World w;
  const ViewEstimateMap map(w.memory);
  ParticleFilterOptions o;
  o.outside_margin = deg2rad(20);
  const ParticleFilter near_edge(map, o), plain(map);
  const Eigen::VectorXf z = w.world.observe(3, {0.6, deg2rad(165)});
  const Viewpoint just_out{0.6, deg2rad(150)}, edge{0.6, deg2rad(160)}, far_out{0.6, deg2rad(100)};
  const double floor = plain.likelihoodOfDistance(o.outside_distance);
  EXPECT_TRUE(near_edge.rates(just_out));
  EXPECT_FALSE(near_edge.rates(far_out));
  EXPECT_FALSE(plain.rates(just_out));
  for (int obj = 0; obj < 24; ++obj) {
    EXPECT_DOUBLE_EQ(near_edge.likelihood(obj, just_out, z), near_edge.likelihood(obj, edge, z));
    EXPECT_DOUBLE_EQ(near_edge.likelihood(obj, far_out, z), floor);
    EXPECT_DOUBLE_EQ(plain.likelihood(obj, just_out, z), floor);
  }
  // The true object, seen near the edge, is more likely there than the floor.
  EXPECT_GT(near_edge.likelihood(3, just_out, z), 10 * floor);
  o.outside_margin = -1;
  EXPECT_THROW(o.validate(), InvalidArgument);
}

TEST(ParticleFilter, ResamplingByTheCurrentLikelihoodKeepsThePosterior) {
  // Importance-corrected resampling (the default) estimates the same object posterior as
  // textbook SIR; the printed algorithm (each view counted twice) is more extreme than both.
  World w;
  const ViewEstimateMap map(w.memory);
  Rng rng(8);
  const Viewpoint v = w.region.sample(rng);
  std::vector<Eigen::VectorXf> views;
  for (int i = 0; i < 3; ++i) views.push_back(w.world.observe(3, v, 0.03, &rng));
  auto run = [&](ResamplingScheme s, std::uint64_t seed) {
    ParticleFilterOptions o;
    o.resampling = s;
    o.redraw_fraction = 0;
    o.particles_per_object = 2000;
    o.motion_noise = 0;
    o.seed = seed;
    ParticleFilter pf(map, o);
    pf.initialize(views[0]);
    for (std::size_t i = 1; i < views.size(); ++i) pf.update(0, 0, views[i]);
    return pf.objectProbabilities();
  };
  Eigen::VectorXd a = Eigen::VectorXd::Zero(24), b = a, c = a;
  for (std::uint64_t s = 1; s <= 4; ++s) {
    a += run(ResamplingScheme::kCurrentLikelihood, s) / 4;
    b += run(ResamplingScheme::kPosterior, s) / 4;
    c += run(ResamplingScheme::kAsPrinted, s) / 4;
  }
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 0.05) << a.transpose() << "\n" << b.transpose();
  EXPECT_GT(c.maxCoeff(), a.maxCoeff());
  EXPECT_LT(entropyOf(c), entropyOf(a));
}

TEST(GaussianSampler, DrawsTheStandardNormal) {
  // Moments and tail shares against the normal distribution's (Φ(−1) = 0.1587, Φ(−2) = 0.0228,
  // Φ(−3) = 0.00135), over 10⁶ seeded samples.
  const GaussianSampler g;
  Rng rng(17);
  const int n = 1000000;
  double s = 0, s2 = 0, s4 = 0;
  int beyond1 = 0, beyond2 = 0, beyond3 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = g(rng);
    s += x;
    s2 += x * x;
    s4 += x * x * x * x;
    beyond1 += std::abs(x) > 1;
    beyond2 += std::abs(x) > 2;
    beyond3 += std::abs(x) > 3;
  }
  EXPECT_NEAR(s / n, 0.0, 0.005);
  EXPECT_NEAR(s2 / n, 1.0, 0.01);
  EXPECT_NEAR(s4 / n, 3.0, 0.05);  // kurtosis of the normal
  EXPECT_NEAR(beyond1 / double(n), 2 * 0.158655, 0.003);
  EXPECT_NEAR(beyond2 / double(n), 2 * 0.0227501, 0.001);
  EXPECT_NEAR(beyond3 / double(n), 2 * 0.0013499, 0.0003);
}
