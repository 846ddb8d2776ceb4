#include "mop/core/files.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mop/core/error.hpp"

namespace fs = std::filesystem;

namespace mop {

namespace {
std::string tempSibling(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  std::ostringstream s;
  s << ".tmp." << target.filename().string() << "." << ::getpid() << "." << counter++;
  return (target.parent_path() / s.str()).string();
}
//! Removes temporaries of `target` (".tmp.<name>.<pid>.<n>…") left by processes that no
//! longer run (a killed writer): a rerun leaves the directory as a clean run would.
void removeStaleTemporaries(const fs::path& target) {
  const std::string prefix = ".tmp." + target.filename().string() + ".";
  std::error_code ec;
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const std::size_t dot = rest.find('.');
    if (dot == std::string::npos || dot == 0) continue;
    pid_t pid = 0;
    bool digits = true;
    for (std::size_t i = 0; i < dot; ++i) {
      if (rest[i] < '0' || rest[i] > '9')
        digits = false;
      else
        pid = pid * 10 + (rest[i] - '0');
    }
    if (!digits || pid <= 0 || pid == ::getpid()) continue;
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;  // still running (or not ours to know)
    std::error_code rm;
    fs::remove_all(it->path(), rm);
  }
}
}  // namespace

void writeFileAtomic(const std::string& path,
                     const std::function<void(const std::string&)>& write) {
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw IoError(path, "cannot create directory: " + ec.message());
  }
  removeStaleTemporaries(target);
  // Keep the real extension last so writers that dispatch on it (OpenCV, PCL) still work.
  const std::string tmp = tempSibling(target) + target.extension().string();
  try {
    write(tmp);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  if (!fs::exists(tmp)) throw IoError(path, "writer produced no file");
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw IoError(path, "cannot move into place: " + ec.message());
  }
}

void writeTextAtomic(const std::string& path, const std::string& contents) {
  writeFileAtomic(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw IoError(path, "cannot open for writing");
    out << contents;
    out.close();
    if (!out) throw IoError(path, "write failed (disk full?)");
  });
}

std::string readTextFile(const std::string& path) {
  requireFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open for reading");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw IoError(path, "read failed");
  return s.str();
}

void requireFile(const std::string& path) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (!fs::exists(st)) throw IoError(path, "no such file");
  if (fs::is_directory(st)) throw IoError(path, "is a directory, expected a file");
}

void requireDirectory(const std::string& path) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (!fs::exists(st)) throw IoError(path, "no such directory");
  if (!fs::is_directory(st)) throw IoError(path, "is not a directory");
}

TempDir::TempDir(const std::string& prefix) {
  const char* base = std::getenv("MOP_TEST_TMP");
  fs::path root = base ? fs::path(base) : fs::temp_directory_path();
  fs::create_directories(root);
  std::string tmpl = (root / (prefix + ".XXXXXX")).string();
  if (!::mkdtemp(tmpl.data())) throw IoError(tmpl, "cannot create temporary directory");
  path_ = tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

}  // namespace mop
