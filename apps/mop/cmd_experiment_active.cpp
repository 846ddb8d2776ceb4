// mop experiment active|vtm|rotation: the evaluations of chapter 3 (sec. 3.2.5, 3.6).
// The in-hand world is the analytic box world (mop::active::BoxWorld: boxes with coloured
// sides, single views ambiguous as in the dissertation's boxes24 set).

#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "mop/active/box_world.hpp"
#include "mop/active/experiment.hpp"
#include "mop/core/files.hpp"

namespace mop::cli {

namespace {

using namespace mop::active;

struct WorldArgs {
  int objects = 24;
  int palette = 6;
  double noise = 0.01;
  std::uint64_t seed = 1;
  int keyframes = 0;  // 0: learn by exploration (sec. 3.4)
};

void addWorldOptions(CLI::App* cmd, WorldArgs& w) {
  cmd->add_option("--objects", w.objects, "number of boxes in the box world")
      ->check(CLI::Range(2, 2000))->capture_default_str();
  cmd->add_option("--palette", w.palette, "number of side colours")
      ->check(CLI::Range(2, 64))->capture_default_str();
  cmd->add_option("--noise", w.noise, "observation noise (std. dev. per histogram bin)")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  cmd->add_option("--seed", w.seed, "seed of the world, the learning and the trials")
      ->capture_default_str();
}

struct Learned {
  std::unique_ptr<BoxWorld> world;
  std::vector<std::string> names;
  ObjectMemory memory;
};

Learned learnBoxWorld(const WorldArgs& w, const GlobalOptions& g, int views) {
  Learned l;
  l.world = std::make_unique<BoxWorld>(w.objects, w.palette, w.seed);
  for (int o = 0; o < w.objects; ++o) l.names.push_back("box" + std::to_string(o));
  const BoxWorld& world = *l.world;
  const double noise = w.noise;
  LearningOptions lo;
  lo.views = views;
  lo.seed = deriveSeed(w.seed, 10);
  l.memory = learnObjects(
      [&world, noise]() { return std::make_unique<BoxWorldEnvironment>(world, ViewRegion{}, noise); },
      l.names, lo, g.progress());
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
      args.world.objects = std::min(args.world.objects, 8);
      args.trials = std::min(args.trials, 2);
      args.iterations = std::min(args.iterations, 8);
      args.views = std::min(args.views, 60);
    }
    const Learned l = learnBoxWorld(args.world, g, args.views);
    const RecognitionModel model(l.memory, {}, {});
    const BoxWorld& world = *l.world;
    const double noise = args.world.noise;
    RecognitionExperimentOptions eo;
    eo.trials_per_object = args.trials;
    eo.seed = deriveSeed(args.world.seed, 20);
    const auto results = runRecognitionExperiment(
        model, [&world, noise]() { return std::make_unique<BoxWorldEnvironment>(world, ViewRegion{}, noise); },
        dissertationConditions(args.iterations, {}, {}), eo, g.progress());
    Json full = {{"experiment", "active"}, {"world", "box"}, {"objects", args.world.objects},
                 {"keyframes", l.memory.keyframeCount()}, {"trials_per_object", args.trials},
                 {"iterations", args.iterations}, {"conditions", Json::array()}};
    Json summary = {{"objects", args.world.objects}, {"keyframes", l.memory.keyframeCount()},
                    {"trials_per_object", args.trials}, {"iterations", args.iterations},
                    {"conditions", Json::object()}};
    for (const auto& r : results) {
      full["conditions"].push_back(toJson(r, l.names));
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
      args.world.objects = std::min(args.world.objects, 8);
      args.trials = 1;
      args.iterations = std::min(args.iterations, 6);
      args.views = 60;
      args.offsets = {-30, 0, 60};
    }
    const Learned l = learnBoxWorld(args.world, g, args.views);
    const RecognitionModel model(l.memory, {}, {});
    const BoxWorld& world = *l.world;
    const double noise = args.world.noise;
    std::vector<Condition> conds;
    for (const auto& c : dissertationConditions(args.iterations, {}, {}))
      if (!c.trial.boosting) conds.push_back(c);
    Json summary = {{"offsets_deg", args.offsets}, {"conditions", Json::object()}};
    std::ostringstream csv;
    csv << "offset_deg";
    for (const auto& c : conds) csv << "," << c.name;
    csv << "\n";
    for (double off : args.offsets) {
      RecognitionExperimentOptions eo;
      eo.trials_per_object = args.trials;
      eo.seed = deriveSeed(args.world.seed, 30);
      const double rad = deg2rad(off);
      const auto rs = runRecognitionExperiment(
          model,
          [&world, noise, rad]() { return std::make_unique<BoxWorldEnvironment>(world, ViewRegion{}, noise, rad); },
          conds, eo, g.progress());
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
      args.world.objects = std::min(args.world.objects, 8);
      args.trials = 2;
      args.views = 60;
    }
    const Learned l = learnBoxWorld(args.world, g, args.views);
    std::vector<ViewTransitionMap> maps;
    for (const auto& m : l.memory.objects()) maps.emplace_back(m);
    Json summary = {{"objects", args.world.objects}, {"offsets", Json::array()}};
    const int K = args.world.objects;
    for (double off : args.offsets) {
      BoxWorldEnvironment env(*l.world, ViewRegion{}, args.world.noise, deg2rad(off));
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
    summary["objects_names"] = l.names;
    writeJsonFile(args.out + "/vtm.json", summary);
    if (args.json) printJson(summary);
    else
      for (const auto& o : summary["offsets"])
        std::cout << "offset " << o["offset_deg"] << " deg: accuracy " << o["accuracy"] << "\n";
  });
}

}  // namespace

void registerExperimentActiveCommands(CLI::App& app, const GlobalOptions& g) {
  registerActive(app, g);
  registerRotation(app, g);
  registerVtm(app, g);
}

}  // namespace mop::cli
