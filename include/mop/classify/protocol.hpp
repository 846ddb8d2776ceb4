#pragma once
//! \file protocol.hpp
//! The evaluation protocol of sec. 2.6.1–2.6.3: object-wise random splits (6 training objects
//! per class, fewer where a class is small, at least one object always tested), 18 training and
//! 18 test views per object (alternate turntable steps, one every 20°), class exclusion and
//! merging, repeated over seeded random splits; accuracy normalised by class size per class and
//! overall for every single descriptor and for 2D / 3D / 2D+3D, confusion matrices, ROC + EER.

#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "mop/classify/composite.hpp"
#include "mop/classify/feature_table.hpp"
#include "mop/classify/train_model.hpp"
#include "mop/features/bag_of_words.hpp"
#include "mop/learn/knn.hpp"
#include "mop/learn/metrics.hpp"

namespace mop::classify {

//! Which classes take part and under which name.
struct ClassMapping {
  std::set<std::string> exclude;             //!< categories left out
  std::map<std::string, std::string> merge;  //!< category → merged class name
  //! The dissertation's choice for MPI-IPA (sec. 2.6.1, footnote 4): perforators and phones
  //! excluded; forks, knives and spoons merged into silverware.
  static ClassMapping thesisMpiIpa();
  //! The class a category maps to; empty when excluded.
  std::string apply(const std::string& category) const;
};

struct SplitOptions {
  int train_objects = 6;     //!< training objects per class (sec. 2.6.1)
  int min_test_objects = 1;  //!< objects that always stay in the test set
  //! Training views per training object, equally spaced among the training views (the even
  //! turntable steps); 0 = all of them (18 of 36 in the dissertation).
  int train_views = 0;
  //! Classes with fewer than train_objects + min_test_objects objects: train on fewer (the
  //! dissertation's rule) when true; otherwise they are excluded and reported.
  bool allow_fewer = true;
  //! Classes with fewer objects than this are excluded and reported (0 = no such rule). The
  //! dissertation's selection on the Washington RGB-D dataset: at least 6 (sec. 2.6.1).
  int min_objects = 0;
  void validate() const;
};

//! One split: view indices into a FeatureTable, and the objects on each side.
struct Split {
  std::vector<int> train_views, test_views;
  std::vector<std::string> class_names;  //!< after mapping; labels index this
  std::vector<int> view_label;           //!< per table view: class index, −1 = not used
  std::vector<int> view_object;          //!< per table view: object id (category/instance)
  std::set<std::string> train_objects, test_objects;  //!< "category/instance"
  std::vector<std::string> excluded_classes;          //!< with the reason
  int excluded_failed_views = 0;                      //!< views dropped because a descriptor failed
};

//! Draws a split. Objects are assigned per class at random with `seed`; views: even positions
//! (by view index) for training objects, odd positions for test objects.
Split makeSplit(const FeatureTable& table, const ClassMapping& mapping, const SplitOptions& options,
                std::uint64_t seed);

struct ProtocolOptions {
  SplitOptions split;
  ClassMapping mapping;
  int splits = 5;  //!< random splits (seeded)
  std::uint64_t seed = 1;
  SvmBankOptions bank;
  FusionOptions fusion;
  features::VocabularyOptions vocabulary;  //!< 50 words (sec. 2.4)
  learn::KnnOptions peer_knn;              //!< the VFH peer: 1-NN under χ² (peers.hpp)
  void validate() const;

  //! The protocol's own flags (`mop experiment categorization`); the classifier's are
  //! TrainModelOptions' (withModelOptions).
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.splits, field("--splits", "random splits (--quick: 2 unless given)").range(1, 1000));
    v(o.split.train_objects, field("--train-objects", "training objects per class").range(1, 1000));
    v(o.split.min_objects, field("--min-objects",
                                 "exclude (and report) classes with fewer objects (6 unless given "
                                 "for a Washington folder, the dissertation's selection)")
                               .range(0, 100000));
  }
};

