// `mop experiment active` on both worlds and `mop active learn|recognize` on the rendered rig.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "mop/core/files.hpp"
#include "mop/core/json.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using mop::test::runMop;

namespace {
const char* kSim = " --world sim --set boxes24 --objects 3 --table-samples 3000 ";
}

TEST(ActiveCli, ExperimentOnTheRenderedRigReportsEveryCondition) {
  mop::TempDir dir;
  const auto r = runMop(std::string("--quiet experiment active") + kSim +
                        "--trials 1 --iterations 3 --views 10 --json --out " + dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const mop::Json j = mop::Json::parse(r.out);
  EXPECT_EQ(j["world"], "sim");
  EXPECT_EQ(j["objects"].get<int>(), 3);
  ASSERT_EQ(j["conditions"].size(), 8u);  // {pf, knn} × {planned, random} × {boost off, on}
  for (const auto& [name, c] : j["conditions"].items()) {
    ASSERT_EQ(c["accuracy"].size(), 4u) << name;  // first view + 3 iterations
    for (const auto& a : c["accuracy"]) {
      EXPECT_GE(a.get<double>(), 0.0);
      EXPECT_LE(a.get<double>(), 1.0);
    }
  }
  const mop::Json full = mop::readJsonFile(dir.path() + "/active.json");
  EXPECT_EQ(full["sim"]["set"], "boxes24");
  EXPECT_TRUE(fs::exists(dir.path() + "/active_accuracy.csv"));
}

TEST(ActiveCli, LearnThenRecognizeOneHeldObject) {
  mop::TempDir dir;
  const std::string mem = dir.path() + "/memory.json";
  auto r = runMop(std::string("--quiet active learn") + kSim + "--views 15 --json --out " + mem);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const mop::Json learned = mop::Json::parse(r.out);
  ASSERT_EQ(learned["object_names"].size(), 3u);
  EXPECT_GE(learned["keyframes"].get<int>(), 3);
  EXPECT_EQ(learned["feature_dim"].get<int>(), 100);  // 10 × 10 a*b* bins (sec. 3.2)
  const std::string name = learned["object_names"][1].get<std::string>();

  r = runMop("--quiet active recognize " + mem + kSim + "--object " + name + " --iterations 4 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const mop::Json t = mop::Json::parse(r.out);
  ASSERT_EQ(t["steps"].size(), 5u);
  for (const auto& st : t["steps"]) {
    double sum = 0;
    for (const auto& [k, p] : st["probabilities"].items()) sum += p.get<double>();
    EXPECT_NEAR(sum, 1.0, 1e-6);
    EXPECT_GE(st["theta_deg"].get<double>(), -1.0);
    EXPECT_LE(st["theta_deg"].get<double>(), 91.0);
  }
  EXPECT_EQ(t["object"], name);
  EXPECT_EQ(t["correct"].get<bool>(), t["decision"] == name);

  // Wrong world for this memory, unknown object, missing memory: clear errors.
  r = runMop("active recognize " + mem + " --world sim --set office8 --objects 3 --object " + name);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("memory.json"), std::string::npos) << r.err;
  r = runMop("active recognize " + mem + kSim + "--object nosuchobject");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nosuchobject"), std::string::npos) << r.err;
  r = runMop("active recognize " + dir.path() + "/missing.json" + kSim + "--object " + name);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("missing.json"), std::string::npos) << r.err;
  r = runMop("active learn --world sim --set nosuchset --out " + dir.path() + "/m2.json");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_FALSE(fs::exists(dir.path() + "/m2.json"));
}
