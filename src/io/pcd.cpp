#include "mop/io/pcd.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/conversions.h>
#include <pcl/io/lzf.h>
#include <pcl/io/pcd_io.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <set>
#include <sstream>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"

namespace mop::io {

std::size_t PcdHeader::pointStep() const {
  std::size_t s = 0;
  for (const auto& f : fields) s += static_cast<std::size_t>(f.size) * f.count;
  return s;
}

std::size_t PcdHeader::valuesPerPoint() const {
  std::size_t n = 0;
  for (const auto& f : fields) n += static_cast<std::size_t>(f.count);
  return n;
}

bool PcdHeader::hasField(const std::string& n) const {
  for (const auto& f : fields)
    if (f.name == n) return true;
  return false;
}

namespace {

std::vector<std::string> splitWords(const std::string& line) {
  std::istringstream s(line);
  std::vector<std::string> w;
  std::string x;
  while (s >> x) w.push_back(x);
  return w;
}

bool parseUnsigned(const std::string& s, std::size_t& out) {
  if (s.empty() || s.size() > 18) return false;
  std::size_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<std::size_t>(c - '0');
  }
  out = v;
  return true;
}

}  // namespace

namespace {

// The header's lines up to DATA, as written: the fields' SIZE, TYPE and COUNT entries are kept
// as text until every line is read.
struct HeaderLines {
  PcdHeader h;
  std::vector<std::string> sizes, types, counts;
  bool have_width = false, have_height = false, have_points = false, have_fields = false;
};

HeaderLines readHeaderLines(std::istream& in, const std::string& path) {
  HeaderLines r;
  PcdHeader& h = r.h;
  std::string line;
  std::size_t lines = 0;
  std::set<std::string> seen_keys;
  while (true) {
    if (!std::getline(in, line))
      throw IoError(path, "not a PCD file or truncated header (no DATA line)");
    if (++lines > 1000 || line.size() > 100000)
      throw IoError(path, "not a PCD file (no DATA line in the first 1000 lines)");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // The header must be plain printable ASCII, and every keyword may appear once (PCL's
    // PCDReader, used for the body before, crashed on headers that mop's parser took
    // differently: fuzz/regressions/pcd/).
    for (unsigned char c : line)
      if ((c < 0x20 && c != '\t') || c > 0x7e)
        throw IoError(path, "not a PCD file (header line " + std::to_string(lines) +
                                " holds a byte that is not printable ASCII)");
    const auto w = splitWords(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string& key = w[0];
    if (!seen_keys.insert(key == "COLUMNS" ? "FIELDS" : key).second)
      throw IoError(path, "bad PCD header: '" + key + "' appears twice");
    const std::vector<std::string> rest(w.begin() + 1, w.end());
    auto one = [&](std::size_t& v) {
      if (rest.size() != 1 || !parseUnsigned(rest[0], v) ||
          v > std::numeric_limits<std::uint32_t>::max())
        throw IoError(path, "bad " + key + " line in header: '" + line + "'");
    };
    if (key == "VERSION") {
      h.version = rest.empty() ? "" : rest[0];
    } else if (key == "FIELDS" || key == "COLUMNS") {
      r.have_fields = true;
      for (const auto& n : rest) h.fields.push_back({n, 4, 'F', 1});
    } else if (key == "SIZE") {
      r.sizes = rest;
    } else if (key == "TYPE") {
      r.types = rest;
    } else if (key == "COUNT") {
      r.counts = rest;
    } else if (key == "WIDTH") {
      std::size_t v;
      one(v);
      h.width = static_cast<std::uint32_t>(v);
      r.have_width = true;
    } else if (key == "HEIGHT") {
      std::size_t v;
      one(v);
      h.height = static_cast<std::uint32_t>(v);
      r.have_height = true;
    } else if (key == "POINTS") {
      one(h.points);
      r.have_points = true;
    } else if (key == "VIEWPOINT") {
      if (rest.size() != 7) throw IoError(path, "bad VIEWPOINT line in header (need 7 numbers)");
    } else if (key == "DATA") {
      if (rest.size() != 1 ||
          (rest[0] != "ascii" && rest[0] != "binary" && rest[0] != "binary_compressed"))
        throw IoError(path, "bad DATA line in header: '" + line +
                                "' (expected ascii, binary or binary_compressed)");
      h.data = rest[0];
      return r;
    } else {
      throw IoError(path, "not a PCD file (unknown header line '" + line.substr(0, 60) + "')");
    }
  }
}

// The fields' sizes, types and counts from the header's entries, and the point count checked
// against WIDTH × HEIGHT.
void checkFields(HeaderLines& r, const std::string& path) {
  PcdHeader& h = r.h;
  if (!r.have_fields || h.fields.empty()) throw IoError(path, "header has no FIELDS");
  if (!r.have_width) throw IoError(path, "header has no WIDTH");
  if (!r.have_height) h.height = 1;  // PCD v0.5 files may omit HEIGHT
  if (!r.have_points) h.points = static_cast<std::size_t>(h.width) * h.height;
  const std::size_t nf = h.fields.size();
  if (r.sizes.size() != nf)
    throw IoError(path, "header SIZE has " + std::to_string(r.sizes.size()) + " entries for " +
                            std::to_string(nf) + " fields");
  if (r.types.size() != nf)
    throw IoError(path, "header TYPE has " + std::to_string(r.types.size()) + " entries for " +
                            std::to_string(nf) + " fields");
  if (!r.counts.empty() && r.counts.size() != nf)
    throw IoError(path, "header COUNT has " + std::to_string(r.counts.size()) + " entries for " +
                            std::to_string(nf) + " fields");
  for (std::size_t i = 0; i < nf; ++i) {
    PcdField& f = h.fields[i];
    std::size_t v;
    if (!parseUnsigned(r.sizes[i], v) || (v != 1 && v != 2 && v != 4 && v != 8))
      throw IoError(path, "field '" + f.name + "': bad SIZE '" + r.sizes[i] + "'");
    f.size = static_cast<int>(v);
    if (r.types[i].size() != 1 || std::string("IUF").find(r.types[i][0]) == std::string::npos)
      throw IoError(path, "field '" + f.name + "': bad TYPE '" + r.types[i] + "'");
    f.type = r.types[i][0];
    if (f.type == 'F' && f.size != 4 && f.size != 8)
      throw IoError(path, "field '" + f.name + "': float of size " + r.sizes[i]);
    if (!r.counts.empty()) {
      if (!parseUnsigned(r.counts[i], v) || v == 0 || v > 100000)
        throw IoError(path, "field '" + f.name + "': bad COUNT '" + r.counts[i] + "'");
      f.count = static_cast<int>(v);
    }
  }
  if (static_cast<std::size_t>(h.width) * h.height != h.points)
    throw IoError(path, "header says WIDTH " + std::to_string(h.width) + " × HEIGHT " +
                            std::to_string(h.height) + " but POINTS " + std::to_string(h.points));
}

// The body (`body` bytes after the header, `in` positioned at its start) must hold everything
// the header announces.
void checkBodySize(const PcdHeader& h, std::istream& in, std::size_t body,
                   const std::string& path) {
  if (h.pointStep() > 0 && h.points > std::numeric_limits<std::size_t>::max() / 2 / h.pointStep())
    throw IoError(path, "header announces " + std::to_string(h.points) + " points, too many");
  const std::size_t expect = h.points * h.pointStep();
  if (h.data == "ascii") {
    // Every point is a line of at least one character per value, blank-separated.
    if (h.points > 0 && body + 1 < h.points * 2 * h.valuesPerPoint())
      throw IoError(path, "truncated: ASCII data holds " + std::to_string(body) +
                              " bytes, too few for the " + std::to_string(h.points) +
                              " points the header announces");
  } else if (h.data == "binary") {
    if (body < expect)
      throw IoError(path, "truncated: binary data holds " + std::to_string(body) +
                              " bytes, the "
                              "header announces " +
                              std::to_string(expect) + " (" + std::to_string(h.points) +
                              " points)");
  } else if (h.data == "binary_compressed" && h.points > 0) {
    std::uint32_t sz[2] = {0, 0};
    if (body < 8 || !in.read(reinterpret_cast<char*>(sz), 8))
      throw IoError(path, "truncated: binary_compressed block header missing");
    if (sz[1] != expect)
      throw IoError(path, "corrupt: compressed block unpacks to " + std::to_string(sz[1]) +
                              " bytes, the header announces " + std::to_string(expect));
    if (body - 8 < sz[0])
      throw IoError(path, "truncated: compressed block has " + std::to_string(body - 8) + " of " +
                              std::to_string(sz[0]) + " bytes");
    if (sz[0] == 0) throw IoError(path, "corrupt: empty compressed block");
    // LZF's densest code is 3 bytes for 264 (a long back reference): no block unpacks to
    // more than 88 times its size, so a larger claim is corrupt (and is not allocated).
    if (sz[1] > 88ull * sz[0] + 32)
      throw IoError(path, "corrupt: a compressed block of " + std::to_string(sz[0]) +
                              " bytes cannot unpack to the " + std::to_string(sz[1]) +
                              " bytes the header announces");
  }
}

}  // namespace

PcdHeader readPcdHeader(const std::string& path) {
  requireFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open for reading");
  in.seekg(0, std::ios::end);
  const std::size_t file_size = static_cast<std::size_t>(in.tellg());
  in.seekg(0);
  if (file_size == 0) throw IoError(path, "empty file");
  HeaderLines r = readHeaderLines(in, path);
  r.h.data_offset = static_cast<std::size_t>(in.tellg());
  checkFields(r, path);
  checkBodySize(r.h, in, file_size - r.h.data_offset, path);
  return r.h;
}

namespace {

//! The low `size` bytes of `bits` in PCD's byte order (little endian): two's complement
//! truncation of an integer already checked to fit.
void storeLittleEndian(std::uint8_t* dst, int size, std::uint64_t bits) {
  for (int k = 0; k < size; ++k) dst[k] = static_cast<std::uint8_t>(bits >> (8 * k));
}

//! Parses one ASCII value of `f` into `dst` (f.size bytes); false when it is not a number of
//! that type or out of its range.
bool parseAsciiValue(const std::string& tok, const PcdField& f, std::uint8_t* dst) {
  const char* b = tok.c_str();
  char* e = nullptr;
  errno = 0;
  if (f.type == 'F') {
    if (f.size == 4) {
      const float x = std::strtof(b, &e);  // accepts nan, inf
      if (e == b || *e != '\0' || (errno == ERANGE && std::isinf(x))) return false;
      std::memcpy(dst, &x, 4);
    } else {
      const double v = std::strtod(b, &e);
      if (e == b || *e != '\0' || (errno == ERANGE && std::isinf(v))) return false;
      std::memcpy(dst, &v, 8);
    }
    return true;
  }
  if (f.type == 'I') {
    const long long v = std::strtoll(b, &e, 10);
    if (e == b || *e != '\0' || errno == ERANGE) return false;
    const long long lo =
        f.size == 8 ? std::numeric_limits<long long>::min() : -(1LL << (8 * f.size - 1));
    const long long hi =
        f.size == 8 ? std::numeric_limits<long long>::max() : (1LL << (8 * f.size - 1)) - 1;
    if (v < lo || v > hi) return false;
    storeLittleEndian(dst, f.size, static_cast<std::uint64_t>(v));
    return true;
  }
  if (tok[0] == '-') return false;
  const unsigned long long v = std::strtoull(b, &e, 10);
  if (e == b || *e != '\0' || errno == ERANGE) return false;
  if (f.size < 8 && v > (1ULL << (8 * f.size)) - 1) return false;
  storeLittleEndian(dst, f.size, v);
  return true;
}

//! The bytes after the header, read in one call into a buffer of the file's size.
std::vector<char> readBody(const std::string& path, const PcdHeader& h) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw IoError(path, "cannot open for reading");
  const std::streamoff end = in.tellg();
  const std::size_t size = end > static_cast<std::streamoff>(h.data_offset)
                               ? static_cast<std::size_t>(end) - h.data_offset
                               : 0;
  std::vector<char> body(size);
  in.seekg(static_cast<std::streamoff>(h.data_offset));
  if (size > 0 && !in.read(body.data(), static_cast<std::streamsize>(size)))
    throw IoError(path, "cannot read the data after the header");
  return body;
}

//! Decodes the body of a validated header into point-interleaved bytes (h.points × step).
std::vector<std::uint8_t> decodeBody(const std::string& path, const PcdHeader& h) {
  const std::size_t step = h.pointStep();
  const std::size_t n = h.points;
  std::vector<std::uint8_t> data(n * step);
  const std::vector<char> body = readBody(path, h);
  if (h.data == "binary") {
    if (body.size() < data.size())
      throw IoError(path, "truncated: binary data holds " + std::to_string(body.size()) +
                              " bytes, the header announces " + std::to_string(data.size()));
    std::memcpy(data.data(), body.data(), data.size());
  } else if (h.data == "binary_compressed") {
    std::uint32_t sz[2] = {0, 0};
    if (body.size() < 8) throw IoError(path, "truncated: binary_compressed block header missing");
    std::memcpy(sz, body.data(), 8);
    if (sz[1] != data.size() || body.size() - 8 < sz[0] || sz[0] == 0)
      throw IoError(path, "corrupt binary_compressed block sizes");
    // Not zero-filled (6 MB for a Kinect cloud): every byte is written or the block rejected.
    std::unique_ptr<std::uint8_t[]> soa(new std::uint8_t[data.size()]);
    // PCL's liblzf decoder checks every reference and run against both buffers (0 on error).
    const unsigned got =
        pcl::lzfDecompress(body.data() + 8, sz[0], soa.get(), static_cast<unsigned>(data.size()));
    if (got != data.size())
      throw IoError(path, "corrupt: the compressed block does not unpack to the " +
                              std::to_string(data.size()) + " bytes the header announces");
    // The block holds the fields one after another (all points' x, then all y, ...).
    std::size_t src = 0, offset = 0;
    for (const auto& f : h.fields) {
      const std::size_t fb = static_cast<std::size_t>(f.size) * f.count;
      for (std::size_t i = 0; i < n; ++i)
        std::memcpy(&data[i * step + offset], &soa[src + i * fb], fb);
      src += fb * n;
      offset += fb;
    }
  } else {  // ascii: one point per non-empty line, its fields' elements separated by blanks
    const std::size_t elems = h.valuesPerPoint();
    std::size_t i = 0, line_no = 0, at = 0;
    std::vector<std::string> tok;
    while (i < n && at < body.size()) {  // the lines of the buffer, without copying it
      const char* start = body.data() + at;
      const void* nl = std::memchr(start, '\n', body.size() - at);
      const std::size_t len =
          nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - start) : body.size() - at;
      at += len + 1;
      ++line_no;
      tok = splitWords(std::string(start, len));
      if (tok.empty()) continue;
      if (tok.size() != elems)
        throw IoError(path, "corrupt: ASCII point " + std::to_string(i) + " (body line " +
                                std::to_string(line_no) + ") has " + std::to_string(tok.size()) +
                                " values, the header announces " + std::to_string(elems));
      std::uint8_t* dst = &data[i * step];
      std::size_t t = 0;
      for (const auto& f : h.fields)
        for (int c = 0; c < f.count; ++c, ++t, dst += f.size)
          if (!parseAsciiValue(tok[t], f, dst))
            throw IoError(path, "corrupt: ASCII point " + std::to_string(i) + ", field '" + f.name +
                                    "': '" + tok[t].substr(0, 40) + "' is not a value of its type");
      ++i;
    }
    if (i < n)
      throw IoError(path, "truncated: ASCII data holds " + std::to_string(i) +
                              " points, the header announces " + std::to_string(n));
  }
  return data;
}

}  // namespace

