// The chapter-3 commands as library calls (runs.hpp) on the analytic box world: what each run
// writes, its --quick sizes, and the refusals of learn and recognize.

#include "mop/active/runs.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "mop/core/error.hpp"

using namespace mop;
using namespace mop::active;
namespace fs = std::filesystem;

namespace {

ProgressOptions quiet() {
  ProgressOptions p;
  p.quiet = true;
  return p;
}

fs::path freshDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("mop_runs_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

Json readJson(const fs::path& p) {
  std::ifstream in(p);
  return Json::parse(in);
}

ExperimentRun quickBoxRun(const fs::path& out) {
  ExperimentRun run;
  run.world.kind = "box";
  run.world.seed = 3;
  run.quick = true;
  run.out = out.string();
  return run;
}

}  // namespace

TEST(ActiveRuns, ActiveExperimentWritesItsFilesAtTheQuickSizes) {
  const fs::path out = freshDir("active");
  const ActiveExperimentResult r =
      runActiveExperimentRun(quickBoxRun(out), {"pf+planned", "knn+random"}, quiet());
  EXPECT_EQ(r.names.size(), 8u);  // --quick: at most 8 boxes of the default 24
  EXPECT_EQ(r.trials_per_object, 2);
  EXPECT_EQ(r.iterations, 8);
  ASSERT_EQ(r.conditions.size(), 2u);
  const ActiveExperimentResult back =
      ActiveExperimentResult::fromJson(readJson(out / "active.json"), "active.json");
  EXPECT_EQ(back.names, r.names);
  const Json written = back.toJson(), computed = r.toJson();  // viewpoints: degrees ↔ radians
  for (const char* key : {"name", "accuracy", "entropy", "confusion", "calibration"})
    for (std::size_t c = 0; c < 2; ++c)
      EXPECT_EQ(written["conditions"][c][key], computed["conditions"][c][key]) << key;
  for (const char* csv : {"active_accuracy.csv", "active_entropy.csv"}) {
    std::ifstream in(out / csv);
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header.rfind("iteration", 0), 0u) << csv;
  }
  fs::remove_all(out);
}

TEST(ActiveRuns, RotationAndVtmUseTheirQuickOffsetsAndWriteTheirDocuments) {
  const fs::path out = freshDir("rotvtm");
  ExperimentRun run = quickBoxRun(out);
  const RotationExperimentResult rot = runRotationExperimentRun(run, {10, 20}, quiet());
  EXPECT_EQ(rot.offsets_deg, (std::vector<double>{-30, 0, 60}));  // --quick replaces them
  EXPECT_EQ(RotationExperimentResult::fromJson(readJson(out / "rotation.json"), "r").toJson(),
            rot.toJson());
  EXPECT_TRUE(fs::exists(out / "rotation.csv"));
  run.quick = false;
  run.world.objects = 4;
  run.views = 30;
  run.trials = 1;
  const VtmExperimentResult vtm = runVtmExperimentRun(run, {0, 30}, false, quiet());
  ASSERT_EQ(vtm.offsets.size(), 2u);
  EXPECT_EQ(vtm.names.size(), 4u);
  EXPECT_EQ(VtmExperimentResult::fromJson(readJson(out / "vtm.json"), "v").toJson(), vtm.toJson());
  fs::remove_all(out);
}

TEST(ActiveRuns, LearnNeedsExactlyOneDestinationAndResumesADatabase) {
  const fs::path dir = freshDir("learn");
  fs::create_directories(dir);
  LearnRun run;
  run.world.kind = "box";
  run.world.objects = 3;
  run.views = 20;
  EXPECT_THROW(runLearn(run, quiet()), InvalidArgument);
  run.out = (dir / "m.json").string();
  run.memory = (dir / "m.sqlite").string();
  EXPECT_THROW(runLearn(run, quiet()), InvalidArgument);
  EXPECT_FALSE(fs::exists(run.out));

  run.out.clear();
  const Json first = runLearn(run, quiet());
  EXPECT_EQ(first["learned"].size(), 3u);
  EXPECT_EQ(first["objects_in_memory"].get<std::size_t>(), 3u);
  const Json again = runLearn(run, quiet());
  EXPECT_EQ(again["learned"].size(), 0u);  // every object is in the database already
  EXPECT_EQ(again["keyframes"], first["keyframes"]);
  EXPECT_NE(learnSummaryText(again).find("holds 3 objects"), std::string::npos);

  run.memory.clear();
  run.out = (dir / "m.json").string();
  const Json json = runLearn(run, quiet());
  EXPECT_EQ(json["keyframes"], first["keyframes"]);  // same world, same seeds
  EXPECT_TRUE(fs::exists(run.out));
  EXPECT_NE(learnSummaryText(json).find("learned 3 objects"), std::string::npos);
  fs::remove_all(dir);
}

TEST(ActiveRuns, RecognizeChecksTheMemoryAgainstTheWorldAndTheObject) {
  const fs::path dir = freshDir("recognize");
  fs::create_directories(dir);
  LearnRun learn;
  learn.world.kind = "box";
  learn.world.objects = 3;
  learn.views = 30;
  learn.out = (dir / "m.json").string();
  runLearn(learn, quiet());

  RecognizeRun run;
  run.world = learn.world;
  run.memory = learn.out;
  run.object = "no-such-object";
  run.iterations = 3;
  try {
    runRecognize(run);
    ADD_FAILURE() << "unknown object accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-object"), std::string::npos);
  }
  RecognizeRun other = run;
  other.world.objects = 4;
  try {
    runRecognize(other);
    ADD_FAILURE() << "memory of another world accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(learn.out), std::string::npos);
  }
  const InHandWorld world(learn.world);
  run.object = world.names().back();
  run.viz = (dir / "viz").string();
  const TrialRecord r = runRecognize(run);
  EXPECT_EQ(r.object, run.object);
  EXPECT_EQ(r.steps.size(), 4u);  // the first view and 3 iterations
  EXPECT_EQ(TrialRecord::fromJson(readJson(dir / "viz" / "trial.json"), "t").toJson(), r.toJson());
  fs::remove_all(dir);
}
