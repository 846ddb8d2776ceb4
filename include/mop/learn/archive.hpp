#pragma once
//! \file archive.hpp
//! A small checked binary container for model files: little-endian primitives, length-prefixed
//! strings and arrays, and named section tags so that a load from a file of another kind or
//! version fails with a message that names the file and what was expected. Writing goes through
//! mop::writeFileAtomic, so a failed save leaves nothing behind.

#include <cstdint>
#include <string>
#include <vector>

namespace mop::learn {

class ArchiveWriter {
 public:
  void u32(std::uint32_t v);
  void u64(std::uint64_t v);
  void i32(std::int32_t v);
  void f64(double v);
  void str(const std::string& s);
  void floats(const std::vector<float>& v);
  void floats(const float* data, std::size_t n);
  void doubles(const std::vector<double>& v);
  void ints(const std::vector<int>& v);
  //! A section marker: the reader's expect() checks it.
  void tag(const std::string& name) { str(name); }
  const std::string& bytes() const { return buf_; }
  //! Writes magic + format version + body atomically to `path`.
  void save(const std::string& path, const std::string& magic, std::uint32_t version) const;

 private:
  void raw(const void* p, std::size_t n);
  std::string buf_;
};

class ArchiveReader {
 public:
  //! Reads `path`; IoError when missing, when the magic differs (another kind of file) or when
  //! the format version differs from `version` (a model from another mop version).
  static ArchiveReader open(const std::string& path, const std::string& magic,
                            std::uint32_t version);
  //! Reads from memory (`where` names the source in errors).
  ArchiveReader(std::string bytes, std::string where);

  std::uint32_t u32();
  std::uint64_t u64();
  std::int32_t i32();
  double f64();
  std::string str();
  std::vector<float> floats();
  std::vector<double> doubles();
  std::vector<int> ints();
  //! Throws IoError(where, "expected section 'name' ...") unless the next tag is `name`.
  void expect(const std::string& name);
  //! Throws IoError when bytes are left over (a file of a newer layout).
  void expectEnd() const;
  //! IoError naming the source.
  [[noreturn]] void fail(const std::string& problem) const;
  const std::string& where() const { return where_; }

 private:
  void raw(void* p, std::size_t n);
  std::size_t count(std::size_t elem_size);
  std::string buf_;
  std::string where_;
  std::size_t pos_ = 0;
};

}  // namespace mop::learn
