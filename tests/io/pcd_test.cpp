// PCD reading: every real cloud cross-checked against PCL's own reader; truncated and corrupt
// files give IoError naming the file.

#include "mop/io/pcd.hpp"

#include <gtest/gtest.h>
#include <pcl/common/io.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "test_support.hpp"

using namespace mop;
using namespace mop::io;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> realClouds() {
  std::vector<std::string> out;
  for (const char* sub : {"mosd/learn", "pcl-scenes"}) {
    const std::string dir = test::sharedData(sub);
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".pcd") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string slurp(const std::string& p) { return readTextFile(p); }

void expectIoError(const std::string& path, const std::string& needle) {
  try {
    readPcd(path);
    ADD_FAILURE() << "readPcd accepted " << path << " (expected '" << needle << "')";
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
  EXPECT_THROW(summarizePcd(path), IoError);
}

CloudXYZRGBA smallCloud(std::uint32_t w, std::uint32_t h) {
  CloudXYZRGBA c(w, h);
  for (std::uint32_t v = 0; v < h; ++v)
    for (std::uint32_t u = 0; u < w; ++u) {
      auto& p = c(u, v);
      p.x = 0.01f * u;
      p.y = 0.02f * v;
      p.z = 1.0f + 0.001f * (u + v);
      p.r = static_cast<std::uint8_t>(u);
      p.g = static_cast<std::uint8_t>(v);
      p.b = 7;
      p.a = 255;
    }
  c(0, 0).x = c(0, 0).y = c(0, 0).z = std::numeric_limits<float>::quiet_NaN();
  c.is_dense = false;
  return c;
}

}  // namespace

TEST(Pcd, RealCloudsMatchPclReader) {
  MOP_REQUIRE_SHARED_DATA();
  const auto files = realClouds();
  ASSERT_EQ(files.size(), 48u) << "45 mOSD + 3 pcl-scenes clouds expected";
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    const LabelledCloud ours = readPcd(f);
    const CloudSummary sum = summarizePcd(f);
    pcl::PointCloud<pcl::PointXYZRGBL> peer;  // PCL's reader, no validation by mop
    ASSERT_EQ(pcl::io::loadPCDFile(f, peer), 0);
    ASSERT_EQ(ours.cloud->width, peer.width);
    ASSERT_EQ(ours.cloud->height, peer.height);
    ASSERT_EQ(ours.cloud->size(), peer.size());
    EXPECT_EQ(sum.points, peer.size());
    EXPECT_EQ(sum.width, peer.width);
    EXPECT_EQ(sum.height, peer.height);
    std::size_t finite = 0, mismatch = 0;
    std::map<std::uint32_t, std::size_t> hist;
    for (std::size_t i = 0; i < peer.size(); ++i) {
      const auto& q = peer.points[i];
      const auto& p = ours.cloud->points[i];
      const bool fin = std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
      finite += fin;
      if (fin && (p.x != q.x || p.y != q.y || p.z != q.z || p.rgba != q.rgba)) ++mismatch;
      if (!fin && std::isfinite(p.z)) ++mismatch;
      ++hist[q.label];
    }
    EXPECT_EQ(mismatch, 0u);
    EXPECT_EQ(sum.valid_points, finite);
    EXPECT_EQ(countFinite(*ours.cloud), finite);
    const bool labelled = f.find("mosd") != std::string::npos;
    EXPECT_EQ(sum.labelled, labelled);
    EXPECT_EQ(ours.hasLabels(), labelled);
    if (labelled) {
      EXPECT_EQ(sum.labels, hist);
      for (std::size_t i = 0; i < peer.size(); ++i)
        if (ours.labels[i] != peer.points[i].label) {
          ADD_FAILURE() << "label mismatch at " << i;
          break;
        }
      // mOSD scheme: label 0 exactly for the invalid points.
      EXPECT_EQ(sum.labels.count(0) ? sum.labels.at(0) : 0u, peer.size() - finite);
      EXPECT_EQ(sum.fields, (std::vector<std::string>{"label", "x", "y", "z", "rgba"}));
    } else {
      EXPECT_TRUE(sum.labels.empty());
    }
  }
}

