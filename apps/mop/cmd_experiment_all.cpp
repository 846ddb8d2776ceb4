// mop experiment all --out DIR [--quick]: every experiment of chapters 2 and 3 at the
// dissertation's sizes (or quick ones), each into its own folder of DIR, then mop report DIR.
// Resumable: an experiment whose folder holds its finished marker is not run again; a step that
// fails stops the run, and rerunning the command resumes from it.

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "cli.hpp"

namespace fs = std::filesystem;

namespace mop::cli {

namespace {

std::string sourceFile(const std::string& rel) {
#ifdef MOP_SOURCE_DIR
  const fs::path p = fs::path(MOP_SOURCE_DIR) / rel;
  if (fs::exists(p)) return p.string();
#endif
  return fs::exists(rel) ? rel : "";
}

std::vector<ChainStep> allSteps(const std::string& out, bool quick, const std::string& mesh_set) {
  std::vector<ChainStep> s;
  auto dir = [&](const std::string& n) { return out + "/" + n; };
  auto add = [&](std::string name, std::string title, std::vector<std::string> args) {
    if (quick) args.push_back("--quick");
    s.push_back({std::move(name), std::move(title), std::move(args), {}});
  };
  // Chapter 2.
  const std::string tt = dir("turntable");
  s.push_back(
      {"turntable",
       "simulated turntable dataset of the Table 1 classes (sec. 2.3)",
       quick ? std::vector<std::string>{"synth", "turntable", "--preset", "mpi-ipa", "--instances",
                                        "1", "--views", "4", "--scale", "0.25", "--out", tt}
             : std::vector<std::string>{"synth", "turntable", "--preset", "mpi-ipa", "--views",
                                        "36", "--scale", "0.5", "--out", tt},
       {}});
  add("categorization",
      "composite classifier, object-wise splits, peers (sec. 2.6, Table 3-4, Fig. 16-23)",
      {"experiment", "categorization", "--dataset", tt, "--thesis-classes", "--out",
       dir("categorization")});
  add("segmentation", "in-hand figure/ground on the rendered rig (sec. 3.1.2)",
      {"experiment", "segmentation", "--source", "sim", "--out", dir("segmentation")});
  // Chapter 3 on the rendered rig (sec. 3.2.5, 3.6): trials and iterations as the dissertation ran
  // them.
  struct Active {
    std::string set;
    int trials, iterations;
  };
  const std::vector<Active> sets = {{"boxes24", 10, 15},
                                    {"cups-dots", 10, 15},
                                    {"office8", 10, 10},
                                    {"teaboxes", 10, 10},
                                    {"brown-cups", 6, 15}};
  for (const auto& a : sets)
    add("active-" + a.set,
        "recognition by turning the object, " + a.set + " (sec. 3.6, Fig. 43-44, 47-49)",
        {"experiment", "active", "--world", "sim", "--set", a.set, "--trials",
         std::to_string(a.trials), "--iterations", std::to_string(a.iterations), "--out",
         dir("active-" + a.set)});
  if (!mesh_set.empty())
    add("active-mesh8", "recognition by turning the object, a set of meshes read through assimp",
        {"experiment", "active", "--world", "sim", "--set", mesh_set, "--trials", "10",
         "--iterations", "10", "--conditions",
         "pf+planned+boost,pf+planned,pf+random,knn+planned,knn+random", "--out",
         dir("active-mesh8")});
  add("rotation-boxes24", "grasp rotation -30..+60 deg, boxes24 (sec. 3.6.1.2, Fig. 45)",
      {"experiment", "rotation", "--world", "sim", "--set", "boxes24", "--trials", "3", "--out",
       dir("rotation-boxes24")});
  add("vtm-boxes24", "View-Transition-Maps, boxes24, learned grasp and +30 deg (sec. 3.2.5)",
      {"experiment", "vtm", "--world", "sim", "--set", "boxes24", "--offsets", "0", "30", "--out",
       dir("vtm-boxes24")});
  add("vtm-brown-cups", "View-Transition-Maps, brown-cups (sec. 3.2.6)",
      {"experiment", "vtm", "--world", "sim", "--set", "brown-cups", "--offsets", "0", "--out",
       dir("vtm-brown-cups")});
  return s;
}

}  // namespace

void registerExperimentAllCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = experimentCommand(app)->add_subcommand(
      "all",
      "every experiment of chapters 2 and 3 (the dissertation's sizes, or --quick), then "
      "mop report; resumable: finished experiments are not run again");
  auto out = std::make_shared<std::string>();
  auto quick = std::make_shared<bool>(false);
  auto mesh = std::make_shared<std::string>(sourceFile("examples/mesh-objects/mesh8.json"));
  cmd->add_option("--out", *out,
                  "output directory (one folder per experiment; the report in OUT/report)")
      ->required();
  cmd->add_flag("--quick", *quick,
                "every experiment at its --quick size (minutes instead of hours)");
  cmd->add_option("--mesh-set", *mesh,
                  "object set of meshes for the generalisation run ('' = skip)")
      ->capture_default_str();
  auto only = std::make_shared<std::string>();
  cmd->add_option(
      "--only", *only,
      "comma-separated experiments to run (folder names: turntable, categorization, "
      "segmentation, active-boxes24, active-cups-dots, active-office8, active-teaboxes, "
      "active-brown-cups, active-mesh8, rotation-boxes24, vtm-boxes24, vtm-brown-cups; "
      "default: all)");
  cmd->callback([out, quick, mesh, only, &g]() {
    fs::create_directories(*out);
    std::vector<ChainStep> steps = allSteps(*out, *quick, *mesh);
    if (!only->empty()) {
      std::vector<ChainStep> kept;
      for (const auto& name : splitList(*only)) {
        const auto it = std::find_if(steps.begin(), steps.end(),
                                     [&](const ChainStep& s) { return s.name == name; });
        if (it == steps.end()) throw UsageError("--only: no experiment '" + name + "'");
        kept.push_back(*it);
      }
      steps = kept;
    }
    const double total = runChain(steps, g, *out);
    const std::string report_dir = (fs::path(*out) / "report").string();
    runChain({{"", "the report", {"report", *out, "--out", report_dir}, {}}}, g);
    std::cerr << "mop experiment all: " << steps.size() << " experiments in " << total << " s\n";
    std::cout << (fs::path(report_dir) / "report.html").string() << "\n";
  });
}

}  // namespace mop::cli
