// mop synth inhand --set NAME [--viewpoints N] [--seed S] --out DIR: renders the in-hand rig
// (sec. 3.1, 3.3.1) holding each object of a set at sampled viewpoints or given joint
// configurations and writes mop's dataset layout (docs/formats.md), one category per object.

#include <filesystem>
#include <memory>

#include "bind_options.hpp"
#include "cli.hpp"
#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/sim/icub_kinematics.hpp"
#include "mop/sim/inhand_dataset.hpp"
#include "mop/sim/inhand_geometry.hpp"
#include "mop/sim/inhand_presets.hpp"
#include "mop/sim/object_set.hpp"

namespace mop::cli {

namespace {

struct SynthInhandArgs {
  sim::InHandDatasetOptions options;  // viewpoints, band, seed, noise, table samples
  std::string set, objects, joints_file, out, dump_set, contact_sheet;
  std::vector<double> grasp{0.0, 0.0, 0.0};
  bool no_stereo = false, json = false;
  std::size_t reachability = 0;
};

void runSynthInhand(const SynthInhandArgs& a, const GlobalOptions& g) {
  requireField(a.grasp.size() == 3, "--grasp-rotation", a.grasp.size(),
               "expected three angles rx,ry,rz [deg]");
  const Eigen::Vector3d grasp(a.grasp[0], a.grasp[1], a.grasp[2]);
  if (a.reachability > 0) {
    // The reachable part of the view sphere (sec. 3.6): uniform joint samples within the limits.
    sim::InHandGeometryOptions go;
    go.grasp_rotation_deg = grasp;
    const sim::ReachabilityReport r =
        sim::measureReachability(sim::InHandGeometry(go), a.reachability, a.options.seed);
    Json j = r.toJson();
    if (!a.json) j.erase("counts");
    printJson(j);
    if (a.out.empty() && a.dump_set.empty()) return;
  }
  if (a.set.empty()) throw UsageError("synth inhand: --set NAME is required");
  // Everything is checked before the first file is written.
  const bool is_file = !sim::isInHandPreset(a.set) && std::filesystem::exists(a.set);
  if (!is_file && !sim::isInHandPreset(a.set))
    sim::inHandPresetJson(a.set);  // InvalidArgument naming the presets
  const Json spec = is_file ? readJsonFile(a.set) : sim::inHandPresetJson(a.set);
  const sim::ObjectSet set =
      is_file ? sim::loadObjectSet(a.set) : sim::objectSetFromJson(spec, "preset " + a.set);
  if (!a.dump_set.empty()) sim::writeObjectSet(a.dump_set, set.spec.is_null() ? spec : set.spec);
  if (a.out.empty()) {
    if (a.dump_set.empty())
      throw UsageError("synth inhand: --out DIR is required (or --dump-set FILE)");
    if (a.json)
      printJson({{"set", set.name}, {"dump_set", a.dump_set}, {"objects", set.objects.size()}});
    return;
  }
  sim::InHandDatasetOptions o = a.options;
  o.objects = splitList(a.objects);
  o.rig.geometry.grasp_rotation_deg = grasp;
  o.rig.render_second_eye = !a.no_stereo;
  o.validate();
  if (!a.contact_sheet.empty()) sim::checkContactSheetPath(a.contact_sheet);
  if (!a.joints_file.empty())
    o.joints = sim::readJointConfigurations(a.joints_file, sim::icubTorsoRightArm().size());
  const sim::InHandDatasetSummary s = sim::writeInHandDataset(set, spec, a.out, o, g.progress());
  if (!a.contact_sheet.empty()) sim::writeInHandContactSheet(a.out, a.contact_sheet);
  if (a.json) printJson(s.toJson());
}

}  // namespace

void registerSynthInhandCommand(CLI::App& app, const GlobalOptions& g) {
  CLI::App* synth = synthCommand(app);  // shared with the turntable and table-top rigs
  auto a = std::make_shared<SynthInhandArgs>();
  auto* cmd = synth->add_subcommand(
      "inhand", "render the iCub in-hand rig holding each object of a set (sec. 3.1, 3.3.1)");
  cmd->add_option("--set", a->set,
                  "object set: boxes24, cups-dots, brown-cups, teaboxes, office8, or a "
                  "mop-object-set JSON file (required unless --reachability)");
  cmd->add_option("--objects", a->objects, "comma-separated subset of the set's objects");
  bindOptions(cmd, a->options);
  cmd->add_option(
      "--joints", a->joints_file,
      "JSON file {\"joints_deg\": [[10 angles], …]}: render these configurations instead");
  cmd->add_option("--grasp-rotation", a->grasp, "object rotation about the hand's x,y,z axes [deg]")
      ->delimiter(',')
      ->expected(3);
  cmd->add_flag("--no-stereo", a->no_stereo, "render only the left eye");
  cmd->add_option("--out", a->out, "output dataset directory");
  cmd->add_option("--dump-set", a->dump_set, "write the object set as mop-object-set JSON");
  cmd->add_option("--contact-sheet", a->contact_sheet,
                  "also write a mosaic of the left-eye views (.png or .jpg)");
  cmd->add_option("--reachability", a->reachability,
                  "sample N joint configurations and print the reachable part of the view sphere");
  cmd->add_flag("--json", a->json, "print a JSON summary on stdout");
  cmd->callback([a, &g]() { runSynthInhand(*a, g); });
}

}  // namespace mop::cli
