#include "mop/classify/categorization_experiment.hpp"

#include <algorithm>
#include <map>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"

namespace mop::classify {

namespace {

void requireIncreasing(const std::vector<int>& v, const std::string& field) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    requireField(v[i] >= 1, field, v[i], "curve points must be >= 1");
    if (i > 0) requireField(v[i] > v[i - 1], field, v[i], "curve points must increase");
  }
}

// Learning curves (Fig. 19-22): accuracy vs training objects per class and views per object.
std::vector<LearningCurve> learningCurves(const FeatureTable& table,
                                          const CategorizationExperimentOptions& o,
                                          std::size_t classes,
                                          const ProgressOptions& progress_options) {
  const ProtocolOptions& po = o.protocol;
  const int train_objects = po.split.train_objects;
  const int reps = o.curve_repetitions > 0 ? o.curve_repetitions : (o.quick ? 1 : 30);
  std::map<std::string, int> views_per_object;
  for (const auto& v : table.views) ++views_per_object[v.category + "/" + v.instance];
  int max_views = 0;
  for (const auto& [obj, n] : views_per_object) max_views = std::max(max_views, n);
  const std::vector<int> objects =
      !o.curve_objects.empty() ? learningCurvePoints(o.curve_objects, train_objects)
      : o.quick                ? learningCurvePoints({1, train_objects}, train_objects)
                : learningCurvePoints({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, train_objects);
  const std::vector<int> views =
      !o.curve_views.empty() ? learningCurvePoints(o.curve_views, (max_views + 1) / 2)
      : o.quick              ? learningCurvePoints({1, 3}, (max_views + 1) / 2)
                             : learningCurvePoints({1, 2, 3, 4, 6, 9, 12, 18}, (max_views + 1) / 2);
  const std::size_t svms = (objects.size() + views.size()) * static_cast<std::size_t>(reps) *
                           classes * table.columns.size();
  Progress cp("categorization: learning curves", svms, progress_options);
  std::vector<LearningCurve> curves;
  curves.push_back(
      runLearningCurve(table, po, LearningCurve::Parameter::kTrainObjects, objects, reps, &cp));
  curves.push_back(
      runLearningCurve(table, po, LearningCurve::Parameter::kTrainViews, views, reps, &cp));
  cp.finish();
  return curves;
}

}  // namespace

void CategorizationExperimentOptions::validate() const {
  requireIncreasing(curve_objects, "CategorizationExperimentOptions.curve_objects");
  requireIncreasing(curve_views, "CategorizationExperimentOptions.curve_views");
  requireField(curve_repetitions >= 0, "CategorizationExperimentOptions.curve_repetitions",
               curve_repetitions, "must be >= 0 (0: the default)");
  if (real) real->validate();
}

std::vector<int> learningCurvePoints(const std::vector<int>& candidates, int max_value) {
  std::vector<int> out;
  for (int v : candidates)
    if (v >= 1 && v <= max_value && (out.empty() || out.back() != v)) out.push_back(v);
  if (out.empty()) out.push_back(std::max(1, max_value));
  return out;
}

CategorizationExperimentResult runCategorizationExperiment(
    const FeatureTable& table, const CategorizationExperimentOptions& o, const FeatureTable* peers,
    const ProgressOptions& progress_options) {
  o.validate();
  const ProtocolOptions& po = o.protocol;
  const std::size_t classes = makeSplit(table, po.mapping, po.split, po.seed).class_names.size();
  CategorizationExperimentResult r;
  Progress progress("categorization: SVMs",
                    static_cast<std::size_t>(po.splits) * classes * table.columns.size(),
                    progress_options);
  r.report = runProtocol(table, po, &progress, peers);
  progress.finish();
  if (o.curves) r.curves = learningCurves(table, o, classes, progress_options);
  if (o.real) r.real = runRealMosd(table, *o.real, po, peers, progress_options);
  return r;
}

Json CategorizationExperimentResult::toJson(const Json& provenance) const {
  Json full = report.toJson();
  full["format"] = kCategorizationResultFormat;
  full["version"] = kCategorizationResultVersion;
  full["experiment"] = "categorization";
  for (auto it = provenance.begin(); it != provenance.end(); ++it) full[it.key()] = it.value();
  for (const auto& c : curves) full["learning_curves"][c.parameterName()] = c.toJson();
  if (real) full["real"] = real->toJson();
  return full;
}

Json CategorizationExperimentResult::summaryJson() const {
  const ProtocolReport& rep = report;
  Json summary;
  summary["modes"] = Json::object();
  for (const auto& [m, acc] : rep.mode_accuracy)
    summary["modes"][m] = {
        {"accuracy", acc.mean}, {"std", acc.std}, {"eer", rep.mode_roc.at(m).eer}};
  summary["descriptors"] = Json::object();
  for (const auto& [d, acc] : rep.descriptor_accuracy)
    summary["descriptors"][d] = {{"accuracy", acc.mean}, {"std", acc.std}};
  summary["peers"] = Json::object();
  for (const auto& [p, acc] : rep.peer_accuracy)
    summary["peers"][p] = {{"accuracy", acc.mean}, {"std", acc.std}};
  if (real) summary["real"] = real->summaryJson();
  summary["splits"] = rep.splits;
  summary["classes"] = rep.class_names;
  summary["excluded_classes"] = rep.excluded_classes;
  return summary;
}

void CategorizationExperimentResult::write(const std::string& out, const Json& provenance) const {
  const ProtocolReport& rep = report;
  writeJsonFile(out + "/categorization.json", toJson(provenance));
  writeTextAtomic(out + "/accuracy.csv", rep.accuracyCsv());
  Json confusion = Json::object();
  auto writeConfusions = [&](const char* kind,
                             const std::map<std::string, learn::ConfusionMatrix>& cms) {
    for (const auto& [n, cm] : cms) {
      writeTextAtomic(out + "/confusion_" + n + ".csv", cm.toCsv(rep.class_names));
      confusion[kind][n] = cm.toJson(rep.class_names);
    }
  };
  writeConfusions("modes", rep.mode_confusion);
  writeConfusions("descriptors", rep.descriptor_confusion);
  writeConfusions("peers", rep.peer_confusion);
  writeJsonFile(out + "/confusion.json", confusion);
  Json roc = Json::object();
  for (const auto& [m, rc] : rep.mode_roc) {
    writeTextAtomic(out + "/roc_" + m + ".csv", rc.toCsv());
    roc[m] = rc.toJson();
  }
  writeJsonFile(out + "/roc.json", roc);
  for (const auto& c : curves) {
    writeTextAtomic(out + "/curve_" + c.parameterName() + ".csv", c.toCsv());
    writeJsonFile(out + "/curve_" + c.parameterName() + ".json", c.toJson());
  }
  writeJsonFile(out + "/summary.json", summaryJson());
}

}  // namespace mop::classify