//! The file as a PCLPointCloud2, decoded by mop rather than PCL's PCDReader (fuzzing PCL's
//! reader corrupted the heap inside uninstrumented code, docs/reliability.md; here all but the
//! LZF block, which PCL's checked decoder unpacks, is read under the sanitizers): fields at
//! consecutive offsets as in the file, is_dense false when any float element is not finite (PCL's
//! rule).
pcl::PCLPointCloud2 readPcdBlob(const std::string& path, PcdHeader& h) {
  h = readPcdHeader(path);
  if (h.points == 0) throw IoError(path, "empty cloud (0 points)");
  pcl::PCLPointCloud2 blob;
  std::uint32_t offset = 0;
  for (const auto& f : h.fields) {
    pcl::PCLPointField pf;
    pf.name = f.name;
    pf.offset = offset;
    const int type = pcl::getFieldType(f.size, f.type);
    if (type < 0) throw IoError(path, "field '" + f.name + "': unsupported type");
    pf.datatype = static_cast<std::uint8_t>(type);
    pf.count = static_cast<pcl::uindex_t>(f.count);
    blob.fields.push_back(pf);
    offset += static_cast<std::uint32_t>(f.size * f.count);
  }
  blob.width = h.width;
  blob.height = h.height;
  blob.point_step = offset;
  blob.row_step = offset * h.width;
  blob.is_bigendian = false;
  blob.data = decodeBody(path, h);
  blob.is_dense = true;
  for (std::size_t j = 0; j < h.fields.size() && blob.is_dense; ++j) {
    const PcdField& f = h.fields[j];
    if (f.type != 'F') continue;
    for (std::size_t i = 0; i < h.points && blob.is_dense; ++i)
      for (int c = 0; c < f.count; ++c) {
        const std::uint8_t* p =
            &blob.data[i * offset + blob.fields[j].offset + static_cast<std::size_t>(c) * f.size];
        double v;
        if (f.size == 4) {
          float x;
          std::memcpy(&x, p, 4);
          v = x;
        } else {
          std::memcpy(&v, p, 8);
        }
        if (!std::isfinite(v)) {
          blob.is_dense = false;
          break;
        }
      }
  }
  return blob;
}

