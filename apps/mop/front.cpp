// mop: the front of the command-line tool. It answers `mop --help`, `mop --version` and `mop
// info` on the light kinds (clouds, Washington RGB-D layouts) with the same code as mop-full
// (app.cpp, cmd_info.cpp and mop::io's readers), without loading OpenCV's image codecs, PCL's
// algorithms, the renderer or the classifier; for every other command, and for `mop info` on a
// kind it does not describe itself, it executes mop-full in place (execv: same pid, same argv,
// so exit status, signals and output are mop-full's).

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app.hpp"
#include "info_kinds.hpp"

namespace fs = std::filesystem;

namespace mop::cli {

namespace {
//! Thrown where the front cannot go on; not a std::exception, so parseAndRun lets it through.
struct RunFullTool {};
[[noreturn]] Json handToFullTool() { throw RunFullTool{}; }
}  // namespace

// The describers of the kinds that need the image codecs, the classifier or SQLite (mop-full's
// are in info_full_kinds.cpp, cmd_train.cpp and cmd_active.cpp).
Json describeKinectFrame(const std::string&) { handToFullTool(); }
Json describeMopDataset(const std::string&) { handToFullTool(); }
Json describeModel(const std::string&) { handToFullTool(); }
Json describeObjectMemory(const std::string&) { handToFullTool(); }

}  // namespace mop::cli

namespace {

//! mop-full beside the front (build tree), then at MOP_FULL_FROM_BINDIR relative to the front's
//! directory (after cmake --install: ../libexec/mop/mop-full).
std::vector<std::string> fullToolPaths() {
  std::error_code ec;
  const fs::path dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  return {(dir / "mop-full").string(), (dir / MOP_FULL_FROM_BINDIR).lexically_normal().string()};
}

[[noreturn]] void runFullTool(char** argv) {
  const std::vector<std::string> paths = fullToolPaths();
  for (const std::string& p : paths) {
    ::execv(p.c_str(), argv);
    if (errno != ENOENT) {
      std::cerr << "mop: error: cannot run " << p << ": " << std::strerror(errno) << "\n";
      std::exit(1);
    }
  }
  std::cerr << "mop: error: cannot find mop-full (looked for " << paths[0] << " and " << paths[1]
            << ")\n";
  std::exit(1);
}

//! True for the command lines the front answers: `--help`, `-h` or `--version` alone, or
//! `info …`, each after any -q/--quiet.
bool frontAnswers(const std::vector<std::string>& args) {
  std::size_t i = 0;
  while (i < args.size() && (args[i] == "-q" || args[i] == "--quiet")) ++i;
  if (i == args.size()) return false;
  if (args[i] == "info") return true;
  return i + 1 == args.size() && (args[i] == "-h" || args[i] == "--help" || args[i] == "--version");
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (frontAnswers(args)) {
    try {
      mop::cli::GlobalOptions g;
      const std::unique_ptr<CLI::App> app = mop::cli::makeRootApp(g);
      mop::cli::registerInfoCommand(*app, g);
      return mop::cli::parseAndRun(*app, args);
    } catch (const mop::cli::RunFullTool&) {
      // a kind that mop-full describes: nothing was printed yet
    }
  }
  runFullTool(argv);
}
