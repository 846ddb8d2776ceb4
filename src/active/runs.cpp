#include "mop/active/runs.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "mop/active/memory_database.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/rng.hpp"

namespace mop::active {
namespace {

// The run checked (an output folder is needed, before any work) with its --quick caps on the
// world and the exploration (the experiment's own caps on trials and iterations are applied by
// the caller).
ExperimentRun prepared(ExperimentRun run) {
  if (run.out.empty()) throw InvalidArgument("--out: an output directory is required");
  if (!run.quick) return run;
  const bool sim = run.world.kind == "sim";
  run.world.objects = std::min(run.world.objects, sim ? 4 : 8);
  run.views = std::min(run.views, sim ? 30 : 60);
  return run;
}

// Exploration with `views` per object, seeded from the world's seed (stream 10).
LearningOptions learningOptions(const InHandWorld& world, int views) {
  LearningOptions lo;
  lo.views = views;
  lo.seed = deriveSeed(world.options().seed, 10);
  return lo;
}

ObjectMemory learnFor(const InHandWorld& world, const ExperimentRun& run,
                      const ProgressOptions& progress) {
  return learnWorld(world, learningOptions(world, run.views), progress);
}

// The output folder, created, and the path of `name` in it.
std::string outputIn(const ExperimentRun& run, const std::string& name) {
  std::filesystem::create_directories(run.out);
  return (std::filesystem::path(run.out) / name).string();
}

}  // namespace

ActiveExperimentResult runActiveExperimentRun(const ExperimentRun& given,
                                              const std::vector<std::string>& conditions,
                                              const ProgressOptions& progress) {
  ExperimentRun run = prepared(given);
  if (run.quick) {
    run.trials = std::min(run.trials, 2);
    run.iterations = std::min(run.iterations, 8);
  }
  const InHandWorld world(run.world);
  const ObjectMemory memory = learnFor(world, run, progress);
  ActiveExperimentOptions eo = experimentOptions(run.recognizer, run.trials, run.iterations);
  eo.conditions = conditions;
  eo.seed = deriveSeed(world.options().seed, 20);
  const ActiveExperimentResult r = runActiveExperiment(world, memory, eo, progress);
  writeJsonFile(outputIn(run, "active.json"), r.toJson());
  writeTextAtomic(outputIn(run, "active_accuracy.csv"), r.curveCsv(false));
  writeTextAtomic(outputIn(run, "active_entropy.csv"), r.curveCsv(true));
  return r;
}

RotationExperimentResult runRotationExperimentRun(const ExperimentRun& given,
                                                  const std::vector<double>& offsets_deg,
                                                  const ProgressOptions& progress) {
  ExperimentRun run = prepared(given);
  RotationExperimentOptions ro;
  ro.offsets_deg = offsets_deg;
  if (run.quick) {
    run.trials = 1;
    run.iterations = std::min(run.iterations, 6);
    ro.offsets_deg = {-30, 0, 60};
  }
  const InHandWorld world(run.world);
  const ObjectMemory memory = learnFor(world, run, progress);
  ro.trials = experimentOptions(run.recognizer, run.trials, run.iterations);
  ro.trials.seed = deriveSeed(world.options().seed, 30);
  const RotationExperimentResult r = runRotationExperiment(world, memory, ro, progress);
  writeJsonFile(outputIn(run, "rotation.json"), r.toJson());
  writeTextAtomic(outputIn(run, "rotation.csv"), r.csv());
  return r;
}

VtmExperimentResult runVtmExperimentRun(const ExperimentRun& given,
                                        const std::vector<double>& offsets_deg,
                                        bool thresholds_from_memory,
                                        const ProgressOptions& progress) {
  ExperimentRun run = prepared(given);
  if (run.quick) run.trials = 2;
  const InHandWorld world(run.world);
  const ObjectMemory memory = learnFor(world, run, progress);
  VtmExperimentOptions vo;
  vo.trials_per_object = run.trials;
  vo.offsets_deg = offsets_deg;
  vo.seed = world.options().seed;
  vo.thresholds_from_memory = thresholds_from_memory;
  const VtmExperimentResult r = runVtmExperiment(world, memory, vo, progress);
  writeJsonFile(outputIn(run, "vtm.json"), r.toJson());
  return r;
}

Json runLearn(const LearnRun& run, const ProgressOptions& progress) {
  if (run.out.empty() == run.memory.empty())
    throw InvalidArgument("mop active learn: give exactly one of --out FILE.json or --memory FILE");
  const InHandWorld world(run.world);
  LearningOptions lo = learningOptions(world, run.views);
  Json j = world.describe();
  ObjectMemory memory;
  if (!run.memory.empty()) {
    lo.thumbnail_size = 64;
    MemoryDatabase db = MemoryDatabase::openForWriting(run.memory);
    j["learned"] = learnWorldInto(world, lo, db, progress);
    memory = db.load();
    j["memory"] = run.memory;
    j["objects_in_memory"] = memory.size();
  } else {
    memory = learnWorld(world, lo, progress);
    memory.save(run.out);
    j["memory"] = run.out;
  }
  j["keyframes"] = memory.keyframeCount();
  j["feature_dim"] = memory.featureDim();
  j["likelihood_sigma"] = estimateObservationSpread(memory).rms;
  for (const auto& m : memory.objects()) j["keyframes_per_object"][m.name] = m.keyframes.size();
  return j;
}

std::string learnSummaryText(const Json& j) {
  std::ostringstream s;
  if (j.contains("learned"))
    s << "learned " << j["learned"].size() << " objects; " << j["memory"].get<std::string>()
      << " holds " << j["objects_in_memory"].get<std::size_t>() << " objects, "
      << j["keyframes"].get<std::size_t>() << " keyframes\n";
  else
    s << "learned " << j["keyframes_per_object"].size() << " objects, "
      << j["keyframes"].get<std::size_t>() << " keyframes -> " << j["memory"].get<std::string>()
      << "\n";
  return s.str();
}

TrialRecord runRecognize(const RecognizeRun& run) {
  const ObjectMemory memory = ObjectMemory::load(run.memory);  // IoError names the file
  const InHandWorld world(run.world);
  std::vector<std::string> names;
  for (const auto& m : memory.objects()) names.push_back(m.name);
  if (names != world.names())
    throw DataError(run.memory +
                    ": its objects do not match the world given (learn and recognize need the "
                    "same --world/--set/--objects options)");
  const auto it = std::find(names.begin(), names.end(), run.object);
  if (it == names.end()) throw InvalidArgument("--object " + run.object + ": not in " + run.memory);
  ViewEstimateOptions vo;
  vo.region = world.region();
  const RecognitionModel model(memory, vo, {});
  TrialOptions to = run.recognizer.trial(run.method, !run.random, run.boost, run.iterations);
  to.record_views = !run.viz.empty();
  const auto env = world.factory(0.0)();
  const TrialResult r =
      runTrial(model, *env, static_cast<int>(it - names.begin()), to, run.trial_seed);
  const TrialRecord record = trialRecord(r, names, run.method, !run.random, run.boost);
  if (!run.viz.empty()) {
    writeTrialFigures(run.viz, r, names, world.region());
    writeJsonFile(run.viz + "/trial.json", record.toJson());
  }
  return record;
}

}  // namespace mop::active
