#include "mop/active/memory_database.hpp"

#include <sqlite3.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"

namespace mop::active {

namespace fs = std::filesystem;

namespace {

// Schema version 1. Features are float32, joints and clusters float64, all little-endian blobs.
constexpr const char* kSchema = R"sql(
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE objects (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  keyframes INTEGER NOT NULL);
CREATE TABLE keyframes (
  object_id INTEGER NOT NULL REFERENCES objects(id),
  idx INTEGER NOT NULL,
  theta REAL NOT NULL,
  phi REAL NOT NULL,
  feature BLOB NOT NULL,
  joints BLOB NOT NULL,
  thumbnail BLOB,
  PRIMARY KEY (object_id, idx));
CREATE TABLE view_estimates (
  object_id INTEGER PRIMARY KEY REFERENCES objects(id),
  theta_min REAL NOT NULL, theta_max REAL NOT NULL, phi_min REAL NOT NULL, phi_max REAL NOT NULL,
  grid_step REAL NOT NULL, k INTEGER NOT NULL, nt INTEGER NOT NULL, np INTEGER NOT NULL,
  dim INTEGER NOT NULL, data BLOB NOT NULL);
CREATE TABLE clusters (
  idx INTEGER PRIMARY KEY,
  center BLOB NOT NULL,
  prior REAL NOT NULL);
CREATE TABLE cluster_objects (
  cluster INTEGER NOT NULL REFERENCES clusters(idx),
  object_id INTEGER NOT NULL REFERENCES objects(id),
  fraction REAL NOT NULL,
  PRIMARY KEY (cluster, object_id));
)sql";

}  // namespace

struct MemoryDatabase::Impl {
  sqlite3* db = nullptr;
  std::string path;
  ~Impl() {
    if (db) sqlite3_close_v2(db);
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw IoError(path, what + (db ? std::string(": ") + sqlite3_errmsg(db) : std::string()));
  }
  void exec(const char* sql) {
    char* err = nullptr;
    if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err ? err : "unknown error";
      sqlite3_free(err);
      throw IoError(path, std::string("SQLite: ") + msg);
    }
  }
};