pcl::PCLPointCloud2 readPcdBlob(const std::string& path) {
  PcdHeader h;
  return readPcdBlob(path, h);
}

namespace {

const pcl::PCLPointField* findField(const pcl::PCLPointCloud2& b, const std::string& n) {
  for (const auto& f : b.fields)
    if (f.name == n) return &f;
  return nullptr;
}

//! Reads element 0 of an integer/float field as uint32.
std::uint32_t readLabel(const std::uint8_t* p, const pcl::PCLPointField& f,
                        const std::string& path) {
  switch (f.datatype) {
    case pcl::PCLPointField::UINT8:
      return p[0];
    case pcl::PCLPointField::INT8:
      return static_cast<std::uint32_t>(static_cast<std::int8_t>(p[0]));
    case pcl::PCLPointField::UINT16: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case pcl::PCLPointField::INT16: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return static_cast<std::uint32_t>(v);
    }
    case pcl::PCLPointField::UINT32: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::INT32: {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      return static_cast<std::uint32_t>(v);
    }
    case pcl::PCLPointField::FLOAT32: {
      float v;
      std::memcpy(&v, p, 4);
      // A float label must be a label (found by fuzz_pcd: 4.29e9 cast to uint32 is UB).
      if (!(v >= 0.f && v < 4294967296.f))
        throw IoError(path, "field 'label' holds " + std::to_string(v) + ", not a label");
      return static_cast<std::uint32_t>(v);
    }
    default:
      return 0;
  }
}

