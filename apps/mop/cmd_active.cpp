// mop active learn|recognize: the chapter-3 pieces on their own — explore the objects and keep
// an object memory (sec. 3.4), then recognise one held object by turning it (sec. 3.5).

#include <algorithm>
#include <fstream>
#include <iostream>

#include "active_options.hpp"
#include "cli.hpp"
#include "info_kinds.hpp"
#include "mop/active/memory_database.hpp"
#include "mop/active/viz.hpp"
#include "mop/active/world.hpp"
#include "mop/core/error.hpp"
#include "mop/core/json.hpp"

namespace mop::cli {

namespace {

using namespace mop::active;

void registerLearn(CLI::App* group, const GlobalOptions& g) {
  struct Args {
    WorldArgs world;
    int views = 120;
    bool json = false;
    std::string out, memory;
  };
  auto a = std::make_shared<Args>();
  auto* learn = group->add_subcommand(
      "learn", "explore every object of the world (sec. 3.4) and write the object memory");
  addWorldOptions(learn, a->world);
  learn->add_option("--views", a->views, "exploration views per object")
      ->check(CLI::Range(5, 5000))
      ->capture_default_str();
  auto* out = learn->add_option("--out", a->out, "object memory file to write (JSON, replaced)");
  auto* db = learn->add_option(
      "--memory", a->memory,
      "object memory database (SQLite) to add the objects to, created when absent: each object "
      "is committed when it is learned, objects already in it are skipped (a rerun resumes)");
  out->excludes(db);
  learn->add_flag("--json", a->json, "print a summary as JSON on stdout");
  learn->callback([a, &g]() {
    if (a->out.empty() == a->memory.empty())
      throw UsageError("mop active learn: give exactly one of --out FILE.json or --memory FILE");
    const InHandWorld world(a->world.resolve());
    LearningOptions lo;
    lo.views = a->views;
    lo.seed = deriveSeed(world.options().seed, 10);
    Json j = world.describe();
    ObjectMemory memory;
    if (!a->memory.empty()) {
      lo.thumbnail_size = 64;
      MemoryDatabase db = MemoryDatabase::openForWriting(a->memory);
      const auto learned = learnWorldInto(world, lo, db, g.progress());
      j["learned"] = learned;
      memory = db.load();
      j["memory"] = a->memory;
      j["objects_in_memory"] = memory.size();
    } else {
      memory = learnWorld(world, lo, g.progress());
      memory.save(a->out);
      j["memory"] = a->out;
    }
    j["keyframes"] = memory.keyframeCount();
    j["feature_dim"] = memory.featureDim();
    j["likelihood_sigma"] = estimateObservationSpread(memory).rms;
    for (const auto& m : memory.objects()) j["keyframes_per_object"][m.name] = m.keyframes.size();
    if (a->json)
      printJson(j);
    else if (!a->memory.empty())
      std::cout << "learned " << j["learned"].size() << " objects; " << a->memory << " holds "
                << memory.size() << " objects, " << memory.keyframeCount() << " keyframes\n";
    else
      std::cout << "learned " << memory.size() << " objects, " << memory.keyframeCount()
                << " keyframes -> " << a->out << "\n";
  });
}

void registerExport(CLI::App* group) {
  struct Args {
    std::string memory, out;
  };
  auto a = std::make_shared<Args>();
  auto* ex = group->add_subcommand(
      "export", "write an object memory (database or JSON) as the JSON export format");
  ex->add_option("MEMORY", a->memory, "object memory written by mop active learn")->required();
  ex->add_option("--out", a->out, "JSON file to write")->required();
  ex->callback([a]() {
    const ObjectMemory memory = ObjectMemory::load(a->memory);  // IoError names the file
    memory.save(a->out);
    std::cout << "exported " << memory.size() << " objects, " << memory.keyframeCount()
              << " keyframes -> " << a->out << "\n";
  });
}

void registerRecognize(CLI::App* group) {
  struct Args {
    WorldArgs world;
    RecognizerArgs rec;
    std::string memory, object, recognizer = "pf", viz;
    bool random = false, boost = false, json = false;
    int iterations = 15;
    std::uint64_t trial_seed = 1;
  };
  auto a = std::make_shared<Args>();
  auto* rec = group->add_subcommand(
      "recognize", "put one object into the hand and recognise it by turning it (sec. 3.5)");
  rec->add_option("MEMORY", a->memory,
                  "object memory written by mop active learn (database or JSON)")
      ->required();
  addWorldOptions(rec, a->world);
  addRecognizerOptions(rec, a->rec);
  rec->add_option("--object", a->object, "the object to hold (name in the memory)")->required();
  rec->add_option("--recognizer", a->recognizer,
                  "pf: particle filter (sec. 3.5.1); knn: kNN on keyframes")
      ->check(CLI::IsMember({"pf", "knn"}))
      ->capture_default_str();
  rec->add_flag("--random", a->random, "random reachable views instead of planned ones");
  rec->add_flag("--boost", a->boost, "boosting by global appearance clusters (sec. 3.5.3)");
  rec->add_option("--iterations", a->iterations, "views after the first one")
      ->check(CLI::Range(1, 200))
      ->capture_default_str();
  rec->add_option("--trial-seed", a->trial_seed, "seed of the trial (start pose, noise)")
      ->capture_default_str();
  rec->add_option("--viz", a->viz,
                  "write one PNG per view into DIR: the eye's view, the planner's utility over the "
                  "reachable view sphere and the object probabilities (Fig. 41)");
  rec->add_flag("--json", a->json, "print the trial as JSON on stdout");
  rec->callback([a]() {
    const ObjectMemory memory = ObjectMemory::load(a->memory);  // IoError names the file
    const InHandWorld world(a->world.resolve());
    std::vector<std::string> mem_names;
    for (const auto& m : memory.objects()) mem_names.push_back(m.name);
    if (mem_names != world.names())
      throw DataError(a->memory +
                      ": its objects do not match the world given (learn and "
                      "recognize need the same --world/--set/--objects options)");
    const auto it = std::find(mem_names.begin(), mem_names.end(), a->object);
    if (it == mem_names.end()) throw UsageError("--object " + a->object + ": not in " + a->memory);
    const int object = static_cast<int>(it - mem_names.begin());
    ViewEstimateOptions vo;
    vo.region = world.region();
    const RecognitionModel model(memory, vo, {});
    TrialOptions to = a->rec.trial(a->recognizer, !a->random, a->boost, a->iterations);
    to.record_views = !a->viz.empty();
    const auto env = world.factory(0.0)();
    const TrialResult r = runTrial(model, *env, object, to, a->trial_seed);
    const TrialRecord record = trialRecord(r, mem_names, a->recognizer, !a->random, a->boost);
    const Json j = record.toJson();
    if (!a->viz.empty()) {
      writeTrialFigures(a->viz, r, mem_names, world.region());
      writeJsonFile(a->viz + "/trial.json", j);
    }
    if (a->json)
      printJson(j);
    else
      std::cout << record.summaryText();
  });
}

}  // namespace

Json describeObjectMemory(const std::string& path) { return describeMemoryFile(path); }

void registerActiveToolsCommand(CLI::App& app, const GlobalOptions& g) {
  auto* group = topCommand(app, "active");
  registerLearn(group, g);
  registerRecognize(group);
  registerExport(group);
}

}  // namespace mop::cli
