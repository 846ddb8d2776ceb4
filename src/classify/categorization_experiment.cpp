#include "mop/classify/categorization_experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

#include "mop/classify/peers.hpp"
#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/rng.hpp"
#include "mop/features/feature_file.hpp"

namespace mop::classify {

namespace {

void requireIncreasing(const std::vector<int>& v, const std::string& field) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    requireField(v[i] >= 1, field, v[i], "curve points must be >= 1");
    if (i > 0) requireField(v[i] > v[i - 1], field, v[i], "curve points must increase");
  }
}

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// A phase read back from the checkpoint and the compute time it had taken.
template <class T>
struct Kept {
  T value;
  double seconds = 0;  // 0 in a checkpoint written before 2026-12-25 (no "seconds")
};

// The phases kept in CategorizationExperimentOptions::checkpoint_dir: DIR/NAME.json holds
// {"format", "key", "seconds" (compute time of the phase so far), "phase": <its document>}.
class Checkpoint {
 public:
  Checkpoint(const CategorizationExperimentOptions& o, const ProgressOptions& progress)
      : dir_(o.checkpoint_dir),
        key_(o.checkpoint_key),
        phase_keys_(o.checkpoint_phase_keys),
        accepted_(o.checkpoint_accepted_keys),
        progress_(progress) {
    if (!dir_.empty()) std::filesystem::create_directories(dir_);
  }
  // The kept phase `name` read by `read`, or nullopt (no checkpoint, no file, another key, or a
  // file that does not read: said on the progress stream).
  template <class T, class Read>
  std::optional<Kept<T>> load(const std::string& name, Read read) const {
    const std::string path = this->path(name);
    if (dir_.empty() || !std::filesystem::exists(path)) return std::nullopt;
    try {
      const Json j = readJsonFile(path);
      const std::string key = requireJson<std::string>(j, "key", path);
      const auto also = accepted_.find(phaseOf(name));
      if (requireJson<std::string>(j, "format", path) != kFormat ||
          (key != keyOf(name) && (also == accepted_.end() || key != also->second))) {
        say(path + ": of other inputs or options, recomputed");
        return std::nullopt;
      }
      if (!j.contains("phase")) throw IoError(path, "missing field 'phase'");
      Kept<T> out{read(j.at("phase"), path), 0};
      if (j.contains("seconds")) out.seconds = requireJson<double>(j, "seconds", path);
      say(path + ": kept");
      return out;
    } catch (const Error& e) {
      say(std::string(e.what()) + "; recomputed");
      return std::nullopt;
    }
  }
  void save(const std::string& name, const Json& phase, double seconds) const {
    if (dir_.empty()) return;
    writeJsonFile(
        path(name),
        Json{{"format", kFormat}, {"key", keyOf(name)}, {"seconds", seconds}, {"phase", phase}});
  }
  bool enabled() const { return !dir_.empty(); }
  // The kept phase `name`, or `compute()`'s value saved as `toJson` writes it; `time` receives
  // the phase's compute time either way.
  template <class T, class Read, class Compute, class ToJson>
  T keptOrComputed(const std::string& name, Read read, Compute compute, ToJson toJson,
                   PhaseTime& time) const {
    if (auto kept = load<T>(name, read)) {
      time = {kept->seconds, true};
      return std::move(kept->value);
    }
    const auto t0 = Clock::now();
    T value = compute();
    time = {secondsSince(t0), false};
    save(name, toJson(value), time.seconds);
    return value;
  }

 private:
  static constexpr const char* kFormat = "mop-categorization-checkpoint-1";
  std::string path(const std::string& name) const { return dir_ + "/" + name + ".json"; }
  // The phase a checkpoint file belongs to: both curves share the key "curves".
  static std::string phaseOf(const std::string& name) {
    return name.rfind("curve_", 0) == 0 ? "curves" : name;
  }
  const std::string& keyOf(const std::string& name) const {
    const auto it = phase_keys_.find(phaseOf(name));
    return it == phase_keys_.end() ? key_ : it->second;
  }
  void say(const std::string& line) const {
    if (!progress_.quiet && progress_.stream)
      std::fprintf(progress_.stream, "categorization: checkpoint %s\n", line.c_str());
  }
  std::string dir_, key_;
  std::map<std::string, std::string> phase_keys_, accepted_;
  ProgressOptions progress_;
};

