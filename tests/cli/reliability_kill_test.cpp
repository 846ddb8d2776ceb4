// Kill tests (docs/reliability.md): `mop synth turntable`, `mop features`, `mop train`,
// `mop active learn --memory` and `mop experiment categorization` are killed with SIGKILL at
// random moments (three seeds each).
// Afterwards every file they left must be readable by mop's own readers (or be absent), a rerun
// must finish the work, and its outputs must be byte-identical to those of a run that was never
// interrupted (which also checks that the same seed gives the same bytes). An object memory must
// hold exactly the objects committed before the kill: a prefix of the world's objects, each one
// whole.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <thread>

#include "mop/active/memory_database.hpp"
#include "mop/classify/model_file.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/json.hpp"
#include "mop/core/rng.hpp"
#include "mop/features/feature_file.hpp"
#include "mop/io/dataset.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

//! Starts `mop args…` (output discarded); returns its pid.
pid_t startMop(const std::vector<std::string>& args) {
  std::vector<std::string> all{MOP_CLI_PATH, "--quiet"};
  all.insert(all.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr))
      ::_exit(126);
    ::execv(MOP_CLI_PATH, argv.data());
    ::_exit(127);
  }
  return pid;
}

//! Runs `mop args…` to the end; returns its exit status and wall time [s].
std::pair<int, double> runMop(const std::vector<std::string>& args) {
  const auto t0 = Clock::now();
  const pid_t pid = startMop(args);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s};
}

//! Runs `mop args…` and sends SIGKILL after `delay` seconds; true when the kill hit a running
//! process (false: it had finished already).
bool runAndKill(const std::vector<std::string>& args, double delay) {
  const pid_t pid = startMop(args);
  const auto until = Clock::now() + std::chrono::duration<double>(delay);
  int status = 0;
  while (Clock::now() < until) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status);
}

//! Every regular file under `root` (relative path → bytes), temporaries of writeFileAtomic and
//! of the dataset writer (names starting with ".tmp.") and SQLite's -wal/-shm left out.
std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> files;
  if (!fs::exists(root)) return files;
  if (fs::is_regular_file(root)) {
    files[root.filename().string()] = mop::readTextFile(root.string());
    return files;
  }
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    const std::string name = it->path().filename().string();
    if (name.rfind(".tmp.", 0) == 0) {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file())
      files[fs::relative(it->path(), root).string()] = mop::readTextFile(it->path().string());
  }
  return files;
}

std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> t;
  if (!fs::is_directory(dir)) return t;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().rfind(".tmp.", 0) == 0) t.push_back(e.path().string());
  return t;
}

//! a == b, else where the bytes first differ (never the bytes themselves: they are binary).
::testing::AssertionResult sameBytes(const std::string& a, const std::string& b) {
  if (a == b) return ::testing::AssertionSuccess();
  std::size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  return ::testing::AssertionFailure()
         << "sizes " << a.size() << " and " << b.size() << ", first difference at byte " << i;
}

::testing::AssertionResult sameFiles(const std::map<std::string, std::string>& a,
                                     const std::map<std::string, std::string>& b) {
  for (const auto& [name, bytes] : a) {
    const auto it = b.find(name);
    if (it == b.end()) return ::testing::AssertionFailure() << name << " only in the first";
    if (auto r = sameBytes(bytes, it->second); !r) return r << " in " << name;
  }
  for (const auto& [name, bytes] : b)
    if (!a.count(name)) return ::testing::AssertionFailure() << name << " only in the second";
  return ::testing::AssertionSuccess();
}

//! Kill moments for a run that takes `seconds` when undisturbed: uniform in [5 %, 95 %].
std::vector<double> killMoments(double seconds) {
  std::vector<double> t;
  for (std::uint64_t seed : {1, 2, 3}) t.push_back(mop::Rng(seed).uniform(0.05, 0.95) * seconds);
  return t;
}

class KillTest : public ::testing::Test {
 protected:
  mop::TempDir dir_;
  std::string path(const std::string& rel) const { return dir_.path() + "/" + rel; }
};

}  // namespace

