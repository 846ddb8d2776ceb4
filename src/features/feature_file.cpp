// The mop feature file (docs/formats.md, "mop feature file"). Little-endian binary:
//   "MOPFEAT\n" | u32 version | u32 n | header JSON (n bytes) | u64 FNV-1a(header JSON)
//   then records  "VIEW" | u32 n | payload (n bytes) | u64 FNV-1a(payload)
//   payload = u32 k | key JSON (k bytes) | per column: i32 rows | i32 cols | rows·cols f32
//   and finally   "END\0" | u32 8 | u64 number of VIEW records | u64 FNV-1a(those 8 bytes)

#include "mop/features/feature_file.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"

namespace mop::features {

namespace {

constexpr char kMagic[8] = {'M', 'O', 'P', 'F', 'E', 'A', 'T', '\n'};
constexpr char kViewTag[4] = {'V', 'I', 'E', 'W'};
constexpr char kEndTag[4] = {'E', 'N', 'D', '\0'};

std::uint64_t fnv1a(const char* p, std::size_t n) {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(p[i]);
    h *= 1099511628211ULL;
  }
  return h;
}

template <typename T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}

// Sequential reader over a byte buffer; `ok` turns false on reading past the end.
struct Cursor {
  const std::string& data;
  std::size_t pos = 0;
  bool ok = true;
  template <typename T>
  T get() {
    T v{};
    if (pos + sizeof v > data.size()) {
      ok = false;
      return v;
    }
    std::memcpy(&v, data.data() + pos, sizeof v);
    pos += sizeof v;
    return v;
  }
  std::string bytes(std::size_t n) {
    if (pos + n > data.size()) {
      ok = false;
      return {};
    }
    std::string s = data.substr(pos, n);
    pos += n;
    return s;
  }
};

std::string encodeHeader(const FeatureFileHeader& h) {
  const std::string json = h.toJson().dump();
  std::string s(kMagic, 8);
  put<std::uint32_t>(s, kFeatureFileVersion);
  put<std::uint32_t>(s, static_cast<std::uint32_t>(json.size()));
  s += json;
  put<std::uint64_t>(s, fnv1a(json.data(), json.size()));
  return s;
}

// Parses the file header; returns the header and sets `pos` after it. IoError on problems.
FeatureFileHeader decodeHeader(const std::string& data, std::size_t& pos, const std::string& path) {
  Cursor c{data};
  const std::string magic = c.bytes(8);
  if (!c.ok || magic != std::string(kMagic, 8))
    throw IoError(path, "not a mop feature file (bad magic)");
  const auto version = c.get<std::uint32_t>();
  if (!c.ok) throw IoError(path, "truncated header");
  if (version != static_cast<std::uint32_t>(kFeatureFileVersion))
    throw IoError(path, "feature file version " + std::to_string(version) +
                            " (this build reads version " + std::to_string(kFeatureFileVersion) +
                            ")");
  const auto n = c.get<std::uint32_t>();
  const std::string json = c.bytes(n);
  const auto sum = c.get<std::uint64_t>();
  if (!c.ok) throw IoError(path, "truncated header");
  if (sum != fnv1a(json.data(), json.size())) throw IoError(path, "header checksum mismatch");
  Json j;
  try {
    j = Json::parse(json);
  } catch (const nlohmann::json::exception& e) {
    throw IoError(path, std::string("header is not JSON: ") + e.what());
  }
  pos = c.pos;
  return FeatureFileHeader::fromJson(j, path);
}

std::string encodeView(const FeatureFileHeader& h, const ViewFeatures& v) {
  if (v.values.size() != h.columns.size())
    throw DataError("feature file: view " + v.key() + " has " + std::to_string(v.values.size()) +
                    " descriptor values, header has " + std::to_string(h.columns.size()) +
                    " columns");
  std::string p;
  const std::string key =
      Json{{"category", v.category}, {"instance", v.instance}, {"index", v.index}}.dump();
  put<std::uint32_t>(p, static_cast<std::uint32_t>(key.size()));
  p += key;
  for (std::size_t c = 0; c < h.columns.size(); ++c) {
    const cv::Mat& m = v.values[c];
    const FeatureColumn& col = h.columns[c];
    const bool shape_ok = m.type() == CV_32FC1 && (m.rows == 0 || m.cols == col.dim) &&
                          (col.bow || (m.rows == 1 && m.cols == col.dim));
    if (!shape_ok)
      throw DataError("feature file: view " + v.key() + ", descriptor " + col.name + ": got " +
                      std::to_string(m.rows) + " x " + std::to_string(m.cols) + " (type " +
                      std::to_string(m.type()) + "), expected " + (col.bow ? "n" : "1") + " x " +
                      std::to_string(col.dim) + " CV_32F");
    if (m.rows > 0 && !cv::checkRange(m))
      throw DataError("feature file: view " + v.key() + ", descriptor " + col.name +
                      ": non-finite values");
    put<std::int32_t>(p, m.rows);
    put<std::int32_t>(p, m.rows ? m.cols : col.dim);
    const cv::Mat cont = m.isContinuous() ? m : m.clone();
    if (m.rows)
      p.append(reinterpret_cast<const char*>(cont.ptr<float>(0)), cont.total() * sizeof(float));
  }
  std::string r(kViewTag, 4);
  put<std::uint32_t>(r, static_cast<std::uint32_t>(p.size()));
  r += p;
  put<std::uint64_t>(r, fnv1a(p.data(), p.size()));
  return r;
}

