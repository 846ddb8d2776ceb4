#pragma once
//! \file runs.hpp
//! The chapter-3 commands as library calls: `mop experiment active|rotation|vtm` (learn the
//! world's objects by exploration, run the trials, write the result files into a folder) and
//! `mop active learn|recognize` (learn into a memory file or database; recognise one held
//! object). The CLI only binds these options' flags and prints the results.

#include <cstdint>
#include <string>
#include <vector>

#include "mop/active/recognizer_settings.hpp"
#include "mop/active/viz.hpp"
#include "mop/active/world.hpp"
#include "mop/core/json.hpp"
#include "mop/core/options.hpp"
#include "mop/core/progress.hpp"

namespace mop::active {

//! What `mop experiment active|rotation|vtm` share: the world, the recogniser, the sizes and the
//! output folder. The objects are learned with `views` exploration views each (the learning seed
//! derived from the world's seed, stream 10).
struct ExperimentRun {
  WorldOptions world;
  RecognizerSettings recognizer;
  int trials = 10;      //!< trials per object (and condition, offset)
  int iterations = 15;  //!< views after the first one (vtm: not used)
  int views = 120;      //!< exploration views per object when learning
  //! Each experiment's small sizes for tests: at most 4 rig objects or 8 boxes, 30 (rig) or 60
  //! (boxes) exploration views, and fewer trials and iterations (see each run function).
  bool quick = false;
  std::string out;  //!< folder of the result files (created)

  //! The sizes and the folder (`mop experiment vtm` leaves out "iterations"); the world and the
  //! recogniser describe their own fields.
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.trials, field("--trials", "trials per object (and condition, offset)").range(1, 1000));
    v(o.iterations, field("--iterations", "views after the first one").range(1, 200));
    v(o.views, field("--views", "exploration views per object when learning").range(5, 5000));
    v(o.out, field("--out", "output directory").required());
  }
};

//! `mop experiment active`: learns, runs the conditions (empty = all eight), writes
//! `out/active.json`, `active_accuracy.csv` and `active_entropy.csv`. --quick: at most 2 trials
//! and 8 iterations. Trials seeded from the world's seed (stream 20).
ActiveExperimentResult runActiveExperimentRun(const ExperimentRun& run,
                                              const std::vector<std::string>& conditions,
                                              const ProgressOptions& progress = {});

//! `mop experiment rotation`: the grasp turned by each offset [deg] after learning; writes
//! `out/rotation.json` and `rotation.csv`. --quick: 1 trial, at most 6 iterations, offsets -30, 0,
//! 60. Trials seeded from the world's seed (stream 30).
RotationExperimentResult runRotationExperimentRun(const ExperimentRun& run,
                                                  const std::vector<double>& offsets_deg,
                                                  const ProgressOptions& progress = {});

//! `mop experiment vtm`: View-Transition-Map recognition at each grasp offset [deg]; writes
//! `out/vtm.json`. `thresholds_from_memory`: VtmExperimentOptions::thresholds_from_memory.
//! --quick: 2 trials.
VtmExperimentResult runVtmExperimentRun(const ExperimentRun& run,
                                        const std::vector<double>& offsets_deg,
                                        bool thresholds_from_memory,
                                        const ProgressOptions& progress = {});

//! `mop active learn`: the world's objects explored and kept in exactly one of `out` (a JSON
//! memory, replaced) or `memory` (an SQLite memory database, created when absent; objects it
//! holds are skipped and each new one is committed when learned, so a rerun resumes).
struct LearnRun {
  WorldOptions world;
  int views = 120;
  std::string out, memory;
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.views, field("--views", "exploration views per object").range(5, 5000));
  }
};

//! The summary of a learn run: {world..., "memory", "keyframes", "feature_dim",
//! "likelihood_sigma", "keyframes_per_object", and with a database "learned" (names learned by
//! this run) and "objects_in_memory"}. InvalidArgument unless exactly one of out / memory is set.
Json runLearn(const LearnRun& run, const ProgressOptions& progress = {});
//! One line: what was learned and where it went.
std::string learnSummaryText(const Json& summary);

//! `mop active recognize`: one object of the memory put into the hand and recognised by
//! turning it.
struct RecognizeRun {
  WorldOptions world;  //!< must hold the memory's objects, in its order
  RecognizerSettings recognizer;
  std::string memory;            //!< object memory (database or JSON)
  std::string object;            //!< the object to hold (a name in the memory)
  std::string method = "pf";     //!< pf | knn
  bool random = false;           //!< random reachable views instead of planned ones
  bool boost = false;            //!< boosting by global appearance clusters (sec. 3.5.3)
  int iterations = 15;           //!< views after the first one
  std::uint64_t trial_seed = 1;  //!< start pose and noise
  std::string viz;               //!< folder for one PNG per view and trial.json ("" = none)

  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.object, field("--object", "the object to hold (name in the memory)").required());
    v(o.method, field("--recognizer", "pf: particle filter (sec. 3.5.1); knn: kNN on keyframes")
                    .oneOf({"pf", "knn"}));
    v(o.random, field("--random", "random reachable views instead of planned ones"));
    v(o.boost, field("--boost", "boosting by global appearance clusters (sec. 3.5.3)"));
    v(o.iterations, field("--iterations", "views after the first one").range(1, 200));
    v(o.trial_seed, field("--trial-seed", "seed of the trial (start pose, noise)"));
    v(o.viz, field("--viz",
                   "write one PNG per view into DIR: the eye's view, the planner's utility over "
                   "the reachable view sphere and the object probabilities (Fig. 41)"));
  }
};

//! Runs the trial (IoError naming the memory file when it cannot be read, DataError when its
//! objects are not the world's, InvalidArgument for an object not in it) and, with `viz`, writes
//! the figures and `viz/trial.json`.
TrialRecord runRecognize(const RecognizeRun& run);

}  // namespace mop::active
