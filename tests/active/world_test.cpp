// The chapter-3 experiments as library calls (world.hpp) on the analytic box world: the active,
// rotation and VTM experiments with their typed results, JSON, CSV and option checks.

#include "mop/active/world.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "mop/core/error.hpp"

using namespace mop;
using namespace mop::active;

namespace {

ProgressOptions quiet() {
  ProgressOptions p;
  p.quiet = true;
  return p;
}

struct SmallBoxWorld {
  InHandWorld world;
  ObjectMemory memory;
  SmallBoxWorld() : world(options()), memory(learnWorld(world, learning(), quiet())) {}
  static WorldOptions options() {
    WorldOptions o;
    o.kind = "box";
    o.objects = 4;
    o.seed = 3;
    return o;
  }
  static LearningOptions learning() {
    LearningOptions lo;
    lo.views = 40;
    lo.seed = 11;
    return lo;
  }
};

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace

TEST(ActiveWorld, ActiveExperimentResultsAndTheirFiles) {
  const SmallBoxWorld w;
  EXPECT_EQ(w.world.names().size(), 4u);
  EXPECT_EQ(w.memory.size(), 4u);
  ActiveExperimentOptions o;
  o.trials_per_object = 2;
  o.iterations = 3;
  o.conditions = {"pf+planned", "knn+random"};
  const ActiveExperimentResult r = runActiveExperiment(w.world, w.memory, o, quiet());
  ASSERT_EQ(r.conditions.size(), 2u);
  EXPECT_EQ(r.conditions[0].name, "pf+planned");
  EXPECT_EQ(r.trials_per_object, 2);
  EXPECT_EQ(r.keyframes, w.memory.keyframeCount());
  for (const auto& c : r.conditions) {
    ASSERT_EQ(c.accuracy.size(), 4u);  // the first view and 3 iterations
    for (double a : c.accuracy) {
      EXPECT_GE(a, 0.0);
      EXPECT_LE(a, 1.0);
    }
  }
  // The CSV: a header and one row per iteration; the first column counts, the others are the
  // conditions' accuracies.
  const std::string csv = r.curveCsv(false);
  EXPECT_EQ(lines(csv), 5u);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "iteration,pf+planned,knn+random");
  std::istringstream rows(csv);
  std::string row;
  std::getline(rows, row);
  for (int i = 0; std::getline(rows, row); ++i) {
    EXPECT_EQ(row.substr(0, row.find(',')), std::to_string(i));
    EXPECT_NEAR(std::stod(row.substr(row.find(',') + 1)), r.conditions[0].accuracy[i], 1e-6);
  }
  EXPECT_NE(r.curveCsv(true), csv);
  const Json s = r.summaryJson("box");
  EXPECT_EQ(s.at("world"), "box");
  EXPECT_EQ(s.at("objects"), 4);
  EXPECT_EQ(s.at("conditions").at("knn+random").at("final_accuracy").get<double>(),
            r.conditions[1].accuracy.back());
  EXPECT_TRUE(s.at("conditions").at("pf+planned").at("calibration").contains("confident_trials"));
  const Json j = r.toJson();
  EXPECT_EQ(j.at("format"), kActiveResultFormat);
  EXPECT_EQ(j.at("conditions").size(), 2u);
  // An unknown condition and impossible sizes are refused before any trial.
  o.conditions = {"pf+sideways"};
  EXPECT_THROW(runActiveExperiment(w.world, w.memory, o, quiet()), InvalidArgument);
  o.conditions.clear();
  o.iterations = 0;
  EXPECT_THROW(runActiveExperiment(w.world, w.memory, o, quiet()), InvalidArgument);
}

TEST(ActiveWorld, RotationAndVtmExperimentsCoverEveryOffset) {
  const SmallBoxWorld w;
  RotationExperimentOptions ro;
  ro.offsets_deg = {0, 60};
  ro.trials.trials_per_object = 1;
  ro.trials.iterations = 2;
  ro.trials.conditions = {"pf+random"};
  const RotationExperimentResult r = runRotationExperiment(w.world, w.memory, ro, quiet());
  EXPECT_EQ(r.offsets_deg, ro.offsets_deg);
  ASSERT_EQ(r.accuracy.size(), 1u);
  EXPECT_EQ(r.accuracy[0].first, "pf+random");
  EXPECT_EQ(r.accuracy[0].second.size(), 2u);
  EXPECT_EQ(lines(r.csv()), 3u);  // header + one row per offset
  EXPECT_EQ(r.toJson().at("format"), kRotationResultFormat);

  VtmExperimentOptions vo;
  vo.trials_per_object = 2;
  vo.offsets_deg = {0, 30};
  const VtmExperimentResult v = runVtmExperiment(w.world, w.memory, vo, quiet());
  ASSERT_EQ(v.offsets.size(), 2u);
  for (const auto& off : v.offsets) {
    EXPECT_EQ(off.confusion.rows(), 4);
    EXPECT_EQ(off.confusion.cols(), 5);  // the last column: no decision
    EXPECT_EQ(off.confusion.sum(), 4 * vo.trials_per_object);
    EXPECT_NEAR(off.accuracy, off.confusion.diagonal().sum() / 8.0, 1e-12);
  }
  EXPECT_EQ(v.toJson().at("format"), kVtmResultFormat);
}
