#include "mop/report/runs.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "mop/active/object_memory.hpp"
#include "mop/active/runs.hpp"
#include "mop/active/segmentation_source.hpp"
#include "mop/classify/categorization_experiment.hpp"
#include "mop/classify/dataset_views.hpp"
#include "mop/classify/model_file.hpp"
#include "mop/classify/scene_labels.hpp"
#include "mop/classify/train_model.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/json.hpp"
#include "mop/report/report.hpp"
#include "mop/scene/evaluate_segmentation.hpp"
#include "mop/segment/inhand_segmenter.hpp"
#include "mop/sim/tabletop.hpp"
#include "mop/sim/turntable_set.hpp"

namespace fs = std::filesystem;

namespace mop::report {
namespace {

//! Marks a folder written by `mop demo`, so that a rerun may replace it.
constexpr const char* kDemoMarker = ".mop-demo";

std::string in(const std::string& out, const std::string& name) {
  return (fs::path(out) / name).string();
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

//! `mop synth turntable --preset mpi-ipa [--instances N] --views V --scale S --out DIR`.
void synthTurntable(const std::string& out, int instances, int views, double scale,
                    const ProgressOptions& progress) {
  sim::TurntableRun t;
  t.set.preset = "mpi-ipa";
  t.set.instances = instances;
  t.rig.views = views;
  t.rig.scale = scale;
  t.out = out;
  sim::runTurntable(t, progress);
}

//! `--world sim --set SET`: the rendered rig holding the set.
active::WorldOptions rigWorld(const std::string& set) {
  active::WorldOptions w;
  w.kind = "sim";
  w.set = set;
  return w;
}

//! `mop experiment active|rotation|vtm --world sim --set SET`'s run.
active::ExperimentRun rigRun(const std::string& set, const std::string& out, bool quick) {
  active::ExperimentRun r;
  r.world = rigWorld(set);
  r.quick = quick;
  r.out = out;
  return r;
}

void writeReportInto(const std::string& dir, const std::string& report_dir,
                     const std::string& page) {
  const Report r = writeReport(dir, report_dir);
  if (!page.empty()) writeReportPage(r, report_dir, page);
}

// The demo's chapter-3 steps on the rendered iCub rig.
void addRigSteps(std::vector<ChainStep>& steps, const std::string& out, bool quick,
                 const ProgressOptions& p) {
  auto step = [&](std::string title, std::function<void()> run) {
    steps.push_back({"", std::move(title), std::move(run)});
  };
  // Chapter 3 on the rendered iCub rig, segmented as the rig's recognition segments
  // (segment::extendedOptions with the robot's self mask; docs/segment.md).
  step(
      "in-hand figure/ground on the rendered iCub rig: Lab GMMs + graph cut + disparity "
      "(sec. 3.1.2, Fig. 26)",
      [=] {
        active::SegmentationRun s;
        s.source = "sim";
        s.rig.self_model = true;
        s.extended = true;
        s.experiment.segmenter = segment::extendedOptions();
        s.quick = quick;
        s.out = in(out, "segmentation");
        active::runSegmentationRun(s, p);
      });
  step(
      "active recognition on the rig (cups-dots): particle filter vs kNN, planned vs random "
      "views (sec. 3.6, Fig. 43-44, 47-49)",
      [=] {
        active::ExperimentRun r = rigRun("cups-dots", in(out, "active"), quick);
        if (!quick) {
          r.trials = 4;
          r.iterations = 10;
        }
        active::runActiveExperimentRun(
            r,
            quick ? std::vector<std::string>{"pf+planned", "pf+random", "knn+planned", "knn+random"}
                  : std::vector<std::string>{},
            p);
      });
  const std::string trial = in(out, "trial"), memory = in(out, "trial/memory.json");
  step("learn the cups-dots objects by exploration on the rig (sec. 3.2)", [=] {
    active::LearnRun l;
    l.world = rigWorld("cups-dots");
    l.views = quick ? 40 : 120;
    l.out = memory;
    active::runLearn(l, p);
  });
  step("recognise one held cup by turning it: eye view, planner utility, beliefs (Fig. 41)", [=] {
    active::RecognizeRun r;
    r.world = rigWorld("cups-dots");
    r.memory = memory;
    const auto mem = active::ObjectMemory::load(memory);
    if (mem.objects().empty()) throw DataError(memory + ": no objects");
    r.object = mem.objects().front().name;
    r.iterations = quick ? 5 : 10;
    r.viz = trial;
    active::runRecognize(r);
  });
}

}  // namespace

double runChain(const std::vector<ChainStep>& steps, const std::string& done_dir,
                std::size_t shown_total) {
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  const auto t_all = Clock::now();
  const std::size_t n = std::max(shown_total, steps.size());
  std::size_t k = 0;
  for (const ChainStep& s : steps) {
    std::cerr << "== [" << ++k << "/" << n << "] " << s.title;
    const fs::path done = fs::path(done_dir) / s.name / ".done";
    if (!done_dir.empty() && fs::exists(done)) {
      std::cerr << ": done earlier, kept\n";
      continue;
    }
    std::cerr << "\n";
    const auto t = Clock::now();
    s.run();
    const double sec = seconds(t);
    if (!done_dir.empty()) {
      fs::create_directories(done.parent_path());
      writeTextAtomic(done.string(), std::to_string(sec) + " s\n");
    }
    std::cerr << "   ok (" << sec << " s)\n";
  }
  return seconds(t_all);
}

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

std::vector<ChainStep> demoSteps(const std::string& data, const std::string& out, bool quick,
                                 const ProgressOptions& progress) {
  std::vector<ChainStep> steps;
  auto step = [&](std::string title, std::function<void()> run) {
    steps.push_back({"", std::move(title), std::move(run)});
  };
  const ProgressOptions p = progress;
  // Chapter 2: a simulated training set, the composite classifier, its evaluation.
  const std::string tt = in(out, "turntable"), feats = in(out, "features.mopf"),
                    model = in(out, "model.mopm");
  step(quick ? "synthesise a training set: the 18 classes of Table 1, 2 objects each, 3 views, "
               "1/4 size (sec. 2.3)"
             : "synthesise a training set: the 18 classes of Table 1, 3 objects each, 8 views, "
               "1/2 size (sec. 2.3)",
       [=] { synthTurntable(tt, quick ? 2 : 3, quick ? 3 : 8, quick ? 0.25 : 0.5, p); });
  step("fuse ToF depth into the colour view (sec. 2.3.1), compute the eight descriptors (sec. 2.4)",
       [=] { classify::extractDatasetFeatures(tt, {}, {}, "", feats, {}, p); });
  step("train the composite 2D+3D classifier: SVM bank + MLP fusion (sec. 2.5)", [=] {
    classify::TrainModelOptions o;
    o.quick = true;
    classify::saveModel(
        model, classify::trainModel(
                   classify::featuresOfInput(feats, model + ".features.mopfeat", p), o, p));
  });
  step("evaluate it on object-wise splits, with the PCL peers (sec. 2.6: Table 3-4, Fig. 16-18" +
           std::string(quick ? ")" : ", 19-22)"),
       [=] {
         classify::CategorizationRun c;
         c.features = feats;
         c.quick = true;
         c.no_curves = quick;
         c.out = in(out, "categorization");
         classify::runCategorizationRun(c, p);
       });
  // Real table-top scenes (or synthetic ones), labelled with the model and drawn.
  std::vector<std::string> clouds, scored;
  if (!data.empty()) {
    clouds = realSceneClouds(data, quick);
    scored = evalClouds(data, quick);
  }
  if (clouds.empty()) {
    const std::string tab = in(out, "tabletop");
    const int n = quick ? 2 : 6;
    step("no real scenes: synthesise table-top scenes seen by the Kinect model", [=] {
      sim::TableTopRigOptions o;
      o.kind = sim::TableTopKind::Mixed;
      sim::writeTableTopDataset(tab, o, n, 1, p);
    });
    for (int i = 0; i < n; ++i) {
      clouds.push_back(tab + "/mixed" + std::to_string(i) + ".pcd");
      scored.push_back(clouds.back());
    }
  }
  for (const auto& c : clouds)
    step("label the objects of " + fs::path(c).filename().string() +
             ": plane RANSAC, ROI, mean shift, the classifier (sec. 2.6.4, Fig. 23)",
         [=] {
           classify::SceneFileOptions o;
           o.model = model;
           o.out_dir = in(out, "scenes");
           for (const auto& note : classify::labelSceneFile(c, o).notes)
             std::cerr << "mop scene: " << note << "\n";
         });
  step("score the segmentation of " + std::to_string(scored.size()) +
           " cloud(s) against their ground truth, with the PCL peers",
       [=] {
         const scene::SegmentationEvaluation e = scene::evaluateSegmentation(scored, {}, p);
         fs::create_directories(fs::path(out) / "eval-seg");
         writeJsonFile(in(out, "eval-seg/eval_seg.json"), e.toJson());
       });
  addRigSteps(steps, out, quick, p);
  step("the report: every figure and table above",
       [=] { writeReportInto(out, in(out, "report"), in(out, "report.html")); });
  return steps;
}

std::string runDemo(const DemoOptions& o, const ProgressOptions& progress) {
  if (!o.data.empty() && !fs::is_directory(o.data)) throw IoError(o.data, "not a directory");
  const std::string data = o.data.empty() ? findSharedData() : o.data;
  if (data.empty())
    std::cerr << "mop demo: ../shared/data not found; synthetic table-top scenes instead\n";
  const fs::path out(o.out);
  if (fs::exists(out)) {
    if (!fs::is_directory(out)) throw IoError(o.out, "exists and is not a directory");
    if (fs::exists(out / kDemoMarker))
      fs::remove_all(out);
    else if (!fs::is_empty(out))
      throw IoError(o.out, "not empty and not written by mop demo (no " + std::string(kDemoMarker) +
                               "); choose another --out");
  }
  fs::create_directories(out);
  writeTextAtomic((out / kDemoMarker).string(), "written by mop demo\n");
  const std::vector<ChainStep> steps = demoSteps(data, o.out, o.quick, progress);
  const double seconds = runChain(steps);
  std::cerr << "mop demo: " << steps.size() << " steps done in " << seconds
            << " s; open the report in a browser:\n";
  return fs::absolute(out / "report.html").lexically_normal().string();
}

std::vector<ChainStep> allExperimentSteps(const AllExperimentsOptions& o,
                                          const ProgressOptions& progress) {
  std::vector<ChainStep> s;
  const ProgressOptions p = progress;
  const bool quick = o.quick;
  const std::string out = o.out;
  // Chapter 2.
  const std::string tt = in(out, "turntable");
  s.push_back({"turntable", "simulated turntable dataset of the Table 1 classes (sec. 2.3)",
               [=] { synthTurntable(tt, quick ? 1 : 0, quick ? 4 : 36, quick ? 0.25 : 0.5, p); }});
  s.push_back({"categorization",
               "composite classifier, object-wise splits, peers (sec. 2.6, Table 3-4, Fig. 16-23)",
               [=] {
                 classify::CategorizationRun c;
                 c.dataset = tt;
                 c.model.thesis_classes = true;
                 c.quick = quick;
                 c.out = in(out, "categorization");
                 classify::runCategorizationRun(c, p);
               }});
  s.push_back({"segmentation", "in-hand figure/ground on the rendered rig (sec. 3.1.2)", [=] {
                 active::SegmentationRun r;
                 r.source = "sim";
                 r.quick = quick;
                 r.out = in(out, "segmentation");
                 active::runSegmentationRun(r, p);
               }});
  // Chapter 3 on the rendered rig (sec. 3.2.5, 3.6): trials and iterations as the dissertation ran
  // them.
  struct Active {
    std::string set, name;
    int trials, iterations;
    std::vector<std::string> conditions;
  };
  std::vector<Active> sets = {{"boxes24", "boxes24", 10, 15, {}},
                              {"cups-dots", "cups-dots", 10, 15, {}},
                              {"office8", "office8", 10, 10, {}},
                              {"teaboxes", "teaboxes", 10, 10, {}},
                              {"brown-cups", "brown-cups", 6, 15, {}}};
  if (!o.mesh_set.empty())
    sets.push_back({o.mesh_set,
                    "mesh8",
                    10,
                    10,
                    {"pf+planned+boost", "pf+planned", "pf+random", "knn+planned", "knn+random"}});
  for (const auto& a : sets) {
    const std::string name = "active-" + a.name;
    s.push_back(
        {name,
         a.name == "mesh8"
             ? "recognition by turning the object, a set of meshes read through assimp"
             : "recognition by turning the object, " + a.set + " (sec. 3.6, Fig. 43-44, 47-49)",
         [=] {
           active::ExperimentRun r = rigRun(a.set, in(out, name), quick);
           r.trials = a.trials;
           r.iterations = a.iterations;
           active::runActiveExperimentRun(r, a.conditions, p);
         }});
  }
  s.push_back(
      {"rotation-boxes24", "grasp rotation -30..+60 deg, boxes24 (sec. 3.6.1.2, Fig. 45)", [=] {
         active::ExperimentRun r = rigRun("boxes24", in(out, "rotation-boxes24"), quick);
         r.trials = 3;
         active::runRotationExperimentRun(r, active::RotationExperimentOptions{}.offsets_deg, p);
       }});
  s.push_back(
      {"vtm-boxes24", "View-Transition-Maps, boxes24, learned grasp and +30 deg (sec. 3.2.5)", [=] {
         active::runVtmExperimentRun(rigRun("boxes24", in(out, "vtm-boxes24"), quick), {0, 30},
                                     false, p);
       }});
  s.push_back({"vtm-brown-cups", "View-Transition-Maps, brown-cups (sec. 3.2.6)", [=] {
                 active::runVtmExperimentRun(rigRun("brown-cups", in(out, "vtm-brown-cups"), quick),
                                             {0}, false, p);
               }});
  return s;
}

std::string runAllExperiments(const AllExperimentsOptions& o, const ProgressOptions& progress,
                              double* seconds) {
  if (o.out.empty()) throw InvalidArgument("--out: an output directory is required");
  std::vector<ChainStep> steps = allExperimentSteps(o, progress);
  if (!o.only.empty()) {
    std::vector<ChainStep> kept;
    for (const auto& name : options::splitList(o.only)) {
      const auto it = std::find_if(steps.begin(), steps.end(),
                                   [&](const ChainStep& s) { return s.name == name; });
      if (it == steps.end()) throw InvalidArgument("--only: no experiment '" + name + "'");
      kept.push_back(*it);
    }
    steps = kept;
  }
  fs::create_directories(o.out);
  const double total = runChain(steps, o.out);
  if (seconds) *seconds = total;
  const std::string report_dir = in(o.out, "report");
  runChain({{"", "the report", [&] { writeReportInto(o.out, report_dir, ""); }}});
  std::cerr << "mop experiment all: " << steps.size() << " experiments in " << total << " s\n";
  return (fs::path(report_dir) / "report.html").string();
}

}  // namespace mop::report