std::vector<std::uint32_t> labelsOf(const pcl::PCLPointCloud2& b, const std::string& path) {
  const auto* f = findField(b, "label");
  if (!f) return {};
  if (f->datatype == pcl::PCLPointField::FLOAT64)
    throw IoError(path, "field 'label' must be an integer");
  const std::size_t n = static_cast<std::size_t>(b.width) * b.height;
  std::vector<std::uint32_t> labels(n);
  for (std::size_t i = 0; i < n; ++i)
    labels[i] = readLabel(&b.data[i * b.point_step + f->offset], *f, path);
  return labels;
}

void requireXYZ(const PcdHeader& h, const std::string& path) {
  for (const char* n : {"x", "y", "z"})
    if (!h.hasField(n)) throw IoError(path, std::string("cloud has no '") + n + "' field");
  for (const auto& f : h.fields)
    if ((f.name == "x" || f.name == "y" || f.name == "z") && (f.type != 'F' || f.count != 1))
      throw IoError(path, "field '" + f.name + "' must be a single float");
}

}  // namespace

LabelledCloud readPcd(const std::string& path) {
  PcdHeader h;
  const pcl::PCLPointCloud2 blob = readPcdBlob(path, h);
  requireXYZ(h, path);
  LabelledCloud out;
  out.cloud = std::make_shared<CloudXYZRGBA>();
  const bool has_color = findField(blob, "rgba") || findField(blob, "rgb");
  // fromPCLPointCloud2 maps fields by name (rgb and rgba interchangeably); without colour in
  // the file it leaves rgba untouched, so start from opaque white.
  out.cloud->resize(h.points);
  for (auto& p : out.cloud->points) p.rgba = 0xffffffffu;
  if (has_color) {
    pcl::fromPCLPointCloud2(blob, *out.cloud);
  } else {
    pcl::PointCloud<pcl::PointXYZ> xyz;
    pcl::fromPCLPointCloud2(blob, xyz);
    for (std::size_t i = 0; i < h.points; ++i) {
      auto& p = out.cloud->points[i];
      p.x = xyz.points[i].x;
      p.y = xyz.points[i].y;
      p.z = xyz.points[i].z;
    }
  }
  out.cloud->width = blob.width;
  out.cloud->height = blob.height;
  out.cloud->is_dense = blob.is_dense;
  out.labels = labelsOf(blob, path);
  return out;
}

