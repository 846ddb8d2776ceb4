// isSqliteFile (memory_database.hpp), apart from the database code: `mop info` sniffs a file
// without linking SQLite or the image codecs of the thumbnails.
#include <cstring>
#include <fstream>

#include "mop/active/memory_database.hpp"

namespace mop::active {

bool isSqliteFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[16] = {};
  if (!in.read(magic, 16)) return false;
  return std::memcmp(magic, "SQLite format 3\0", 16) == 0;
}

}  // namespace mop::active
