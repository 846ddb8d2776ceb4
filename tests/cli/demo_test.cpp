// `mop demo` (the README's main job): what it refuses. The quick demo end to end is ctest
// report.demo_quick.

#include <gtest/gtest.h>

#include <filesystem>

#include "mop/core/files.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

// The quick demo itself runs as ctest report.demo_quick (tests/report/demo_quick.cmake), whose
// report the browser test opens; here only its refusals.
TEST(DemoCli, RefusesAForeignOutputFolderAndWritesNothing) {
  mop::TempDir dir;
  const std::string out = dir.path() + "/mine";
  fs::create_directories(out);
  mop::writeTextAtomic(out + "/notes.txt", "my notes\n");
  const auto r = mop::test::runMop("demo --quick --out " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not written by mop demo"), std::string::npos) << r.err;
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(out)) n += e.path().filename() != "notes.txt";
  EXPECT_EQ(n, 0u);
  EXPECT_EQ(mop::readTextFile(out + "/notes.txt"), "my notes\n");
}

TEST(DemoCli, MissingDataFolderIsAnErrorNamingIt) {
  mop::TempDir dir;
  const auto r = mop::test::runMop("demo --quick --data " + dir.path() + "/nothere --out " +
                                   dir.path() + "/demo");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(dir.path() + "/nothere"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() + "/demo"));
}

TEST(DemoCli, BadUsageExitsTwo) {
  EXPECT_EQ(mop::test::runMop("demo --no-such-flag").exit_code, 2);
  EXPECT_EQ(mop::test::runMop("experiment active --objects 1 --out /tmp/x").exit_code, 2);
}

TEST(FeaturesCli, FusesTheSimulatedTurntableDataset) {
  // The turntable rig's depth comes from a separate ToF camera: `mop features` must fuse it
  // (sec. 2.3.1) and compute every descriptor for every view.
  mop::TempDir dir;
  const std::string ds = dir.path() + "/tt", out = dir.path() + "/tt.mopf";
  ASSERT_EQ(
      mop::test::runMop(
          "-q synth turntable --preset mpi-ipa --instances 1 --views 1 --scale 0.5 --out " + ds)
          .exit_code,
      0);
  const auto r = mop::test::runMop("features " + ds + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("18 views (18 computed"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out));
}
