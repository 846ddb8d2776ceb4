#pragma once
// Shared by the fuzz targets (fuzz_<reader>.cpp): each target writes its input into a scratch
// directory and runs one of mop's readers of outside data on it. A reader may reject the input
// with a mop::Error (that is what it must do with bad data); any other exception, a crash, a
// sanitizer report, a leak or a timeout is a bug. The same sources build libFuzzer executables
// (cmake -DMOP_FUZZ=ON, clang) and, in the normal build, programs that replay files (the
// regression inputs run by ctest, fuzz/regress_main.cpp).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "mop/core/error.hpp"

namespace mop::fuzz {

namespace fs = std::filesystem;

//! A per-process scratch directory (in /dev/shm when there is one), emptied for every input.
inline const std::string& scratchDir() {
  static const std::string dir = [] {
    const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    return (base / ("mop-fuzz-" + std::to_string(::getpid()))).string();
  }();
  return dir;
}

//! Empties (and creates) the scratch directory; returns it.
inline const std::string& freshScratch() {
  struct RemoveAtExit {
    ~RemoveAtExit() {
      std::error_code ec;
      fs::remove_all(scratchDir(), ec);
    }
  };
  (void)scratchDir();  // constructed first, so it outlives remove_at_exit
  static RemoveAtExit remove_at_exit;
  std::error_code ec;
  fs::remove_all(scratchDir(), ec);
  fs::create_directories(scratchDir());
  return scratchDir();
}

inline std::string writeFile(const std::string& path, const std::uint8_t* data, std::size_t size) {
  const fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

//! The input as one file `name` in a fresh scratch directory; returns its path.
inline std::string inputAsFile(const std::string& name, const std::uint8_t* data,
                               std::size_t size) {
  return writeFile(freshScratch() + "/" + name, data, size);
}

//! A bundle is several files in one input: entries "@@mop-fuzz-file <relative path>\n<bytes>",
//! one after the other (fuzz/bundle.py packs a directory). Paths may hold [A-Za-z0-9_.-/] and
//! no "..": other entries are skipped. At most 16 entries of which the paths are ≤ 120 bytes.
//! Returns the fresh scratch directory holding the files.
inline std::string inputAsBundle(const std::uint8_t* data, std::size_t size) {
  const std::string dir = freshScratch();
  const std::string in(reinterpret_cast<const char*>(data), size);
  const std::string marker = "@@mop-fuzz-file ";
  std::size_t pos = in.find(marker);
  for (int entries = 0; pos != std::string::npos && entries < 16; ++entries) {
    const std::size_t name_begin = pos + marker.size();
    const std::size_t nl = in.find('\n', name_begin);
    if (nl == std::string::npos) break;
    const std::size_t next = in.find(marker, nl + 1);
    const std::string name = in.substr(name_begin, nl - name_begin);
    const std::size_t end = next == std::string::npos ? in.size() : next;
    bool ok = !name.empty() && name.size() <= 120 && name[0] != '/' &&
              name.find("..") == std::string::npos && name.back() != '/';
    for (char c : name)
      ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '_' || c == '.' || c == '-' || c == '/');
    if (ok) {
      std::error_code ec;
      const fs::path p = fs::path(dir) / name;
      try {  // a path that clashes with an earlier one ("a" and "a/b") is skipped
        if (!fs::is_directory(p, ec))
          writeFile(p.string(), reinterpret_cast<const std::uint8_t*>(in.data()) + nl + 1,
                    end - nl - 1);
      } catch (const fs::filesystem_error&) {
      }
    }
    pos = next;
  }
  return dir;
}

//! Runs `read`; a mop::Error is the reader's proper answer to bad data, anything else escapes.
//! With MOP_FUZZ_VERBOSE set, rejections are printed (to check that seeds are accepted).
template <typename F>
void expectCleanRejection(F&& read) {
  static const bool verbose = std::getenv("MOP_FUZZ_VERBOSE") != nullptr;
  try {
    read();
    if (verbose) std::fprintf(stderr, "  accepted\n");
  } catch (const mop::Error& e) {
    if (verbose) std::fprintf(stderr, "  rejected: %s\n", e.what());
  }
}

}  // namespace mop::fuzz
