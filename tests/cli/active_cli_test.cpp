// `mop experiment active` on both worlds and `mop active learn|recognize` on the rendered rig.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "mop/active/particle_filter.hpp"
#include "mop/active/view_estimate_map.hpp"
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

  r = runMop("--quiet active recognize " + mem + kSim + "--object " + name +
             " --iterations 4 --json");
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

TEST(ActiveCli, ExperimentOutputsCarryFormatVersionAndCalibration) {
  mop::TempDir dir;
  auto r = runMop(
      std::string("--quiet experiment active") + kSim +
      "--trials 1 --iterations 2 --views 10 --conditions pf+planned,knn+random --json --out " +
      dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const mop::Json full = mop::readJsonFile(dir.path() + "/active.json");
  EXPECT_EQ(full["format"], "mop-active-experiment");
  EXPECT_EQ(full["version"].get<int>(), 1);
  ASSERT_EQ(full["conditions"].size(), 2u);
  for (const auto& c : full["conditions"]) {
    const auto& cal = c["calibration"];
    EXPECT_GE(cal["confident_trials"].get<int>(), 0);
    EXPECT_LE(cal["confident_trials"].get<int>(), 3);
    int binned = 0;
    for (const auto& b : cal["reliability"]) binned += b["trials"].get<int>();
    EXPECT_EQ(binned, 3) << c["name"];  // every trial lands in one bin
  }
  EXPECT_GT(full["likelihood_sigma"].get<double>(), 0.0);
  // --tail-dof learned: the tail fitted on the memory, one of the candidates, recorded.
  r = runMop(std::string("--quiet experiment active") + kSim +
             "--trials 1 --iterations 1 --views 10 --conditions pf+random --tail-dof learned "
             "--json --out " +
             dir.path() + "/learned");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double nu = mop::readJsonFile(dir.path() + "/learned/active.json")["tail_dof"];
  const auto& fits = mop::active::defaultTailDofCandidates();
  const double scale = mop::active::ParticleFilterOptions{}.learned_tail_scale;
  EXPECT_TRUE(nu > 0 && std::any_of(fits.begin(), fits.end(),
                                    [&](double c) { return std::abs(scale * c - nu) < 1e-12; }))
      << nu;
  EXPECT_EQ(mop::Json::parse(r.out)["tail_dof"].get<double>(), nu);
  EXPECT_EQ(full["tail_dof"].get<double>(), nu);  // learned is the default
  // A given tail is used as given.
  r = runMop(std::string("--quiet experiment active") + kSim +
             "--trials 1 --iterations 1 --views 10 --conditions pf+random --tail-dof 1.5 --json "
             "--out " +
             dir.path() + "/fixed");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(mop::Json::parse(r.out)["tail_dof"].get<double>(), 1.5);
  for (const char* bad : {"-3", "many"}) {
    r = runMop(std::string("--quiet experiment active") + kSim + "--tail-dof " + bad + " --out " +
               dir.path() + "/bad");
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("--tail-dof"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir.path() + "/bad/active.json"));
  }
  // An unknown condition is a usage error naming it.
  r = runMop(std::string("--quiet experiment active") + kSim + "--conditions pf+sideways --out " +
             dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("pf+sideways"), std::string::npos) << r.err;
}

// The two example sets of meshes (mesh8, and heldout8, which nothing was tuned on) load through
// assimp and every object is seen in the simulated hand.
TEST(ActiveCli, ExampleMeshSetsRenderEveryObjectInTheHand) {
  for (const auto& [folder, name] :
       {std::pair{"mesh-objects", "mesh8"}, std::pair{"mesh-objects-heldout", "heldout8"}}) {
    const std::string set =
        std::string(MOP_SOURCE_DIR) + "/examples/" + folder + "/" + name + ".json";
    mop::TempDir dir;
    const auto r = runMop("--quiet synth inhand --set " + set +
                          " --viewpoints 1 --theta-min 0 --json --out " + dir.path() + "/ds");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const mop::Json j = mop::Json::parse(r.out);
    EXPECT_EQ(j["set"], name);
    EXPECT_EQ(j["objects"], 8);
    EXPECT_EQ(j["views_written"], 8) << name;
    EXPECT_EQ(j["views_skipped"], 0) << name;
  }
}