// The protocol report with everything write() draws from: its JSON, the pooled confusions, the
// ROC points and their thresholds (roc_<mode>.csv's first column; not in roc.json, and the first
// is +inf, which JSON lacks: non-finite values are written as strings).
Json reportCheckpoint(const ProtocolReport& r) {
  Json thresholds = Json::object();
  for (const auto& [m, roc] : r.mode_roc) {
    Json& t = thresholds[m] = Json::array();
    for (const auto& p : roc.points)
      t.push_back(std::isfinite(p.threshold) ? Json(p.threshold)
                  : std::isnan(p.threshold)  ? Json("nan")
                                             : Json(p.threshold > 0 ? "inf" : "-inf"));
  }
  return {{"report", r.toJson()},
          {"confusions", r.confusions().toJson()},
          {"roc", r.rocJson()},
          {"roc_thresholds", thresholds}};
}

double thresholdFromJson(const Json& v, const std::string& where) {
  if (v.is_number()) return v.get<double>();
  if (v == "inf") return std::numeric_limits<double>::infinity();
  if (v == "-inf") return -std::numeric_limits<double>::infinity();
  if (v == "nan") return std::numeric_limits<double>::quiet_NaN();
  throw IoError(where, "a threshold is neither a number nor inf, -inf or nan");
}

ProtocolReport reportFromCheckpoint(const Json& j, const std::string& where) {
  for (const char* k : {"report", "confusions", "roc", "roc_thresholds"})
    if (!j.contains(k)) throw IoError(where, "missing field 'phase." + std::string(k) + "'");
  ProtocolReport r = ProtocolReport::fromJson(j.at("report"), where + ": report");
  if (!j.at("confusions").empty()) {
    const ProtocolConfusions c =
        ProtocolConfusions::fromJson(j.at("confusions"), where + ": confusions");
    if (c.class_names != r.class_names)
      throw IoError(where, "the confusions are over other classes than the report");
    r.mode_confusion = c.modes;
    r.descriptor_confusion = c.descriptors;
    r.peer_confusion = c.peers;
    r.mode_roc = ProtocolReport::rocFromJson(j.at("roc"), where + ": roc");
    for (auto& [m, roc] : r.mode_roc) {
      const std::string w = where + ": roc_thresholds." + m;
      const Json& t = j.at("roc_thresholds").contains(m) ? j.at("roc_thresholds").at(m) : Json();
      if (!t.is_array() || t.size() != roc.points.size())
        throw IoError(w, "expected one threshold per ROC point");
      for (std::size_t i = 0; i < t.size(); ++i)
        roc.points[i].threshold = thresholdFromJson(t[i], w);
    }
  }
  return r;
}

// Learning curves (Fig. 19-22): accuracy vs training objects per class and views per object.
std::vector<LearningCurve> learningCurves(const FeatureTable& table,
                                          const CategorizationExperimentOptions& o,
                                          std::size_t classes, const Checkpoint& checkpoint,
                                          std::map<std::string, PhaseTime>& timing,
                                          const ProgressOptions& progress_options) {
  ProtocolOptions po = o.protocol;
  if (o.curve_quick_grid) po.bank.grid = SvmBankOptions::quick().grid;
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
  using P = LearningCurve::Parameter;
  for (const auto& [parameter, values] :
       {std::pair{P::kTrainObjects, objects}, std::pair{P::kTrainViews, views}}) {
    const std::string name =
        std::string("curve_") + (parameter == P::kTrainObjects ? "train_objects" : "train_views");
    const auto kept = checkpoint.load<LearningCurve>(name, LearningCurve::fromJson);
    const auto t0 = Clock::now();
    const double kept_seconds = kept ? kept->seconds : 0;
    LearningCurveResume resume;
    if (kept) resume.kept = &kept->value;
    if (checkpoint.enabled())
      resume.after_point = [&](const LearningCurve& c) {
        checkpoint.save(name, c.toJson(), kept_seconds + secondsSince(t0));
      };
    curves.push_back(runLearningCurve(table, po, parameter, values, reps, &cp, resume));
    timing[name] = {kept_seconds + secondsSince(t0), kept.has_value()};
  }
  cp.finish();
  return curves;
}

}  // namespace