//! `base` with the classifier options of `mop train`: vocabulary size, layer 2's MLP bags, the
//! seed, the class mapping (thesis_classes) and, with `quick`, the coarse SVM grid
//! (SvmBankOptions::quick()), hidden structures {4} and {8} and at most 200 MLP iterations.
ProtocolOptions withModelOptions(ProtocolOptions base, const TrainModelOptions& model);

//! Results of one split.
struct SplitResult {
  std::map<std::string, learn::ConfusionMatrix> descriptor;  //!< single descriptors (SVM argmax)
  std::map<std::string, learn::ConfusionMatrix> mode;        //!< 2d, 3d, 2d+3d
  std::map<std::string, Eigen::MatrixXd> mode_scores;        //!< test views × classes
  std::vector<int> test_labels;
  Split split;
  double train_seconds = 0;
};

//! Bag-of-words vocabularies from the training views' local descriptors (sec. 2.4: training
//! objects only); an empty Vocabulary for global columns.
std::vector<features::Vocabulary> buildVocabularies(const FeatureTable& table,
                                                    const std::vector<int>& train_views,
                                                    const features::VocabularyOptions& options);

//! Per column the views × dim matrix of `views`; bag-of-words columns become histograms over
//! `vocabularies`.
std::vector<FeatureMatrix> descriptorMatrices(
    const FeatureTable& table, const std::vector<int>& views,
    const std::vector<features::Vocabulary>& vocabularies);

//! Sets `ts.descriptor_names` to the table's columns and `ts.features` to the matrices of `views`
//! (descriptorMatrices); returns each column's modality by name (for CompositeClassifier::train).
//! Labels and groups are the caller's.
std::map<std::string, std::string> setTableDescriptors(
    TrainingSet& ts, const FeatureTable& table, const std::vector<int>& views,
    const std::vector<features::Vocabulary>& vocabularies);

//! The training set of a split: its classes, the training views' descriptors
//! (setTableDescriptors), their labels and their objects as groups. `modality`, when given,
//! receives the columns' modalities.
TrainingSet splitTrainingSet(const FeatureTable& table, const Split& split,
                             const std::vector<features::Vocabulary>& vocabularies,
                             std::map<std::string, std::string>* modality = nullptr);

//! Trains on one split and scores its test views.
SplitResult runSplit(const FeatureTable& table, const Split& split, const ProtocolOptions& options,
                     std::uint64_t seed, Progress* progress = nullptr);

//! The pooled confusion matrices of a ProtocolReport, as confusion.json holds them.
struct ProtocolConfusions {
  std::vector<std::string> class_names;  //!< every matrix is over these
  std::map<std::string, learn::ConfusionMatrix> modes, descriptors, peers;
  //! {"modes"|"descriptors"|"peers": {name: ConfusionMatrix::toJson}}; a kind without matrices
  //! is left out.
  Json toJson() const;
  //! Reads toJson()'s document back (a kind left out reads as none); the classes are those of
  //! the first matrix. IoError naming `where` and the matrix for a broken matrix, one over other
  //! classes, or no matrix at all.
  static ProtocolConfusions fromJson(const Json& j, const std::string& where);
};

