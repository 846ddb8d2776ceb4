// mop info PATH [--json]: what a cloud, frame, dataset, model or memory holds.
//
// Built into both the `mop` front and mop-full: the matchers of every kind and the describers of
// the light kinds (clouds, Washington layouts) are here; the describers that read images or
// load a model or memory are in info_full_kinds.cpp, cmd_train.cpp and cmd_active.cpp (mop-full
// only); the front's versions of those hand the command to mop-full (front.cpp).

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli.hpp"
#include "info_kinds.hpp"
#include "mop/active/memory_database.hpp"
#include "mop/classify/model_file.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/dataset.hpp"
#include "mop/io/kinect.hpp"
#include "mop/io/pcd.hpp"
#include "mop/io/washington.hpp"

namespace fs = std::filesystem;

namespace mop::cli {

std::vector<InfoKind> infoKinds() {
  return {
      {"cloud", isPcdPath, describeCloud},
      {"rgbd_frame", isKinectFramePath, describeKinectFrame},
      {"mop_dataset", isMopDatasetPath, describeMopDataset},
      {"washington_dataset", isWashingtonPath, describeWashington},
      {"cloud_directory", isCloudDirectory, describeCloudDirectory},
      {"model", isModelPath, describeModel},
      {"object_memory", isObjectMemoryPath, describeObjectMemory},
  };
}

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
  const io::CloudSummary s = io::summarizePcd(path);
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
  if (io::looksLikeKinectFrame(path)) return true;
  if (!hasExtension(path, ".xml")) return false;
  std::error_code ec;
  return fs::exists(io::kinectFramePaths(path).depth, ec);
}

bool isMopDatasetPath(const std::string& path) {
  if (fs::path(path).filename() == io::kDatasetIndexName) return true;
  return isDirectory(path) && io::DatasetReader::looksLikeDataset(path);
}

bool isWashingtonPath(const std::string& path) {
  return isDirectory(path) && io::WashingtonDataset::looksLike(path);
}

Json describeWashington(const std::string& path) {
  const io::WashingtonDataset ds(path);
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
    const io::CloudSummary s = io::summarizePcd((fs::path(path) / f).string());
    points += s.points;
    valid += s.valid_points;
    labelled += s.labelled;
  }
  return {{"kind", "cloud_directory"},  {"path", path},
          {"clouds", files.size()},     {"files", files},
          {"points", points},           {"valid_points", valid},
          {"labelled_clouds", labelled}};
}

bool isModelPath(const std::string& path) { return classify::looksLikeModel(path); }

bool isObjectMemoryPath(const std::string& path) {
  if (active::isSqliteFile(path)) return true;
  // A JSON export: nlohmann writes keys sorted, so "format" comes first.
  std::ifstream in(path, std::ios::binary);
  std::string head(256, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head.find("\"mop-object-memory\"") != std::string::npos;
}

namespace {

Json describe(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError(path, "no such file or directory");
  for (const auto& k : infoKinds())
    if (k.matches(path)) return k.describe(path);
  if (isDirectory(path))
    throw IoError(path,
                  "unknown dataset layout (neither a mop dataset with dataset.json nor "
                  "the Washington RGB-D layout <cat>/<cat>_<n>/<cat>_<n>_<video>_<frame>_"
                  "crop.png)");
  throw IoError(
      path,
      "unknown kind of file (expected a .pcd cloud, a Kinect *_depth.tiff / "
      "*_rgb.tiff / .xml frame, a dataset directory or dataset.json, a model or an object "
      "memory)");
}

void printText(const Json& j) {
  std::cout << j.value("kind", std::string("?")) << ": " << j.value("path", std::string()) << "\n";
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "kind" || it.key() == "path") continue;
    std::cout << "  " << it.key() << ": "
              << (it.value().is_string() ? it.value().get<std::string>() : it.value().dump())
              << "\n";
  }
}

}  // namespace

void registerInfoCommand(CLI::App& app, const GlobalOptions& /*g*/) {
  auto* cmd = topCommand(app, "info");
  auto paths = std::make_shared<std::vector<std::string>>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("PATH", *paths,
                  "file or directory; with several paths --json prints an array of objects")
      ->required();
  cmd->add_flag("--json", *json, "print JSON on stdout");
  cmd->callback([paths, json]() {
    // Describe everything first: a failure on any path prints nothing on stdout.
    std::vector<Json> out;
    for (const auto& p : *paths) out.push_back(describe(p));
    if (*json)
      printJson(out.size() == 1 ? out[0] : Json(out));
    else
      for (const auto& j : out) printText(j);
  });
}

}  // namespace mop::cli
