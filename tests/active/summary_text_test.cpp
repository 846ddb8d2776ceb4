// The chapter-3 commands' text and summaries, written by the result types (world.hpp, viz.hpp,
// speed.hpp) and the trials' options from the recogniser's settings.

#include <gtest/gtest.h>

#include "mop/active/speed.hpp"
#include "mop/active/viz.hpp"
#include "mop/active/world.hpp"

using namespace mop;
using namespace mop::active;

TEST(SummaryText, ActiveExperimentALinePerCondition) {
  ActiveExperimentResult r;
  r.iterations = 2;
  ConditionResult c;
  c.name = "pf+planned";
  c.accuracy = {0.5, 0.75};
  c.mean_entropy = {1.0, 0.25};
  c.log_loss = {0.7, 0.125};
  c.calibration.confident_trials = 3;
  c.calibration.confident_accuracy = 1;
  r.conditions = {c};
  EXPECT_EQ(r.summaryText(),
            "pf+planned: accuracy after 2 iterations 0.75, entropy 0.25, log loss 0.125 "
            "(confident 3 trials, 1 right)\n");
}

TEST(SummaryText, RotationSummaryAndVtmLines) {
  RotationExperimentResult r;
  r.names = {"a", "b"};
  r.offsets_deg = {0, 30};
  r.accuracy = {{"pf+planned", {1.0, 0.5}}};
  r.calibration = {{"pf+planned", {Calibration{}, Calibration{}}}};
  const Json s = r.summaryJson("box");
  EXPECT_EQ(s["world"], "box");
  EXPECT_EQ(s["objects"], 2);
  EXPECT_EQ(s["offsets_deg"], (Json{0.0, 30.0}));
  EXPECT_EQ(s["conditions"], r.toJson()["conditions"]);

  VtmExperimentResult v;
  v.offsets = {{0, 0.9375, {}}, {30, 0.5, {}}};
  EXPECT_EQ(v.summaryText(), "offset 0 deg: accuracy 0.9375\noffset 30 deg: accuracy 0.5\n");
}

TEST(SummaryText, TrialViewsThenTheDecision) {
  TrialRecord t;
  t.object = "cup";
  t.decision = "box";
  t.steps = {{10, 200, "cup", 0.5, {}}, {20.5, 180, "box", 0.125, {}}};
  EXPECT_EQ(t.summaryText(),
            "view 0: theta 10 phi 200 -> cup (entropy 0.5)\n"
            "view 1: theta 20.5 phi 180 -> box (entropy 0.125)\n"
            "decision: box (wrong)\n");
  t.decision = "cup";
  EXPECT_NE(t.summaryText().find("decision: cup (correct)"), std::string::npos);
}

TEST(SummaryText, SpeedTableHasAHeaderAndARowPerCount) {
  SpeedReport r;
  r.rows = {{24, 1.5, 2.25, 3.125, 188, 6.4, 0}, {100, 10, 20, 30, 188, 25.5, 0}};
  EXPECT_EQ(r.table(),
            " objects  update ms  variance ms   entropy ms candidates  memory MB\n"
            "      24      1.500        2.250        3.125        188        6.4\n"
            "     100     10.000       20.000       30.000        188       25.5\n");
}

TEST(SummaryText, ExperimentOptionsCarryTheSettings) {
  RecognizerSettings s;
  s.knn_k = 5;
  s.stop_entropy = 0.2;
  s.boost_views = 3;
  s.criterion = "variance";
  const ActiveExperimentOptions o = experimentOptions(s, 4, 7);
  EXPECT_EQ(o.trials_per_object, 4);
  EXPECT_EQ(o.iterations, 7);
  EXPECT_EQ(o.knn_k, 5);
  EXPECT_DOUBLE_EQ(o.stop_entropy, 0.2);
  EXPECT_EQ(o.boost_views, 3);
  EXPECT_EQ(o.planner.criterion, s.planner().criterion);
  EXPECT_EQ(o.filter.particles_per_object, s.filter().particles_per_object);
}