//! Aggregate over splits: mean ± std of the normalised accuracy per mode, descriptor and PCL
//! peer (overall and per class), pooled confusion matrices, ROC curves and EERs.
struct ProtocolReport {
  std::vector<std::string> class_names;
  std::map<std::string, learn::MeanStd> mode_accuracy, descriptor_accuracy, peer_accuracy;
  //! name → class → mean ± std over splits of the class's accuracy (Table 4).
  std::map<std::string, std::map<std::string, learn::MeanStd>> mode_per_class, descriptor_per_class,
      peer_per_class;
  std::map<std::string, learn::ConfusionMatrix> mode_confusion, descriptor_confusion,
      peer_confusion;
  std::map<std::string, learn::RocCurve> mode_roc;
  std::vector<std::string> excluded_classes;
  int excluded_failed_views = 0;
  int splits = 0;
  double train_seconds_mean = 0;
  //! categorization.json's body: {"modes": {mode: {"accuracy", "std", "n", "eer", "auc",
  //! "per_class": {class: {"accuracy", "std"}}}}, "descriptors" and "peers" (the same without
  //! "eer" and "auc"), "classes", "splits", "excluded_classes", "excluded_failed_views",
  //! "train_seconds_per_split"}. Not the confusion matrices (confusions()) nor the ROC points
  //! (rocJson()), which go to files of their own.
  Json toJson() const;
  //! Reads toJson()'s fields back: the confusion maps stay empty and mode_roc holds each mode's
  //! EER and AUC without points (confusion.json and roc.json have them: ProtocolConfusions,
  //! rocFromJson). The per-class "n" is not written and reads as 0. IoError naming `where` and
  //! the field for a missing or malformed field.
  static ProtocolReport fromJson(const Json& j, const std::string& where);
  //! The pooled confusion matrices with class_names (confusion.json).
  ProtocolConfusions confusions() const;
  //! roc.json: {mode: RocCurve::toJson} of mode_roc.
  Json rocJson() const;
  //! Reads rocJson()'s document back: at least one mode (IoError naming `where` and the mode).
  static std::map<std::string, learn::RocCurve> rocFromJson(const Json& j,
                                                            const std::string& where);
  //! Table 3/4 shapes as CSV: one row per name (modes, descriptors, peers), columns overall
  //! mean, std, then the per-class means.
  std::string accuracyCsv() const;
};

//! `peers` (optional): the PCL peer descriptors of the same views (peers.hpp); the peers are
//! then trained and scored on every split too, with the bank's grid-search options.
ProtocolReport runProtocol(const FeatureTable& table, const ProtocolOptions& options,
                           Progress* progress = nullptr, const FeatureTable* peers = nullptr);

//! A learning curve (Fig. 19–22): accuracy vs the number of training objects per class or vs
//! the number of training views per object, each value repeated over random splits.
struct LearningCurve {
  enum class Parameter { kTrainObjects, kTrainViews };
  Parameter parameter = Parameter::kTrainObjects;
  struct Point {
    int value = 0;
    int repetitions = 0;
    std::map<std::string, learn::MeanStd> mode_accuracy;
    std::map<std::string, std::map<std::string, learn::MeanStd>> mode_per_class;
  };
  std::vector<std::string> class_names;
  std::vector<Point> points;
  std::string parameterName() const;  //!< "train_objects" or "train_views"
  //! {"parameter", "classes", "points": [{"value", "repetitions", "modes": {mode: {"accuracy",
  //! "std", "n", "per_class": {class: {"accuracy", "std", "n"}}}}}]} (curve_<parameter>.json).
  Json toJson() const;
  //! Reads toJson()'s document back, every field (a per-class "n" absent in a file written
  //! before 2026-12-25 reads as 0); IoError naming `where` and the field for an unknown
  //! parameter, no points or a malformed field.
  static LearningCurve fromJson(const Json& j, const std::string& where);
  //! Long format: parameter value, mode, class ("all" = normalised accuracy), mean, std, n.
  std::string toCsv() const;
};

//! A learning curve computed point by point can be resumed: `kept` holds points of an earlier,
//! interrupted run of the same table and options (a value with the same repetitions is taken
//! from it, not recomputed, its fits counted on `progress`), and `after_point` is called with the
//! curve so far after each newly computed point, to save it. Each point's splits are seeded by its
//! value and repetition only, so a resumed curve equals an uninterrupted one.
struct LearningCurveResume {
  const LearningCurve* kept = nullptr;
  std::function<void(const LearningCurve&)> after_point;
};

//! Runs `repetitions` seeded random splits per value (objects: SplitOptions::train_objects, the
//! test side keeps at least one object; views: SplitOptions::train_views with the other split
//! options as given). InvalidArgument for an empty value list or values < 1; DataError when a
//! kept point is over other classes than the table's splits.
LearningCurve runLearningCurve(const FeatureTable& table, const ProtocolOptions& options,
                               LearningCurve::Parameter parameter, const std::vector<int>& values,
                               int repetitions, Progress* progress = nullptr,
                               const LearningCurveResume& resume = {});

}  // namespace mop::classify
