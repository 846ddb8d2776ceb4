// mop experiment active|vtm|rotation: the evaluations of chapter 3 (sec. 3.2.5, 3.6).
// The in-hand world is either the analytic box world (--world box, mop::active::BoxWorld: boxes
// with coloured sides, single views ambiguous as in the dissertation's boxes24 set) or the
// rendered iCub rig (--world sim --set PRESET, mop::active::SimInHandEnvironment: rendered eye
// images, in-hand segmentation, colour histograms, noisy proprioception).

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "mop/active/box_world.hpp"
#include "mop/active/experiment.hpp"
#include "mop/active/sim_environment.hpp"
#include "mop/sim/inhand_presets.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"

namespace mop::cli {

namespace {

using namespace mop::active;

struct WorldArgs {
  std::string world = "box";
  int objects = 24;
  int palette = 6;
  double noise = 0.01;
  std::uint64_t seed = 1;
  // --world sim
  std::string set = "office8";
  bool truth_mask = false;
  double encoder_noise_deg = 0.5;
  std::size_t table_samples = 20000;
};

void addWorldOptions(CLI::App* cmd, WorldArgs& w) {
  cmd->add_option("--world", w.world,
                  "box: analytic coloured boxes; sim: the rendered iCub rig with a preset set")
      ->check(CLI::IsMember({"box", "sim"}))->capture_default_str();
  cmd->add_option("--objects", w.objects, "box: number of boxes; sim: at most this many objects of the set")
      ->check(CLI::Range(2, 2000))->capture_default_str();
  cmd->add_option("--palette", w.palette, "box: number of side colours")
      ->check(CLI::Range(2, 64))->capture_default_str();
  cmd->add_option("--noise", w.noise, "box: observation noise (std. dev. per histogram bin)")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  cmd->add_option("--set", w.set, "sim: in-hand preset (boxes24, cups-dots, brown-cups, teaboxes, office8)")
      ->capture_default_str();
  cmd->add_flag("--truth-mask", w.truth_mask,
                "sim: describe the renderer's object mask instead of segmenting the eye image");
  cmd->add_option("--encoder-noise", w.encoder_noise_deg, "sim: joint encoder noise [deg]")
      ->check(CLI::Range(0.0, 10.0))->capture_default_str();
  cmd->add_option("--table-samples", w.table_samples, "sim: joint samples of each viewpoint table")
      ->check(CLI::Range(std::size_t{100}, std::size_t{10000000}))->capture_default_str();
  cmd->add_option("--seed", w.seed, "seed of the world, the learning and the trials")
      ->capture_default_str();
}

// An in-hand world: object names and a factory of environments (one per worker thread), with
// the object rotated in the hand by a grasp offset about the hand's z axis [deg].
struct World {
  std::string kind;
  std::vector<std::string> names;
  std::unique_ptr<BoxWorld> box;  // --world box
  sim::ObjectSet set;             // --world sim
  SimEnvironmentOptions sim_options;
  double noise = 0;

