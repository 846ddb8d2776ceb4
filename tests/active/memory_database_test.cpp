// The SQLite object memory: round trip against the in-memory ObjectMemory, one transaction per
// object, the stored V_est maps and clusters against the recogniser's own, concurrent readers,
// damaged files.

#include "mop/active/memory_database.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "mop/active/appearance_clusters.hpp"
#include "mop/active/view_estimate_map.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/json.hpp"
#include "mop/core/rng.hpp"

using namespace mop;
using namespace mop::active;
namespace fs = std::filesystem;

namespace {

//! An object with `n` keyframes of random features, viewpoints in the default region, joints
//! and (for every other keyframe) a random thumbnail.
ObjectModel randomObject(const std::string& name, int n, int dim, std::uint64_t seed) {
  Rng rng(seed);
  ObjectModel m;
  m.name = name;
  const ViewRegion region;
  for (int i = 0; i < n; ++i) {
    Keyframe k;
    k.feature.resize(dim);
    for (int j = 0; j < dim; ++j) k.feature[j] = static_cast<float>(rng.uniform());
    k.viewpoint = region.sample(rng);
    k.joints.resize(7);
    for (int j = 0; j < 7; ++j) k.joints[j] = rng.uniform(-1, 1);
    if (i % 2 == 0) {
      k.thumbnail.create(12, 16, CV_8UC3);
      cv::randu(k.thumbnail, 0, 255);
    }
    m.keyframes.push_back(std::move(k));
  }
  return m;
}

void expectSameMemory(const ObjectMemory& a, const ObjectMemory& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t o = 0; o < a.size(); ++o) {
    const auto& x = a.objects()[o];
    const auto& y = b.objects()[o];
    EXPECT_EQ(x.name, y.name);
    ASSERT_EQ(x.keyframes.size(), y.keyframes.size());
    for (std::size_t i = 0; i < x.keyframes.size(); ++i) {
      const auto& p = x.keyframes[i];
      const auto& q = y.keyframes[i];
      EXPECT_EQ(p.feature, q.feature);  // bit-exact: stored as float32
      EXPECT_EQ(p.viewpoint.theta, q.viewpoint.theta);
      EXPECT_EQ(p.viewpoint.phi, q.viewpoint.phi);
      EXPECT_EQ(p.joints, q.joints);
      ASSERT_EQ(p.thumbnail.empty(), q.thumbnail.empty());
      if (!p.thumbnail.empty()) {
        EXPECT_EQ(cv::norm(p.thumbnail, q.thumbnail, cv::NORM_INF), 0);
      }
    }
  }
}

}  // namespace

TEST(MemoryDatabase, RoundTripEqualsTheMemoryAndTheJsonExport) {
  TempDir dir;
  ObjectMemory memory;
  for (int o = 0; o < 4; ++o)
    memory.add(randomObject("obj" + std::to_string(o), 5 + o, 24, 10 + o));
  const std::string db = dir.path() + "/m.sqlite";
  saveMemoryDatabase(memory, db);
  EXPECT_TRUE(isSqliteFile(db));
  EXPECT_FALSE(fs::exists(db + "-wal") && fs::file_size(db + "-wal") > 0);
  const ObjectMemory back = MemoryDatabase::openForReading(db).load();
  expectSameMemory(memory, back);
  // ObjectMemory::load reads the database too, and the JSON export keeps all but thumbnails.
  expectSameMemory(memory, ObjectMemory::load(db));
  back.save(dir.path() + "/m.json");
  const ObjectMemory json = ObjectMemory::load(dir.path() + "/m.json");
  ASSERT_EQ(json.size(), 4u);
  EXPECT_EQ(json.objects()[3].keyframes[7].feature, memory.objects()[3].keyframes[7].feature);
  const auto s = MemoryDatabase::openForReading(db).summary();
  EXPECT_EQ(s.objects, 4u);
  EXPECT_EQ(s.keyframes, memory.keyframeCount());
  EXPECT_EQ(s.thumbnails, 3u + 3u + 4u + 4u);  // every other keyframe of 5, 6, 7, 8
  EXPECT_EQ(s.feature_dim, 24);
  EXPECT_EQ(s.view_estimates, 4u);
  EXPECT_EQ(s.names, (std::vector<std::string>{"obj0", "obj1", "obj2", "obj3"}));
}