void CategorizationExperimentOptions::validate() const {
  requireIncreasing(curve_objects, "CategorizationExperimentOptions.curve_objects");
  requireIncreasing(curve_views, "CategorizationExperimentOptions.curve_views");
  requireField(curve_repetitions >= 0, "CategorizationExperimentOptions.curve_repetitions",
               curve_repetitions, "must be >= 0 (0: the default)");
  if (!checkpoint_dir.empty() && checkpoint_key.empty())
    throw InvalidArgument(
        "CategorizationExperimentOptions.checkpoint_key: empty (required with "
        "checkpoint_dir '" +
        checkpoint_dir + "')");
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
  const Checkpoint checkpoint(o, progress_options);
  r.report = checkpoint.keptOrComputed<ProtocolReport>(
      "protocol", reportFromCheckpoint,
      [&] {
        Progress progress("categorization: SVMs",
                          static_cast<std::size_t>(po.splits) * classes * table.columns.size(),
                          progress_options);
        ProtocolReport rep = runProtocol(table, po, &progress, peers);
        progress.finish();
        return rep;
      },
      reportCheckpoint, r.timing["protocol"]);
  if (o.curves)
    r.curves = learningCurves(table, o, classes, checkpoint, r.timing, progress_options);
  if (o.real)
    r.real = checkpoint.keptOrComputed<RealMosdResult>(
        "real", RealMosdResult::fromJson,
        [&] { return runRealMosd(table, *o.real, po, peers, progress_options); },
        [](const RealMosdResult& m) { return m.toJson(); }, r.timing["real"]);
  return r;
}

Json CategorizationExperimentResult::toJson(const Json& extra) const {
  Json full = report.toJson();
  full["format"] = kCategorizationResultFormat;
  full["version"] = kCategorizationResultVersion;
  full["experiment"] = "categorization";
  for (const Json* p : {&provenance, &extra})
    for (auto it = p->begin(); it != p->end(); ++it) full[it.key()] = it.value();
  for (const auto& c : curves) full["learning_curves"][c.parameterName()] = c.toJson();
  if (real) full["real"] = real->toJson();
  return full;
}

CategorizationExperimentResult CategorizationExperimentResult::fromJson(const Json& j,
                                                                        const std::string& where) {
  requireResultFormat(j, kCategorizationResultFormat, kCategorizationResultVersion, where,
                      "mop experiment categorization --out DIR");
  const std::string exp = requireJson<std::string>(j, "experiment", where);
  if (exp != "categorization")
    throw IoError(where, "field 'experiment' is '" + exp + "', expected 'categorization'");
  CategorizationExperimentResult r;
  r.report = ProtocolReport::fromJson(j, where);
  if (j.contains("learning_curves")) {
    const Json& lc = j.at("learning_curves");
    if (!lc.is_object()) throw IoError(where, "field 'learning_curves': expected an object");
    for (const auto& [name, c] : lc.items()) {
      const std::string w = where + ": learning_curves." + name;
      r.curves.push_back(LearningCurve::fromJson(c, w));
      if (r.curves.back().parameterName() != name)
        throw IoError(w, "field 'parameter' is '" + r.curves.back().parameterName() +
                             "', expected '" + name + "'");
    }
  }
  if (j.contains("real") && !j.at("real").is_null())
    r.real = RealMosdResult::fromJson(j.at("real"), where + ": real");
  const Json own = r.toJson();
  for (const auto& [k, v] : j.items())
    if (!own.contains(k)) r.provenance[k] = v;
  return r;
}