enum class Rec { kView, kEnd, kBad };

// Reads one record at `pos`. On kView fills `v`; on kEnd fills `count`. kBad = torn or corrupt
// (`why` says what), leaving pos unchanged.
Rec decodeRecord(const std::string& data, std::size_t& pos, const FeatureFileHeader& h,
                 ViewFeatures& v, std::uint64_t& count, std::string& why) {
  Cursor c{data, pos};
  const std::string tag = c.bytes(4);
  const auto n = c.get<std::uint32_t>();
  const std::string payload = c.bytes(n);
  const auto sum = c.get<std::uint64_t>();
  if (!c.ok) {
    why = "truncated record at byte " + std::to_string(pos);
    return Rec::kBad;
  }
  if (sum != fnv1a(payload.data(), payload.size())) {
    why = "checksum mismatch in record at byte " + std::to_string(pos);
    return Rec::kBad;
  }
  if (tag == std::string(kEndTag, 4)) {
    Cursor e{payload};
    count = e.get<std::uint64_t>();
    if (!e.ok) {
      why = "bad end marker";
      return Rec::kBad;
    }
    pos = c.pos;
    return Rec::kEnd;
  }
  if (tag != std::string(kViewTag, 4)) {
    why = "unknown record tag at byte " + std::to_string(pos);
    return Rec::kBad;
  }
  Cursor p{payload};
  const auto kn = p.get<std::uint32_t>();
  const std::string key = p.bytes(kn);
  try {
    const Json k = Json::parse(key);
    v.category = k.at("category").get<std::string>();
    v.instance = k.at("instance").get<std::string>();
    v.index = k.at("index").get<int>();
  } catch (const nlohmann::json::exception&) {
    why = "bad view key in record at byte " + std::to_string(pos);
    return Rec::kBad;
  }
  v.values.clear();
  for (const FeatureColumn& col : h.columns) {
    const auto rows = p.get<std::int32_t>(), cols = p.get<std::int32_t>();
    if (!p.ok || rows < 0 || cols != col.dim || (!col.bow && rows != 1)) {
      why = "view " + v.key() + ", descriptor " + col.name + ": bad shape " + std::to_string(rows) +
            " x " + std::to_string(cols);
      return Rec::kBad;
    }
    cv::Mat m(rows, cols, CV_32F);
    const std::string bytes = p.bytes(static_cast<std::size_t>(rows) * cols * sizeof(float));
    if (!p.ok) {
      why = "view " + v.key() + ", descriptor " + col.name + ": truncated values";
      return Rec::kBad;
    }
    if (rows) std::memcpy(m.ptr<float>(0), bytes.data(), bytes.size());
    v.values.push_back(m);
  }
  if (p.pos != payload.size()) {
    why = "view " + v.key() + ": trailing bytes in record";
    return Rec::kBad;
  }
  pos = c.pos;
  return Rec::kView;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open for reading");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

bool FeatureColumn::operator==(const FeatureColumn& o) const {
  return name == o.name && modality == o.modality && bow == o.bow && dim == o.dim &&
         options == o.options;
}

Json FeatureFileHeader::toJson() const {
  Json cols = Json::array();
  for (const auto& c : columns)
    cols.push_back({{"name", c.name},
                    {"modality", toString(c.modality)},
                    {"bow", c.bow},
                    {"dim", c.dim},
                    {"options", c.options}});
  return {{"format", "mop-features"},
          {"version", kFeatureFileVersion},
          {"dataset", dataset},
          {"descriptors", cols},
          {"extra", extra}};
}

FeatureFileHeader FeatureFileHeader::fromJson(const Json& j, const std::string& where) {
  if (requireJson<std::string>(j, "format", where) != "mop-features")
    throw IoError(where, "header format is not mop-features");
  FeatureFileHeader h;
  h.dataset = requireJson<std::string>(j, "dataset", where);
  if (j.contains("extra")) h.extra = j.at("extra");
  const Json cols = requireJson<Json>(j, "descriptors", where);
  if (!cols.is_array()) throw IoError(where, "header field 'descriptors' must be an array");
  for (const Json& c : cols) {
    FeatureColumn col;
    col.name = requireJson<std::string>(c, "name", where);
    const auto mod = requireJson<std::string>(c, "modality", where);
    if (mod != "2d" && mod != "3d")
      throw IoError(where, "descriptor " + col.name + ": modality '" + mod + "'");
    col.modality = mod == "2d" ? Modality::k2D : Modality::k3D;
    col.bow = requireJson<bool>(c, "bow", where);
    col.dim = requireJson<int>(c, "dim", where);
    if (col.dim < 1) throw IoError(where, "descriptor " + col.name + ": dim must be >= 1");
    col.options = requireJson<Json>(c, "options", where);
    if (h.column(col.name) >= 0) throw IoError(where, "descriptor " + col.name + " listed twice");
    h.columns.push_back(col);
  }
  return h;
}

int FeatureFileHeader::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string ViewFeatures::key() const {
  char buf[32];
  std::snprintf(buf, sizeof buf, "view_%04d", index);
  return category + "/" + instance + "/" + buf;
}

FeatureFileHeader FeatureFile::readHeader(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw IoError(path, "no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open for reading");
  std::string prefix(16, '\0');  // magic, version, header length
  in.read(&prefix[0], 16);
  prefix.resize(static_cast<std::size_t>(in.gcount()));
  std::uint32_t n = 0;
  if (prefix.size() == 16) std::memcpy(&n, prefix.data() + 12, 4);
  // The announced header length is checked against the file before anything is allocated
  // (a 4 GB allocation for a corrupt length; fuzz/regressions/feature_file/).
  std::error_code ec;
  const std::uintmax_t file_size = std::filesystem::file_size(path, ec);
  const bool plausible = !ec && static_cast<std::uintmax_t>(n) + 8 <= file_size;
  std::string rest;
  if (prefix.size() == 16 && prefix.compare(0, 8, std::string(kMagic, 8)) == 0 && plausible) {
    rest.assign(static_cast<std::size_t>(n) + 8, '\0');  // header JSON and its checksum
    in.read(&rest[0], static_cast<std::streamsize>(rest.size()));
    rest.resize(static_cast<std::size_t>(in.gcount()));
  } else {
    rest.clear();
  }
  std::size_t pos = 0;
  return decodeHeader(prefix + rest, pos, path);
}

FeatureFile FeatureFile::load(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw IoError(path, "no such file");
  const std::string data = slurp(path);
  FeatureFile f;
  f.path_ = path;
  std::size_t pos = 0;
  f.header_ = decodeHeader(data, pos, path);
  std::set<std::string> keys;
  for (;;) {
    if (pos == data.size()) throw IoError(path, "incomplete feature file (no end marker)");
    ViewFeatures v;
    std::uint64_t count = 0;
    std::string why;
    const Rec r = decodeRecord(data, pos, f.header_, v, count, why);
    if (r == Rec::kBad) throw IoError(path, why);
    if (r == Rec::kEnd) {
      if (count != f.views_.size())
        throw IoError(path, "end marker counts " + std::to_string(count) + " views, file has " +
                                std::to_string(f.views_.size()));
      if (pos != data.size()) throw IoError(path, "data after the end marker");
      break;
    }
    if (!keys.insert(v.key()).second) throw IoError(path, "view " + v.key() + " appears twice");
    f.views_.push_back(std::move(v));
  }
  std::sort(f.views_.begin(), f.views_.end(),
            [](const ViewFeatures& a, const ViewFeatures& b) { return a.key() < b.key(); });
  return f;
}

int FeatureFile::requireOptions(const std::string& name, const Json& options) const {
  const int c = header_.column(name);
  if (c < 0) throw IoError(path_, "has no descriptor '" + name + "'");
  const Json& have = header_.columns[c].options;
  if (have != options) {
    for (auto it = options.begin(); it != options.end(); ++it)
      if (!have.contains(it.key()) || have.at(it.key()) != it.value())
        throw IoError(path_, "descriptor " + name + " was computed with " + it.key() + " = " +
                                 (have.contains(it.key()) ? have.at(it.key()).dump() : "(absent)") +
                                 ", expected " + it.value().dump());
    throw IoError(path_, "descriptor " + name + " options differ: file " + have.dump() +
                             ", expected " + options.dump());
  }
  return c;
}

FeatureFileWriter::FeatureFileWriter(const std::string& path, const FeatureFileHeader& header,
                                     bool resume)
    : path_(path), partial_(path + ".partial"), header_(header) {
  namespace fs = std::filesystem;
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) fs::create_directories(parent, ec);
  const std::string head = encodeHeader(header_);
  if (resume && fs::is_regular_file(partial_)) {
    const std::string data = slurp(partial_);
    std::size_t pos = 0;
    FeatureFileHeader old;
    try {
      old = decodeHeader(data, pos, partial_);
    } catch (const IoError&) {
      pos = 0;  // unreadable header: start over
    }
    if (pos > 0) {
      if (old.toJson() != header_.toJson())
        throw IoError(partial_,
                      "an unfinished run with different descriptors or options exists "
                      "(file " +
                          old.toJson().dump() + ", now " + header_.toJson().dump() +
                          "); remove it or run with the same options");
      for (;;) {
        ViewFeatures v;
        std::uint64_t count;
        std::string why;
        const std::size_t before = pos;
        if (pos == data.size() || decodeRecord(data, pos, header_, v, count, why) != Rec::kView) {
          pos = before;
          break;
        }
        done_.insert(v.key());
      }
      resumed_ = done_.size();
      fs::resize_file(partial_, pos, ec);  // cut a torn last record
      if (ec) throw IoError(partial_, "cannot truncate: " + ec.message());
      file_ = std::fopen(partial_.c_str(), "ab");
      if (!file_) throw IoError(partial_, "cannot open for appending");
      return;
    }
  }
  file_ = std::fopen(partial_.c_str(), "wb");
  if (!file_) throw IoError(partial_, "cannot create");
  if (std::fwrite(head.data(), 1, head.size(), file_) != head.size() || std::fflush(file_) != 0)
    throw IoError(partial_, "write failed");
}