TEST(MemoryDatabase, AddIsOneTransactionAndRejectsBadObjects) {
  TempDir dir;
  const std::string path = dir.path() + "/m.sqlite";
  MemoryDatabase db = MemoryDatabase::openForWriting(path);
  db.add(randomObject("a", 6, 10, 1));
  EXPECT_THROW(db.add(randomObject("a", 3, 10, 2)), InvalidArgument);  // duplicate
  EXPECT_THROW(db.add(randomObject("b", 3, 11, 3)), InvalidArgument);  // other dimension
  ObjectModel nan = randomObject("c", 3, 10, 4);
  nan.keyframes[2].feature[0] = std::nanf("");
  EXPECT_THROW(db.add(nan), InvalidArgument);  // fails after 2 keyframes would have been written
  ObjectModel none;
  none.name = "d";
  EXPECT_THROW(db.add(none), InvalidArgument);
  // Nothing of the failed adds is left behind: one object, its six keyframes.
  const auto s = MemoryDatabase::openForReading(path).summary();
  EXPECT_EQ(s.objects, 1u);
  EXPECT_EQ(s.keyframes, 6u);
  // A second writer adds to the same file.
  MemoryDatabase other = MemoryDatabase::openForWriting(path);
  other.add(randomObject("e", 4, 10, 5));
  EXPECT_EQ(db.objectNames(), (std::vector<std::string>{"a", "e"}));
}

TEST(MemoryDatabase, StoredViewEstimatesAndClustersEqualTheRecognisersOwn) {
  TempDir dir;
  ObjectMemory memory;
  for (int o = 0; o < 3; ++o) memory.add(randomObject("o" + std::to_string(o), 12, 8, 40 + o));
  ViewEstimateOptions vo;
  vo.grid_step = deg2rad(10.0);
  const std::string path = dir.path() + "/m.sqlite";
  saveMemoryDatabase(memory, path, vo);
  const MemoryDatabase db = MemoryDatabase::openForReading(path);
  // V_est of the whole memory (what RecognitionModel builds) at every stored cell.
  const ViewEstimateMap map(memory, vo);
  for (int o = 0; o < 3; ++o) {
    const StoredViewEstimate v = db.viewEstimate("o" + std::to_string(o));
    ASSERT_EQ(v.dim, 8);
    ASSERT_EQ(v.data.size(), static_cast<std::size_t>(v.nt) * v.np * v.dim);
    EXPECT_EQ(v.grid_step, vo.grid_step);
    for (int i = 0; i < v.nt; ++i)
      for (int j = 0; j < v.np; ++j) {
        const Viewpoint at{std::min(v.region.theta_min + i * v.grid_step, v.region.theta_max),
                           std::min(v.region.phi_min + j * v.grid_step, v.region.phi_max)};
        const float* want = map.at(o, at);
        for (int d = 0; d < v.dim; ++d)
          ASSERT_EQ(v.data[(static_cast<std::size_t>(i) * v.np + j) * v.dim + d], want[d]);
      }
  }
  EXPECT_THROW(db.viewEstimate("nosuch"), IoError);
  const AppearanceClusters clusters(memory);
  const StoredClusters c = db.clusters();
  ASSERT_EQ(c.centers.rows(), clusters.clusterCount());
  EXPECT_EQ(c.centers, clusters.centers());
  EXPECT_EQ(c.makeup, clusters.clusterMakeup());
  EXPECT_EQ(c.prior, clusters.clusterPrior());
  EXPECT_EQ(c.distance_scale, clusters.distanceScale());
  // Each object's keyframes are spread over the clusters: its column sums to 1.
  for (int o = 0; o < 3; ++o) EXPECT_NEAR(c.makeup.col(o).sum(), 1.0, 1e-12);
}