CategorizationSummary CategorizationExperimentResult::summary() const {
  CategorizationSummary s;
  s.modes = report.mode_accuracy;
  for (const auto& [m, acc] : report.mode_accuracy) s.mode_eer[m] = report.mode_roc.at(m).eer;
  s.descriptors = report.descriptor_accuracy;
  s.peers = report.peer_accuracy;
  if (real) s.real = real->summaryJson();
  s.splits = report.splits;
  s.classes = report.class_names;
  s.excluded_classes = report.excluded_classes;
  return s;
}

Json CategorizationSummary::toJson() const {
  Json summary;
  summary["modes"] = Json::object();
  for (const auto& [m, acc] : modes)
    summary["modes"][m] = {{"accuracy", acc.mean}, {"std", acc.std}, {"eer", mode_eer.at(m)}};
  summary["descriptors"] = Json::object();
  for (const auto& [d, acc] : descriptors)
    summary["descriptors"][d] = {{"accuracy", acc.mean}, {"std", acc.std}};
  summary["peers"] = Json::object();
  for (const auto& [p, acc] : peers)
    summary["peers"][p] = {{"accuracy", acc.mean}, {"std", acc.std}};
  if (!real.is_null()) summary["real"] = real;
  summary["splits"] = splits;
  summary["classes"] = classes;
  summary["excluded_classes"] = excluded_classes;
  return summary;
}

bool CategorizationSummary::recognizes(const Json& j) {
  return j.is_object() && j.contains("modes") && j.contains("descriptors");
}

CategorizationSummary CategorizationSummary::fromJson(const Json& j, const std::string& where) {
  if (!recognizes(j))
    throw IoError(where, "not a categorization summary (no 'modes' and 'descriptors')");
  CategorizationSummary s;
  auto named = [&](const char* key, std::map<std::string, learn::MeanStd>& out) {
    if (!j.at(key).is_object())
      throw IoError(where, "field '" + std::string(key) + "': expected an object");
    for (const auto& [name, v] : j.at(key).items()) {
      const std::string w = where + ": " + key + "." + name;
      out[name].mean = requireNumberOrNull(v, "accuracy", w);
      out[name].std = requireNumberOrNull(v, "std", w);
      if (std::string(key) == "modes") s.mode_eer[name] = requireNumberOrNull(v, "eer", w);
    }
  };
  named("modes", s.modes);
  named("descriptors", s.descriptors);
  if (!j.contains("peers")) throw IoError(where, "missing field 'peers'");
  named("peers", s.peers);
  if (j.contains("real")) s.real = j.at("real");
  s.splits = requireJson<int>(j, "splits", where);
  s.classes = requireJson<std::vector<std::string>>(j, "classes", where);
  if (j.contains("excluded_classes"))
    s.excluded_classes = requireJson<std::vector<std::string>>(j, "excluded_classes", where);
  return s;
}

void CategorizationExperimentResult::write(const std::string& out, const Json& extra) const {
  const ProtocolReport& rep = report;
  writeJsonFile(out + "/categorization.json", toJson(extra));
  writeTextAtomic(out + "/accuracy.csv", rep.accuracyCsv());
  const ProtocolConfusions confusions = rep.confusions();
  for (const auto* cms : {&confusions.modes, &confusions.descriptors, &confusions.peers})
    for (const auto& [n, cm] : *cms)
      writeTextAtomic(out + "/confusion_" + n + ".csv", cm.toCsv(rep.class_names));
  writeJsonFile(out + "/confusion.json", confusions.toJson());
  for (const auto& [m, rc] : rep.mode_roc) writeTextAtomic(out + "/roc_" + m + ".csv", rc.toCsv());
  writeJsonFile(out + "/roc.json", rep.rocJson());
  for (const auto& c : curves) {
    writeTextAtomic(out + "/curve_" + c.parameterName() + ".csv", c.toCsv());
    writeJsonFile(out + "/curve_" + c.parameterName() + ".json", c.toJson());
  }
  writeJsonFile(out + "/timing.json", timingJson());
  writeJsonFile(out + "/summary.json", summaryJson());
}

