#include "mop/io/describe.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>

#include "mop/io/dataset.hpp"
#include "mop/io/kinect.hpp"
#include "mop/io/pcd.hpp"
#include "mop/io/washington.hpp"

namespace fs = std::filesystem;

namespace mop::io {

namespace {
bool hasExtension(const std::string& path, const char* ext) {
  std::string e = fs::path(path).extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e == ext;
}
bool isDirectory(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}
}  // namespace

bool isPcdPath(const std::string& path) { return hasExtension(path, ".pcd") && !isDirectory(path); }

Json describeCloud(const std::string& path) {
  const CloudSummary s = summarizePcd(path);
  Json j = {{"kind", "cloud"},           {"path", path},
            {"points", s.points},        {"valid_points", s.valid_points},
            {"width", s.width},          {"height", s.height},
            {"organized", s.height > 1}, {"fields", s.fields}};
  if (s.labelled) {
    Json labels = Json::object();
    for (const auto& [l, n] : s.labels) labels[std::to_string(l)] = n;
    j["labels"] = labels;
  }
  return j;
}

bool isKinectFramePath(const std::string& path) {
  if (looksLikeKinectFrame(path)) return true;
  if (!hasExtension(path, ".xml")) return false;
  std::error_code ec;
  return fs::exists(kinectFramePaths(path).depth, ec);
}

bool isMopDatasetPath(const std::string& path) {
  if (fs::path(path).filename() == kDatasetIndexName) return true;
  return isDirectory(path) && DatasetReader::looksLikeDataset(path);
}

bool isWashingtonPath(const std::string& path) {
  return isDirectory(path) && WashingtonDataset::looksLike(path);
}

Json describeWashington(const std::string& path) {
  const WashingtonDataset ds(path);
  Json per = Json::object();
  std::map<std::string, std::size_t> frames;
  for (const auto& f : ds.frames()) ++frames[f.category];
  for (const auto& [c, inst] : ds.instances())
    per[c] = {{"instances", inst.size()}, {"frames", frames[c]}};
  return {{"kind", "washington_dataset"},    {"path", ds.root()},
          {"categories", ds.categories()},   {"per_category", per},
          {"instances", ds.instanceCount()}, {"frames", ds.frames().size()},
          {"views", ds.frames().size()}};
}

bool isCloudDirectory(const std::string& path) {
  if (!isDirectory(path)) return false;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(path, ec))
    if (isPcdPath(e.path().string())) return true;
  return false;
}

Json describeCloudDirectory(const std::string& path) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(path, ec))
    if (isPcdPath(e.path().string())) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  std::size_t points = 0, valid = 0, labelled = 0;
  for (const auto& f : files) {
    const CloudSummary s = summarizePcd((fs::path(path) / f).string());
    points += s.points;
    valid += s.valid_points;
    labelled += s.labelled;
  }
  return {{"kind", "cloud_directory"},  {"path", path},
          {"clouds", files.size()},     {"files", files},
          {"points", points},           {"valid_points", valid},
          {"labelled_clouds", labelled}};
}

}  // namespace mop::io
