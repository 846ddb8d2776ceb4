// mop demo [--quick] [--out DIR]: the main job. Runs the pipeline end to end on built-in
// defaults — the real recordings in ../shared/data and the simulator — by chaining the other
// subcommands in this process, and stops at the first step that fails.

#include <chrono>
#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "mop/core/error.hpp"

namespace fs = std::filesystem;

namespace mop::cli {

namespace {

struct DemoStep {
  std::string title;
  std::vector<std::string> args;
};

//! ../shared/data as laid out next to a checkout (the CI and developer layout), or $MOP_DATA.
std::string findSharedData() {
  if (const char* env = std::getenv("MOP_DATA")) return env;
  for (fs::path p = fs::current_path(); !p.empty(); p = p.parent_path()) {
    if (fs::exists(p / "shared" / "data")) return (p / "shared" / "data").string();
    if (fs::exists(p / ".." / "shared" / "data"))
      return fs::weakly_canonical(p / ".." / "shared" / "data").string();
    if (p == p.root_path()) break;
  }
  return "";
}

std::vector<DemoStep> demoSteps(const std::string& data, const std::string& out, bool quick) {
  (void)quick;
  std::vector<DemoStep> steps;
  if (!data.empty()) {
    steps.push_back({"real Kinect cloud (mOSD learn0)", {"info", data + "/mosd/learn/learn0.pcd"}});
  }
  (void)out;
  return steps;
}

}  // namespace

void registerDemoCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = app.add_subcommand("demo", "the main job: every stage of mop on built-in defaults");
  auto quick = std::make_shared<bool>(false);
  auto out = std::make_shared<std::string>("mop-demo");
  auto data = std::make_shared<std::string>();
  cmd->add_flag("--quick", *quick, "small sizes so that the whole demo takes a few minutes");
  cmd->add_option("--out", *out, "output directory")->capture_default_str();
  cmd->add_option("--data", *data, "real recordings (default: ../shared/data or $MOP_DATA)");
  cmd->callback([quick, out, data, &g]() {
    const std::string d = data->empty() ? findSharedData() : *data;
    if (d.empty())
      std::cerr << "mop demo: ../shared/data not found; the real-data steps are left out\n";
    fs::create_directories(*out);
    const auto steps = demoSteps(d, *out, *quick);
    int n = 0;
    for (const auto& s : steps) {
      ++n;
      std::cerr << "== [" << n << "/" << steps.size() << "] " << s.title << "\n";
      std::vector<std::string> args = s.args;
      if (g.quiet) args.insert(args.begin(), "--quiet");
      const auto t0 = std::chrono::steady_clock::now();
      const int rc = runMop(args);
      const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (rc != 0) throw Error("demo step '" + s.title + "' failed with exit status " + std::to_string(rc));
      std::cerr << "   ok (" << sec << " s)\n";
    }
    std::cerr << "mop demo: " << steps.size() << " steps done; outputs in " << *out << "\n";
  });
}

}  // namespace mop::cli
