// mop info PATH [--json]: what a cloud, frame, dataset, model or memory holds.
//
// Built into both the `mop` front and mop-full: the kinds in dispatch order, the matchers of the
// model and memory files and the printing. The io kinds are mop::io's (mop/io/describe.hpp); the
// describers that read images or load a model or memory are mop-full's (info_full_kinds.cpp,
// cmd_train.cpp, cmd_active.cpp); the front's versions of those hand the command to mop-full
// (front.cpp).

#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "info_kinds.hpp"
#include "mop/active/memory_database.hpp"
#include "mop/classify/model_file.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/describe.hpp"

namespace fs = std::filesystem;

namespace mop::cli {

std::vector<InfoKind> infoKinds() {
  return {
      {"cloud", io::isPcdPath, io::describeCloud},
      {"rgbd_frame", io::isKinectFramePath, describeKinectFrame},
      {"mop_dataset", io::isMopDatasetPath, describeMopDataset},
      {"washington_dataset", io::isWashingtonPath, io::describeWashington},
      {"cloud_directory", io::isCloudDirectory, io::describeCloudDirectory},
      {"model", isModelPath, describeModel},
      {"object_memory", isObjectMemoryPath, describeObjectMemory},
  };
}

bool isModelPath(const std::string& path) { return classify::looksLikeModel(path); }

bool isObjectMemoryPath(const std::string& path) { return active::looksLikeObjectMemory(path); }

namespace {

Json describe(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError(path, "no such file or directory");
  for (const auto& k : infoKinds())
    if (k.matches(path)) return k.describe(path);
  if (fs::is_directory(path, ec))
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