TEST(ActiveCli, SetFileWorksInEveryChapter3CommandAndVtmWritesObjectNames) {
  // The set of meshes read through assimp (examples/mesh-objects), two of its objects.
  const std::string set = std::string(MOP_SOURCE_DIR) + "/examples/mesh-objects/mesh8.json";
  ASSERT_TRUE(fs::exists(set)) << set;
  mop::TempDir dir;
  const std::string w = " --world sim --set " + set + " --objects 2 --table-samples 3000 ";
  auto r =
      runMop("--quiet experiment vtm" + w +
             "--views 10 --trials 1 --offsets 0 --memory-thresholds --json --out " + dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const mop::Json vtm = mop::readJsonFile(dir.path() + "/vtm.json");
  EXPECT_EQ(vtm["format"], "mop-vtm-experiment");
  ASSERT_EQ(vtm["object_names"].size(), 2u);
  EXPECT_EQ(vtm["sim"]["set"], "mesh8");
  // --memory-thresholds: scaled to the memory's spread, recorded with the result.
  EXPECT_GT(vtm["match_threshold"].get<double>(), vtm["verify_threshold"].get<double>());
  EXPECT_GT(vtm["verify_threshold"].get<double>(), 0.0);
  r = runMop("--quiet active learn" + w + "--views 10 --json --out " + dir.path() + "/m.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string name = mop::Json::parse(r.out)["object_names"][0].get<std::string>();
  r = runMop("--quiet active recognize " + dir.path() + "/m.json" + w + "--object " + name +
             " --iterations 2 --viz " + dir.path() + "/viz --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.path() + "/viz/view_00.png"));
  EXPECT_TRUE(fs::exists(dir.path() + "/viz/view_02.png"));
  EXPECT_TRUE(fs::exists(dir.path() + "/viz/trial.json"));
  // A set file that does not exist names itself.
  r = runMop("--quiet experiment active --world sim --set " + dir.path() + "/none.json --out " +
             dir.path());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("none.json"), std::string::npos) << r.err;
}

TEST(ActiveCli, BenchActiveReportsTheInterfaceFields) {
  const auto r = runMop("--quiet bench active --objects 4 8 --repetitions 1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const mop::Json j = mop::Json::parse(r.out);
  EXPECT_EQ(j["objects"].get<int>(), 4);
  EXPECT_EQ(j["particles_per_object"].get<int>(), 150);
  EXPECT_EQ(j["planning_particles"].get<int>(), 300);
  for (const char* k : {"update_ms", "variance_planning_ms", "entropy_planning_ms"})
    EXPECT_GT(j[k].get<double>(), 0.0) << k;
  EXPECT_GT(j["candidates"].get<int>(), 9 * 14 - 1);
  ASSERT_EQ(j["scaling"].size(), 2u);
  EXPECT_EQ(j["scaling"][1]["objects"].get<int>(), 8);
  EXPECT_GT(j["scaling"][1]["memory_mb"].get<double>(), j["scaling"][0]["memory_mb"].get<double>());
  EXPECT_GT(j["tail_dof"].get<double>(), 0.0);  // the learned tail is never Gaussian
  EXPECT_EQ(j["tail_dof"], j["scaling"][0]["tail_dof"]);
}

TEST(ActiveCli, ExperimentAllRunsTheChosenExperimentsResumablyAndReports) {
  mop::TempDir dir;
  const std::string cmd =
      "--quiet experiment all --quick --only vtm-brown-cups --out " + dir.path();
  auto r = runMop(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.path() + "/vtm-brown-cups/vtm.json"));
  EXPECT_TRUE(fs::exists(dir.path() + "/vtm-brown-cups/.done"));
  EXPECT_NE(r.out.find("report.html"), std::string::npos) << r.out;
  // Rerun: the finished experiment is kept, not run again.
  const auto stamp = fs::last_write_time(dir.path() + "/vtm-brown-cups/vtm.json");
  r = runMop(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(fs::last_write_time(dir.path() + "/vtm-brown-cups/vtm.json"), stamp);
  r = runMop("--quiet experiment all --only nosuch --out " + dir.path());
  EXPECT_EQ(r.exit_code, 2);
}

TEST(ActiveCli, LearnIntoAMemoryDatabaseAddsObjectsAndExportsTheJsonForm) {
  mop::TempDir dir;
  const std::string db = dir.path() + "/memory.sqlite";
  const std::string box = " --world box --views 20 ";
  auto r = runMop("--quiet active learn" + box + "--objects 4 --json --memory " + db);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(mop::Json::parse(r.out)["learned"].size(), 4u);
  // The interface of issue 20: kind, objects, keyframes.
  r = runMop("info " + db + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  mop::Json info = mop::Json::parse(r.out);
  EXPECT_EQ(info["kind"], "object_memory");
  EXPECT_EQ(info["objects"].get<int>(), 4);
  const int kf4 = info["keyframes"].get<int>();
  EXPECT_GE(kf4, 4);
  // A larger world adds only the objects the memory lacks.
  r = runMop("--quiet active learn" + box + "--objects 6 --json --memory " + db);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const mop::Json more = mop::Json::parse(r.out);
  EXPECT_EQ(more["learned"], mop::Json({"box4", "box5"}));
  EXPECT_EQ(more["objects_in_memory"].get<int>(), 6);
  // Learning the six at once into JSON gives the same memory as the export, byte for byte.
  ASSERT_EQ(runMop("--quiet active learn" + box + "--objects 6 --out " + dir.path() + "/ref.json")
                .exit_code,
            0);
  r = runMop("active export " + db + " --out " + dir.path() + "/export.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(mop::readTextFile(dir.path() + "/export.json"),
            mop::readTextFile(dir.path() + "/ref.json"));
  info = mop::Json::parse(runMop("info " + db + " --json").out);
  EXPECT_GT(info["keyframes"].get<int>(), kf4);
  EXPECT_EQ(info["view_estimates"].get<int>(), 6);
  // recognize reads the database.
  r = runMop("--quiet active recognize " + db +
             " --world box --objects 6 --object box3 --iterations 2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Exactly one of --out and --memory; a file that is not a database is not taken over.
  EXPECT_EQ(runMop("active learn" + box + "--objects 2").exit_code, 2);
  mop::writeTextAtomic(dir.path() + "/notes.txt", "keep me");
  r = runMop("--quiet active learn" + box + "--objects 2 --memory " + dir.path() + "/notes.txt");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("notes.txt"), std::string::npos) << r.err;
  EXPECT_EQ(mop::readTextFile(dir.path() + "/notes.txt"), "keep me");
}