TEST_F(KillTest, SynthTurntableFeaturesAndTrain) {
  const std::vector<std::string> synth = {"synth",       "turntable", "--preset", "mpi-ipa",
                                          "--instances", "1",         "--views",  "3",
                                          "--scale",     "0.3",       "--seed",   "4"};
  auto synthTo = [&](const std::string& out) {
    auto a = synth;
    a.insert(a.end(), {"--out", out});
    return a;
  };
  const auto [rc, t_synth] = runMop(synthTo(path("ref_ds")));
  ASSERT_EQ(rc, 0);
  const auto ref_ds = snapshot(path("ref_ds"));
  ASSERT_GT(ref_ds.size(), 10u);
  int killed = 0;
  for (double t : killMoments(t_synth)) {
    const std::string out = path("ds");
    fs::remove_all(out);
    killed += runAndKill(synthTo(out), t);
    if (fs::exists(out + "/dataset.json")) {
      // Whatever is there reads cleanly: the index, and every view that the reader lists.
      const mop::io::DatasetReader r(out);
      for (const auto& k : r.views()) EXPECT_NO_THROW(r.readView(k)) << k.str();
    }
    ASSERT_EQ(runMop(synthTo(out)).first, 0) << "rerun after a kill at " << t << " s";
    EXPECT_TRUE(sameFiles(snapshot(out), ref_ds)) << "kill at " << t << " s";
    EXPECT_TRUE(temporaries(out).empty()) << temporaries(out)[0];
  }
  EXPECT_GE(killed, 2) << "the kills should hit running processes (run took " << t_synth << " s)";

  // mop features on the reference dataset.
  auto featuresTo = [&](const std::string& out) {
    return std::vector<std::string>{"features", path("ref_ds"), "--threads", "2", "--out", out};
  };
  const auto [rc_f, t_feat] = runMop(featuresTo(path("ref.mopfeat")));
  ASSERT_EQ(rc_f, 0);
  const std::string ref_feat = mop::readTextFile(path("ref.mopfeat"));
  killed = 0;
  for (double t : killMoments(t_feat)) {
    const std::string out = path("f.mopfeat");
    fs::remove(out);
    killed += runAndKill(featuresTo(out), t);
    if (fs::exists(out)) {
      EXPECT_NO_THROW(mop::features::FeatureFile::load(out));
    }
    ASSERT_EQ(runMop(featuresTo(out)).first, 0) << "rerun after a kill at " << t << " s";
    EXPECT_TRUE(sameBytes(mop::readTextFile(out), ref_feat)) << "kill at " << t << " s";
    EXPECT_FALSE(fs::exists(out + ".partial"));
  }
  EXPECT_GE(killed, 2) << "run took " << t_feat << " s";

  // mop train on the reference features.
  auto trainTo = [&](const std::string& out) {
    return std::vector<std::string>{
        "train", path("ref.mopfeat"), "--quick", "--words", "8", "--out", out};
  };
  const auto [rc_t, t_train] = runMop(trainTo(path("ref.mopmodel")));
  ASSERT_EQ(rc_t, 0);
  const std::string ref_model = mop::readTextFile(path("ref.mopmodel"));
  killed = 0;
  for (double t : killMoments(t_train)) {
    const std::string out = path("models/m.mopmodel");
    fs::remove_all(path("models"));
    killed += runAndKill(trainTo(out), t);
    if (fs::exists(out)) {
      EXPECT_NO_THROW(mop::classify::loadModel(out));
    }
    ASSERT_EQ(runMop(trainTo(out)).first, 0) << "rerun after a kill at " << t << " s";
    EXPECT_TRUE(sameBytes(mop::readTextFile(out), ref_model)) << "kill at " << t << " s";
    EXPECT_TRUE(temporaries(path("models")).empty()) << temporaries(path("models"))[0];
  }
  EXPECT_GE(killed, 2) << "run took " << t_train << " s";
}

TEST_F(KillTest, ActiveLearnCommitsWholeObjects) {
  const std::vector<std::string> world = {"--world",   "sim", "--set",           "boxes24",
                                          "--objects", "4",   "--table-samples", "2000",
                                          "--views",   "12"};
  auto learn = [&](const std::string& flag, const std::string& out) {
    std::vector<std::string> a{"active", "learn"};
    a.insert(a.end(), world.begin(), world.end());
    a.insert(a.end(), {flag, out});
    return a;
  };
  // The reference: the JSON memory of one uninterrupted run.
  const auto [rc, t_learn] = runMop(learn("--out", path("ref.json")));
  ASSERT_EQ(rc, 0);
  const std::string ref = mop::readTextFile(path("ref.json"));
  const mop::active::ObjectMemory ref_memory = mop::active::ObjectMemory::load(path("ref.json"));
  ASSERT_EQ(ref_memory.size(), 4u);
  int killed = 0;
  for (double t : killMoments(t_learn)) {
    const std::string db = path("m.sqlite");
    for (const char* s : {"", "-wal", "-shm"}) fs::remove(db + s);
    killed += runAndKill(learn("--memory", db), t);
    if (fs::exists(db) && fs::file_size(db) > 0) {
      // Exactly the objects committed: the first k of the world, each as in the reference.
      const mop::active::ObjectMemory m = mop::active::ObjectMemory::load(db);
      ASSERT_LE(m.size(), 4u);
      for (std::size_t o = 0; o < m.size(); ++o) {
        EXPECT_EQ(m.objects()[o].name, ref_memory.objects()[o].name);
        ASSERT_EQ(m.objects()[o].keyframes.size(), ref_memory.objects()[o].keyframes.size());
        for (std::size_t k = 0; k < m.objects()[o].keyframes.size(); ++k)
          EXPECT_EQ(m.objects()[o].keyframes[k].feature,
                    ref_memory.objects()[o].keyframes[k].feature);
      }
      const auto info = mop::test::runMop("info " + db + " --json");
      ASSERT_EQ(info.exit_code, 0) << info.err;
      EXPECT_EQ(mop::Json::parse(info.out)["objects"].get<std::size_t>(), m.size());
    }
    ASSERT_EQ(runMop(learn("--memory", db)).first, 0) << "rerun after a kill at " << t << " s";
    ASSERT_EQ(runMop({"active", "export", db, "--out", path("export.json")}).first, 0);
    EXPECT_TRUE(sameBytes(mop::readTextFile(path("export.json")), ref)) << "kill at " << t << " s";
  }
  EXPECT_GE(killed, 2) << "run took " << t_learn << " s";
}

