// isSqliteFile and looksLikeObjectMemory (memory_database.hpp), apart from the database code: `mop
// info` sniffs a file without linking SQLite or the image codecs of the thumbnails.
#include <cstring>
#include <fstream>
#include <string>

#include "mop/active/memory_database.hpp"

namespace mop::active {

bool isSqliteFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[16] = {};
  if (!in.read(magic, 16)) return false;
  return std::memcmp(magic, "SQLite format 3\0", 16) == 0;
}

bool looksLikeObjectMemory(const std::string& path) {
  if (isSqliteFile(path)) return true;
  // A JSON export: nlohmann writes keys sorted, so "format" comes first.
  std::ifstream in(path, std::ios::binary);
  std::string head(256, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head.find("\"mop-object-memory\"") != std::string::npos;
}

}  // namespace mop::active
