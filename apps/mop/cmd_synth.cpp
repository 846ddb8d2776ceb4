// mop synth turntable|inhand …: generate data with the simulator.
//
// This file owns the shared `synth` command and its `turntable` part; the in-hand rig adds its
// own `inhand` sub-subcommand to synthCommand(app) from its own file.

#include "bind_options.hpp"
#include "cli.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/sim/object_set.hpp"
#include "mop/sim/turntable.hpp"
#include "mop/sim/turntable_set.hpp"

namespace mop::cli {

CLI::App* synthCommand(CLI::App& app) { return topCommand(app, "synth"); }

namespace {

struct TurntableArgs {
  sim::TurntableSetOptions set;
  sim::TurntableRigOptions rig;
  std::uint64_t seed = 1;
  std::string out, dump_set, contact_sheet, randomize;
  int sheet_instances = 3;
  bool json = false;
};

void runTurntable(TurntableArgs a, const GlobalOptions& g) {
  if (a.out.empty() && a.dump_set.empty())
    throw UsageError("synth turntable: --out DIR is required");
  if (!a.contact_sheet.empty() && a.out.empty())
    throw UsageError("synth turntable: --contact-sheet needs --out");
  sim::TurntableSet set;
  try {  // the usage errors' texts as before: "mop: synth turntable: …"
    set = sim::turntableSet(a.set, a.seed);
    a.rig.randomize = sim::parseTurntableRandomization(a.randomize);
  } catch (const InvalidArgument& e) {
    throw UsageError(std::string("synth turntable: ") + e.what());
  }
  if (!a.dump_set.empty()) sim::writeObjectSet(a.dump_set, set.doc);
  Json result{{"objects", set.doc["objects"].size()}};
  if (!a.out.empty()) {
    const sim::TurntableRunSummary s =
        sim::writeTurntableDataset(set.doc, set.base_dir, a.out, a.rig, a.seed, g.progress());
    result = s.toJson();
    result["dataset"] = a.out;
    result["views_per_s"] = s.seconds > 0 ? s.views_written / s.seconds : 0.0;
    result.update(set.categoryCounts());
  }
  if (!a.dump_set.empty()) result["object_set"] = a.dump_set;
  if (!a.contact_sheet.empty()) {
    sim::writeTurntableContactSheet(a.out, a.contact_sheet, a.sheet_instances);
    result["contact_sheet"] = a.contact_sheet;
  }
  if (a.json) printJson(result);
}

}  // namespace

void registerSynthTurntableCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = synthCommand(app)->add_subcommand("turntable",
                                                "render the turntable dataset of sec. 2.3 (stereo "
                                                "colour + time-of-flight, or a Kinect; 36 views "
                                                "per object)");
  auto a = std::make_shared<TurntableArgs>();
  bindOptions(cmd, a->set);
  bindOptions(cmd, a->rig);
  cmd->add_option("--seed", a->seed, "random seed (object draws and sensor noise)");
  cmd->add_option("--out", a->out,
                  "output dataset directory (resumes when it already holds this dataset)");
  cmd->add_option("--dump-set", a->dump_set, "also write the object set as JSON to this file");
  cmd->add_option(
      "--contact-sheet", a->contact_sheet,
      "also write a PNG with view 0 (colour + ToF depth) of the first instances of every class");
  cmd->add_option("--sheet-instances", a->sheet_instances,
                  "instances per class on the contact sheet")
      ->check(CLI::Range(1, 20));
  cmd->add_option("--randomize", a->randomize,
                  "vary per view (seeded): lighting, distance, elevation, background, "
                  "object-color, noise; comma-separated, or all / none")
      ->capture_default_str();
  cmd->add_flag("--json", a->json, "print a JSON summary on stdout");
  cmd->callback([a, &g]() { runTurntable(*a, g); });
}

}  // namespace mop::cli
