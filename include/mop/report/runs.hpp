#pragma once
//! \file runs.hpp
//! The two chains of the command line as library calls: `mop demo` (the main job: a small
//! simulated training set, the composite classifier and its evaluation, real table-top scenes
//! labelled, the in-hand segmentation and active recognition on the rendered rig, the report) and
//! `mop experiment all` (every experiment of chapters 2 and 3 at the dissertation's sizes, then the
//! report; resumable). Each step is a call of another module's run function
//! (sim::runTurntable, classify::runCategorizationRun, active::runActiveExperimentRun, …).

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "mop/core/options.hpp"
#include "mop/core/progress.hpp"

namespace mop::report {

//! One step of a chain.
struct ChainStep {
  std::string name;  //!< `experiment all`: the step's folder under OUT (marker OUT/name/.done)
  std::string title;
  std::function<void()> run;
};

//! Runs the steps in order, each announced on stderr ("== [k/n] title", then its seconds; n is at
//! least `shown_total`); the first that fails stops the chain (its exception goes on). With
//! `done_dir`, a step whose marker DIR/name/.done exists is kept, and one that finishes gets the
//! marker (its seconds). Returns the seconds of the whole chain.
double runChain(const std::vector<ChainStep>& steps, const std::string& done_dir = "",
                std::size_t shown_total = 0);

//! ../shared/data as laid out next to a checkout (the CI and developer layout, searched from the
//! working directory upwards), or $MOP_DATA; "" when there is none.
std::string findSharedData();

struct DemoOptions {
  bool quick = false;
  std::string out = "mop-demo";
  std::string data;  //!< real recordings ("" = findSharedData())
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.quick, field("--quick", "small sizes: about two minutes instead of about twenty"));
    v(o.out, field("--out",
                   "output directory (created; a previous demo's folder is replaced, any other "
                   "non-empty folder is an error)"));
    v(o.data, field("--data", "real recordings (default: ../shared/data or $MOP_DATA)"));
  }
};

//! The demo's steps (the report last), for `out` already prepared; `data` "" = synthetic
//! table-top scenes instead of the real ones.
std::vector<ChainStep> demoSteps(const std::string& data, const std::string& out, bool quick,
                                 const ProgressOptions& progress);

//! `mop demo`: checks `data` and `out` (a folder written by an earlier demo is replaced; any other
//! non-empty folder is an IoError naming it), runs demoSteps and returns the report page's
//! absolute path (OUT/report.html, its figures in OUT/report/).
std::string runDemo(const DemoOptions& options, const ProgressOptions& progress = {});

struct AllExperimentsOptions {
  std::string out;       //!< one folder per experiment; the report in OUT/report
  bool quick = false;    //!< every experiment at its --quick size
  std::string mesh_set;  //!< object set of meshes for the generalisation run ("" = skip)
  std::string only;      //!< comma-separated experiment names ("" = all)
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.out,
      field("--out", "output directory (one folder per experiment; the report in OUT/report)")
          .required());
    v(o.quick, field("--quick", "every experiment at its --quick size (minutes instead of hours)"));
    v(o.mesh_set,
      field("--mesh-set", "object set of meshes for the generalisation run ('' = skip)"));
    v(o.only, field("--only",
                    "comma-separated experiments to run (folder names: turntable, categorization, "
                    "segmentation, active-boxes24, active-cups-dots, active-office8, "
                    "active-teaboxes, active-brown-cups, active-mesh8, rotation-boxes24, "
                    "vtm-boxes24, vtm-brown-cups; default: all)"));
  }
};

//! Every experiment's step: the turntable dataset, the categorization, the in-hand segmentation
//! and the chapter-3 runs on the rendered rig with the trials and iterations of sec. 3.6.
std::vector<ChainStep> allExperimentSteps(const AllExperimentsOptions& options,
                                          const ProgressOptions& progress);

//! `mop experiment all`: the steps named by `only` (InvalidArgument for an unknown name) or all,
//! each skipped when its folder holds the finished marker, then the report. Returns the report's
//! page (OUT/report/report.html) and, in `seconds`, the experiments' time.
std::string runAllExperiments(const AllExperimentsOptions& options,
                              const ProgressOptions& progress = {}, double* seconds = nullptr);

}  // namespace mop::report
