#pragma once
//! \file real_mosd.hpp
//! Real mOSD segments classified by a composite classifier trained on synthetic views
//! (`mop experiment categorization --real-mosd`, docs/categorization.md): every labelled object
//! of the clouds DIR/<class>/*.pcd is one fused object view; the classifier is trained on all
//! synthetic views of the categories mapped to each real class, in the 3d mode and (with 2D
//! descriptors) 2d+3d, with the ESF + SVM peer beside it when peer features are given; the
//! domain gap per descriptor is the MMD² between the synthetic and the real layer-1 inputs.

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mop/classify/feature_table.hpp"
#include "mop/classify/protocol.hpp"
#include "mop/core/json.hpp"
#include "mop/core/progress.hpp"
#include "mop/features/descriptor.hpp"
#include "mop/learn/metrics.hpp"

namespace mop::classify {

struct RealMosdOptions {
  std::string dir;  //!< labelled mOSD clouds DIR/<class>/*.pcd, one folder per real class
  //! Real class (a folder of `dir`) → the synthetic categories trained for it.
  std::map<std::string, std::vector<std::string>> classes;
  //! IoError naming `dir` when it is not a directory; InvalidArgument for fewer than 2 classes.
  void validate() const;
};

//! "boxes=books,drink_cartons;cylinders=cans" → real class → synthetic categories
//! (`--real-classes`); InvalidArgument for an item without CLASS=CATEGORY or fewer than 2 classes.
std::map<std::string, std::vector<std::string>> parseRealClasses(const std::string& text);

//! One labelled object of an mOSD cloud as a fused object view (the Kinect's registered colour
//! and points share one 640 × 480 pixel grid).
struct RealView {
  std::string key;  //!< class/file.pcd#object
  int label = -1;   //!< index into the real classes
  features::ObjectView view;
};

//! The labelled objects of DIR/<classes[c]>/*.pcd (files in name order, objects by id), read
//! through io::readPcd and decoded with scene::mosdObjectIds. IoError naming the file for a
//! folder without clouds, a cloud without labels or an unorganized cloud.
std::vector<RealView> readRealMosd(const std::string& dir, const std::vector<std::string>& classes);

struct RealMosdPrediction {
  std::string view, truth;
  std::map<std::string, std::pair<std::string, double>> modes;  //!< mode → (class, confidence)
  std::string esf_svm;  //!< the ESF + SVM peer's class; empty without it
};

struct RealMosdResult {
  std::vector<std::string> classes;  //!< the real classes (folders, sorted)
  std::map<std::string, std::vector<std::string>> training_categories;
  std::string mode;  //!< the main mode: "2d+3d" when there are 2D descriptors, else "3d"
  std::map<std::string, learn::ConfusionMatrix> modes;
  std::optional<learn::ConfusionMatrix> esf_svm;  //!< the ESF + SVM peer
  //! Each descriptor alone (its SVMs' largest decision value), a diagnostic beside the modes.
  std::map<std::string, learn::ConfusionMatrix> descriptors;
  std::map<std::string, learn::Mmd> domain_gap;  //!< per descriptor (at least 2 real views)
  double mean_mmd2 = 0;                          //!< sum over descriptors / their number
  std::size_t training_views = 0, training_objects = 0;
  int excluded_failed_training_views = 0;
  std::vector<RealMosdPrediction> predictions;  //!< one per real view
  //! categorization.json's "real": {"accuracy", "per_class" (of the main mode), "views",
  //! "mode", "modes": {mode: {"accuracy", "per_class", "confusion"}}, "descriptors" (the same
  //! per descriptor; absent in files written before 2026-12-25), "peers", "domain_gap":
  //! {"descriptors", "mean_mmd2"}, "classes", "training_categories", "training_views",
  //! "training_objects", "excluded_failed_training_views", "predictions"}.
  //! The Mmd's row counts are not written.
  Json toJson() const;
  //! Reads toJson()'s document back (the domain gaps' row counts 0). The accuracies, per-class
  //! values and "views" are derived from the confusions and predictions and must agree with
  //! them. IoError naming `where` and the field for a missing, malformed or disagreeing field.
  static RealMosdResult fromJson(const Json& j, const std::string& where);
  //! summary.json's "real": the same without predictions, confusions and training counts (per
  //! descriptor: "accuracy" and "per_class").
  Json summaryJson() const;
};

//! Trains on every synthetic view of `table` whose category `options.classes` maps (views with a
//! failed descriptor excluded), classifies every labelled object of `options.dir`.
//! InvalidArgument for a class folder without categories; DataError for a mapped category
//! without views or a table without 3D descriptors.
RealMosdResult runRealMosd(const FeatureTable& table, const RealMosdOptions& options,
                           const ProtocolOptions& protocol, const FeatureTable* peers = nullptr,
                           const ProgressOptions& progress = {});

}  // namespace mop::classify