TEST(Pcd, TruncatedRealCloudIsIoError) {
  MOP_REQUIRE_SHARED_DATA();
  const std::string src = test::sharedData("mosd/learn/learn0.pcd");
  const std::string bytes = slurp(src);
  TempDir dir;
  const std::string f = dir.path() + "/learn0_truncated.pcd";
  // PCL pads its files after the compressed block (3889 bytes here); cut into the block itself.
  for (std::size_t keep : {bytes.size() - 5000, bytes.size() / 2, std::size_t{300}}) {
    writeTextAtomic(f, bytes.substr(0, keep));
    expectIoError(f, "truncated");
  }
  const auto data = bytes.find("DATA binary_compressed\n") + 23;
  writeTextAtomic(f, bytes.substr(0, data));  // header only
  expectIoError(f, "truncated");
  writeTextAtomic(f, bytes.substr(0, 120));  // cut inside the header
  expectIoError(f, "header");
  // Corrupt compressed payload: LZF has no checksum, so it is either rejected or decodes to a
  // cloud of the announced size; it must never crash or return a short cloud.
  std::string corrupt = bytes;
  for (std::size_t i = data + 100; i < corrupt.size(); i += 997)
    corrupt[i] = static_cast<char>(~corrupt[i]);
  writeTextAtomic(f, corrupt);
  try {
    EXPECT_EQ(readPcd(f).cloud->size(), 307200u);
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), f);
  }
}

TEST(Pcd, AllEncodingsRoundTripAndTruncationIsCaught) {
  TempDir dir;
  const CloudXYZRGBA c = smallCloud(16, 12);
  std::vector<std::uint32_t> labels(c.size());
  for (std::size_t i = 0; i < labels.size(); ++i)
    labels[i] = static_cast<std::uint32_t>(i % 5) * 10;
  const std::string comp = dir.path() + "/c.pcd";
  writePcd(comp, c, labels);
  const LabelledCloud back = readPcd(comp);
  EXPECT_EQ(back.cloud->width, 16u);
  EXPECT_EQ(back.cloud->height, 12u);
  EXPECT_EQ(back.labels, labels);
  EXPECT_EQ((*back.cloud)(5, 7).z, c(5, 7).z);
  EXPECT_EQ((*back.cloud)(5, 7).rgba, c(5, 7).rgba);
  EXPECT_EQ(countFinite(*back.cloud), c.size() - 1);

  pcl::PCDWriter w;
  const std::string ascii = dir.path() + "/a.pcd", binary = dir.path() + "/b.pcd";
  ASSERT_EQ(w.writeASCII(ascii, c), 0);
  ASSERT_EQ(w.writeBinary(binary, c), 0);
  for (const auto& f : {ascii, binary}) {
    const LabelledCloud r = readPcd(f);
    EXPECT_EQ(r.cloud->size(), c.size());
    EXPECT_FALSE(r.hasLabels());
    EXPECT_NEAR((*r.cloud)(3, 4).y, c(3, 4).y, 1e-6);
  }
  const std::string b = slurp(binary);
  writeTextAtomic(binary, b.substr(0, b.size() - 10));
  expectIoError(binary, "truncated");
  const std::string a = slurp(ascii);
  writeTextAtomic(ascii, a.substr(0, a.size() * 2 / 3));
  EXPECT_THROW(readPcd(ascii), IoError);

  // xyz-only cloud: colour defaults to white.
  pcl::PointCloud<pcl::PointXYZ> xyz;
  xyz.push_back({1, 2, 3});
  const std::string xf = dir.path() + "/xyz.pcd";
  ASSERT_EQ(w.writeBinary(xf, xyz), 0);
  const auto x = readPcd(xf);
  EXPECT_EQ(x.cloud->points[0].z, 3.0f);
  EXPECT_EQ(x.cloud->points[0].r, 255);
}

