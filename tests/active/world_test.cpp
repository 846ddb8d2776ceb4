// The chapter-3 experiments as library calls (world.hpp) on the analytic box world: the active,
// rotation and VTM experiments with their typed results, JSON, CSV and option checks.

#include "mop/active/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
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

// Two JSON documents are equal up to `tol` in every number (viewpoints go through degrees and
// radians); the path of the first difference otherwise.
std::string jsonDifference(const Json& a, const Json& b, double tol, const std::string& at = "") {
  if (a.is_number() && b.is_number())
    return std::abs(a.get<double>() - b.get<double>()) <= tol ? "" : at;
  if (a.type() != b.type() || a.size() != b.size()) return at.empty() ? "(root)" : at;
  if (a.is_object()) {
    for (const auto& [k, v] : a.items()) {
      if (!b.contains(k)) return at + "." + k;
      const std::string d = jsonDifference(v, b.at(k), tol, at + "." + k);
      if (!d.empty()) return d;
    }
    return "";
  }
  if (a.is_array()) {
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string d = jsonDifference(a[i], b[i], tol, at + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : at;
}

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
  // fromJson reads the document back: the same document again, the same typed values.
  const ActiveExperimentResult back = ActiveExperimentResult::fromJson(j, "active.json");
  EXPECT_EQ(jsonDifference(back.toJson(), j, 1e-9), "");
  EXPECT_EQ(back.names, r.names);
  ASSERT_EQ(back.conditions.size(), 2u);
  EXPECT_EQ(back.conditions[1].confusion, r.conditions[1].confusion);
  EXPECT_EQ(back.conditions[0].calibration.confident_trials,
            r.conditions[0].calibration.confident_trials);
  ASSERT_EQ(back.conditions[0].viewpoints.size(), 8u);  // 4 objects × 2 trials
  EXPECT_NEAR(back.conditions[0].viewpoints[3][1].phi, r.conditions[0].viewpoints[3][1].phi, 1e-12);
  // Another format, an older file and broken shapes are errors naming the file.
  auto refused = [&](Json doc, const std::string& text) {
    try {
      ActiveExperimentResult::fromJson(doc, "active.json");
      ADD_FAILURE() << "accepted; expected an error containing " << text;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
      EXPECT_EQ(e.path().rfind("active.json", 0), 0u) << e.path();
    }
  };
  Json d = j;
  d.erase("format");
  refused(d, "older mop");
  d = j;
  d["version"] = 2;
  refused(d, "version 2");
  d = j;
  d["conditions"][1]["confusion"].erase(0);
  refused(d, "rows of counts");
  d = j;
  d["conditions"][0]["viewpoints_deg"].erase(0);
  refused(d, "expected objects × trials_per_object = 8");
  d = j;
  d["conditions"][0]["log_loss"].erase(0);
  refused(d, "one value per iteration");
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
  const RotationExperimentResult rb = RotationExperimentResult::fromJson(r.toJson(), "rot.json");
  EXPECT_EQ(jsonDifference(rb.toJson(), r.toJson(), 1e-12), "");
  EXPECT_EQ(rb.accuracy, r.accuracy);
  Json bad = r.toJson();
  bad["conditions"]["pf+random"].erase(0);
  EXPECT_THROW(RotationExperimentResult::fromJson(bad, "rot.json"), IoError);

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
  const VtmExperimentResult vb = VtmExperimentResult::fromJson(v.toJson(), "vtm.json");
  EXPECT_EQ(jsonDifference(vb.toJson(), v.toJson(), 0), "");
  EXPECT_EQ(vb.offsets[1].confusion, v.offsets[1].confusion);
  Json vbad = v.toJson();
  vbad["offsets"][0]["confusion"][0][4] = -1;
  EXPECT_THROW(VtmExperimentResult::fromJson(vbad, "vtm.json"), IoError);
  vbad = v.toJson();
  vbad["experiment"] = "rotation";
  EXPECT_THROW(VtmExperimentResult::fromJson(vbad, "vtm.json"), IoError);
}
