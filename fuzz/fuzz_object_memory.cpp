// Object memories written by `mop active learn`: the SQLite database and the JSON export
// (mop::active::ObjectMemory::load, MemoryDatabase): `mop active recognize`, `mop info`.
#include <cstring>

#include "fuzz_support.hpp"
#include "mop/active/memory_database.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool sqlite = size >= 16 && std::memcmp(data, "SQLite format 3", 15) == 0;
  const std::string path =
      mop::fuzz::inputAsFile(sqlite ? "memory.sqlite" : "memory.json", data, size);
  mop::fuzz::expectCleanRejection([&] { (void)mop::active::ObjectMemory::load(path); });
  if (sqlite)
    mop::fuzz::expectCleanRejection([&] {
      const auto db = mop::active::MemoryDatabase::openForReading(path);
      (void)db.summary();
      (void)db.clusters();
      for (const auto& n : db.objectNames()) (void)db.viewEstimate(n);
    });
  return 0;
}
