// The rendered in-hand environment: proprioception, arm control through the viewpoint table,
// and colour-histogram observations of the segmented object, checked against the rig's own
// ground truth (true joints, true viewpoint, rendered object mask) and colour science.

#include "mop/active/sim_environment.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>

#include "mop/active/world.hpp"
#include "mop/core/error.hpp"
#include "mop/sim/inhand_presets.hpp"

using namespace mop;
using namespace mop::active;

namespace {

sim::ObjectSet boxesSubset(const std::vector<std::string>& names) {
  sim::ObjectSet all = sim::loadInHandPreset("boxes24");
  sim::ObjectSet s;
  s.name = "boxes24-subset";
  for (const auto& n : names) s.objects.push_back(all.find(n));
  return s;
}

SimEnvironmentOptions quickOptions() {
  SimEnvironmentOptions o;
  o.table_samples = 4000;
  return o;
}

// a* coordinate (bin index along a*) of the histogram's heaviest bin.
int peakABin(const Eigen::VectorXf& h, int bins) {
  Eigen::Index i = 0;
  h.maxCoeff(&i);
  return static_cast<int>(i) / bins;
}
int peakBBin(const Eigen::VectorXf& h, int bins) {
  Eigen::Index i = 0;
  h.maxCoeff(&i);
  return static_cast<int>(i) % bins;
}

}  // namespace

TEST(SimInHandEnvironment, WithoutEncoderNoiseMeasuredViewpointIsTheTrueOne) {
  SimEnvironmentOptions o = quickOptions();
  o.encoder_noise_deg = 0.0;
  SimInHandEnvironment env(boxesSubset({"box_red"}), o);
  env.reset(0, 7);
  EXPECT_LT(angleBetween(env.measuredViewpoint(), env.trueViewpoint()), 1e-9);
  EXPECT_TRUE(env.reachable().contains(env.measuredViewpoint()) ||
              angleBetween(env.reachable().clamp(env.measuredViewpoint()),
                           env.measuredViewpoint()) < deg2rad(5));
}

TEST(SimInHandEnvironment, ArmReachesTargetViewpointsAndEncoderNoiseStaysSmall) {
  SimEnvironmentOptions o = quickOptions();
  o.encoder_noise_deg = 0.5;
  SimInHandEnvironment env(boxesSubset({"box_red"}), o);
  env.reset(0, 3);
  Rng rng(5);
  double err_sum = 0, noise_sum = 0;
  const int n = 20;
  for (int i = 0; i < n; ++i) {
    const Viewpoint target = env.reachable().sample(rng);
    env.moveTo(target);
    err_sum += angleBetween(env.trueViewpoint(), target);
    noise_sum += angleBetween(env.trueViewpoint(), env.measuredViewpoint());
  }
  // The table solves to ~0.2 deg (docs/sim-inhand.md); 4000 samples give a few degrees.
  EXPECT_LT(err_sum / n, deg2rad(6));
  // 0.5 deg per joint over ten joints moves the believed viewpoint by a few degrees at most.
  EXPECT_GT(noise_sum / n, 0.0);
  EXPECT_LT(noise_sum / n, deg2rad(5));
}

TEST(SimInHandEnvironment, ObservationIsTheColourOfTheSegmentedObject) {
  SimEnvironmentOptions o = quickOptions();
  SimInHandEnvironment env(boxesSubset({"box_red", "box_yellow", "box_blue"}), o);
  const int bins = o.histogram_bins;
  std::vector<Eigen::VectorXf> h;
  for (int k = 0; k < 3; ++k) {
    env.reset(k, 11 + k);
    h.push_back(env.observe());
    // √h by default: unit Euclidean norm (the histogram sums to 1).
    EXPECT_NEAR(h.back().squaredNorm(), 1.0f, 1e-4f);
    EXPECT_GT(env.lastObjectPixels(), 200);
    EXPECT_GT(env.lastMaskIoU(), 0.7) << env.objectNames()[k];
  }
  // CIE L*a*b*: red has a* > 0 (towards the top a*-bins), yellow b* >> 0 with a* near 0,
  // blue b* < 0. Compare the histogram peaks, not absolute bins.
  EXPECT_GT(peakABin(h[0], bins), peakABin(h[1], bins));  // red is redder than yellow
  EXPECT_GT(peakBBin(h[1], bins), peakBBin(h[2], bins));  // yellow is yellower than blue
  EXPECT_LT(peakBBin(h[2], bins), bins / 2);              // blue: b* < 0
}

TEST(SimInHandEnvironment, TruthMaskModeAndSameSeedSameObservation) {
  SimEnvironmentOptions o = quickOptions();
  o.segment = false;
  SimInHandEnvironment a(boxesSubset({"box_blue"}), o), b(boxesSubset({"box_blue"}), o);
  a.reset(0, 21);
  b.reset(0, 21);
  const Eigen::VectorXf ha = a.observe(), hb = b.observe();
  EXPECT_EQ(ha, hb);
  EXPECT_DOUBLE_EQ(a.lastMaskIoU(), 1.0);
}

TEST(SimInHandEnvironment, BadUseIsAClearError) {
  SimInHandEnvironment env(boxesSubset({"box_red"}), quickOptions());
  EXPECT_THROW(env.observe(), DataError);  // nothing in the hand yet
  EXPECT_THROW(env.reset(1, 0), InvalidArgument);
  env.reset(0, 0);
  EXPECT_THROW(env.moveJoints(Eigen::VectorXd::Zero(3)), InvalidArgument);
  SimEnvironmentOptions bad = quickOptions();
  bad.histogram_bins = 1;
  EXPECT_THROW(SimInHandEnvironment(boxesSubset({"box_red"}), bad), InvalidArgument);
  EXPECT_THROW(SimInHandEnvironment(sim::ObjectSet{}, quickOptions()), InvalidArgument);
}

// The default segmenter (segment::extendedOptions()) against the earlier configuration (the
// dissertation's pipeline + self mask, inner box 0.35) on the same seeded views: masks at least
// as good on average (docs/segment.md: 0.92 against 0.83 mean IoU over 300 rig views).
TEST(SimInHandEnvironment, ExtendedSegmenterIsTheDefaultAndNoWorse) {
  SimEnvironmentOptions o = quickOptions();
  EXPECT_TRUE(o.extended_segmentation);
  auto meanIoU = [&](bool extended) {
    SimEnvironmentOptions x = o;
    x.extended_segmentation = extended;
    SimInHandEnvironment env(boxesSubset({"box_rgb", "box_gby", "box_byo"}), x);
    double sum = 0;
    for (int k = 0; k < 6; ++k) {
      env.reset(k % 3, 31 + k);
      env.observe();
      sum += env.lastMaskIoU();
    }
    return sum / 6;
  };
  const double extended = meanIoU(true), earlier = meanIoU(false);
  EXPECT_GE(extended, earlier - 0.02) << extended << " vs " << earlier;
  EXPECT_GT(extended, 0.8);
  WorldOptions w;
  w.kind = "sim";
  w.segmenter = "grabcut";
  try {
    w.validate();
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("WorldOptions.segmenter"), std::string::npos) << e.what();
  }
}
