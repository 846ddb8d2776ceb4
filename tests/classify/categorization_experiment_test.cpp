// classify::runCategorizationExperiment (the library side of `mop experiment categorization`):
// the protocol, the curves at the requested points, the files written, the options checked.

#include "mop/classify/categorization_experiment.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "synthetic_table.hpp"

using namespace mop;
using namespace mop::classify;
namespace fs = std::filesystem;

namespace {
// 3 classes × 3 objects × 6 views.
FeatureTable threeByThreeTable() {
  test::SyntheticTableOptions so;
  so.classes = 3;
  so.objects = 3;
  so.views = 6;
  return test::syntheticTable(so);
}
}  // namespace

TEST(CategorizationExperiment, CurvePointsAreClippedToTheTable) {
  EXPECT_EQ(learningCurvePoints({1, 2, 3, 4, 6}, 3), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(learningCurvePoints({5, 8}, 3), (std::vector<int>{3}));
  EXPECT_EQ(learningCurvePoints({2}, 0), (std::vector<int>{1}));
}

TEST(CategorizationExperiment, RunsTheProtocolAndCurvesAndWritesEveryFile) {
  const FeatureTable t = threeByThreeTable();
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

namespace {

CategorizationExperimentOptions checkpointedOptions(const std::string& dir) {
  CategorizationExperimentOptions o;
  o.protocol = test::quickProtocolOptions();
  o.protocol.splits = 2;
  o.protocol.split.train_objects = 2;
  o.curve_objects = {1, 2};
  o.curve_views = {1, 2, 3};
  o.curve_repetitions = 2;
  o.checkpoint_dir = dir;
  o.checkpoint_key = "key-1";
  return o;
}

std::map<std::string, std::string> filesOf(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    out[e.path().filename().string()] = readTextFile(e.path().string());
  return out;
}

}  // namespace

// An experiment interrupted after its protocol and in the middle of a curve resumes from its
// checkpoint: every written file but timing.json is byte-identical with the uninterrupted run's
// (the protocol's training time per split included, which only the kept phase can reproduce).
TEST(CategorizationExperiment, AResumedRunWritesTheSameBytes) {
  const FeatureTable t = threeByThreeTable();
  TempDir dir;
  const std::string ck = dir.path() + "/checkpoint";
  ProgressOptions quiet;
  quiet.quiet = true;
  const CategorizationExperimentOptions o = checkpointedOptions(ck);
  const CategorizationExperimentResult a = runCategorizationExperiment(t, o, nullptr, quiet);
  a.write(dir.path() + "/a");
  for (const char* f : {"protocol.json", "curve_train_objects.json", "curve_train_views.json"})
    ASSERT_TRUE(fs::exists(ck + "/" + f)) << f;

  // The interruption: the views curve not started, the objects curve after its first point.
  fs::remove(ck + "/curve_train_views.json");
  Json objects = readJsonFile(ck + "/curve_train_objects.json");
  ASSERT_EQ(objects["phase"]["points"].size(), 2u);
  objects["phase"]["points"].erase(1);
  writeJsonFile(ck + "/curve_train_objects.json", objects);
  const CategorizationExperimentResult b = runCategorizationExperiment(t, o, nullptr, quiet);
  b.write(dir.path() + "/b");
  auto fa = filesOf(dir.path() + "/a"), fb = filesOf(dir.path() + "/b");
  ASSERT_EQ(fa.size(), fb.size());
  // timing.json holds measured times: the kept protocol's is carried over, the curves were
  // partly kept and partly measured again.
  const Json ta = Json::parse(fa.at("timing.json")), tb = Json::parse(fb.at("timing.json"));
  EXPECT_EQ(tb["phases"]["protocol"],
            (Json{{"seconds", a.timing.at("protocol").seconds}, {"kept", true}}));
  EXPECT_FALSE(ta["phases"]["protocol"]["kept"].get<bool>());
  EXPECT_TRUE(tb["phases"]["curve_train_objects"]["kept"].get<bool>());
  EXPECT_FALSE(tb["phases"]["curve_train_views"]["kept"].get<bool>());
  EXPECT_GT(tb["phases"]["curve_train_views"]["seconds"].get<double>(), 0.0);
  EXPECT_GE(tb["total_seconds"].get<double>(), tb["phases"]["protocol"]["seconds"].get<double>());
  fa.erase("timing.json");
  fb.erase("timing.json");
  for (const auto& [name, bytes] : fa) EXPECT_TRUE(fb.at(name) == bytes) << name;
  EXPECT_EQ(readJsonFile(ck + "/curve_train_objects.json")["phase"]["points"].size(), 2u);
}

// A kept phase is read, not recomputed (a planted value comes out); one of another key or one
// that does not read is recomputed, with a line naming the file.
TEST(CategorizationExperiment, KeptPhasesAreReadAndStaleOnesRecomputed) {
  const FeatureTable t = test::syntheticTable({});
  TempDir dir;
  const std::string ck = dir.path() + "/checkpoint";
  CategorizationExperimentOptions o = checkpointedOptions(ck);
  o.curves = false;
  ProgressOptions quiet;
  quiet.quiet = true;
  const double computed =
      runCategorizationExperiment(t, o, nullptr, quiet).report.mode_accuracy.at("2d+3d").mean;
  Json kept = readJsonFile(ck + "/protocol.json");
  kept["phase"]["report"]["modes"]["2d+3d"]["accuracy"] = 0.125;
  kept.erase("seconds");  // as the first checkpoints (2026-12-25 morning) were written
  writeJsonFile(ck + "/protocol.json", kept);
  const CategorizationExperimentResult planted = runCategorizationExperiment(t, o, nullptr, quiet);
  EXPECT_EQ(planted.report.mode_accuracy.at("2d+3d").mean, 0.125);
  EXPECT_TRUE(planted.timing.at("protocol").kept);
  EXPECT_EQ(planted.timing.at("protocol").seconds, 0.0);  // not recorded then

  o.checkpoint_key = "key-2";  // other inputs or options
  EXPECT_EQ(runCategorizationExperiment(t, o, nullptr, quiet).report.mode_accuracy.at("2d+3d").mean,
            computed);
  EXPECT_EQ(readJsonFile(ck + "/protocol.json")["key"], "key-2");  // replaced

  writeTextAtomic(ck + "/protocol.json", "{\"format\": ");  // unreadable
  std::FILE* log = std::tmpfile();
  ASSERT_NE(log, nullptr);
  ProgressOptions logged;
  logged.stream = log;
  logged.bar = 0;
  EXPECT_EQ(
      runCategorizationExperiment(t, o, nullptr, logged).report.mode_accuracy.at("2d+3d").mean,
      computed);
  std::rewind(log);
  std::string text(4096, '\0');
  text.resize(std::fread(text.data(), 1, text.size(), log));
  std::fclose(log);
  EXPECT_NE(text.find("protocol.json"), std::string::npos) << text;
  EXPECT_NE(text.find("recomputed"), std::string::npos) << text;

  o.checkpoint_key.clear();
  EXPECT_THROW(runCategorizationExperiment(t, o, nullptr, quiet), InvalidArgument);
}

namespace {
// A run over the feature file `dir`/f.mopfeat (written with "features, version 1"), into
// `dir`/out.
CategorizationRun keyedRun(const TempDir& dir) {
  writeTextAtomic(dir.path() + "/f.mopfeat", "features, version 1");
  CategorizationRun run;
  run.features = dir.path() + "/f.mopfeat";
  run.out = dir.path() + "/out";
  return run;
}
}  // namespace

// The key of runCategorizationRun's checkpoint follows the feature files' bytes and the options,
// not the output folder.
TEST(CategorizationRun, CheckpointKeyFollowsInputsAndOptions) {
  TempDir dir;
  const CategorizationRun run = keyedRun(dir);
  const std::string f = run.features;
  const std::string key = categorizationCheckpointKey(run, f, "");
  EXPECT_EQ(key.size(), 16u);
  CategorizationRun moved = run;
  moved.out = dir.path() + "/elsewhere";
  EXPECT_EQ(categorizationCheckpointKey(moved, f, ""), key);
  CategorizationRun other = run;
  other.protocol.splits = 7;
  EXPECT_NE(categorizationCheckpointKey(other, f, ""), key);
  other = run;
  other.curve_repetitions = 3;
  EXPECT_NE(categorizationCheckpointKey(other, f, ""), key);
  writeTextAtomic(f, "features, version 2");
  EXPECT_NE(categorizationCheckpointKey(run, f, ""), key);
}

// Each phase's key covers what that phase depends on: the curves' and the real data's options
// leave the protocol's key alone; the key of the checkpoints written before per-phase keys
// (categorizationCheckpointKey) ignores --curve-grid, which did not exist then.
TEST(CategorizationRun, PhaseKeysFollowWhatEachPhaseDependsOn) {
  TempDir dir;
  const CategorizationRun run = keyedRun(dir);
  const std::string f = run.features;
  const auto keys = categorizationPhaseKeys(run, f, "");
  ASSERT_EQ(keys.size(), 3u);
  EXPECT_NE(keys.at("protocol"), keys.at("curves"));
  EXPECT_NE(keys.at("protocol"), keys.at("real"));
  const auto changed = [&](const CategorizationRun& other) {
    std::set<std::string> out;
    for (const auto& [phase, key] : categorizationPhaseKeys(other, f, ""))
      if (key != keys.at(phase)) out.insert(phase);
    return out;
  };
  using Phases = std::set<std::string>;
  CategorizationRun other = run;
  other.out = dir.path() + "/elsewhere";
  EXPECT_EQ(changed(other), Phases{});
  other = run;
  other.curve_repetitions = 3;
  EXPECT_EQ(changed(other), Phases{"curves"});
  other = run;
  other.curve_views = "1,3";
  EXPECT_EQ(changed(other), Phases{"curves"});
  other = run;
  other.curve_full_grid = true;
  EXPECT_EQ(changed(other), Phases{"curves"});
  EXPECT_EQ(categorizationCheckpointKey(other, f, ""), categorizationCheckpointKey(run, f, ""));
  other = run;
  other.real_classes = "boxes=books;cylinders=cans";
  EXPECT_EQ(changed(other), Phases{"real"});
  other = run;
  other.protocol.splits = 7;
  EXPECT_EQ(changed(other), (Phases{"protocol", "curves", "real"}));
  other = run;
  other.model.words = 20;
  EXPECT_EQ(changed(other), (Phases{"protocol", "curves", "real"}));
  writeTextAtomic(f, "features, version 2");
  EXPECT_EQ(changed(run), (Phases{"protocol", "curves", "real"}));
}

// A checkpoint file is read under its phase's key or the accepted older key, and a phase
// without a key of its own uses checkpoint_key.
TEST(CategorizationExperiment, PhaseKeysAndAcceptedKeysDecideWhatIsKept) {
  const FeatureTable t = test::syntheticTable({});
  TempDir dir;
  const std::string ck = dir.path() + "/checkpoint";
  CategorizationExperimentOptions o = checkpointedOptions(ck);
  o.curve_objects = {1};
  o.curve_views = {1};
  o.curve_repetitions = 1;
  o.checkpoint_phase_keys = {{"protocol", "p-1"}, {"curves", "c-1"}};
  ProgressOptions quiet;
  quiet.quiet = true;
  runCategorizationExperiment(t, o, nullptr, quiet);
  EXPECT_EQ(readJsonFile(ck + "/protocol.json")["key"], "p-1");
  EXPECT_EQ(readJsonFile(ck + "/curve_train_objects.json")["key"], "c-1");
  EXPECT_EQ(readJsonFile(ck + "/curve_train_views.json")["key"], "c-1");

  // Planted values show what is read: the curves' key changes, the protocol's does not.
  Json p = readJsonFile(ck + "/protocol.json");
  p["phase"]["report"]["modes"]["2d+3d"]["accuracy"] = 0.125;
  writeJsonFile(ck + "/protocol.json", p);
  Json c = readJsonFile(ck + "/curve_train_views.json");
  c["phase"]["points"][0]["modes"]["2d+3d"]["accuracy"] = 0.25;
  writeJsonFile(ck + "/curve_train_views.json", c);
  o.checkpoint_phase_keys["curves"] = "c-2";
  CategorizationExperimentResult r = runCategorizationExperiment(t, o, nullptr, quiet);
  EXPECT_EQ(r.report.mode_accuracy.at("2d+3d").mean, 0.125);
  ASSERT_EQ(r.curves.size(), 2u);
  EXPECT_NE(r.curves[1].points[0].mode_accuracy.at("2d+3d").mean, 0.25);
  EXPECT_EQ(readJsonFile(ck + "/curve_train_views.json")["key"], "c-2");

  // An older key is accepted for the phases it is given for, and not written.
  c = readJsonFile(ck + "/curve_train_views.json");
  c["key"] = "all-0";
  c["phase"]["points"][0]["modes"]["2d+3d"]["accuracy"] = 0.25;
  writeJsonFile(ck + "/curve_train_views.json", c);
  p = readJsonFile(ck + "/protocol.json");
  p["key"] = "all-0";
  writeJsonFile(ck + "/protocol.json", p);
  o.checkpoint_accepted_keys = {{"protocol", "all-0"}};
  r = runCategorizationExperiment(t, o, nullptr, quiet);
  EXPECT_EQ(r.report.mode_accuracy.at("2d+3d").mean, 0.125);
  EXPECT_NE(r.curves[1].points[0].mode_accuracy.at("2d+3d").mean, 0.25);  // not for the curves
  c["key"] = "all-0";
  writeJsonFile(ck + "/curve_train_views.json", c);
  o.checkpoint_accepted_keys["curves"] = "all-0";
  r = runCategorizationExperiment(t, o, nullptr, quiet);
  EXPECT_EQ(r.curves[1].points[0].mode_accuracy.at("2d+3d").mean, 0.25);
  EXPECT_EQ(readJsonFile(ck + "/protocol.json")["key"], "all-0");  // kept as it was
}

// --curve-grid quick: the curves' SVMs are searched on the quick grid, the protocol's are not.
TEST(CategorizationExperiment, CurvesOnTheQuickGridAreTheCurvesOfTheQuickBank) {
  const FeatureTable t = threeByThreeTable();
  CategorizationExperimentOptions o;
  o.protocol = test::quickProtocolOptions();
  o.protocol.bank.grid = learn::GridSearchOptions{};  // the full grid for the protocol
  o.protocol.bank.grid.folds = 3;
  o.protocol.splits = 1;
  o.protocol.split.train_objects = 2;
  o.curve_objects = {2};
  o.curve_views = {3};
  o.curve_repetitions = 1;
  o.curve_quick_grid = true;
  ProgressOptions quiet;
  quiet.quiet = true;
  const CategorizationExperimentResult r = runCategorizationExperiment(t, o, nullptr, quiet);
  ProtocolOptions quick = o.protocol;
  quick.bank.grid = SvmBankOptions::quick().grid;
  using P = LearningCurve::Parameter;
  const LearningCurve objects = runLearningCurve(t, quick, P::kTrainObjects, {2}, 1);
  const LearningCurve views = runLearningCurve(t, quick, P::kTrainViews, {3}, 1);
  ASSERT_EQ(r.curves.size(), 2u);
  EXPECT_EQ(r.curves[0].toJson(), objects.toJson());
  EXPECT_EQ(r.curves[1].toJson(), views.toJson());
  // The protocol stayed on its own grid: the same as the protocol alone.
  const ProtocolReport alone = runProtocol(t, o.protocol);
  for (const auto& [mode, acc] : alone.mode_accuracy)
    EXPECT_DOUBLE_EQ(r.report.mode_accuracy.at(mode).mean, acc.mean) << mode;
  for (const auto& [d, acc] : alone.descriptor_accuracy)
    EXPECT_DOUBLE_EQ(r.report.descriptor_accuracy.at(d).mean, acc.mean) << d;
}