std::map<std::string, PhaseTime> CategorizationExperimentResult::timingFromJson(
    const Json& j, const std::string& where) {
  if (!j.is_object() || !j.contains("phases") || !j.at("phases").is_object())
    throw IoError(where, "field 'phases': expected an object");
  std::map<std::string, PhaseTime> out;
  for (const auto& [name, v] : j.at("phases").items()) {
    const std::string w = where + ": phases." + name;
    out[name] = {requireJson<double>(v, "seconds", w), requireJson<bool>(v, "kept", w)};
  }
  return out;
}

Json CategorizationExperimentResult::timingJson() const {
  Json phases = Json::object();
  double total = 0;
  for (const auto& [name, t] : timing) {
    phases[name] = {{"seconds", t.seconds}, {"kept", t.kept}};
    total += t.seconds;
  }
  return {{"phases", phases}, {"total_seconds", total}};
}

namespace {

// The feature files to evaluate: as given, or extracted from the dataset into `out` (kept files
// reused when they are of the same dataset and options); the peers' "" with no_peers.
std::pair<std::string, std::string> featureFiles(const CategorizationRun& run,
                                                 const ProgressOptions& progress) {
  std::string feat = run.features, peer_feat = run.peer_features;
  if (!run.dataset.empty()) {
    feat = run.out + "/features.mopfeat";
    const std::string id = datasetId(run.dataset, run.views);
    const std::string hint = "remove it or choose another --out";
    reuseOrExtractFeatures(run.dataset, run.views, run.descriptor_options, feat, hint, progress);
    if (peer_feat.empty() && !run.no_peers) {
      peer_feat = run.out + "/peers.mopfeat";
      if (std::filesystem::exists(peer_feat))
        features::requireFeaturesOf(peer_feat, id, hint);
      else
        features::extractFeatures(*datasetViews(run.dataset, run.views), peerDescriptors(), id,
                                  peer_feat, {}, progress);
    }
  }
  if (run.no_peers) peer_feat.clear();
  return {feat, peer_feat};
}

}  // namespace

namespace {
// The text a checkpoint key hashes: `run`'s command line without the flags in `leave_out` (each
// with its value, or alone for a switch), its sub-options, and the feature files' bytes.
std::string checkpointKeyText(const CategorizationRun& run, const std::string& features,
                              const std::string& peer_features,
                              const std::vector<std::string>& leave_out) {
  CategorizationRun r = run;
  r.out.clear();
  std::string text;
  auto add = [&](const std::vector<std::string>& args) {
    for (const auto& a : args) text += a + '\n';
  };
  std::vector<std::string> own = options::commandLine(r), kept;
  for (std::size_t i = 0; i < own.size(); ++i) {
    if (std::find(leave_out.begin(), leave_out.end(), own[i]) == leave_out.end()) {
      kept.push_back(own[i]);
      continue;
    }
    // A flag followed by its value (not by the next flag) takes the value with it.
    if (i + 1 < own.size() && own[i + 1].rfind("--", 0) != 0) ++i;
  }
  add(kept);
  add(options::commandLine(r.views));
  add(options::commandLine(r.protocol));
  add(options::commandLine(r.model));
  text += std::to_string(r.splits_given) + std::to_string(r.min_objects_given) + '\n';
  for (const std::string& f : {features, peer_features})
    if (!f.empty()) text += f + ':' + std::to_string(stableHash(readTextFile(f))) + '\n';
  return text;
}

std::string hexHash(const std::string& text) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(stableHash(text)));
  return hex;
}
}  // namespace

std::string categorizationCheckpointKey(const CategorizationRun& run, const std::string& features,
                                        const std::string& peer_features) {
  return hexHash(checkpointKeyText(run, features, peer_features, {"--curve-grid"}));
}

