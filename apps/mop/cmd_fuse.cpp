// mop fuse: time-of-flight → colour registration (sec. 2.3.1) of one image pair.

#include <filesystem>
#include <iostream>

#include "bind_options.hpp"
#include "cli.hpp"
#include "mop/fusion/fused_view_file.hpp"

namespace mop::cli {

void registerFuseCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = topCommand(app, "fuse");
  struct Args {
    fusion::FuseFilesOptions in;
    std::string out;
    bool force = false, json = false;
  };
  auto a = std::make_shared<Args>();
  bindOptions(cmd, a->in);
  cmd->add_option("--out", a->out, "output directory (must not exist unless --force)")->required();
  cmd->add_flag("--force", a->force, "replace an existing output directory");
  cmd->add_flag("--json", a->json, "print a JSON summary on stdout");
  cmd->callback([a, &g]() {
    std::error_code ec;
    if (std::filesystem::exists(a->out, ec) && !a->force)
      throw UsageError(a->out + ": output directory exists (use --force to replace it)");
    const fusion::FusedView f = fusion::fuseFiles(a->in);
    Json j = fusion::writeFusedView(f, a->in, a->out, g.progress());
    if (a->json) {
      j["out"] = a->out;
      printJson(j);
    } else {
      std::cout << "fused " << f.color.cols << "x" << f.color.rows << " view, " << f.validCount()
                << " valid pixels -> " << a->out << "\n";
    }
  });
}

}  // namespace mop::cli
