#pragma once
//! \file categorization_experiment.hpp
//! `mop experiment categorization` as a library call: the evaluation protocol of sec. 2.6.1-2.6.3
//! on a feature table (object-wise splits, every mode, descriptor and PCL peer), the learning
//! curves of Fig. 19-22, and optionally real mOSD segments classified by a model trained on the
//! synthetic views; and the files it writes.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mop/classify/dataset_views.hpp"
#include "mop/classify/protocol.hpp"
#include "mop/classify/real_mosd.hpp"
#include "mop/core/json.hpp"
#include "mop/core/options.hpp"
#include "mop/core/progress.hpp"

namespace mop::classify {

//! categorization.json's "format" and "version" (read back by `mop report`).
constexpr const char* kCategorizationResultFormat = "mop-categorization-experiment";
constexpr int kCategorizationResultVersion = 1;

struct CategorizationExperimentOptions {
  ProtocolOptions protocol;
  bool curves = true;  //!< the learning curves (Fig. 19-22)
  //! Curve points: training objects per class and training views per object (increasing,
  //! >= 1; values beyond what the table has are dropped). Empty: the defaults, {1, …, 10} objects
  //! and {1, 2, 3, 4, 6, 9, 12, 18} views, or {1, train_objects} and {1, 3} with `quick`.
  std::vector<int> curve_objects, curve_views;
  int curve_repetitions = 0;  //!< random splits per curve point; 0: 30, or 1 with `quick`
  bool quick = false;         //!< the quick curve defaults above
  //! The curves' SVMs searched on SvmBankOptions::quick()'s grid (log2 steps of 4, no fine
  //! stage, 3 folds) instead of the protocol's; the committees and layer 2 stay the protocol's.
  //! About 7× fewer SVM trainings per curve point (`mop experiment categorization`'s default,
  //! `--curve-grid quick`; docs/categorization.md, "Learning curves").
  bool curve_quick_grid = false;
  std::optional<RealMosdOptions> real;  //!< classify the real mOSD segments too
  //! Where the finished phases are kept ("" = nowhere): protocol.json (the 5-split protocol),
  //! curve_<parameter>.json (each learning curve, saved after every point) and real.json. A rerun
  //! with the same `checkpoint_key` takes them from there instead of recomputing them, so an
  //! interrupted experiment resumes at the last finished phase or curve point and its outputs are
  //! byte-identical with an uninterrupted run's. A file with another key (other inputs or
  //! options) or one that does not read is recomputed and replaced, with a line on the progress
  //! stream. The caller removes the folder when the outputs are written.
  std::string checkpoint_dir;
  //! Identifies the inputs and options of the run (runCategorizationRun: a hash of the feature
  //! files and the command line); required with checkpoint_dir. Written with, and required of,
  //! every phase that has no key of its own in checkpoint_phase_keys.
  std::string checkpoint_key;
  //! Per phase ("protocol", "curves" for both curves, "real"): the key that identifies only what
  //! that phase depends on, so that changing the curves' options keeps the protocol.
  std::map<std::string, std::string> checkpoint_phase_keys;
  //! Per phase: one more key accepted when reading (not written): a checkpoint of an earlier
  //! mop, keyed over every option, that is still valid for the phase.
  std::map<std::string, std::string> checkpoint_accepted_keys;
  void validate() const;
};

//! summary.json (and `--json`'s output), read back by `mop report` for Table 3. It has no format
//! field: scripts read it as it is.
struct CategorizationSummary {
  //! Mean ± std per mode, descriptor and peer ("n" is not in summary.json and reads as 0).
  std::map<std::string, learn::MeanStd> modes, descriptors, peers;
  std::map<std::string, double> mode_eer;  //!< per mode
  Json real;                               //!< RealMosdResult::summaryJson(), or null
  int splits = 0;
  std::vector<std::string> classes, excluded_classes;
  //! {"modes": {mode: {"accuracy", "std", "eer"}}, "descriptors" and "peers": {name:
  //! {"accuracy", "std"}}, "real" (with a real run), "splits", "classes", "excluded_classes"}.
  Json toJson() const;
  //! Whether `j` has summary.json's shape (an object with "modes" and "descriptors"): how a
  //! summary.json is told from other files without a format field.
  static bool recognizes(const Json& j);
  //! Reads toJson()'s document back ("real" as it stands); "excluded_classes" may be absent (a
  //! summary written before 2026-12-17). IoError naming `where` and the field otherwise.
  static CategorizationSummary fromJson(const Json& j, const std::string& where);
};

//! The compute time of one phase of the experiment.
struct PhaseTime {
  double seconds = 0;  //!< measured; a kept phase's as its checkpoint recorded it
  bool kept = false;   //!< taken wholly or partly from an earlier run's checkpoint
};

struct CategorizationExperimentResult {
  ProtocolReport report;
  //! "protocol", "curve_train_objects", "curve_train_views", "real": the time each took, summed
  //! over the runs that computed it (the only outputs that differ between a resumed and an
  //! uninterrupted run; timing.json, not in toJson()).
  std::map<std::string, PhaseTime> timing;
  //! timing.json: {"phases": {name: {"seconds", "kept"}}, "total_seconds"}.
  Json timingJson() const;
  //! Reads timingJson()'s document back; IoError naming `where` and the field otherwise.
  static std::map<std::string, PhaseTime> timingFromJson(const Json& j, const std::string& where);
  std::vector<LearningCurve> curves;  //!< train_objects, train_views (empty without curves)
  std::optional<RealMosdResult> real;
  //! Fields a writer adds to categorization.json (the CLI: feature files and options), an
  //! object; fromJson keeps every top-level field that is not the result's here.
  Json provenance = Json::object();
  //! categorization.json: the report, {"format": kCategorizationResultFormat, "version": 1,
  //! "experiment": "categorization"}, "learning_curves" by
  //! parameter name, "real"; the fields of `provenance` and then of `extra` are added.
  Json toJson(const Json& extra = Json::object()) const;
  //! Reads toJson()'s document back: the report without its confusion matrices and ROC points
  //! (confusion.json and roc.json: ProtocolConfusions::fromJson, ProtocolReport::rocFromJson),
  //! the curves, the real run and the provenance. IoError naming `where` for another format or
  //! version (an older file says which command rewrites it) and for a malformed field.
  static CategorizationExperimentResult fromJson(const Json& j, const std::string& where);
  //! What summary.json holds.
  CategorizationSummary summary() const;
  Json summaryJson() const { return summary().toJson(); }
  //! Writes categorization.json, summary.json, accuracy.csv, confusion_<name>.csv,
  //! confusion.json, roc_<mode>.csv, roc.json, curve_<parameter>.csv/.json and timing.json into
  //! `out_dir`.
  void write(const std::string& out_dir, const Json& extra = Json::object()) const;
};

//! The curve points of `candidates` that a table allows: values in [1, max_value], repeats
//! dropped; {max(1, max_value)} when none is left.
std::vector<int> learningCurvePoints(const std::vector<int>& candidates, int max_value);

//! Runs the protocol (with the PCL peers when `peers` is given), the curves and the real-data
//! run. Nothing is written.
CategorizationExperimentResult runCategorizationExperiment(
    const FeatureTable& table, const CategorizationExperimentOptions& options,
    const FeatureTable* peers = nullptr, const ProgressOptions& progress = {});

//! `mop experiment categorization` as one call: the feature files (given, or extracted from a
//! dataset into `out`, kept files reused when they are of the same dataset and options), the
//! protocol with its --quick and dataset defaults, and every output written into `out`.
struct CategorizationRun {
  std::string dataset;             //!< mop dataset or Washington folder (exactly one of these two)
  std::string features;            //!< feature file written by `mop features`
  std::string peer_features;       //!< the PCL peers' features (default with a dataset: extracted)
  std::string out;                 //!< output folder (created)
  std::string descriptor_options;  //!< with a dataset: descriptor options JSON file
  std::string real_mosd;           //!< labelled mOSD clouds DIR/<class>/*.pcd ("" = none)
  std::string real_classes = "boxes=books,drink_cartons;cylinders=cans,cups";
  std::string curve_objects, curve_views;  //!< comma-separated curve points ("" = defaults)
  int curve_repetitions = 0;               //!< 0 = the default (30, --quick 1)
  bool curve_full_grid = false;            //!< --curve-grid full: the protocol's grid
  bool quick = false, no_peers = false, no_curves = false;
  DatasetViewOptions views;
  ProtocolOptions protocol;  //!< --splits, --train-objects, --min-objects, …
  TrainModelOptions model;   //!< the classifier's options, as `mop train`'s (its quick unused)
  //! Whether the user chose the splits / the minimum objects per class; otherwise 5 splits (2
  //! with quick) and, on a Washington folder, 6 objects per class.
  bool splits_given = false, min_objects_given = false;

  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.dataset, field("--dataset",
                       "mop dataset directory or Washington RGB-D Object Dataset folder "
                       "(features are extracted into OUT)"));
    v(o.descriptor_options,
      field("--descriptor-options",
            "with --dataset: descriptor options JSON passed to mop features (see mop features "
            "--help)"));
    v(o.features, field("--features", "feature file written by mop features"));
    v(o.peer_features, field("--peer-features",
                             "feature file with the PCL peer descriptors pcl_esf, pcl_vfh "
                             "(default with --dataset: extracted into OUT/peers.mopfeat)"));
    v(o.out, field("--out", "output directory").required());
    v(o.curve_repetitions,
      field("--curve-repetitions", "random splits per learning-curve point (default 30, --quick 1)")
          .range(1, 1000));
    v(o.curve_objects,
      field("--curve-objects",
            "training objects per class of the Fig. 19 curve, e.g. 1,2,4,6 (default 1-10 up to "
            "--train-objects; --quick: 1 and --train-objects)"));
    v(o.curve_views,
      field("--curve-views",
            "training views per object of the Fig. 20-22 curves, e.g. 1,3,6 (default "
            "1,2,3,4,6,9,12,18 up to half the views; --quick: 1,3)"));
    v(o.curve_full_grid,
      field("--curve-grid",
            "SVM grid of the learning curves: quick (log2 steps of 4, 3 folds: about 7x "
            "fewer SVMs) or full (the protocol's)"),
      options::Names<bool>{{"quick", false}, {"full", true}});
    v(o.no_curves, field("--no-curves", "skip the learning curves (Fig. 19-22)"));
    v(o.no_peers, field("--no-peers", "skip the PCL peers"));
    v(o.quick, field("--quick",
                     "coarse grid (2^4 steps, 3 grid folds), 2 splits, 1 repetition per curve "
                     "point"));
    v(o.real_mosd, field("--real-mosd",
                         "labelled mOSD clouds DIR/<class>/*.pcd: train on the synthetic views "
                         "of --real-classes, classify every labelled object (3d and 2d+3d)"));
    v(o.real_classes, field("--real-classes",
                            "real class = synthetic categories, e.g. "
                            "'boxes=books,drink_cartons;cylinders=cans,cups'"));
  }
};