// `mop experiment categorization` keeps its finished phases in OUT/checkpoint: killed at any
// moment and rerun, it writes the outputs of an uninterrupted run (the protocol's training time
// aside when the kill came before the protocol was kept: it is measured again) and removes the
// checkpoint.
TEST_F(KillTest, CategorizationExperimentResumesFromItsCheckpoint) {
  ASSERT_EQ(runMop({"synth", "turntable", "--preset", "shapes", "--instances", "3", "--views", "4",
                    "--scale", "0.3", "--seed", "4", "--out", path("ds")})
                .first,
            0);
  ASSERT_EQ(runMop({"features", path("ds"), "--out", path("f.mopfeat")}).first, 0);
  auto experimentTo = [&](const std::string& out) {
    return std::vector<std::string>{
        "experiment", "categorization", "--features", path("f.mopfeat"),
        "--quick",    "--words",        "8",          "--train-objects",
        "2",          "--splits",       "8",          "--curve-repetitions",
        "40",         "--out",          out};
  };
  // The files compared: all, with the measured times (timing.json, categorization.json's
  // training time per split) left out.
  auto outputs = [](const std::string& dir) {
    auto files = snapshot(dir);
    files.erase("timing.json");
    mop::Json j = mop::Json::parse(files.at("categorization.json"));
    j.erase("train_seconds_per_split");
    files["categorization.json"] = j.dump();
    return files;
  };
  const auto [rc, t_ref] = runMop(experimentTo(path("ref")));
  ASSERT_EQ(rc, 0);
  const auto ref = outputs(path("ref"));
  ASSERT_FALSE(fs::exists(path("ref/checkpoint")));
  // The run is short (≈ 1.5 s idle), so one slow reference under load would put the later kills
  // after the end: the kill moments follow the faster of two uninterrupted runs (the second one
  // must write the same files, too).
  const auto [rc2, t_again] = runMop(experimentTo(path("ref2")));
  ASSERT_EQ(rc2, 0);
  EXPECT_TRUE(sameFiles(outputs(path("ref2")), ref));
  const double t_run = std::min(t_ref, t_again);
  int killed = 0, resumed = 0;
  for (double t : killMoments(t_run)) {
    const std::string out = path("exp");
    fs::remove_all(out);
    killed += runAndKill(experimentTo(out), t);
    const std::string kept = out + "/checkpoint/protocol.json";
    mop::Json kept_seconds;  // the kept protocol's training time, which the rerun must write
    if (fs::exists(kept)) {
      ASSERT_NO_THROW(kept_seconds =
                          mop::readJsonFile(kept)["phase"]["report"]["train_seconds_per_split"]);
      ++resumed;
    }
    ASSERT_EQ(runMop(experimentTo(out)).first, 0) << "rerun after a kill at " << t << " s";
    EXPECT_TRUE(sameFiles(outputs(out), ref)) << "kill at " << t << " s";
    if (!kept_seconds.is_null()) {
      EXPECT_EQ(mop::readJsonFile(out + "/categorization.json")["train_seconds_per_split"],
                kept_seconds);
    }
    EXPECT_FALSE(fs::exists(out + "/checkpoint"));
    EXPECT_TRUE(temporaries(out).empty()) << temporaries(out)[0];
  }
  EXPECT_GE(killed, 2) << "run took " << t_run << " s";
  EXPECT_GE(resumed, 1) << "no kill came after the protocol phase (run took " << t_run << " s)";
}
