// In-hand worlds and the experiments of chapter 3 (sec. 3.2.5, 3.6) as library functions.

#include "mop/active/world.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "mop/active/view_estimate_map.hpp"
#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/sim/inhand_presets.hpp"

namespace mop::active {

void WorldOptions::validate() const {
  requireField(kind == "box" || kind == "sim", "WorldOptions.kind", kind, "must be box or sim");
  requireField(objects >= 1, "WorldOptions.objects", objects, "must be >= 1");
  requireField(palette >= 2, "WorldOptions.palette", palette, "must be >= 2");
  requireField(noise >= 0 && noise <= 1, "WorldOptions.noise", noise, "must be in [0, 1]");
  requireField(encoder_noise_deg >= 0 && encoder_noise_deg <= 10, "WorldOptions.encoder_noise_deg",
               encoder_noise_deg, "must be in [0, 10] [deg]");
  requireField(table_samples >= 100, "WorldOptions.table_samples", table_samples, "must be >= 100");
  requireField(segmenter == "extended" || segmenter == "self-model", "WorldOptions.segmenter",
               segmenter, "must be extended or self-model");
  if (region) region->validate();
}

ViewRegion defaultRegionOfSet(const std::string& set) {
  ViewRegion r;
  if (set == "office8" || set == "teaboxes" || set == "brown-cups") r.theta_min = deg2rad(20);
  return r;
}

InHandWorld::InHandWorld(const WorldOptions& options) : options_(options) {
  options_.validate();
  if (options_.kind == "box") {
    region_ = options_.region.value_or(ViewRegion{});
    box_ = std::make_unique<BoxWorld>(options_.objects, options_.palette, options_.seed);
    for (int o = 0; o < options_.objects; ++o) names_.push_back("box" + std::to_string(o));
    return;
  }
  set_ = std::make_shared<sim::ObjectSet>(sim::loadInHandSet(options_.set));
  if (static_cast<int>(set_->objects.size()) > options_.objects)
    set_->objects.resize(static_cast<std::size_t>(options_.objects));
  for (const auto& o : set_->objects) names_.push_back(o.name);
  region_ = options_.region.value_or(defaultRegionOfSet(set_->name));
  sim_options_.segment = !options_.truth_mask;
  sim_options_.extended_segmentation = options_.segmenter == "extended";
  sim_options_.encoder_noise_deg = options_.encoder_noise_deg;
  sim_options_.table_samples = options_.table_samples;
  sim_options_.region = region_;
  sim_options_.validate();
}

EnvironmentFactory InHandWorld::factory(double grasp_deg) const {
  if (box_) {
    const BoxWorld* b = box_.get();
    const double n = options_.noise, rad = deg2rad(grasp_deg);
    const ViewRegion r = region_;
    return [b, n, rad, r]() { return std::make_unique<BoxWorldEnvironment>(*b, r, n, rad); };
  }
  SimEnvironmentOptions o = sim_options_;
  o.grasp_rotation_deg = Eigen::Vector3d(0, 0, grasp_deg);
  std::shared_ptr<const sim::ObjectSet> s = set_;
  return [s, o]() { return std::make_unique<SimInHandEnvironment>(*s, o); };
}

Json InHandWorld::describe() const {
  Json j = {{"world", options_.kind},
            {"objects", names_.size()},
            {"object_names", names_},
            {"region_deg",
             {rad2deg(region_.theta_min), rad2deg(region_.theta_max), rad2deg(region_.phi_min),
              rad2deg(region_.phi_max)}}};
  if (set_)
    j["sim"] = {{"set", set_->name},
                {"segmented", sim_options_.segment},
                {"segmenter", sim_options_.segment ? options_.segmenter : "truth-mask"},
                {"encoder_noise_deg", sim_options_.encoder_noise_deg},
                {"histogram_bins", sim_options_.histogram_bins},
                {"sqrt_histogram", sim_options_.sqrt_histogram}};
  return j;
}

ObjectMemory learnWorld(const InHandWorld& world, const LearningOptions& options,
                        const ProgressOptions& progress) {
  LearningOptions lo = options;
  lo.exploration.region = world.region();
  return learnObjects(world.factory(0.0), world.names(), lo, progress);
}

std::vector<std::string> learnWorldInto(const InHandWorld& world, const LearningOptions& options,
                                        MemoryDatabase& memory, const ProgressOptions& progress) {
  LearningOptions lo = options;
  lo.exploration.region = world.region();
  const std::vector<std::string> have = memory.objectNames();
  std::vector<int> todo;
  for (std::size_t o = 0; o < world.names().size(); ++o)
    if (std::find(have.begin(), have.end(), world.names()[o]) == have.end())
      todo.push_back(static_cast<int>(o));
  ViewEstimateOptions vo;
  vo.region = world.region();
  std::vector<std::string> learned;
  learnObjectsInOrder(
      world.factory(0.0), world.names(), todo, lo,
      [&](int o, ObjectModel&& m) {
        memory.add(m, vo);
        learned.push_back(world.names()[static_cast<std::size_t>(o)]);
      },
      progress);
  return learned;
}

namespace {

// The world's description inside a result document: every field but the result's own, with the
// object names it must carry.
Json worldOf(const Json& j, std::initializer_list<const char*> result_fields,
             std::vector<std::string>& names, const std::string& where) {
  Json world = j;
  for (const char* k : result_fields) world.erase(k);
  requireJson<std::string>(world, "world", where);
  names = requireJson<std::vector<std::string>>(world, "object_names", where);
  if (names.empty()) throw IoError(where, "field 'object_names': no objects");
  return world;
}

// The format, version and experiment name of a result document of `mop experiment <expected>`.
void requireExperiment(const Json& j, const char* format, const std::string& expected,
                       const std::string& where) {
  requireResultFormat(j, format, kExperimentResultVersion, where,
                      "mop experiment " + expected + " --out DIR");
  const std::string exp = requireJson<std::string>(j, "experiment", where);
  if (exp != expected)
    throw IoError(where, "field 'experiment' is '" + exp + "', expected '" + expected + "'");
}

std::vector<Condition> selectConditions(const ActiveExperimentOptions& o, bool boosting_too) {
  std::vector<Condition> all = dissertationConditions(o.iterations, o.filter, o.planner);
  std::vector<Condition> out;
  for (auto& c : all) {
    c.trial.knn_k = o.knn_k;
    c.trial.stop_entropy = o.stop_entropy;
    c.trial.boost_views = o.boost_views;
    const bool wanted = o.conditions.empty() ? (boosting_too || !c.trial.boosting)
                                             : std::find(o.conditions.begin(), o.conditions.end(),
                                                         c.name) != o.conditions.end();
    if (wanted) out.push_back(c);
  }
  for (const auto& n : o.conditions)
    if (std::none_of(all.begin(), all.end(), [&](const Condition& c) { return c.name == n; }))
      throw InvalidArgument("condition '" + n + "': not one of pf|knn + planned|random [+boost]");
  return out;
}

ViewEstimateOptions mapOptions(const InHandWorld& world) {
  ViewEstimateOptions vo;
  vo.region = world.region();
  return vo;
}

}  // namespace

void ActiveExperimentOptions::validate() const {
  requireField(trials_per_object >= 1, "ActiveExperimentOptions.trials_per_object",
               trials_per_object, "must be >= 1");
  requireField(iterations >= 1, "ActiveExperimentOptions.iterations", iterations, "must be >= 1");
  requireField(knn_k >= 1, "ActiveExperimentOptions.knn_k", knn_k, "must be >= 1");
  requireField(boost_views >= 0, "ActiveExperimentOptions.boost_views", boost_views,
               "must be >= 0 (0: every view)");
  requireField(stop_entropy >= 0, "ActiveExperimentOptions.stop_entropy", stop_entropy,
               "must be >= 0");
  filter.validate();
  planner.validate();
}

Json ActiveExperimentResult::toJson() const {
  Json j = world;
  j.update({{"format", kActiveResultFormat},
            {"version", kExperimentResultVersion},
            {"experiment", "active"},
            {"keyframes", keyframes},
            {"likelihood_sigma", likelihood_sigma},
            {"tail_dof", tail_dof},
            {"revisit_angle_deg", revisit_angle_deg},
            {"outside_margin_deg", outside_margin_deg},
            {"trials_per_object", trials_per_object},
            {"iterations", iterations},
            {"conditions", Json::array()}});
  for (const auto& c : conditions) j["conditions"].push_back(active::toJson(c, names));
  return j;
}

ActiveExperimentResult ActiveExperimentResult::fromJson(const Json& j, const std::string& where) {
  requireExperiment(j, kActiveResultFormat, "active", where);
  ActiveExperimentResult r;
  r.world = worldOf(
      j,
      {"format", "version", "experiment", "keyframes", "likelihood_sigma", "tail_dof",
       "revisit_angle_deg", "outside_margin_deg", "trials_per_object", "iterations", "conditions"},
      r.names, where);
  r.keyframes = requireJson<std::size_t>(j, "keyframes", where);
  r.likelihood_sigma = requireJson<double>(j, "likelihood_sigma", where);
  r.tail_dof = requireJson<double>(j, "tail_dof", where);
  r.revisit_angle_deg = requireJson<double>(j, "revisit_angle_deg", where);
  r.outside_margin_deg = requireJson<double>(j, "outside_margin_deg", where);
  r.trials_per_object = requireJson<int>(j, "trials_per_object", where);
  r.iterations = requireJson<int>(j, "iterations", where);
  if (r.trials_per_object < 1) throw IoError(where, "field 'trials_per_object': must be >= 1");
  if (!j.contains("conditions") || !j.at("conditions").is_array() || j.at("conditions").empty())
    throw IoError(where, "field 'conditions': expected a non-empty array");
  const Json& conds = j.at("conditions");
  const std::size_t trials = r.names.size() * static_cast<std::size_t>(r.trials_per_object);
  for (std::size_t i = 0; i < conds.size(); ++i) {
    const std::string w = where + ": conditions[" + std::to_string(i) + "]";
    r.conditions.push_back(conditionResultFromJson(conds[i], r.names.size(), w));
    const ConditionResult& c = r.conditions.back();
    if (c.accuracy.size() != r.conditions.front().accuracy.size())
      throw IoError(w, "conditions have different iteration counts");
    if (c.viewpoints.size() != trials)
      throw IoError(w, std::to_string(c.viewpoints.size()) +
                           " trials of viewpoints, expected objects × trials_per_object = " +
                           std::to_string(trials));
  }
  return r;
}

std::string ActiveExperimentResult::curveCsv(bool entropy) const {
  std::string s = "iteration";
  for (const auto& r : conditions) s += "," + r.name;
  s += "\n";
  const std::size_t n = conditions.empty() ? 0 : conditions[0].accuracy.size();
  for (std::size_t i = 0; i < n; ++i) {
    s += std::to_string(i);
    for (const auto& r : conditions)
      s += "," + std::to_string(entropy ? r.mean_entropy[i] : r.accuracy[i]);
    s += "\n";
  }
  return s;
}

Json ActiveExperimentResult::summaryJson(const std::string& world_kind) const {
  Json summary = {{"world", world_kind},      {"objects", names.size()},
                  {"keyframes", keyframes},   {"likelihood_sigma", likelihood_sigma},
                  {"tail_dof", tail_dof},     {"trials_per_object", trials_per_object},
                  {"iterations", iterations}, {"conditions", Json::object()}};
  for (const auto& c : conditions)
    summary["conditions"][c.name] = {{"final_accuracy", c.accuracy.back()},
                                     {"final_entropy", c.mean_entropy.back()},
                                     {"final_log_loss", c.log_loss.back()},
                                     {"accuracy", c.accuracy},
                                     {"calibration",
                                      {{"confident_trials", c.calibration.confident_trials},
                                       {"confident_accuracy", c.calibration.confident_accuracy}}}};
  return summary;
}

std::string ActiveExperimentResult::summaryText() const {
  std::ostringstream s;
  for (const auto& c : conditions)
    s << c.name << ": accuracy after " << iterations << " iterations " << c.accuracy.back()
      << ", entropy " << c.mean_entropy.back() << ", log loss " << c.log_loss.back()
      << " (confident " << c.calibration.confident_trials << " trials, "
      << c.calibration.confident_accuracy << " right)\n";
  return s.str();
}

ActiveExperimentOptions experimentOptions(const RecognizerSettings& r, int trials, int iterations) {
  ActiveExperimentOptions o;
  o.trials_per_object = trials;
  o.iterations = iterations;
  o.filter = r.filter();
  o.planner = r.planner();
  o.knn_k = r.knn_k;
  o.stop_entropy = r.stop_entropy;
  o.boost_views = r.boost_views;
  return o;
}

Json RotationExperimentResult::summaryJson(const std::string& world_kind) const {
  return {{"world", world_kind},
          {"objects", names.size()},
          {"offsets_deg", offsets_deg},
          {"conditions", toJson()["conditions"]}};
}

std::string VtmExperimentResult::summaryText() const {
  std::ostringstream s;
  for (const auto& o : offsets)
    s << "offset " << o.offset_deg << " deg: accuracy " << o.accuracy << "\n";
  return s.str();
}

ActiveExperimentResult runActiveExperiment(const InHandWorld& world, const ObjectMemory& memory,
                                           const ActiveExperimentOptions& options,
                                           const ProgressOptions& progress) {
  options.validate();
  const RecognitionModel model(memory, mapOptions(world), {});
  RecognitionExperimentOptions eo;
  eo.trials_per_object = options.trials_per_object;
  eo.seed = options.seed;
  ActiveExperimentResult r;
  r.world = world.describe();
  r.names = world.names();
  r.keyframes = memory.keyframeCount();
  const ParticleFilter probe(model.map, options.filter);
  r.likelihood_sigma = probe.sigma();
  r.tail_dof = probe.tailDof();
  r.revisit_angle_deg = rad2deg(options.planner.revisit_angle);
  r.outside_margin_deg = rad2deg(options.filter.outside_margin);
  r.trials_per_object = options.trials_per_object;
  r.iterations = options.iterations;
  r.conditions = runRecognitionExperiment(model, world.factory(0.0),
                                          selectConditions(options, true), eo, progress);
  return r;
}

void RotationExperimentOptions::validate() const {
  trials.validate();
  requireField(!offsets_deg.empty(), "RotationExperimentOptions.offsets_deg", "[]",
               "must not be empty");
}

Json RotationExperimentResult::toJson() const {
  Json j = world;
  Json acc = Json::object(), cal = Json::object();
  for (const auto& [name, a] : accuracy) acc[name] = a;
  for (const auto& [name, cs] : calibration) {
    cal[name] = Json::array();
    for (const auto& c : cs) cal[name].push_back(active::toJson(c));
  }
  j.update({{"format", kRotationResultFormat},
            {"version", kExperimentResultVersion},
            {"experiment", "rotation"},
            {"offsets_deg", offsets_deg},
            {"conditions", acc},
            {"calibration", cal}});
  return j;
}

RotationExperimentResult RotationExperimentResult::fromJson(const Json& j,
                                                            const std::string& where) {
  requireExperiment(j, kRotationResultFormat, "rotation", where);
  RotationExperimentResult r;
  r.world =
      worldOf(j, {"format", "version", "experiment", "offsets_deg", "conditions", "calibration"},
              r.names, where);
  r.offsets_deg = requireJson<std::vector<double>>(j, "offsets_deg", where);
  if (!j.contains("conditions") || !j.at("conditions").is_object() || j.at("conditions").empty())
    throw IoError(where, "field 'conditions': expected a non-empty object");
  if (r.offsets_deg.empty()) throw IoError(where, "field 'offsets_deg': no offsets");
  const Json& cal = j.contains("calibration") ? j.at("calibration") : Json::object();
  if (!cal.is_object()) throw IoError(where, "field 'calibration': expected an object");
  for (const auto& [name, v] : j.at("conditions").items()) {
    const std::string w = where + ": conditions." + name;
    std::vector<double> acc = requireJson<std::vector<double>>(j.at("conditions"), name, where);
    if (acc.size() != r.offsets_deg.size())
      throw IoError(
          w, "expected " + std::to_string(r.offsets_deg.size()) + " accuracies (one per offset)");
    r.accuracy.push_back({name, std::move(acc)});
    std::vector<Calibration> cs;
    if (cal.contains(name)) {
      const Json& a = cal.at(name);
      if (!a.is_array() || a.size() != r.offsets_deg.size())
        throw IoError(where + ": calibration." + name, "expected one calibration per offset");
      for (std::size_t i = 0; i < a.size(); ++i)
        cs.push_back(calibrationFromJson(
            a[i], where + ": calibration." + name + "[" + std::to_string(i) + "]"));
    }
    r.calibration.push_back({name, std::move(cs)});
  }
  return r;
}

std::string RotationExperimentResult::csv() const {
  std::ostringstream s;
  s << "offset_deg";
  for (const auto& c : accuracy) s << "," << c.first;
  s << "\n";
  for (std::size_t i = 0; i < offsets_deg.size(); ++i) {
    s << offsets_deg[i];
    for (const auto& c : accuracy) s << "," << c.second[i];
    s << "\n";
  }
  return s.str();
}

RotationExperimentResult runRotationExperiment(const InHandWorld& world, const ObjectMemory& memory,
                                               const RotationExperimentOptions& options,
                                               const ProgressOptions& progress) {
  options.validate();
  const RecognitionModel model(memory, mapOptions(world), {});
  const std::vector<Condition> conds = selectConditions(options.trials, false);
  RotationExperimentResult r;
  r.world = world.describe();
  r.names = world.names();
  r.offsets_deg = options.offsets_deg;
  for (const auto& c : conds) {
    r.accuracy.push_back({c.name, {}});
    r.calibration.push_back({c.name, {}});
  }
  for (double off : options.offsets_deg) {
    RecognitionExperimentOptions eo;
    eo.trials_per_object = options.trials.trials_per_object;
    eo.seed = options.trials.seed;
    const auto rs = runRecognitionExperiment(model, world.factory(off), conds, eo, progress);
    for (std::size_t c = 0; c < rs.size(); ++c) {
      r.accuracy[c].second.push_back(rs[c].accuracy.back());
      r.calibration[c].second.push_back(rs[c].calibration);
    }
  }
  return r;
}

void VtmExperimentOptions::validate() const {
  requireField(trials_per_object >= 1, "VtmExperimentOptions.trials_per_object", trials_per_object,
               "must be >= 1");
  requireField(!offsets_deg.empty(), "VtmExperimentOptions.offsets_deg", "[]", "must not be empty");
  vtm.validate();
}

Json VtmExperimentResult::toJson() const {
  Json j = world;
  Json offs = Json::array();
  for (const auto& o : offsets)
    offs.push_back({{"offset_deg", o.offset_deg},
                    {"accuracy", o.accuracy},
                    {"confusion", mop::toJson(o.confusion)}});
  j.update({{"format", kVtmResultFormat},
            {"version", kExperimentResultVersion},
            {"experiment", "vtm"},
            {"match_threshold", match_threshold},
            {"verify_threshold", verify_threshold},
            {"offsets", offs}});
  return j;
}

VtmExperimentResult VtmExperimentResult::fromJson(const Json& j, const std::string& where) {
  requireExperiment(j, kVtmResultFormat, "vtm", where);
  VtmExperimentResult r;
  r.world = worldOf(
      j, {"format", "version", "experiment", "match_threshold", "verify_threshold", "offsets"},
      r.names, where);
  r.match_threshold = requireJson<double>(j, "match_threshold", where);
  r.verify_threshold = requireJson<double>(j, "verify_threshold", where);
  if (!j.contains("offsets") || !j.at("offsets").is_array() || j.at("offsets").empty())
    throw IoError(where, "field 'offsets': expected a non-empty array");
  const auto k = static_cast<Eigen::Index>(r.names.size());
  const Json& offs = j.at("offsets");
  for (std::size_t i = 0; i < offs.size(); ++i) {
    const std::string w = where + ": offsets[" + std::to_string(i) + "]";
    Offset o;
    o.offset_deg = requireJson<double>(offs[i], "offset_deg", w);
    o.accuracy = requireJson<double>(offs[i], "accuracy", w);
    if (!offs[i].contains("confusion")) throw IoError(w, "missing field 'confusion'");
    o.confusion = countMatrixFromJson(offs[i].at("confusion"), k, k + 1, w + ".confusion");
    r.offsets.push_back(std::move(o));
  }
  return r;
}

VtmOptions vtmThresholdsFromMemory(const VtmOptions& base, const ObjectMemory& memory) {
  std::vector<float> d =
      estimateMixtureSpread(memory, ViewEstimateOptions{}.neighbourhood).distances;
  if (d.empty()) return base;
  const std::size_t k = std::min(d.size() - 1, static_cast<std::size_t>(0.95 * d.size()));
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(k), d.end());
  const double q95 = d[k];
  if (!(q95 > 0)) return base;
  VtmOptions o = base;
  o.match_threshold = base.match_threshold * q95 / kBoxWorldSpreadQ95;
  o.verify_threshold = base.verify_threshold * q95 / kBoxWorldSpreadQ95;
  return o;
}