//! Checks the run (InvalidArgument: not exactly one of dataset and features, descriptor options
//! without a dataset, bad curve points or real classes) before any work, then extracts what is
//! missing, runs runCategorizationExperiment with its checkpoint in `out`/checkpoint (keyed by
//! categorizationCheckpointKey), writes the result into `out` and removes the checkpoint.
//! An interrupted run resumes: rerun it with the same arguments.
//! The checkpoint key of a run: a 64-bit FNV-1a hash, in hex, of the feature files' bytes and of
//! every option of `run` that changes the result (not `out`). The version of mop is not part of
//! it: a run resumed by another build mixes phases computed by both. `--curve-grid` is left out:
//! this is the key mop wrote before that option and before per-phase keys (session 22), and it
//! is accepted for the phases it still describes (categorizationPhaseKeys).
std::string categorizationCheckpointKey(const CategorizationRun& run, const std::string& features,
                                        const std::string& peer_features);
//! Per phase, the key over what the phase depends on: "protocol" (the inputs and every option but
//! the curves' and the real data's), "curves" (those and the curves' options), "real" (those and
//! the real data's options). Same hash and inputs as categorizationCheckpointKey.
std::map<std::string, std::string> categorizationPhaseKeys(const CategorizationRun& run,
                                                           const std::string& features,
                                                           const std::string& peer_features);

CategorizationExperimentResult runCategorizationRun(const CategorizationRun& run,
                                                    const ProgressOptions& progress = {});

}  // namespace mop::classify