namespace {

//! A prepared statement; step() returns true while rows come.
class Statement {
 public:
  Statement(const MemoryDatabase::Impl& d, const char* sql) : d_(d) {
    if (sqlite3_prepare_v2(d.db, sql, -1, &s_, nullptr) != SQLITE_OK)
      d.fail("not a mop object memory (cannot prepare '" + std::string(sql).substr(0, 40) + "')");
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    d_.fail("SQLite step failed");
  }
  void reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  void run() {
    step();
    reset();
  }
  Statement& bind(int i, double v) { return check(sqlite3_bind_double(s_, i, v)); }
  Statement& bind(int i, long long v) { return check(sqlite3_bind_int64(s_, i, v)); }
  Statement& bind(int i, const std::string& v) {
    return check(sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }
  //! An empty range is an empty blob (not NULL).
  Statement& bindBlob(int i, const void* p, std::size_t n) {
    if (!p || n == 0) return check(sqlite3_bind_zeroblob(s_, i, 0));
    return check(sqlite3_bind_blob64(s_, i, p, n, SQLITE_TRANSIENT));
  }
  //! An empty range is NULL.
  Statement& bindOptionalBlob(int i, const void* p, std::size_t n) {
    if (!p || n == 0) return check(sqlite3_bind_null(s_, i));
    return check(sqlite3_bind_blob64(s_, i, p, n, SQLITE_TRANSIENT));
  }
  long long integer(int c) const { return sqlite3_column_int64(s_, c); }
  double real(int c) const { return sqlite3_column_double(s_, c); }
  std::string text(int c) const {
    const auto* t = sqlite3_column_text(s_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  int type(int c) const { return sqlite3_column_type(s_, c); }
  //! A blob of `T`s; IoError when its size is not a multiple of sizeof(T) or not `expect` long.
  template <typename T>
  std::vector<T> blob(int c, const std::string& what, long long expect = -1) const {
    const int n = sqlite3_column_bytes(s_, c);
    const void* p = sqlite3_column_blob(s_, c);
    if (n % static_cast<int>(sizeof(T)) != 0 ||
        (expect >= 0 && n != expect * static_cast<long long>(sizeof(T))))
      d_.fail("corrupt " + what + " (" + std::to_string(n) + " bytes)");
    std::vector<T> v(static_cast<std::size_t>(n) / sizeof(T));
    if (n > 0) std::memcpy(v.data(), p, static_cast<std::size_t>(n));
    return v;
  }
  std::vector<unsigned char> bytes(int c) const { return blob<unsigned char>(c, "blob"); }

 private:
  Statement& check(int rc) {
    if (rc != SQLITE_OK) d_.fail("SQLite bind failed");
    return *this;
  }
  const MemoryDatabase::Impl& d_;
  sqlite3_stmt* s_ = nullptr;
};

std::string metaValue(const MemoryDatabase::Impl& d, const std::string& key) {
  Statement s(d, "SELECT value FROM meta WHERE key = ?");
  s.bind(1, key);
  if (!s.step()) d.fail("not a mop object memory (no '" + key + "' in table meta)");
  return s.text(0);
}

void setMeta(MemoryDatabase::Impl& d, const std::string& key, const std::string& value) {
  Statement s(d, "INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)");
  s.bind(1, key).bind(2, value);
  s.run();
}

void checkFormat(const MemoryDatabase::Impl& d) {
  if (metaValue(d, "format") != MemoryDatabase::kFormat)
    d.fail(std::string("not a mop object memory (meta format is not ") + MemoryDatabase::kFormat +
           ")");
  const std::string v = metaValue(d, "version");
  if (v != std::to_string(MemoryDatabase::kFormatVersion))
    d.fail("object memory database version " + v + " is not supported (expected " +
           std::to_string(MemoryDatabase::kFormatVersion) + ")");
}

void configure(MemoryDatabase::Impl& d) {
  sqlite3_busy_timeout(d.db, 30000);  // wait for a concurrent writer's commit [ms]
  sqlite3_extended_result_codes(d.db, 1);
}

}  // namespace

MemoryDatabase::MemoryDatabase(std::unique_ptr<Impl> impl, std::string path)
    : impl_(std::move(impl)), path_(std::move(path)) {}
MemoryDatabase::MemoryDatabase(MemoryDatabase&&) noexcept = default;
MemoryDatabase& MemoryDatabase::operator=(MemoryDatabase&&) noexcept = default;
MemoryDatabase::~MemoryDatabase() = default;

namespace {

std::unique_ptr<MemoryDatabase::Impl> openReadOnly(const std::string& path) {
  auto d = std::make_unique<MemoryDatabase::Impl>();
  d->path = path;
  if (sqlite3_open_v2(path.c_str(), &d->db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK)
    d->fail("cannot open the object memory");
  configure(*d);
  return d;
}

// A quick structural check so that a damaged file is reported here, not halfway through.
void quickCheck(MemoryDatabase::Impl& d) {
  Statement s(d, "PRAGMA quick_check");
  if (!s.step() || s.text(0) != "ok") d.fail("corrupt database (" + s.text(0) + ")");
}

// The journal of a writer that was killed: a WAL whose index must be rebuilt
// (SQLITE_READONLY_RECOVERY) or a hot rollback journal, left while the database switched to WAL
// (SQLITE_READONLY_ROLLBACK). Only a connection that may write can recover either; one that
// reads the schema does it: the committed transactions stay, the unfinished one is dropped.
bool recoverJournal(const std::string& path) {
  sqlite3* db = nullptr;
  const bool opened =
      sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK;
  bool ok = false;
  if (opened) {
    sqlite3_busy_timeout(db, 30000);
    ok = sqlite3_exec(db, "SELECT count(*) FROM sqlite_master", nullptr, nullptr, nullptr) ==
         SQLITE_OK;
  }
  sqlite3_close(db);
  return ok;
}

}  // namespace

MemoryDatabase MemoryDatabase::openForReading(const std::string& path) {
  requireFile(path);
  if (!isSqliteFile(path)) throw IoError(path, "not an SQLite object memory (no SQLite header)");
  std::unique_ptr<Impl> d = openReadOnly(path);
  try {
    quickCheck(*d);
  } catch (const IoError&) {
    const int code = sqlite3_extended_errcode(d->db);
    if ((code != SQLITE_READONLY_RECOVERY && code != SQLITE_READONLY_ROLLBACK) ||
        !recoverJournal(path))
      throw;
    d = openReadOnly(path);
    quickCheck(*d);
  }
  checkFormat(*d);
  return MemoryDatabase(std::move(d), path);
}

MemoryDatabase MemoryDatabase::openForWriting(const std::string& path) {
  std::error_code ec;
  const fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  const bool existed = fs::exists(p, ec);
  if (existed && !isSqliteFile(path) && fs::file_size(p, ec) > 0)
    throw IoError(path, "exists and is not an SQLite object memory; not overwritten");
  auto d = std::make_unique<Impl>();
  d->path = path;
  if (sqlite3_open_v2(path.c_str(), &d->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK)
    d->fail("cannot open the object memory for writing");
  configure(*d);
  d->exec("PRAGMA journal_mode = WAL");
  d->exec("PRAGMA synchronous = FULL");
  d->exec("PRAGMA foreign_keys = ON");
  d->exec("BEGIN IMMEDIATE");
  bool fresh = false;
  {
    Statement s(*d, "SELECT count(*) FROM sqlite_master WHERE type = 'table'");
    s.step();
    fresh = s.integer(0) == 0;
  }
  if (fresh) {
    d->exec(kSchema);
    setMeta(*d, "format", kFormat);
    setMeta(*d, "version", std::to_string(kFormatVersion));
    setMeta(*d, "feature_dim", "-1");
  }
  d->exec("COMMIT");
  checkFormat(*d);
  return MemoryDatabase(std::move(d), path);
}

std::vector<std::string> MemoryDatabase::objectNames() const {
  Statement s(*impl_, "SELECT name FROM objects ORDER BY id");
  std::vector<std::string> names;
  while (s.step()) names.push_back(s.text(0));
  return names;
}

namespace {

//! A read snapshot (WAL): every query inside sees the same committed objects.
class ReadSnapshot {
 public:
  explicit ReadSnapshot(MemoryDatabase::Impl& d) : d_(d), own_(sqlite3_get_autocommit(d.db) != 0) {
    if (own_) d_.exec("BEGIN");
  }
  ~ReadSnapshot() {
    if (own_) sqlite3_exec(d_.db, "COMMIT", nullptr, nullptr, nullptr);
  }
  ReadSnapshot(const ReadSnapshot&) = delete;
  ReadSnapshot& operator=(const ReadSnapshot&) = delete;

 private:
  MemoryDatabase::Impl& d_;
  bool own_;
};

long long countOf(const MemoryDatabase::Impl& d, const char* sql) {
  Statement s(d, sql);
  s.step();
  return s.integer(0);
}

int featureDimOf(const MemoryDatabase::Impl& d) {
  const std::string v = metaValue(d, "feature_dim");
  try {
    std::size_t used = 0;
    const int dim = std::stoi(v, &used);
    if (used == v.size() && dim >= -1 && dim != 0) return dim;
  } catch (const std::exception&) {
  }
  d.fail("corrupt meta feature_dim '" + v + "'");
}

}  // namespace

MemoryDatabaseSummary MemoryDatabase::summary() const {
  ReadSnapshot snap(*impl_);
  MemoryDatabaseSummary s;
  s.objects = static_cast<std::size_t>(countOf(*impl_, "SELECT count(*) FROM objects"));
  s.keyframes = static_cast<std::size_t>(countOf(*impl_, "SELECT count(*) FROM keyframes"));
  s.thumbnails = static_cast<std::size_t>(
      countOf(*impl_, "SELECT count(*) FROM keyframes WHERE thumbnail IS NOT NULL"));
  s.clusters = static_cast<std::size_t>(countOf(*impl_, "SELECT count(*) FROM clusters"));
  s.view_estimates =
      static_cast<std::size_t>(countOf(*impl_, "SELECT count(*) FROM view_estimates"));
  s.feature_dim = featureDimOf(*impl_);
  s.names = objectNames();
  return s;
}

ObjectMemory MemoryDatabase::load() const {
  ReadSnapshot snap(*impl_);
  const int dim = featureDimOf(*impl_);
  ObjectMemory memory;
  Statement objs(*impl_, "SELECT id, name, keyframes FROM objects ORDER BY id");
  Statement kfs(*impl_,
                "SELECT theta, phi, feature, joints, thumbnail FROM keyframes WHERE object_id = ? "
                "ORDER BY idx");
  while (objs.step()) {
    ObjectModel m;
    m.name = objs.text(1);
    const long long expect = objs.integer(2);
    kfs.bind(1, objs.integer(0));
    while (kfs.step()) {
      Keyframe k;
      k.viewpoint = {kfs.real(0), kfs.real(1)};
      const auto f = kfs.blob<float>(2, "feature of '" + m.name + "'", dim);
      k.feature = Eigen::Map<const Eigen::VectorXf>(f.data(), static_cast<Eigen::Index>(f.size()));
      const auto q = kfs.blob<double>(3, "joints of '" + m.name + "'");
      k.joints = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
      if (kfs.type(4) == SQLITE_BLOB) {
        const auto png = kfs.bytes(4);
        k.thumbnail = cv::imdecode(png, cv::IMREAD_COLOR);
        if (k.thumbnail.empty()) impl_->fail("corrupt thumbnail of '" + m.name + "'");
      }
      m.keyframes.push_back(std::move(k));
    }
    kfs.reset();
    if (static_cast<long long>(m.keyframes.size()) != expect)
      impl_->fail("object '" + m.name + "' has " + std::to_string(m.keyframes.size()) +
                  " keyframes, its row says " + std::to_string(expect));
    try {
      memory.add(std::move(m));
    } catch (const InvalidArgument& e) {
      throw IoError(path_, e.what());
    }
  }
  return memory;
}

StoredViewEstimate MemoryDatabase::viewEstimate(const std::string& object) const {
  Statement s(*impl_,
              "SELECT v.theta_min, v.theta_max, v.phi_min, v.phi_max, v.grid_step, v.k, v.nt, "
              "v.np, v.dim, v.data FROM view_estimates v JOIN objects o ON o.id = v.object_id "
              "WHERE o.name = ?");
  s.bind(1, object);
  if (!s.step()) impl_->fail("no V_est map of object '" + object + "'");
  StoredViewEstimate v;
  v.region = {s.real(0), s.real(1), s.real(2), s.real(3)};
  v.grid_step = s.real(4);
  v.k = static_cast<int>(s.integer(5));
  v.nt = static_cast<int>(s.integer(6));
  v.np = static_cast<int>(s.integer(7));
  v.dim = static_cast<int>(s.integer(8));
  if (v.nt <= 0 || v.np <= 0 || v.dim <= 0 || v.nt > 100000 || v.np > 100000 || v.dim > 1000000)
    impl_->fail("corrupt V_est map of '" + object + "' (grid " + std::to_string(v.nt) + " × " +
                std::to_string(v.np) + " × " + std::to_string(v.dim) + ")");
  v.data = s.blob<float>(9, "V_est map of '" + object + "'",
                         static_cast<long long>(v.nt) * v.np * v.dim);
  return v;
}

StoredClusters MemoryDatabase::clusters() const {
  ReadSnapshot snap(*impl_);
  const int dim = featureDimOf(*impl_);
  const long long K = countOf(*impl_, "SELECT count(*) FROM clusters");
  const long long O = countOf(*impl_, "SELECT count(*) FROM objects");
  StoredClusters c;
  if (K == 0 || dim < 0) return c;
  c.centers.resize(K, dim);
  c.prior.resize(K);
  c.makeup = Eigen::MatrixXd::Zero(K, O);
  c.distance_scale = std::stod(metaValue(*impl_, "cluster_distance_scale"));
  Statement cs(*impl_, "SELECT idx, center, prior FROM clusters ORDER BY idx");
  for (long long r = 0; cs.step(); ++r) {
    if (cs.integer(0) != r) impl_->fail("corrupt clusters table (indices not 0 … K−1)");
    const auto v = cs.blob<float>(1, "cluster centre", dim);
    for (int j = 0; j < dim; ++j) c.centers(r, j) = v[static_cast<std::size_t>(j)];
    c.prior[r] = cs.real(2);
  }
  // Objects in commit order: column o of the make-up is the o-th object by id.
  Statement ms(*impl_,
               "SELECT co.cluster, (SELECT count(*) FROM objects p WHERE p.id < co.object_id), "
               "co.fraction FROM cluster_objects co");
  while (ms.step()) {
    const long long k = ms.integer(0), o = ms.integer(1);
    if (k < 0 || k >= K || o < 0 || o >= O) impl_->fail("corrupt cluster_objects table");
    c.makeup(k, o) = ms.real(2);
  }
  return c;
}

void MemoryDatabase::add(const ObjectModel& model, const ViewEstimateOptions& map_options,
                         const AppearanceClusterOptions& cluster_options) {
  map_options.validate();
  cluster_options.validate();
  Impl& d = *impl_;
  // BEGIN IMMEDIATE takes the write lock now, so a concurrent writer waits here (busy timeout).
  d.exec("BEGIN IMMEDIATE");
  try {
    // Validate against what is committed, exactly as ObjectMemory::add does.
    ObjectMemory memory = load();
    memory.add(model);  // InvalidArgument: duplicate, no keyframes, other dimension
    const int dim = memory.featureDim();
    {
      Statement s(d, "INSERT INTO objects (name, keyframes) VALUES (?, ?)");
      s.bind(1, model.name).bind(2, static_cast<long long>(model.keyframes.size()));
      s.run();
    }
    const long long id = sqlite3_last_insert_rowid(d.db);
    Statement kf(d,
                 "INSERT INTO keyframes (object_id, idx, theta, phi, feature, joints, thumbnail) "
                 "VALUES (?, ?, ?, ?, ?, ?, ?)");
    for (std::size_t i = 0; i < model.keyframes.size(); ++i) {
      const Keyframe& k = model.keyframes[i];
      std::vector<unsigned char> png;
      if (!k.thumbnail.empty() && !cv::imencode(".png", k.thumbnail, png))
        throw DataError(model.name + ": cannot encode the thumbnail of keyframe " +
                        std::to_string(i));
      kf.bind(1, id).bind(2, static_cast<long long>(i));
      kf.bind(3, k.viewpoint.theta).bind(4, k.viewpoint.phi);
      kf.bindBlob(5, k.feature.data(), sizeof(float) * static_cast<std::size_t>(k.feature.size()));
      // An empty joint vector is an empty (not NULL) blob.
      kf.bindBlob(6, k.joints.data(), sizeof(double) * static_cast<std::size_t>(k.joints.size()));
      kf.bindOptionalBlob(7, png.data(), png.size());
      kf.run();
    }
    // The object's V_est map (sec. 3.5.1) on the grid of ViewEstimateMap.
    {
      ObjectMemory one;
      one.add(model);
      const ViewEstimateMap map(one, map_options);
      const ViewRegion& r = map_options.region;
      const double step = map_options.grid_step;
      const int nt = static_cast<int>(std::ceil((r.theta_max - r.theta_min) / step)) + 1;
      const int np = static_cast<int>(std::ceil((r.phi_max - r.phi_min) / step)) + 1;
      std::vector<float> data;
      data.reserve(static_cast<std::size_t>(nt) * np * dim);
      for (int i = 0; i < nt; ++i)
        for (int j = 0; j < np; ++j) {
          const float* f = map.at(0, {std::min(r.theta_min + i * step, r.theta_max),
                                      std::min(r.phi_min + j * step, r.phi_max)});
          data.insert(data.end(), f, f + dim);
        }
      Statement s(d,
                  "INSERT INTO view_estimates (object_id, theta_min, theta_max, phi_min, "
                  "phi_max, grid_step, k, nt, np, dim, data) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, "
                  "?, ?)");
      s.bind(1, id).bind(2, r.theta_min).bind(3, r.theta_max).bind(4, r.phi_min);
      s.bind(5, r.phi_max).bind(6, step).bind(7, static_cast<long long>(map_options.k));
      s.bind(8, static_cast<long long>(nt)).bind(9, static_cast<long long>(np));
      s.bind(10, static_cast<long long>(dim));
      s.bindBlob(11, data.data(), sizeof(float) * data.size());
      s.run();
    }
    // The appearance clusters (sec. 3.5.3) over all objects, replaced as a whole.
    {
      const AppearanceClusters clusters(memory, cluster_options);
      d.exec("DELETE FROM cluster_objects; DELETE FROM clusters;");
      Statement cs(d, "INSERT INTO clusters (idx, center, prior) VALUES (?, ?, ?)");
      Statement ms(d,
                   "INSERT INTO cluster_objects (cluster, object_id, fraction) VALUES (?, ?, ?)");
      std::vector<long long> ids;
      {
        Statement s(d, "SELECT id FROM objects ORDER BY id");
        while (s.step()) ids.push_back(s.integer(0));
      }
      for (int c = 0; c < clusters.clusterCount(); ++c) {
        const Eigen::VectorXf center = clusters.centers().row(c).transpose();
        cs.bind(1, static_cast<long long>(c));
        cs.bindBlob(2, center.data(), sizeof(float) * static_cast<std::size_t>(dim));
        cs.bind(3, clusters.clusterPrior()[c]);
        cs.run();
        for (std::size_t o = 0; o < ids.size(); ++o) {
          const double fr = clusters.clusterMakeup()(c, static_cast<Eigen::Index>(o));
          if (fr == 0) continue;
          ms.bind(1, static_cast<long long>(c)).bind(2, ids[o]).bind(3, fr);
          ms.run();
        }
      }
      char scale[64];
      std::snprintf(scale, sizeof scale, "%.17g", clusters.distanceScale());
      setMeta(d, "cluster_distance_scale", scale);
    }
    setMeta(d, "feature_dim", std::to_string(dim));
    d.exec("COMMIT");
  } catch (...) {
    sqlite3_exec(d.db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void MemoryDatabase::checkpoint() {
  if (sqlite3_wal_checkpoint_v2(impl_->db, nullptr, SQLITE_CHECKPOINT_TRUNCATE, nullptr, nullptr) !=
      SQLITE_OK)
    impl_->fail("WAL checkpoint failed");
}

void saveMemoryDatabase(const ObjectMemory& memory, const std::string& path,
                        const ViewEstimateOptions& map_options,
                        const AppearanceClusterOptions& cluster_options) {
  writeFileAtomic(path, [&](const std::string& tmp) {
    {
      MemoryDatabase db = MemoryDatabase::openForWriting(tmp);
      for (const auto& m : memory.objects()) db.add(m, map_options, cluster_options);
      // Fold the WAL back into the file so that the single file is complete when renamed.
      db.checkpoint();
    }
    std::error_code ec;
    fs::remove(tmp + "-wal", ec);
    fs::remove(tmp + "-shm", ec);
  });
}

Json describeMemoryFile(const std::string& path) {
  Json j = {{"kind", "object_memory"}, {"path", path}};
  if (isSqliteFile(path)) {
    const MemoryDatabaseSummary s = MemoryDatabase::openForReading(path).summary();
    j.update({{"storage", "sqlite"},
              {"objects", s.objects},
              {"keyframes", s.keyframes},
              {"feature_dim", s.feature_dim},
              {"thumbnails", s.thumbnails},
              {"view_estimates", s.view_estimates},
              {"clusters", s.clusters},
              {"object_names", s.names}});
    return j;
  }
  const ObjectMemory m = ObjectMemory::load(path);
  std::vector<std::string> names;
  for (const auto& o : m.objects()) names.push_back(o.name);
  j.update({{"storage", "json"},
            {"objects", m.size()},
            {"keyframes", m.keyframeCount()},
            {"feature_dim", m.featureDim()},
            {"object_names", names}});
  return j;
}

}  // namespace mop::active
