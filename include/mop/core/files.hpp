#pragma once
//! \file files.hpp
//! Atomic file output and checked input. Every file mop writes goes to a temporary name in the
//! same directory and is renamed into place only when complete, so an interrupted or failed
//! run never leaves a partial file behind.

#include <functional>
#include <string>

namespace mop {

//! Calls `write(tmp_path)` and renames tmp_path to `path` when it returns; on an exception the
//! temporary file is removed and the exception propagates. Creates missing parent directories.
//! Temporaries of `path` left by a process that no longer runs (killed while writing) are
//! removed first.
void writeFileAtomic(const std::string& path, const std::function<void(const std::string&)>& write);

//! Writes `contents` to `path` atomically.
void writeTextAtomic(const std::string& path, const std::string& contents);

//! Reads a whole file; throws IoError naming the file when it is missing or unreadable.
std::string readTextFile(const std::string& path);

//! Throws IoError("<path>: no such file") unless `path` is an existing regular file.
void requireFile(const std::string& path);

//! Throws IoError unless `path` is an existing directory.
void requireDirectory(const std::string& path);

//! A directory that is removed with its contents when the object is destroyed (tests, staging).
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "mop");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace mop
