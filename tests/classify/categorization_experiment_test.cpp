// classify::runCategorizationExperiment (the library side of `mop experiment categorization`):
// the protocol, the curves at the requested points, the files written, the options checked.

#include "mop/classify/categorization_experiment.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "synthetic_table.hpp"

using namespace mop;
using namespace mop::classify;
namespace fs = std::filesystem;

TEST(CategorizationExperiment, CurvePointsAreClippedToTheTable) {
  EXPECT_EQ(learningCurvePoints({1, 2, 3, 4, 6}, 3), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(learningCurvePoints({5, 8}, 3), (std::vector<int>{3}));
  EXPECT_EQ(learningCurvePoints({2}, 0), (std::vector<int>{1}));
}

TEST(CategorizationExperiment, RunsTheProtocolAndCurvesAndWritesEveryFile) {
  test::SyntheticTableOptions so;
  so.classes = 3;
  so.objects = 3;
  so.views = 6;
  const FeatureTable t = test::syntheticTable(so);
  CategorizationExperimentOptions o;
  o.protocol = test::quickProtocolOptions();
  o.protocol.splits = 2;
  o.protocol.split.train_objects = 2;
  o.curve_objects = {1, 2, 5};  // 5 is beyond the 2 training objects: dropped
  o.curve_views = {1, 2};
  o.curve_repetitions = 1;
  ProgressOptions quiet;
  quiet.quiet = true;
  const CategorizationExperimentResult r = runCategorizationExperiment(t, o, nullptr, quiet);
  EXPECT_EQ(r.report.splits, 2);
  EXPECT_EQ(r.report.class_names.size(), 3u);
  ASSERT_EQ(r.curves.size(), 2u);
  EXPECT_EQ(r.curves[0].parameterName(), "train_objects");
  ASSERT_EQ(r.curves[0].points.size(), 2u);
  EXPECT_EQ(r.curves[0].points[1].value, 2);
  EXPECT_EQ(r.curves[1].points.size(), 2u);
  EXPECT_FALSE(r.real.has_value());
  // The same protocol alone gives the same report (the experiment adds nothing to it).
  const ProtocolReport alone = runProtocol(t, o.protocol);
  for (const auto& [mode, acc] : alone.mode_accuracy)
    EXPECT_DOUBLE_EQ(r.report.mode_accuracy.at(mode).mean, acc.mean) << mode;

  const Json summary = r.summaryJson();
  EXPECT_EQ(summary.at("splits"), 2);
  for (const auto& [mode, acc] : r.report.mode_accuracy) {
    EXPECT_EQ(summary.at("modes").at(mode).at("accuracy").get<double>(), acc.mean);
    EXPECT_EQ(summary.at("modes").at(mode).at("eer").get<double>(), r.report.mode_roc.at(mode).eer);
  }
  TempDir dir;
  r.write(dir.path(), {{"features", "table.mopfeat"}});
  const Json full = readJsonFile(dir.path() + "/categorization.json");
  EXPECT_EQ(full.at("experiment"), "categorization");
  EXPECT_EQ(full.at("format"), kCategorizationResultFormat);
  EXPECT_EQ(full.at("version").get<int>(), 1);
  EXPECT_EQ(full.at("features"), "table.mopfeat");
  EXPECT_TRUE(full.at("learning_curves").contains("train_views"));
  EXPECT_EQ(readJsonFile(dir.path() + "/summary.json"), summary);
  for (const char* f : {"accuracy.csv", "confusion.json", "roc.json", "curve_train_objects.csv",
                        "curve_train_views.json"})
    EXPECT_TRUE(fs::exists(dir.path() + "/" + f)) << f;
  for (const auto& [mode, cm] : r.report.mode_confusion)
    EXPECT_TRUE(fs::exists(dir.path() + "/confusion_" + mode + ".csv")) << mode;
}

TEST(CategorizationExperiment, BadCurveOptionsAreRejectedBeforeAnyWork) {
  const FeatureTable t = test::syntheticTable({});
  CategorizationExperimentOptions o;
  o.protocol = test::quickProtocolOptions();
  o.curve_objects = {2, 1};
  EXPECT_THROW(runCategorizationExperiment(t, o), InvalidArgument);
  o.curve_objects = {0, 1};
  EXPECT_THROW(runCategorizationExperiment(t, o), InvalidArgument);
  o.curve_objects.clear();
  o.curve_repetitions = -1;
  EXPECT_THROW(runCategorizationExperiment(t, o), InvalidArgument);
}

// The whole command (runCategorizationRun) refuses what it cannot run before any work: nothing
// is extracted or written.
TEST(CategorizationRun, RefusesBadRunsBeforeAnyWork) {
  TempDir dir;
  const std::string out = dir.path() + "/out";
  auto refused = [&out](CategorizationRun run, const std::string& needle) {
    run.out = out;
    try {
      runCategorizationRun(run);
      ADD_FAILURE() << "accepted; expected an error naming " << needle;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(out)) << needle;
  };
  CategorizationRun run;
  refused(run, "exactly one of --dataset");
  run.dataset = dir.path();
  run.features = dir.path() + "/f.mopfeat";
  refused(run, "exactly one of --dataset");
  run.dataset.clear();
  run.descriptor_options = dir.path() + "/o.json";
  refused(run, "--descriptor-options needs --dataset");
  run.descriptor_options.clear();
  run.curve_objects = "2,1";
  refused(run, "--curve-objects");
  run.curve_objects.clear();
  run.real_mosd = dir.path();
  run.real_classes = "boxes";
  refused(run, "--real-classes");
}