TEST(MemoryDatabase, ReadersSeeWholeObjectsWhileAnotherConnectionWrites) {
  TempDir dir;
  const std::string path = dir.path() + "/m.sqlite";
  MemoryDatabase writer = MemoryDatabase::openForWriting(path);
  writer.add(randomObject("first", 4, 16, 99));
  constexpr int kObjects = 15;
  std::atomic<bool> done{false};
  std::thread t([&] {
    for (int o = 0; o < kObjects; ++o)
      writer.add(randomObject("w" + std::to_string(o), 3 + o % 5, 16, 100 + o));
    done = true;
  });
  std::size_t last = 0, reads = 0;
  bool ok = true;
  while (!done || reads == 0) {
    const MemoryDatabase reader = MemoryDatabase::openForReading(path);
    const ObjectMemory m = reader.load();  // validates every object's keyframe count
    const auto s = reader.summary();
    ok = ok && m.size() >= last && s.objects >= m.size() && s.objects == s.view_estimates;
    for (std::size_t o = 1; o < m.size(); ++o)
      ok = ok && m.objects()[o].keyframes.size() == 3 + (o - 1) % 5;
    last = m.size();
    ++reads;
  }
  t.join();
  EXPECT_TRUE(ok);
  EXPECT_GE(reads, 1u);
  EXPECT_EQ(MemoryDatabase::openForReading(path).load().size(), kObjects + 1u);
}

// A writer killed in the middle of a transaction leaves a hot rollback journal, which only a
// connection that may write can roll back: a read-only open then fails with
// SQLITE_READONLY_ROLLBACK ("attempt to write a readonly database", seen in
// KillTest.ActiveLearnCommitsWholeObjects). Here a child process deletes the memory's meta rows
// in rollback-journal mode and exits without committing or closing; reading must still work and
// give the memory as it was committed.
TEST(MemoryDatabase, ReadsTheMemoryOfAWriterThatWasKilled) {
  TempDir dir;
  const std::string path = dir.path() + "/m.sqlite";
  {
    MemoryDatabase writer = MemoryDatabase::openForWriting(path);
    writer.add(randomObject("first", 4, 16, 7));
    writer.add(randomObject("second", 5, 16, 8));
  }
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    sqlite3* db = nullptr;
    bool ok = sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK;
    for (const char* sql : {"PRAGMA journal_mode = DELETE", "PRAGMA cache_size = 1",
                            "BEGIN IMMEDIATE", "DELETE FROM meta", "DELETE FROM keyframes"})
      ok = ok && sqlite3_exec(db, sql, nullptr, nullptr, nullptr) == SQLITE_OK;
    std::_Exit(ok ? 0 : 3);  // no COMMIT, no close: the journal stays hot
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "child status " << status;
  ASSERT_TRUE(fs::exists(path + "-journal"));
  const MemoryDatabase reader = MemoryDatabase::openForReading(path);
  const ObjectMemory m = reader.load();
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m.objects()[1].name, "second");
  EXPECT_EQ(m.objects()[1].keyframes.size(), 5u);
}

TEST(MemoryDatabase, DamagedFilesAreErrorsNamingTheFile) {
  TempDir dir;
  ObjectMemory memory;
  memory.add(randomObject("a", 40, 64, 7));
  memory.add(randomObject("b", 40, 64, 8));
  const std::string good = dir.path() + "/good.sqlite";
  saveMemoryDatabase(memory, good);
  const std::string bytes = readTextFile(good);
  auto expectIoError = [&](const std::string& name, const std::string& contents) {
    const std::string p = dir.path() + "/" + name;
    {
      std::ofstream out(p, std::ios::binary);
      out << contents;
    }
    try {
      (void)ObjectMemory::load(p);
      ADD_FAILURE() << name << ": no error";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  };
  expectIoError("truncated.sqlite", bytes.substr(0, bytes.size() / 2));
  expectIoError("header.sqlite", bytes.substr(0, 100));
  // Page 2's b-tree header (pages are 4096 bytes) overwritten: not a valid page type.
  ASSERT_GT(bytes.size(), 8192u);
  std::string flipped = bytes;
  for (std::size_t i = 4096; i < 4108; ++i) flipped[i] = '\xff';
  expectIoError("flipped.sqlite", flipped);
  expectIoError("text.sqlite", "SQLite format 3");
  expectIoError("empty.sqlite", std::string());
  EXPECT_THROW(MemoryDatabase::openForReading(dir.path() + "/none.sqlite"), IoError);
  // openForWriting refuses to take over a file that is not a database.
  {
    std::ofstream out(dir.path() + "/note.txt");
    out << "hello";
  }
  EXPECT_THROW(MemoryDatabase::openForWriting(dir.path() + "/note.txt"), IoError);
  EXPECT_EQ(readTextFile(dir.path() + "/note.txt"), "hello");
}
