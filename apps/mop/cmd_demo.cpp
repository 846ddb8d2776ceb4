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
  std::vector<DemoStep> steps;
  if (!data.empty()) {
    const std::string mosd = data + "/mosd/learn";
    steps.push_back(
        {"real Kinect cloud: what it holds (mOSD learn0)", {"info", mosd + "/learn0.pcd"}});
    steps.push_back({"real Kinect depth + RGB frame",
                     {"info", data + "/kinect-frames/frame_20121214T142255.814212_depth.tiff"}});
    steps.push_back({"table-top scene on a real cloud: plane RANSAC, ROI, mean shift (sec. 2.6.4)",
                     {"scene", mosd + "/learn33.pcd", "--out", out + "/scene-learn33"}});
    steps.push_back({"table-top scene on the PCL mug scene",
                     {"scene", data + "/pcl-scenes/table_scene_mug_stereo_textured.pcd", "--out",
                      out + "/scene-mug"}});
    if (quick)
      steps.push_back({"segmentation scored against mOSD ground truth (one cloud, with PCL peers)",
                       {"eval-seg", mosd + "/learn0.pcd"}});
    else
      steps.push_back({"segmentation scored against mOSD ground truth (45 clouds, with PCL peers)",
                       {"eval-seg", mosd}});
  }
  const std::string tt = out + "/turntable";
  if (quick)
    steps.push_back({"simulated turntable dataset (Table 1 classes, 1 instance, 2 views, 1/4 size)",
                     {"synth", "turntable", "--preset", "mpi-ipa", "--instances", "1", "--views",
                      "2", "--scale", "0.25", "--out", tt}});
  else
    steps.push_back(
        {"simulated turntable dataset (Table 1 classes, 2 instances, 36 views, 1/2 size)",
         {"synth", "turntable", "--preset", "mpi-ipa", "--instances", "2", "--views", "36",
          "--scale", "0.5", "--out", tt}});
  steps.push_back({"what the simulated dataset holds", {"info", tt}});
  steps.push_back({"fusion (sec. 2.3.1) + the eight descriptors of sec. 2.4 for every view",
                   {"features", tt, "--out", out + "/features.mopf"}});
  steps.push_back(
      {"simulated iCub holding the cups-dots set (sec. 3.2.5): eye images at sampled viewpoints",
       {"synth", "inhand", "--set", "cups-dots", "--viewpoints", quick ? "4" : "40", "--out",
        out + "/inhand"}});
  std::vector<std::string> seg{"experiment", "segmentation", "--out", out + "/segmentation"};
  if (quick) seg.push_back("--quick");
  steps.push_back(
      {"in-hand figure/ground segmentation: Lab GMMs + graph cut + disparity (sec. 3.1.2)", seg});
  std::vector<std::string> act{"experiment", "active", "--out", out + "/active"};
  if (quick) act.push_back("--quick");
  steps.push_back(
      {"active recognition: particle filter vs kNN, planned vs random views (sec. 3.6)", act});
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
      const StepRun r = runMopStep(s.args, g);
      if (r.exit_code != 0)
        throw Error("demo step '" + s.title + "' failed with exit status " +
                    std::to_string(r.exit_code));
      std::cerr << "   ok (" << r.seconds << " s)\n";
    }
    std::cerr << "mop demo: " << steps.size() << " steps done; outputs in " << *out << "\n";
  });
}

}  // namespace mop::cli