CloudXYZRGBA::Ptr readPcdXYZRGBA(const std::string& path) { return readPcd(path).cloud; }

CloudSummary summarizePcd(const std::string& path) {
  PcdHeader h;
  const pcl::PCLPointCloud2 blob = readPcdBlob(path, h);
  requireXYZ(h, path);
  CloudSummary s;
  s.points = h.points;
  s.width = h.width;
  s.height = h.height;
  for (const auto& f : h.fields) s.fields.push_back(f.name);
  const auto* fx = findField(blob, "x");
  const auto* fy = findField(blob, "y");
  const auto* fz = findField(blob, "z");
  if (fx && fy && fz) {
    for (std::size_t i = 0; i < h.points; ++i) {
      const std::uint8_t* p = &blob.data[i * blob.point_step];
      float x, y, z;
      std::memcpy(&x, p + fx->offset, 4);
      std::memcpy(&y, p + fy->offset, 4);
      std::memcpy(&z, p + fz->offset, 4);
      if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) ++s.valid_points;
    }
  }
  const auto labels = labelsOf(blob, path);
  s.labelled = h.hasField("label");
  for (auto l : labels) ++s.labels[l];
  return s;
}

void writePcd(const std::string& path, const CloudXYZRGBA& cloud,
              const std::vector<std::uint32_t>& labels) {
  if (!labels.empty() && labels.size() != cloud.size())
    throw DataError(path + ": " + std::to_string(labels.size()) + " labels for " +
                    std::to_string(cloud.size()) + " points");
  if (cloud.empty()) throw DataError(path + ": refusing to write an empty cloud");
  writeFileAtomic(path, [&](const std::string& tmp) {
    pcl::PCDWriter writer;
    int rc = 0;
    if (labels.empty()) {
      rc = writer.writeBinaryCompressed(tmp, cloud);
    } else {
      pcl::PointCloud<pcl::PointXYZRGBL> l;
      l.width = cloud.width;
      l.height = cloud.height;
      l.is_dense = cloud.is_dense;
      l.resize(cloud.size());
      l.width = cloud.width;
      l.height = cloud.height;
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        auto& q = l.points[i];
        const auto& p = cloud.points[i];
        q.x = p.x;
        q.y = p.y;
        q.z = p.z;
        q.rgba = p.rgba;
        q.label = labels[i];
      }
      rc = writer.writeBinaryCompressed(tmp, l);
    }
    if (rc < 0) throw IoError(path, "PCL cannot write the cloud");
  });
}

}  // namespace mop::io