FeatureFileWriter::~FeatureFileWriter() {
  if (file_) std::fclose(file_);
}

void FeatureFileWriter::append(const ViewFeatures& view) {
  if (finished_) throw InvalidArgument("FeatureFileWriter::append after finish()");
  if (has(view.key())) throw DataError("feature file: view " + view.key() + " written twice");
  const std::string r = encodeView(header_, view);
  if (std::fwrite(r.data(), 1, r.size(), file_) != r.size() || std::fflush(file_) != 0)
    throw IoError(partial_, "write failed");
  done_.insert(view.key());
}

void FeatureFileWriter::finish() {
  if (finished_) return;
  std::string payload;
  put<std::uint64_t>(payload, done_.size());
  std::string r(kEndTag, 4);
  put<std::uint32_t>(r, static_cast<std::uint32_t>(payload.size()));
  r += payload;
  put<std::uint64_t>(r, fnv1a(payload.data(), payload.size()));
  if (std::fwrite(r.data(), 1, r.size(), file_) != r.size() || std::fflush(file_) != 0)
    throw IoError(partial_, "write failed");
  std::fclose(file_);
  file_ = nullptr;
  std::error_code ec;
  std::filesystem::rename(partial_, path_, ec);
  if (ec) throw IoError(path_, "cannot rename " + partial_ + ": " + ec.message());
  finished_ = true;
}

