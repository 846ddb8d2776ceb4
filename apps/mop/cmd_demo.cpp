// mop demo [--quick] [--out DIR]: the main job. On built-in defaults it synthesises a small
// training set, trains the composite classifier, labels the objects of real table-top scenes
// (../shared/data; synthetic scenes when it is absent) and draws them, runs the in-hand
// segmentation and active recognition on the rendered iCub rig, and ends with `mop report`:
// the report is DIR/report/ and its page DIR/report.html (figures linked into report/), the last
// line on stdout. Each step is another subcommand run in this
// process (runMopStep) or one library call; the first step that fails stops the demo.

#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "mop/active/object_memory.hpp"
#include "mop/active/runs.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/scene/evaluate_segmentation.hpp"

namespace fs = std::filesystem;

namespace mop::cli {

namespace {

//! Marks a folder written by `mop demo`, so that a rerun may replace it.
constexpr const char* kDemoMarker = ".mop-demo";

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

//! The real table-top clouds the demo labels: mOSD learn clouds of each subset (boxes, stacked
//! boxes, occluded objects, cylinders) and the PCL scenes; only those present are used.
std::vector<std::string> realSceneClouds(const std::string& data, bool quick) {
  std::vector<std::string> rel;
  for (int n : quick ? std::vector<int>{4, 36} : std::vector<int>{4, 20, 28, 33, 36, 42})
    rel.push_back("mosd/learn/learn" + std::to_string(n) + ".pcd");
  rel.push_back("pcl-scenes/table_scene_mug_stereo_textured.pcd");
  if (!quick) rel.push_back("pcl-scenes/milk_cartoon_all_small_clorox.pcd");
  std::vector<std::string> out;
  for (const auto& r : rel)
    if (fs::exists(fs::path(data) / r)) out.push_back((fs::path(data) / r).string());
  return out;
}

//! The mOSD clouds scored against their ground truth (all 45 in the full demo).
std::vector<std::string> evalClouds(const std::string& data, bool quick) {
  const fs::path learn = fs::path(data) / "mosd" / "learn";
  if (!fs::is_directory(learn)) return {};
  if (!quick) return scene::listSceneClouds(learn.string());
  std::vector<std::string> out;
  for (const char* n : {"learn4.pcd", "learn36.pcd"})
    if (fs::exists(learn / n)) out.push_back((learn / n).string());
  return out;
}

std::vector<ChainStep> demoSteps(const std::string& data, const std::string& out, bool quick,
                                 const GlobalOptions& g) {
  std::vector<ChainStep> steps;
  auto dir = [&](const std::string& n) { return (fs::path(out) / n).string(); };
  auto run = [&](std::string title, std::vector<std::string> args) {
    steps.push_back({"", std::move(title), std::move(args), {}});
  };
  // Chapter 2: a simulated training set, the composite classifier, its evaluation.
  const std::string tt = dir("turntable"), feats = dir("features.mopf"), model = dir("model.mopm");
  run(quick ? "synthesise a training set: the 18 classes of Table 1, 2 objects each, 3 views, "
              "1/4 size (sec. 2.3)"
            : "synthesise a training set: the 18 classes of Table 1, 3 objects each, 8 views, "
              "1/2 size (sec. 2.3)",
      {"synth", "turntable", "--preset", "mpi-ipa", "--instances", quick ? "2" : "3", "--views",
       quick ? "3" : "8", "--scale", quick ? "0.25" : "0.5", "--out", tt});
  run("fuse ToF depth into the colour view (sec. 2.3.1), compute the eight descriptors (sec. 2.4)",
      {"features", tt, "--out", feats});
  run("train the composite 2D+3D classifier: SVM bank + MLP fusion (sec. 2.5)",
      {"train", feats, "--quick", "--out", model});
  std::vector<std::string> cat = {"experiment", "categorization", "--features",         feats,
                                  "--quick",    "--out",          dir("categorization")};
  if (quick) cat.push_back("--no-curves");
  run("evaluate it on object-wise splits, with the PCL peers (sec. 2.6: Table 3-4, Fig. 16-18" +
          std::string(quick ? ")" : ", 19-22)"),
      cat);
  // Real table-top scenes (or synthetic ones), labelled with the model and drawn.
  std::vector<std::string> clouds, scored;
  if (!data.empty()) {
    clouds = realSceneClouds(data, quick);
    scored = evalClouds(data, quick);
  }
  if (clouds.empty()) {
    const std::string tab = dir("tabletop");
    run("no real scenes: synthesise table-top scenes seen by the Kinect model",
        {"synth", "tabletop", "--scenes", quick ? "2" : "6", "--kind", "mixed", "--seed", "1",
         "--out", tab});
    for (int i = 0; i < (quick ? 2 : 6); ++i) {
      clouds.push_back(tab + "/mixed" + std::to_string(i) + ".pcd");
      scored.push_back(clouds.back());
    }
  }
  for (const auto& c : clouds)
    run("label the objects of " + fs::path(c).filename().string() +
            ": plane RANSAC, ROI, mean shift, the classifier (sec. 2.6.4, Fig. 23)",
        {"scene", c, "--model", model, "--out", dir("scenes")});
  steps.push_back({"",
                   "score the segmentation of " + std::to_string(scored.size()) +
                       " cloud(s) against their ground truth, with the PCL peers",
                   {},
                   [scored, out, g]() {
                     const scene::SegmentationEvaluation e =
                         scene::evaluateSegmentation(scored, {}, g.progress());
                     fs::create_directories(fs::path(out) / "eval-seg");
                     writeJsonFile((fs::path(out) / "eval-seg" / "eval_seg.json").string(),
                                   e.toJson());
                   }});
  // Chapter 3 on the rendered iCub rig, segmented as the rig's recognition segments
  // (segment::extendedOptions with the robot's self mask; docs/segment.md).
  std::vector<std::string> seg = {"experiment",   "segmentation", "--source", "sim",
                                  "--self-model", "--extended",   "--out",    dir("segmentation")};
  if (quick) seg.push_back("--quick");
  run("in-hand figure/ground on the rendered iCub rig: Lab GMMs + graph cut + disparity "
      "(sec. 3.1.2, Fig. 26)",
      seg);
  std::vector<std::string> act = {"experiment", "active",    "--world", "sim",
                                  "--set",      "cups-dots", "--out",   dir("active")};
  if (quick) {
    act.push_back("--quick");
    act.insert(act.end(), {"--conditions", "pf+planned,pf+random,knn+planned,knn+random"});
  } else {
    act.insert(act.end(), {"--trials", "4", "--iterations", "10"});
  }
  run("active recognition on the rig (cups-dots): particle filter vs kNN, planned vs random "
      "views (sec. 3.6, Fig. 43-44, 47-49)",
      act);
  const std::string trial = dir("trial"), memory = dir("trial/memory.json");
  run("learn the cups-dots objects by exploration on the rig (sec. 3.2)",
      {"active", "learn", "--world", "sim", "--set", "cups-dots", "--views", quick ? "40" : "120",
       "--out", memory});
  steps.push_back({"",
                   "recognise one held cup by turning it: eye view, planner utility, beliefs "
                   "(Fig. 41)",
                   {},
                   [memory, trial, quick]() {
                     active::RecognizeRun r;
                     r.world.kind = "sim";
                     r.world.set = "cups-dots";
                     r.memory = memory;
                     const auto mem = active::ObjectMemory::load(memory);
                     if (mem.objects().empty()) throw DataError(memory + ": no objects");
                     r.object = mem.objects().front().name;
                     r.iterations = quick ? 5 : 10;
                     r.viz = trial;
                     active::runRecognize(r);
                   }});
  return steps;
}

}  // namespace

void registerDemoCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = topCommand(app, "demo");
  auto quick = std::make_shared<bool>(false);
  auto out = std::make_shared<std::string>("mop-demo");
  auto data = std::make_shared<std::string>();
  cmd->add_flag("--quick", *quick, "small sizes: about two minutes instead of about twenty");
  cmd->add_option("--out", *out,
                  "output directory (created; a previous demo's folder is replaced, any other "
                  "non-empty folder is an error)")
      ->capture_default_str();
  cmd->add_option("--data", *data, "real recordings (default: ../shared/data or $MOP_DATA)");
  cmd->callback([quick, out, data, &g]() {
    if (!data->empty() && !fs::is_directory(*data)) throw IoError(*data, "not a directory");
    const std::string d = data->empty() ? findSharedData() : *data;
    if (d.empty())
      std::cerr << "mop demo: ../shared/data not found; synthetic table-top scenes instead\n";
    const fs::path o(*out);
    if (fs::exists(o)) {
      if (!fs::is_directory(o)) throw IoError(*out, "exists and is not a directory");
      if (fs::exists(o / kDemoMarker))
        fs::remove_all(o);
      else if (!fs::is_empty(o))
        throw IoError(*out, "not empty and not written by mop demo (no " +
                                std::string(kDemoMarker) + "); choose another --out");
    }
    fs::create_directories(o);
    writeTextAtomic((o / kDemoMarker).string(), "written by mop demo\n");
    std::vector<ChainStep> steps = demoSteps(d, *out, *quick, g);
    const std::string report = (o / "report").string(), page = (o / "report.html").string();
    steps.push_back({"",
                     "the report: every figure and table above",
                     {"report", *out, "--out", report, "--page", page},
                     {}});
    const double seconds = runChain(steps, g);
    std::cerr << "mop demo: " << steps.size() << " steps done in " << seconds
              << " s; open the report in a browser:\n";
    std::cout << fs::absolute(page).lexically_normal().string() << "\n";
  });
}

}  // namespace mop::cli