VtmExperimentResult runVtmExperiment(const InHandWorld& world, const ObjectMemory& memory,
                                     const VtmExperimentOptions& options_in,
                                     const ProgressOptions& progress) {
  options_in.validate();
  VtmExperimentOptions options = options_in;
  if (options.thresholds_from_memory) options.vtm = vtmThresholdsFromMemory(options.vtm, memory);
  std::vector<ViewTransitionMap> maps;
  for (const auto& m : memory.objects()) maps.emplace_back(m);
  VtmExperimentResult r;
  r.match_threshold = options.vtm.match_threshold;
  r.verify_threshold = options.vtm.verify_threshold;
  r.world = world.describe();
  r.names = world.names();
  const int K = static_cast<int>(r.names.size());
  const int T = options.trials_per_object;
  for (double off : options.offsets_deg) {
    std::vector<int> decision(static_cast<std::size_t>(K) * T, -1);
    Progress bar("VTM trials, offset " + std::to_string(static_cast<int>(off)) + " deg",
                 decision.size(), progress);
    parallelWithEnvironments(world.factory(off), static_cast<long>(decision.size()), bar,
                             [&](InHandEnvironment& env, long n) {
                               const int o = static_cast<int>(n / T), t = static_cast<int>(n % T);
                               decision[n] = runVtmTrial(maps, env, o, options.vtm,
                                                         deriveSeed(options.seed, 1000 * o + t))
                                                 .decision;
                             });
    VtmExperimentResult::Offset res;
    res.offset_deg = off;
    res.confusion = Eigen::MatrixXi::Zero(K, K + 1);
    int correct = 0;
    for (int o = 0; o < K; ++o)
      for (int t = 0; t < T; ++t) {
        const int d = decision[static_cast<std::size_t>(o) * T + t];
        res.confusion(o, d < 0 ? K : d) += 1;
        correct += d == o ? 1 : 0;
      }
    res.accuracy = static_cast<double>(correct) / (K * T);
    r.offsets.push_back(std::move(res));
  }
  return r;
}

}  // namespace mop::active
