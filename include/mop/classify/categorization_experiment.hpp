#pragma once
//! \file categorization_experiment.hpp
//! `mop experiment categorization` as a library call: the evaluation protocol of sec. 2.6.1-2.6.3
//! on a feature table (object-wise splits, every mode, descriptor and PCL peer), the learning
//! curves of Fig. 19-22, and optionally real mOSD segments classified by a model trained on the
//! synthetic views; and the files it writes.

#include <optional>
#include <string>
#include <vector>

#include "mop/classify/protocol.hpp"
#include "mop/classify/real_mosd.hpp"
#include "mop/core/json.hpp"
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
  int curve_repetitions = 0;            //!< random splits per curve point; 0: 30, or 1 with `quick`
  bool quick = false;                   //!< the quick curve defaults above
  std::optional<RealMosdOptions> real;  //!< classify the real mOSD segments too
  void validate() const;
};

struct CategorizationExperimentResult {
  ProtocolReport report;
  std::vector<LearningCurve> curves;  //!< train_objects, train_views (empty without curves)
  std::optional<RealMosdResult> real;
  //! categorization.json: the report, {"format": kCategorizationResultFormat, "version": 1,
  //! "experiment": "categorization"}, "learning_curves" by
  //! parameter name, "real"; `provenance`'s fields (feature files, options) are added.
  Json toJson(const Json& provenance = Json::object()) const;
  //! summary.json (and `--json`'s output): accuracy ± std (and EER) per mode, descriptor and
  //! peer; "real"; "splits", "classes", "excluded_classes".
  Json summaryJson() const;
  //! Writes categorization.json, summary.json, accuracy.csv, confusion_<name>.csv,
  //! confusion.json, roc_<mode>.csv, roc.json, curve_<parameter>.csv/.json into `out_dir`.
  void write(const std::string& out_dir, const Json& provenance = Json::object()) const;
};

//! The curve points of `candidates` that a table allows: values in [1, max_value], repeats
//! dropped; {max(1, max_value)} when none is left.
std::vector<int> learningCurvePoints(const std::vector<int>& candidates, int max_value);

//! Runs the protocol (with the PCL peers when `peers` is given), the curves and the real-data
//! run. Nothing is written.
CategorizationExperimentResult runCategorizationExperiment(
    const FeatureTable& table, const CategorizationExperimentOptions& options,
    const FeatureTable* peers = nullptr, const ProgressOptions& progress = {});

}  // namespace mop::classify
