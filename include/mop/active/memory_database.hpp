#pragma once
//! \file memory_database.hpp
//! The object memory as an SQLite database (Debian's libsqlite3, embedded, no server): the
//! robot's long-term store of what it learned (sec. 3.4). Tables: `objects`, `keyframes`
//! (feature, viewpoint, joints, thumbnail), `view_estimates` (the V_est map of each object,
//! sec. 3.5.1), `clusters` and `cluster_objects` (the appearance clusters of sec. 3.5.3 over all
//! objects), `meta` (format, version, feature dimension). docs/formats.md has the schema.
//!
//! Every learned object is committed in one transaction together with its V_est map and the
//! clusters recomputed over the memory, so a memory holds exactly the objects whose commit
//! finished, whatever happens to the process. The database runs in WAL mode: readers (a
//! recogniser) can open and read it while another process adds objects, and see whole objects.

#include <memory>
#include <string>
#include <vector>

#include "mop/active/appearance_clusters.hpp"
#include "mop/active/object_memory.hpp"
#include "mop/active/view_estimate_map.hpp"
#include "mop/core/json.hpp"

namespace mop::active {

//! True when the file starts with SQLite's header ("SQLite format 3\0").
bool isSqliteFile(const std::string& path);
//! An object memory by its first bytes: a database, or a JSON export (its "mop-object-memory"
//! format name within the first 256 bytes). Cheap; the file is not validated.
bool looksLikeObjectMemory(const std::string& path);

//! What a memory database holds, without loading the features.
struct MemoryDatabaseSummary {
  std::size_t objects = 0, keyframes = 0, thumbnails = 0, clusters = 0, view_estimates = 0;
  int feature_dim = -1;  //!< -1 while the memory is empty
  std::vector<std::string> names;
};

//! The stored V_est map of one object: the expected feature at every cell of the grid of
//! ViewEstimateMap (θ_i = θ_min + i·step, φ_j = φ_min + j·step, both clamped to the region).
struct StoredViewEstimate {
  ViewRegion region;
  double grid_step = 0;
  int k = 0, nt = 0, np = 0, dim = 0;
  std::vector<float> data;  //!< [theta][phi][dim]
};

struct StoredClusters {
  Eigen::MatrixXf centers;  //!< clusters × dim
  Eigen::MatrixXd makeup;   //!< clusters × objects: P(c | o), objects in memory order
  Eigen::VectorXd prior;    //!< P(c)
  double distance_scale = 0;
};

class MemoryDatabase {
 public:
  static constexpr const char* kFormat = "mop-object-memory-db";
  static constexpr int kFormatVersion = 1;

  //! Opens an existing memory read-only (IoError naming the file when it is missing, not an
  //! SQLite file, not a mop memory, of another version, or corrupt).
  static MemoryDatabase openForReading(const std::string& path);
  //! Opens a memory for adding objects, creating it (and its directory) when absent.
  static MemoryDatabase openForWriting(const std::string& path);

  MemoryDatabase(MemoryDatabase&&) noexcept;
  MemoryDatabase& operator=(MemoryDatabase&&) noexcept;
  ~MemoryDatabase();

  const std::string& path() const { return path_; }
  MemoryDatabaseSummary summary() const;
  std::vector<std::string> objectNames() const;  //!< in commit order
  //! All committed objects, in commit order, validated like ObjectMemory::add (IoError).
  ObjectMemory load() const;
  StoredViewEstimate viewEstimate(const std::string& object) const;
  StoredClusters clusters() const;

  //! Commits one object in one transaction: its keyframes (with their thumbnails as PNG), its
  //! V_est map under `map_options`, and the appearance clusters recomputed over all objects.
  //! InvalidArgument for a duplicate name, no keyframes or another feature dimension.
  void add(const ObjectModel& model, const ViewEstimateOptions& map_options = {},
           const AppearanceClusterOptions& cluster_options = {});
  //! Folds the write-ahead log into the database file (a reader of the bare file sees all).
  void checkpoint();

  struct Impl;  //!< the connection (memory_database.cpp)

 private:
  explicit MemoryDatabase(std::unique_ptr<Impl> impl, std::string path);
  std::unique_ptr<Impl> impl_;
  std::string path_;
};

//! Writes `memory` as a new database at `path` (atomically: temporary file + rename).
void saveMemoryDatabase(const ObjectMemory& memory, const std::string& path,
                        const ViewEstimateOptions& map_options = {},
                        const AppearanceClusterOptions& cluster_options = {});

//! What `mop info` prints for an object memory, a database or a JSON export: {"kind":
//! "object_memory", "path", "storage" ("sqlite" | "json"), "objects", "keyframes",
//! "feature_dim", "object_names"} and, for a database, its thumbnail, view-estimate and cluster
//! counts. IoError naming the file when it cannot be read.
Json describeMemoryFile(const std::string& path);

}  // namespace mop::active