  EnvironmentFactory factory(double grasp_deg) const {
    if (kind == "box") {
      const BoxWorld* b = box.get();
      const double n = noise, rad = deg2rad(grasp_deg);
      return [b, n, rad]() { return std::make_unique<BoxWorldEnvironment>(*b, ViewRegion{}, n, rad); };
    }
    SimEnvironmentOptions o = sim_options;
    o.grasp_rotation_deg = Eigen::Vector3d(0, 0, grasp_deg);
    const sim::ObjectSet* s = &set;
    return [s, o]() { return std::make_unique<SimInHandEnvironment>(*s, o); };
  }
  Json describe() const {
    Json j = {{"world", kind}, {"objects", names.size()}, {"object_names", names}};
    if (kind == "sim")
      j["sim"] = {{"set", set.name}, {"segmented", sim_options.segment},
                  {"encoder_noise_deg", sim_options.encoder_noise_deg},
                  {"histogram_bins", sim_options.histogram_bins}};
    return j;
  }
};

World makeWorld(const WorldArgs& w) {
  World world;
  world.kind = w.world;
  world.noise = w.noise;
  if (w.world == "box") {
    world.box = std::make_unique<BoxWorld>(w.objects, w.palette, w.seed);
    for (int o = 0; o < w.objects; ++o) world.names.push_back("box" + std::to_string(o));
    return world;
  }
  world.set = sim::loadInHandPreset(w.set);  // InvalidArgument listing the presets
  if (static_cast<int>(world.set.objects.size()) > w.objects) world.set.objects.resize(static_cast<std::size_t>(w.objects));
  for (const auto& o : world.set.objects) world.names.push_back(o.name);
  world.sim_options.segment = !w.truth_mask;
  world.sim_options.encoder_noise_deg = w.encoder_noise_deg;
  world.sim_options.table_samples = w.table_samples;
  world.sim_options.validate();
  return world;
}

// --quick: fewer objects (rendering makes the sim world the slow one) and exploration views.
void capQuickObjects(WorldArgs& w) { w.objects = std::min(w.objects, w.world == "sim" ? 4 : 8); }
int quickViews(const WorldArgs& w) { return w.world == "sim" ? 30 : 60; }

struct Learned {
  World world;
  ObjectMemory memory;
  const std::vector<std::string>& names() const { return world.names; }
};

Learned learnWorld(const WorldArgs& w, const GlobalOptions& g, int views) {
  Learned l;
  l.world = makeWorld(w);
  LearningOptions lo;
  lo.views = views;
  lo.seed = deriveSeed(w.seed, 10);
  l.memory = learnObjects(l.world.factory(0.0), l.world.names, lo, g.progress());
  return l;
}

std::string csvOf(const std::vector<ConditionResult>& rs, bool entropy) {
  std::ostringstream s;
  s << "iteration";
  for (const auto& r : rs) s << "," << r.name;
  s << "\n";
  const std::size_t n = rs.empty() ? 0 : rs[0].accuracy.size();
  for (std::size_t i = 0; i < n; ++i) {
    s << i;
    for (const auto& r : rs) s << "," << (entropy ? r.mean_entropy[i] : r.accuracy[i]);
    s << "\n";
  }
  return s.str();
}

void registerActive(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = experimentCommand(app)->add_subcommand(
      "active", "recognition by turning the object: particle filter vs kNN, planned vs random "
                "views, with and without boosting (sec. 3.6.1)");
  struct Args {
    WorldArgs world;
    int trials = 10, iterations = 15, views = 120;
    bool quick = false, json = false;
    std::string out;
  };
  auto a = std::make_shared<Args>();
  addWorldOptions(cmd, a->world);
  cmd->add_option("--trials", a->trials, "trials per object and condition")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--iterations", a->iterations, "views after the first one")->check(CLI::Range(1, 200))->capture_default_str();
  cmd->add_option("--views", a->views, "exploration views per object when learning")->check(CLI::Range(5, 5000))->capture_default_str();
  cmd->add_flag("--quick", a->quick, "8 objects, 2 trials, 8 iterations (for tests)");
  cmd->add_flag("--json", a->json, "print the summary as JSON on stdout");
  cmd->add_option("--out", a->out, "output directory")->required();
  cmd->callback([a, &g]() {
    Args args = *a;
    if (args.quick) {
      capQuickObjects(args.world);
      args.trials = std::min(args.trials, 2);
      args.iterations = std::min(args.iterations, 8);
      args.views = std::min(args.views, quickViews(args.world));
    }
    const Learned l = learnWorld(args.world, g, args.views);
    const RecognitionModel model(l.memory, {}, {});
    RecognitionExperimentOptions eo;
    eo.trials_per_object = args.trials;
    eo.seed = deriveSeed(args.world.seed, 20);
    const auto results = runRecognitionExperiment(
        model, l.world.factory(0.0), dissertationConditions(args.iterations, {}, {}), eo, g.progress());
    Json full = l.world.describe();
    full.update({{"experiment", "active"}, {"keyframes", l.memory.keyframeCount()},
                 {"trials_per_object", args.trials}, {"iterations", args.iterations},
                 {"conditions", Json::array()}});
    Json summary = {{"world", l.world.kind}, {"objects", l.names().size()},
                    {"keyframes", l.memory.keyframeCount()},
                    {"trials_per_object", args.trials}, {"iterations", args.iterations},
                    {"conditions", Json::object()}};
    for (const auto& r : results) {
      full["conditions"].push_back(toJson(r, l.names()));
      summary["conditions"][r.name] = {{"final_accuracy", r.accuracy.back()},
                                       {"final_entropy", r.mean_entropy.back()},
                                       {"accuracy", r.accuracy}};
    }
    writeJsonFile(args.out + "/active.json", full);
    writeTextAtomic(args.out + "/active_accuracy.csv", csvOf(results, false));
    writeTextAtomic(args.out + "/active_entropy.csv", csvOf(results, true));
    if (args.json) printJson(summary);
    else
      for (const auto& r : results)
        std::cout << r.name << ": accuracy after " << args.iterations << " iterations "
                  << r.accuracy.back() << ", entropy " << r.mean_entropy.back() << "\n";
  });
}

void registerRotation(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = experimentCommand(app)->add_subcommand(
      "rotation", "sensitivity to grasp changes: the object rotated in the hand by -30..+60 deg "
                  "after learning (sec. 3.6.1.2, Fig. 45)");
  struct Args {
    WorldArgs world;
    int trials = 10, iterations = 15, views = 120;
    std::vector<double> offsets{-30, -15, 0, 15, 30, 45, 60};
    bool quick = false, json = false;
    std::string out;
  };
  auto a = std::make_shared<Args>();
  addWorldOptions(cmd, a->world);
  cmd->add_option("--trials", a->trials, "trials per object, condition and offset")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--iterations", a->iterations, "views after the first one")->check(CLI::Range(1, 200))->capture_default_str();
  cmd->add_option("--offsets", a->offsets, "grasp rotations about the hand's z axis [deg]")->capture_default_str();
  cmd->add_flag("--quick", a->quick, "8 objects, 1 trial, 6 iterations, offsets -30 0 60");
  cmd->add_flag("--json", a->json, "print the summary as JSON on stdout");
  cmd->add_option("--out", a->out, "output directory")->required();
  cmd->callback([a, &g]() {
    Args args = *a;
    if (args.quick) {
      capQuickObjects(args.world);
      args.trials = 1;
      args.iterations = std::min(args.iterations, 6);
      args.views = quickViews(args.world);
      args.offsets = {-30, 0, 60};
    }
    const Learned l = learnWorld(args.world, g, args.views);
    const RecognitionModel model(l.memory, {}, {});
    std::vector<Condition> conds;
    for (const auto& c : dissertationConditions(args.iterations, {}, {}))
      if (!c.trial.boosting) conds.push_back(c);
    Json summary = {{"world", l.world.kind}, {"objects", l.names().size()},
                    {"offsets_deg", args.offsets}, {"conditions", Json::object()}};
    std::ostringstream csv;
    csv << "offset_deg";
    for (const auto& c : conds) csv << "," << c.name;
    csv << "\n";
    for (double off : args.offsets) {
      RecognitionExperimentOptions eo;
      eo.trials_per_object = args.trials;
      eo.seed = deriveSeed(args.world.seed, 30);
      const auto rs = runRecognitionExperiment(model, l.world.factory(off), conds, eo, g.progress());
      csv << off;
      for (const auto& r : rs) {
        summary["conditions"][r.name].push_back(r.accuracy.back());
        csv << "," << r.accuracy.back();
      }
      csv << "\n";
    }
    writeJsonFile(args.out + "/rotation.json", summary);
    writeTextAtomic(args.out + "/rotation.csv", csv.str());
    if (args.json) printJson(summary);
    else std::cout << csv.str();
  });
}

void registerVtm(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = experimentCommand(app)->add_subcommand(
      "vtm", "View-Transition-Map recognition (sec. 3.2.5, Fig. 32-34), with grasp rotations");
  struct Args {
    WorldArgs world;
    int trials = 10, views = 120;
    std::vector<double> offsets{0, 30};
    bool quick = false, json = false;
    std::string out;
  };
  auto a = std::make_shared<Args>();
  addWorldOptions(cmd, a->world);
  cmd->add_option("--trials", a->trials, "trials per object")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--offsets", a->offsets, "grasp rotations about the hand's z axis [deg]")->capture_default_str();
  cmd->add_flag("--quick", a->quick, "8 objects, 2 trials");
  cmd->add_flag("--json", a->json, "print the summary as JSON on stdout");
  cmd->add_option("--out", a->out, "output directory")->required();
  cmd->callback([a, &g]() {
    Args args = *a;
    if (args.quick) {
      capQuickObjects(args.world);
      args.trials = 2;
      args.views = quickViews(args.world);
    }
    const Learned l = learnWorld(args.world, g, args.views);
    std::vector<ViewTransitionMap> maps;
    for (const auto& m : l.memory.objects()) maps.emplace_back(m);
    Json summary = {{"world", l.world.kind}, {"objects", l.names().size()}, {"offsets", Json::array()}};
    const int K = static_cast<int>(l.names().size());
    for (double off : args.offsets) {
      const auto env_ptr = l.world.factory(off)();
      InHandEnvironment& env = *env_ptr;
      Eigen::MatrixXi confusion = Eigen::MatrixXi::Zero(K, K + 1);  // last column: no decision
      int correct = 0;
      for (int o = 0; o < K; ++o)
        for (int t = 0; t < args.trials; ++t) {
          const auto r = runVtmTrial(maps, env, o, {}, deriveSeed(args.world.seed, 1000 * o + t));
          confusion(o, r.decision < 0 ? K : r.decision) += 1;
          if (r.decision == o) ++correct;
        }
      Json conf = Json::array();
      for (int i = 0; i < K; ++i) {
        Json row = Json::array();
        for (int j = 0; j <= K; ++j) row.push_back(confusion(i, j));
        conf.push_back(row);
      }
      summary["offsets"].push_back({{"offset_deg", off},
                                    {"accuracy", static_cast<double>(correct) / (K * args.trials)},
                                    {"confusion", conf}});
    }
    summary["objects_names"] = l.names();
    writeJsonFile(args.out + "/vtm.json", summary);
    if (args.json) printJson(summary);
    else
      for (const auto& o : summary["offsets"])
        std::cout << "offset " << o["offset_deg"] << " deg: accuracy " << o["accuracy"] << "\n";
  });
}

// mop active learn|recognize: the chapter-3 pieces on their own — explore the objects and keep
// an object memory (sec. 3.4), then recognise one held object by turning it (sec. 3.5).
void registerActiveTools(CLI::App& app, const GlobalOptions& g) {
  auto* group = app.add_subcommand("active", "chapter 3 pieces: learn objects by exploration, "
                                             "recognise a held object by turning it");
  group->require_subcommand(1);

  struct LearnArgs {
    WorldArgs world;
    int views = 120;
    bool json = false;
    std::string out;
  };
  auto la = std::make_shared<LearnArgs>();
  auto* learn = group->add_subcommand(
      "learn", "explore every object of the world (sec. 3.4) and write the object memory");
  addWorldOptions(learn, la->world);
  learn->add_option("--views", la->views, "exploration views per object")
      ->check(CLI::Range(5, 5000))->capture_default_str();
  learn->add_option("--out", la->out, "object memory file to write (JSON)")->required();
  learn->add_flag("--json", la->json, "print a summary as JSON on stdout");
  learn->callback([la, &g]() {
    const Learned l = learnWorld(la->world, g, la->views);
    l.memory.save(la->out);
    Json j = l.world.describe();
    j["memory"] = la->out;
    j["keyframes"] = l.memory.keyframeCount();
    j["feature_dim"] = l.memory.featureDim();
    for (const auto& m : l.memory.objects()) j["keyframes_per_object"][m.name] = m.keyframes.size();
    if (la->json) printJson(j);
    else
      std::cout << "learned " << l.memory.size() << " objects, " << l.memory.keyframeCount()
                << " keyframes -> " << la->out << "\n";
  });

  struct RecArgs {
    WorldArgs world;
    std::string memory, object, recognizer = "pf";
    bool random = false, boost = false, json = false;
    int iterations = 15;
    std::uint64_t trial_seed = 1;
  };
  auto ra = std::make_shared<RecArgs>();
  auto* rec = group->add_subcommand(
      "recognize", "put one object into the hand and recognise it by turning it (sec. 3.5)");
  rec->add_option("MEMORY", ra->memory, "object memory written by mop active learn")->required();
  addWorldOptions(rec, ra->world);
  rec->add_option("--object", ra->object, "the object to hold (name in the memory)")->required();
  rec->add_option("--recognizer", ra->recognizer, "pf: particle filter (sec. 3.5.1); knn: kNN on keyframes")
      ->check(CLI::IsMember({"pf", "knn"}))->capture_default_str();
  rec->add_flag("--random", ra->random, "random reachable views instead of planned ones");
  rec->add_flag("--boost", ra->boost, "boosting by global appearance clusters (sec. 3.5.3)");
  rec->add_option("--iterations", ra->iterations, "views after the first one")
      ->check(CLI::Range(1, 200))->capture_default_str();
  rec->add_option("--trial-seed", ra->trial_seed, "seed of the trial (start pose, noise)")->capture_default_str();
  rec->add_flag("--json", ra->json, "print the trial as JSON on stdout");
  rec->callback([ra]() {
    const ObjectMemory memory = ObjectMemory::load(ra->memory);  // IoError names the file
    World world = makeWorld(ra->world);
    std::vector<std::string> mem_names;
    for (const auto& m : memory.objects()) mem_names.push_back(m.name);
    if (mem_names != world.names)
      throw DataError(ra->memory + ": its objects do not match the world given (learn and "
                      "recognize need the same --world/--set/--objects options)");
    const auto it = std::find(mem_names.begin(), mem_names.end(), ra->object);
    if (it == mem_names.end()) throw UsageError("--object " + ra->object + ": not in " + ra->memory);
    const int object = static_cast<int>(it - mem_names.begin());
    const RecognitionModel model(memory, {}, {});
    TrialOptions to;
    to.recognizer = ra->recognizer == "knn" ? Recognizer::kKnn : Recognizer::kParticleFilter;
    to.planned = !ra->random;
    to.boosting = ra->boost;
    to.iterations = ra->iterations;
    const auto env = world.factory(0.0)();
    const TrialResult r = runTrial(model, *env, object, to, ra->trial_seed);
    Json steps = Json::array();
    for (const auto& st : r.steps) {
      Json p = Json::object();
      for (Eigen::Index k = 0; k < st.probabilities.size(); ++k) p[mem_names[static_cast<std::size_t>(k)]] = st.probabilities[k];
      steps.push_back({{"theta_deg", st.viewpoint.theta * 180 / kPi}, {"phi_deg", st.viewpoint.phi * 180 / kPi},
                       {"decision", st.decision >= 0 ? mem_names[static_cast<std::size_t>(st.decision)] : ""},
                       {"entropy", st.entropy}, {"probabilities", p}});
    }
    const std::string decision =
        r.steps.back().decision >= 0 ? mem_names[static_cast<std::size_t>(r.steps.back().decision)] : "";
    Json j = {{"object", ra->object}, {"decision", decision}, {"correct", decision == ra->object},
              {"recognizer", ra->recognizer}, {"planned", !ra->random}, {"boosting", ra->boost},
              {"steps", steps}};
    if (ra->json) printJson(j);
    else {
      for (std::size_t i = 0; i < r.steps.size(); ++i)
        std::cout << "view " << i << ": theta " << steps[i]["theta_deg"].get<double>() << " phi "
                  << steps[i]["phi_deg"].get<double>() << " -> " << steps[i]["decision"].get<std::string>()
                  << " (entropy " << r.steps[i].entropy << ")\n";
      std::cout << "decision: " << decision << (decision == ra->object ? " (correct)" : " (wrong)") << "\n";
    }
  });
}

}  // namespace

void registerExperimentActiveCommands(CLI::App& app, const GlobalOptions& g) {
  registerActive(app, g);
  registerRotation(app, g);
  registerVtm(app, g);
  registerActiveTools(app, g);
}

}  // namespace mop::cli
