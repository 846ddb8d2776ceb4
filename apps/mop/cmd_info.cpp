// mop info PATH [--json]: what a cloud, frame, dataset, model or memory holds.

#include <filesystem>

#include "cli.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"

namespace mop::cli {

void registerInfoCommand(CLI::App& app, const GlobalOptions& /*g*/) {
  auto* cmd = app.add_subcommand("info", "what a dataset, cloud, frame, model or memory holds");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("PATH", *path, "file or directory")->required();
  cmd->add_flag("--json", *json, "print JSON on stdout");
  cmd->callback([path, json]() {
    std::error_code ec;
    if (!std::filesystem::exists(*path, ec)) throw IoError(*path, "no such file or directory");
    throw IoError(*path, "unknown kind of file (expected .pcd, a Kinect *_depth.tiff, a dataset "
                         "directory or a model)");
  });
}

}  // namespace mop::cli