std::map<std::string, std::string> categorizationPhaseKeys(const CategorizationRun& run,
                                                           const std::string& features,
                                                           const std::string& peer_features) {
  const std::vector<std::string> curves = {"--curve-grid", "--curve-repetitions", "--curve-objects",
                                           "--curve-views", "--no-curves"};
  const std::vector<std::string> real = {"--real-mosd", "--real-classes"};
  std::vector<std::string> both = curves;
  both.insert(both.end(), real.begin(), real.end());
  const std::string base = checkpointKeyText(run, features, peer_features, both);
  return {{"protocol", hexHash("protocol\n" + base)},
          {"curves", hexHash("curves\n" + checkpointKeyText(run, features, peer_features, real))},
          {"real", hexHash("real\n" + checkpointKeyText(run, features, peer_features, curves))}};
}

CategorizationExperimentResult runCategorizationRun(const CategorizationRun& run,
                                                    const ProgressOptions& progress) {
  if (run.dataset.empty() == run.features.empty())
    throw InvalidArgument("give exactly one of --dataset DIR and --features FILE");
  if (!run.descriptor_options.empty() && run.dataset.empty())
    throw InvalidArgument(
        "--descriptor-options needs --dataset (a feature file records its options)");
  CategorizationExperimentOptions eo;
  eo.curve_objects = options::parseIncreasingInts(run.curve_objects, "--curve-objects");
  eo.curve_views = options::parseIncreasingInts(run.curve_views, "--curve-views");
  eo.curve_repetitions = run.curve_repetitions;
  eo.curves = !run.no_curves;
  eo.curve_quick_grid = !run.curve_full_grid;
  eo.quick = run.quick;
  if (!run.real_mosd.empty()) {
    RealMosdOptions ro;
    ro.dir = run.real_mosd;
    ro.classes = parseRealClasses(run.real_classes);
    ro.validate();
    eo.real = ro;
  }
  TrainModelOptions m = run.model;
  m.quick = run.quick;
  eo.protocol = withModelOptions(run.protocol, m);
  if (!run.min_objects_given && !run.dataset.empty() && isWashingtonDataset(run.dataset))
    eo.protocol.split.min_objects = 6;
  if (!run.splits_given) eo.protocol.splits = run.quick ? 2 : 5;

  std::filesystem::create_directories(run.out);
  const auto [feat, peer_feat] = featureFiles(run, progress);
  const FeatureTable table = loadFeatureTable(feat);
  FeatureTable peers;
  if (!peer_feat.empty()) peers = loadFeatureTable(peer_feat);
  eo.checkpoint_dir = run.out + "/checkpoint";
  eo.checkpoint_phase_keys = categorizationPhaseKeys(run, feat, peer_feat);
  eo.checkpoint_key = eo.checkpoint_phase_keys.at("protocol");
  // Checkpoints written before per-phase keys (keyed over every option but --curve-grid) still
  // hold for the protocol and the real data, and for the curves when they were of the full grid.
  const std::string before = categorizationCheckpointKey(run, feat, peer_feat);
  eo.checkpoint_accepted_keys = {{"protocol", before}, {"real", before}};
  if (run.curve_full_grid) eo.checkpoint_accepted_keys["curves"] = before;
  const CategorizationExperimentResult r =
      runCategorizationExperiment(table, eo, peer_feat.empty() ? nullptr : &peers, progress);
  // Everything is computed: write the outputs, then drop the checkpoint.
  r.write(run.out, {{"features", feat},
                    {"peer_features", peer_feat},
                    {"quick", run.quick},
                    {"curve_grid", run.curve_full_grid ? "full" : "quick"},
                    {"mlp_bags", run.model.mlp_bags},
                    {"mlp_bag_fraction", run.model.mlp_bag_fraction}});
  std::filesystem::remove_all(eo.checkpoint_dir);
  return r;
}

}  // namespace mop::classify