void requireFeaturesOf(const std::string& file, const std::string& dataset_id,
                       const std::string& hint, const std::string& options_path) {
  const FeatureFileHeader h = FeatureFile::readHeader(file);
  if (h.dataset != dataset_id)
    throw IoError(file,
                  "was computed from '" + h.dataset + "', not from '" + dataset_id + "'; " + hint);
  if (options_path.empty()) return;
  const Json options = readJsonFile(options_path);
  if (!options.is_object())
    throw IoError(options_path, "expected a JSON object {\"<descriptor>\": {options}, ...}");
  for (const auto& [name, fields] : options.items()) {
    const int c = h.column(name);
    if (c < 0)
      throw IoError(file,
                    "has no descriptor '" + name + "' (set in " + options_path + "); " + hint);
    if (!fields.is_object())
      throw IoError(options_path, "'" + name + "': expected an object of option fields");
    const Json& have = h.columns[static_cast<std::size_t>(c)].options;
    for (const auto& [field, value] : fields.items())
      if (!have.contains(field) || have.at(field) != value)
        throw IoError(file,
                      "descriptor '" + name + "' has " + field + " = " +
                          (have.contains(field) ? have.at(field).dump() : std::string("(none)")) +
                          ", " + options_path + " asks for " + value.dump() + "; " + hint);
  }
}

}  // namespace mop::features
