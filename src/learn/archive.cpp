#include "mop/learn/archive.hpp"

#include <cstring>
#include <fstream>
#include <limits>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"

namespace mop::learn {

// All values are stored little-endian; the machines mop targets are little-endian, which the
// static_assert-free check below verifies at run time once.
namespace {
bool littleEndian() {
  const std::uint32_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}
}  // namespace

void ArchiveWriter::raw(const void* p, std::size_t n) {
  buf_.append(static_cast<const char*>(p), n);
}
void ArchiveWriter::u32(std::uint32_t v) { raw(&v, sizeof v); }
void ArchiveWriter::u64(std::uint64_t v) { raw(&v, sizeof v); }
void ArchiveWriter::i32(std::int32_t v) { raw(&v, sizeof v); }
void ArchiveWriter::f64(double v) { raw(&v, sizeof v); }
void ArchiveWriter::str(const std::string& s) {
  u64(s.size());
  raw(s.data(), s.size());
}
void ArchiveWriter::floats(const float* data, std::size_t n) {
  u64(n);
  raw(data, n * sizeof(float));
}
void ArchiveWriter::floats(const std::vector<float>& v) { floats(v.data(), v.size()); }
void ArchiveWriter::doubles(const std::vector<double>& v) {
  u64(v.size());
  raw(v.data(), v.size() * sizeof(double));
}
void ArchiveWriter::ints(const std::vector<int>& v) {
  u64(v.size());
  for (int x : v) i32(x);
}

void ArchiveWriter::save(const std::string& path, const std::string& magic,
                         std::uint32_t version) const {
  if (!littleEndian()) throw IoError(path, "model files are little-endian; this host is not");
  writeFileAtomic(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw IoError(path, "cannot open for writing");
    const std::uint64_t mlen = magic.size();
    out.write(reinterpret_cast<const char*>(&mlen), sizeof mlen);
    out.write(magic.data(), static_cast<std::streamsize>(magic.size()));
    out.write(reinterpret_cast<const char*>(&version), sizeof version);
    out.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    out.close();
    if (!out) throw IoError(path, "write failed (disk full?)");
  });
}

ArchiveReader::ArchiveReader(std::string bytes, std::string where)
    : buf_(std::move(bytes)), where_(std::move(where)) {}

ArchiveReader ArchiveReader::open(const std::string& path, const std::string& magic,
                                  std::uint32_t version) {
  ArchiveReader r(readTextFile(path), path);
  std::uint64_t mlen = 0;
  if (r.buf_.size() < sizeof mlen) r.fail("not a " + magic + " file (too short)");
  std::memcpy(&mlen, r.buf_.data(), sizeof mlen);
  if (mlen != magic.size() || r.buf_.size() < sizeof mlen + mlen ||
      r.buf_.compare(sizeof mlen, mlen, magic) != 0)
    r.fail("not a " + magic + " file (wrong magic)");
  r.pos_ = sizeof mlen + mlen;
  const std::uint32_t v = r.u32();
  if (v != version)
    r.fail(magic + " format version " + std::to_string(v) + ", this mop reads version " +
           std::to_string(version) + " (written by another mop version; retrain)");
  return r;
}

void ArchiveReader::fail(const std::string& problem) const { throw IoError(where_, problem); }

void ArchiveReader::raw(void* p, std::size_t n) {
  if (n > buf_.size() - pos_)
    fail("truncated (needed " + std::to_string(n) + " bytes at offset " + std::to_string(pos_) +
         ", " + std::to_string(buf_.size() - pos_) + " left)");
  if (n == 0) return;  // p may be null (an empty vector's data()): memcpy must not see it
  std::memcpy(p, buf_.data() + pos_, n);
  pos_ += n;
}

std::size_t ArchiveReader::count(std::size_t elem_size) {
  const std::uint64_t n = u64();
  if (n > (buf_.size() - pos_) / elem_size)
    fail("truncated or corrupt (array of " + std::to_string(n) + " elements at offset " +
         std::to_string(pos_) + ")");
  return static_cast<std::size_t>(n);
}

std::uint32_t ArchiveReader::u32() {
  std::uint32_t v;
  raw(&v, sizeof v);
  return v;
}
std::uint64_t ArchiveReader::u64() {
  std::uint64_t v;
  raw(&v, sizeof v);
  return v;
}
std::int32_t ArchiveReader::i32() {
  std::int32_t v;
  raw(&v, sizeof v);
  return v;
}
double ArchiveReader::f64() {
  double v;
  raw(&v, sizeof v);
  return v;
}
std::string ArchiveReader::str() {
  const std::size_t n = count(1);
  std::string s(n, '\0');
  raw(s.data(), n);
  return s;
}
std::vector<float> ArchiveReader::floats() {
  std::vector<float> v(count(sizeof(float)));
  raw(v.data(), v.size() * sizeof(float));
  return v;
}
std::vector<double> ArchiveReader::doubles() {
  std::vector<double> v(count(sizeof(double)));
  raw(v.data(), v.size() * sizeof(double));
  return v;
}
std::vector<int> ArchiveReader::ints() {
  std::vector<int> v(count(sizeof(std::int32_t)));
  for (auto& x : v) x = i32();
  return v;
}
void ArchiveReader::expect(const std::string& name) {
  const std::size_t at = pos_;
  std::string got;
  try {
    got = str();
  } catch (const IoError&) {
    fail("expected section '" + name + "' at offset " + std::to_string(at) + ", file ends");
  }
  if (got != name)
    fail("expected section '" + name + "' at offset " + std::to_string(at) + ", found '" +
         got.substr(0, 40) + "'");
}
void ArchiveReader::expectEnd() const {
  if (pos_ != buf_.size())
    fail(std::to_string(buf_.size() - pos_) + " unexpected bytes at the end");
}

}  // namespace mop::learn