TEST(Pcd, BadHeadersAndEmptyClouds) {
  TempDir dir;
  const std::string f = dir.path() + "/bad.pcd";
  const std::string head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  writeTextAtomic(f, head + "WIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA ascii\n");
  expectIoError(f, "empty cloud");
  writeTextAtomic(f, head + "WIDTH 3\nHEIGHT 2\nPOINTS 5\nDATA ascii\n");
  expectIoError(f, "POINTS 5");
  writeTextAtomic(
      f, "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expectIoError(f, "SIZE");
  writeTextAtomic(f, head + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA lzma\n");
  expectIoError(f, "DATA");
  writeTextAtomic(f, "this is not a point cloud\n");
  expectIoError(f, "not a PCD file");
  writeTextAtomic(f, "");
  expectIoError(f, "empty file");
  writeTextAtomic(
      f, "VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2\n");
  expectIoError(f, "'x'");
  // Headers that PCL's own parser read differently and crashed on (fuzz/regressions/pcd/):
  // a repeated keyword, a byte outside printable ASCII.
  writeTextAtomic(f, "VERSION 0.7\n" + head + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expectIoError(f, "'VERSION' appears twice");
  writeTextAtomic(f,
                  "VERSION 0.7\x0e\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA "
                  "ascii\n1 2 3\n");
  expectIoError(f, "printable ASCII");
  writeTextAtomic(f, head + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  EXPECT_EQ(readPcd(f).cloud->size(), 1u);  // the same header once, in plain ASCII, is fine
  expectIoError(dir.path() + "/missing.pcd", "no such file");
  EXPECT_THROW(writePcd(f, CloudXYZRGBA()), DataError);
}

namespace {

//! PCL's PCDReader on the same file (the peer): fields, geometry, bytes and density must match.
void expectSameBlobAsPcl(const std::string& f) {
  SCOPED_TRACE(f);
  const pcl::PCLPointCloud2 ours = readPcdBlob(f);
  pcl::PCLPointCloud2 peer;
  pcl::PCDReader reader;
  ASSERT_EQ(reader.read(f, peer), 0);
  ASSERT_EQ(ours.fields.size(), peer.fields.size());
  for (std::size_t j = 0; j < peer.fields.size(); ++j) {
    EXPECT_EQ(ours.fields[j].name, peer.fields[j].name);
    EXPECT_EQ(ours.fields[j].offset, peer.fields[j].offset);
    EXPECT_EQ(ours.fields[j].datatype, peer.fields[j].datatype);
    EXPECT_EQ(ours.fields[j].count, peer.fields[j].count);
  }
  EXPECT_EQ(ours.width, peer.width);
  EXPECT_EQ(ours.height, peer.height);
  EXPECT_EQ(ours.point_step, peer.point_step);
  EXPECT_EQ(ours.row_step, peer.row_step);
  EXPECT_EQ(ours.is_dense, peer.is_dense);
  ASSERT_EQ(ours.data.size(), peer.data.size());
  EXPECT_TRUE(ours.data == peer.data) << "decoded bytes differ from PCL's";
}

//! A cloud with a field of every PCD type (and one of COUNT 3), seeded values, some NaN.
pcl::PCLPointCloud2 everyTypeBlob(std::uint32_t w, std::uint32_t h, unsigned seed, bool nan) {
  pcl::PCLPointCloud2 b;
  const std::vector<std::pair<std::string, std::uint8_t>> types = {
      {"x", pcl::PCLPointField::FLOAT32},  {"y", pcl::PCLPointField::FLOAT32},
      {"z", pcl::PCLPointField::FLOAT32},  {"i8", pcl::PCLPointField::INT8},
      {"u8", pcl::PCLPointField::UINT8},   {"i16", pcl::PCLPointField::INT16},
      {"u16", pcl::PCLPointField::UINT16}, {"i32", pcl::PCLPointField::INT32},
      {"u32", pcl::PCLPointField::UINT32}, {"f64", pcl::PCLPointField::FLOAT64},
      {"n3", pcl::PCLPointField::FLOAT32}};
  std::uint32_t off = 0;
  for (const auto& [name, t] : types) {
    pcl::PCLPointField f;
    f.name = name;
    f.offset = off;
    f.datatype = t;
    f.count = name == "n3" ? 3 : 1;
    off += f.count * pcl::getFieldSize(t);
    b.fields.push_back(f);
  }
  b.width = w;
  b.height = h;
  b.point_step = off;
  b.row_step = off * w;
  b.is_dense = !nan;
  b.data.resize(static_cast<std::size_t>(off) * w * h);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uf(-5.f, 5.f);
  for (std::size_t i = 0; i < static_cast<std::size_t>(w) * h; ++i) {
    std::uint8_t* p = &b.data[i * off];
    for (const auto& f : b.fields)
      for (std::uint32_t c = 0; c < f.count; ++c) {
        std::uint8_t* q = p + f.offset + c * pcl::getFieldSize(f.datatype);
        if (f.datatype == pcl::PCLPointField::FLOAT32) {
          float v = uf(rng);
          if (nan && i % 7 == 3 && f.name == "z") v = std::numeric_limits<float>::quiet_NaN();
          std::memcpy(q, &v, 4);
        } else if (f.datatype == pcl::PCLPointField::FLOAT64) {
          const double v = uf(rng) * 1e3;
          std::memcpy(q, &v, 8);
        } else {
          // integers over their whole range, extremes included
          const std::uint64_t r = rng() | (static_cast<std::uint64_t>(rng()) << 32);
          std::memcpy(q, &r, pcl::getFieldSize(f.datatype));
        }
      }
  }
  return b;
}

}  // namespace

TEST(Pcd, DecoderGivesPclReadersBytesOnRealClouds) {
  MOP_REQUIRE_SHARED_DATA();
  for (const auto& f : realClouds()) expectSameBlobAsPcl(f);
}

TEST(Pcd, DecoderGivesPclReadersBytesForEveryTypeAndEncoding) {
  TempDir dir;
  pcl::PCDWriter w;
  const Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  const Eigen::Quaternionf orient = Eigen::Quaternionf::Identity();
  for (unsigned seed : {1u, 2u, 3u})
    for (bool nan : {false, true}) {
      const auto b = everyTypeBlob(9 + seed, seed, seed, nan);
      const std::string base = dir.path() + "/s" + std::to_string(seed) + (nan ? "n" : "d");
      ASSERT_EQ(w.writeASCII(base + "_a.pcd", b, origin, orient, 10), 0);
      ASSERT_EQ(w.writeBinary(base + "_b.pcd", b, origin, orient), 0);
      ASSERT_EQ(w.writeBinaryCompressed(base + "_c.pcd", b, origin, orient), 0);
      for (const char* e : {"_a.pcd", "_b.pcd", "_c.pcd"}) {
        expectSameBlobAsPcl(base + e);
        EXPECT_EQ(readPcdBlob(base + e).is_dense, !nan);
      }
      // binary and compressed hold the written bytes exactly
      EXPECT_TRUE(readPcdBlob(base + "_b.pcd").data == b.data);
      EXPECT_TRUE(readPcdBlob(base + "_c.pcd").data == b.data);
    }
}

TEST(Pcd, LzfBlockDecodesByTheFormatAndRejectsBadReferences) {
  TempDir dir;
  const std::string f = dir.path() + "/lzf.pcd";
  const std::string head =
      "VERSION 0.7\nFIELDS x y z v\nSIZE 4 4 4 1\nTYPE F F F U\nCOUNT 1 1 1 9\nWIDTH 1\n"
      "HEIGHT 1\nPOINTS 1\nDATA binary_compressed\n";
  auto block = [](const std::string& lzf, std::uint32_t raw) {
    std::uint32_t sz[2] = {static_cast<std::uint32_t>(lzf.size()), raw};
    return std::string(reinterpret_cast<const char*>(sz), 8) + lzf;
  };
  // 12 literal bytes (x, y, z = 0), then literal "abc" and a back reference of length 6 at
  // distance 3: "abcabcabc". Literal run: control byte n - 1; reference: ((len - 2) << 5) |
  // ((dist - 1) >> 8), then (dist - 1) & 255.
  std::string lzf = std::string(1, '\x0b') + std::string(12, '\0') +
                    "\x02"
                    "abc" +
                    "\x80\x02";
  writeTextAtomic(f, head + block(lzf, 21));
  const auto b = readPcdBlob(f);
  ASSERT_EQ(b.data.size(), 21u);
  EXPECT_EQ(std::string(b.data.begin() + 12, b.data.end()), "abcabcabc");
  // A reference reaching before the start of the output, a run past the end of the block,
  // and a block that unpacks to fewer bytes than announced: each an IoError naming the file.
  const std::vector<std::string> bad = {std::string(1, '\x0b') + std::string(12, '\0') +
                                            "\x02"
                                            "abc" +
                                            "\x80\x20",
                                        std::string(1, '\x0b') + std::string(12, '\0') +
                                            "\x1f"
                                            "abc",
                                        std::string(1, '\x0b') + std::string(12, '\0') +
                                            "\x02"
                                            "abc" +
                                            "\x20\x02"};
  for (const auto& x : bad) {
    writeTextAtomic(f, head + block(x, 21));
    expectIoError(f, "corrupt");
  }
}

TEST(Pcd, AsciiValuesOutsideTheirTypeAreRejected) {
  TempDir dir;
  const std::string f = dir.path() + "/v.pcd";
  const std::string head =
      "VERSION 0.7\nFIELDS x y z v\nSIZE 4 4 4 1\nTYPE F F F U\nWIDTH 1\nHEIGHT 1\nPOINTS 1\n"
      "DATA ascii\n";
  writeTextAtomic(f, head + "1 2 3 255\n");
  EXPECT_EQ(readPcdBlob(f).data[12], 255);
  for (const char* v : {"256", "-1", "1.5", "abc", "0x10"}) {
    writeTextAtomic(f, head + "1 2 3 " + v + "\n");
    expectIoError(f, "field 'v'");
  }
  writeTextAtomic(f, head + "1 2 3         \n");
  expectIoError(f, "has 3 values");
  writeTextAtomic(f, head + "1e39 2 3 4\n");
  expectIoError(f, "field 'x'");
  writeTextAtomic(f, head + "nan 2 3 4\n");
  EXPECT_FALSE(readPcdBlob(f).is_dense);
}

TEST(Pcd, SizesThatCannotBeRealAreRejectedBeforeAllocating) {
  TempDir dir;
  const std::string f = dir.path() + "/big.pcd";
  const std::string fields = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  // HEIGHT beyond 32 bits (found by fuzz_pcd: it wrapped and announced 8.6e9 points).
  writeTextAtomic(f, fields + "WIDTH 2\nHEIGHT 42949672952\nDATA ascii\n0 0 1\n0 1 1\n");
  expectIoError(f, "bad HEIGHT line");
  // ASCII: a million points cannot fit in a few bytes.
  writeTextAtomic(f, fields + "WIDTH 1000000\nHEIGHT 1\nDATA ascii\n0 0 1\n");
  expectIoError(f, "too few for the 1000000 points");
  // binary_compressed: a 5-byte block cannot unpack to 12 MB (LZF expands at most 88 times).
  std::uint32_t sz[2] = {5, 12000000};
  writeTextAtomic(f, fields + "WIDTH 1000000\nHEIGHT 1\nDATA binary_compressed\n" +
                         std::string(reinterpret_cast<const char*>(sz), 8) +
                         "\x04"
                         "abcde");
  expectIoError(f, "cannot unpack");
}

TEST(Pcd, FloatLabelsMustBeLabels) {
  TempDir dir;
  const std::string f = dir.path() + "/l.pcd";
  const std::string head =
      "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n"
      "DATA ascii\n";
  writeTextAtomic(f, head + "0 0 1 3\n0 1 1 20\n");
  EXPECT_EQ(readPcd(f).labels, (std::vector<std::uint32_t>{3, 20}));
  // found by fuzz_pcd: a float beyond uint32 (UB to convert), and the other non-labels
  for (const char* bad : {"4294967295", "-1", "nan", "inf"}) {
    writeTextAtomic(f, head + "0 0 1 3\n0 1 1 " + bad + "\n");
    expectIoError(f, "not a label");
  }
}
