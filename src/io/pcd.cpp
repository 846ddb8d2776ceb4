#include "mop/io/pcd.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstring>
#include <fstream>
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

PcdHeader readPcdHeader(const std::string& path) {
  requireFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open for reading");
  in.seekg(0, std::ios::end);
  const std::size_t file_size = static_cast<std::size_t>(in.tellg());
  in.seekg(0);
  if (file_size == 0) throw IoError(path, "empty file");

  PcdHeader h;
  std::vector<std::string> sizes, types, counts;
  bool have_width = false, have_height = false, have_points = false, have_fields = false;
  std::string line;
  std::size_t lines = 0;
  std::set<std::string> seen_keys;
  while (true) {
    if (!std::getline(in, line))
      throw IoError(path, "not a PCD file or truncated header (no DATA line)");
    if (++lines > 1000 || line.size() > 100000)
      throw IoError(path, "not a PCD file (no DATA line in the first 1000 lines)");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // PCL's PCDReader parses the header again on its own and crashed (null read) on headers
    // that mop's parser took differently (fuzz/regressions/pcd/): so the header must be plain
    // printable ASCII, and every keyword may appear once.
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
      if (rest.size() != 1 || !parseUnsigned(rest[0], v))
        throw IoError(path, "bad " + key + " line in header: '" + line + "'");
    };
    if (key == "VERSION") {
      h.version = rest.empty() ? "" : rest[0];
    } else if (key == "FIELDS" || key == "COLUMNS") {
      have_fields = true;
      for (const auto& n : rest) h.fields.push_back({n, 4, 'F', 1});
    } else if (key == "SIZE") {
      sizes = rest;
    } else if (key == "TYPE") {
      types = rest;
    } else if (key == "COUNT") {
      counts = rest;
    } else if (key == "WIDTH") {
      std::size_t v;
      one(v);
      h.width = static_cast<std::uint32_t>(v);
      have_width = true;
    } else if (key == "HEIGHT") {
      std::size_t v;
      one(v);
      h.height = static_cast<std::uint32_t>(v);
      have_height = true;
    } else if (key == "POINTS") {
      one(h.points);
      have_points = true;
    } else if (key == "VIEWPOINT") {
      if (rest.size() != 7) throw IoError(path, "bad VIEWPOINT line in header (need 7 numbers)");
    } else if (key == "DATA") {
      if (rest.size() != 1 ||
          (rest[0] != "ascii" && rest[0] != "binary" && rest[0] != "binary_compressed"))
        throw IoError(path, "bad DATA line in header: '" + line +
                                "' (expected ascii, binary or binary_compressed)");
      h.data = rest[0];
      break;
    } else {
      throw IoError(path, "not a PCD file (unknown header line '" + line.substr(0, 60) + "')");
    }
  }
  h.data_offset = static_cast<std::size_t>(in.tellg());
  if (!have_fields || h.fields.empty()) throw IoError(path, "header has no FIELDS");
  if (!have_width) throw IoError(path, "header has no WIDTH");
  if (!have_height) h.height = 1;  // PCD v0.5 files may omit HEIGHT
  if (!have_points) h.points = static_cast<std::size_t>(h.width) * h.height;
  const std::size_t nf = h.fields.size();
  if (sizes.size() != nf)
    throw IoError(path, "header SIZE has " + std::to_string(sizes.size()) + " entries for " +
                            std::to_string(nf) + " fields");
  if (types.size() != nf)
    throw IoError(path, "header TYPE has " + std::to_string(types.size()) + " entries for " +
                            std::to_string(nf) + " fields");
  if (!counts.empty() && counts.size() != nf)
    throw IoError(path, "header COUNT has " + std::to_string(counts.size()) + " entries for " +
                            std::to_string(nf) + " fields");
  for (std::size_t i = 0; i < nf; ++i) {
    PcdField& f = h.fields[i];
    std::size_t v;
    if (!parseUnsigned(sizes[i], v) || (v != 1 && v != 2 && v != 4 && v != 8))
      throw IoError(path, "field '" + f.name + "': bad SIZE '" + sizes[i] + "'");
    f.size = static_cast<int>(v);
    if (types[i].size() != 1 || std::string("IUF").find(types[i][0]) == std::string::npos)
      throw IoError(path, "field '" + f.name + "': bad TYPE '" + types[i] + "'");
    f.type = types[i][0];
    if (f.type == 'F' && f.size != 4 && f.size != 8)
      throw IoError(path, "field '" + f.name + "': float of size " + sizes[i]);
    if (!counts.empty()) {
      if (!parseUnsigned(counts[i], v) || v == 0 || v > 100000)
        throw IoError(path, "field '" + f.name + "': bad COUNT '" + counts[i] + "'");
      f.count = static_cast<int>(v);
    }
  }
  if (static_cast<std::size_t>(h.width) * h.height != h.points)
    throw IoError(path, "header says WIDTH " + std::to_string(h.width) + " × HEIGHT " +
                            std::to_string(h.height) + " but POINTS " + std::to_string(h.points));

  // The body must hold everything the header announces.
  const std::size_t body = file_size - h.data_offset;
  const std::size_t expect = h.points * h.pointStep();
  if (h.data == "binary") {
    if (body < expect)
      throw IoError(path, "truncated: binary data holds " + std::to_string(body) +
                              " bytes, the "
                              "header announces " +
                              std::to_string(expect) + " (" + std::to_string(h.points) +
                              " points)");
  } else if (h.data == "binary_compressed") {
    if (h.points > 0) {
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
    }
  }
  return h;
}

namespace {

//! Reads the file into a PCLPointCloud2 after validation; PCL's own failures become IoError.
pcl::PCLPointCloud2 readBlob(const std::string& path, PcdHeader& h) {
  h = readPcdHeader(path);
  pcl::PCLPointCloud2 blob;
  if (h.points == 0) throw IoError(path, "empty cloud (0 points)");
  pcl::PCDReader reader;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int rc = -1;
  try {
    rc = reader.read(path, blob, origin, orientation, version);
  } catch (const std::exception& e) {
    throw IoError(path, std::string("PCL cannot read the cloud: ") + e.what());
  }
  if (rc < 0) throw IoError(path, "PCL cannot read the cloud (corrupt data)");
  if (static_cast<std::size_t>(blob.width) * blob.height != h.points ||
      blob.data.size() < h.points * static_cast<std::size_t>(blob.point_step))
    throw IoError(path, "corrupt: PCL read " + std::to_string(blob.width * blob.height) +
                            " points, the header announces " + std::to_string(h.points));
  return blob;
}

const pcl::PCLPointField* findField(const pcl::PCLPointCloud2& b, const std::string& n) {
  for (const auto& f : b.fields)
    if (f.name == n) return &f;
  return nullptr;
}

//! Reads element 0 of an integer/float field as uint32.
std::uint32_t readLabel(const std::uint8_t* p, const pcl::PCLPointField& f) {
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
    labels[i] = readLabel(&b.data[i * b.point_step + f->offset], *f);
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
  const pcl::PCLPointCloud2 blob = readBlob(path, h);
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
  const pcl::PCLPointCloud2 blob = readBlob(path, h);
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
