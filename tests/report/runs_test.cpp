// The chains of the command line as library calls (report/runs.hpp): the step runner's markers
// and failures, the steps of `experiment all`, and the refusals before any output.

#include "mop/report/runs.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"

using namespace mop;
using namespace mop::report;
namespace fs = std::filesystem;

namespace {
fs::path freshDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("mop_report_runs_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}
}  // namespace

TEST(Chain, MarksFinishedStepsKeepsThemOnARerunAndStopsAtAFailure) {
  const fs::path dir = freshDir("chain");
  int a = 0, b = 0;
  const std::vector<ChainStep> steps = {{"a", "first", [&] { ++a; }},
                                        {"b", "second", [&] { ++b; }}};
  runChain(steps, dir.string());
  EXPECT_EQ(a, 1);
  EXPECT_EQ(b, 1);
  EXPECT_TRUE(fs::exists(dir / "a" / ".done"));
  fs::remove(dir / "b" / ".done");
  runChain(steps, dir.string());
  EXPECT_EQ(a, 1);  // finished earlier: kept
  EXPECT_EQ(b, 2);
  const std::vector<ChainStep> failing = {{"c", "fails", [] { throw DataError("broken"); }},
                                          {"d", "never", [&] { ++a; }}};
  EXPECT_THROW(runChain(failing, dir.string()), DataError);
  EXPECT_FALSE(fs::exists(dir / "c" / ".done"));
  EXPECT_EQ(a, 1);
  // Without a folder nothing is marked.
  runChain({{"e", "unmarked", [&] { ++b; }}});
  EXPECT_EQ(b, 3);
  EXPECT_FALSE(fs::exists(dir / "e"));
  fs::remove_all(dir);
}

TEST(AllExperiments, StepsAreTheDocumentedFoldersAndAnUnknownOneIsRefusedFirst) {
  AllExperimentsOptions o;
  o.out = freshDir("all").string();
  o.mesh_set = "meshes.json";
  std::vector<std::string> names;
  for (const ChainStep& s : allExperimentSteps(o, {})) names.push_back(s.name);
  EXPECT_EQ(names, (std::vector<std::string>{"turntable", "categorization", "segmentation",
                                             "active-boxes24", "active-cups-dots", "active-office8",
                                             "active-teaboxes", "active-brown-cups", "active-mesh8",
                                             "rotation-boxes24", "vtm-boxes24", "vtm-brown-cups"}));
  o.mesh_set.clear();
  EXPECT_EQ(allExperimentSteps(o, {}).size(), names.size() - 1);
  o.only = "turntable,nosuch";
  try {
    runAllExperiments(o);
    ADD_FAILURE() << "unknown experiment accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("nosuch"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(o.out));
}

TEST(Demo, RefusesAFolderItDidNotWriteAndMissingData) {
  const fs::path dir = freshDir("demo");
  fs::create_directories(dir);
  writeTextAtomic((dir / "notes.txt").string(), "mine\n");
  DemoOptions o;
  o.out = dir.string();
  EXPECT_THROW(runDemo(o), IoError);
  EXPECT_EQ(readTextFile((dir / "notes.txt").string()), "mine\n");
  o.out = (dir / "new").string();
  o.data = (dir / "nothere").string();
  EXPECT_THROW(runDemo(o), IoError);
  EXPECT_FALSE(fs::exists(o.out));
  fs::remove_all(dir);
}
