// mop synth inhand --set NAME [--viewpoints N] [--seed S] --out DIR: renders the in-hand rig
// (sec. 3.1, 3.3.1) holding each object of a set at sampled viewpoints or given joint
// configurations and writes mop's dataset layout (docs/formats.md), one category per object.

#include <filesystem>
#include <memory>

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
  std::string set;
  std::string objects;
  int viewpoints = 12;
  std::string joints_file;
  std::uint64_t seed = 1;
  std::vector<double> grasp{0.0, 0.0, 0.0};
  double encoder_noise_deg = 0.0;
  double pixel_noise = 2.5;
  bool no_stereo = false;
  std::size_t table_samples = 20000;
  double theta_min = 0, theta_max = 90, phi_min = 160, phi_max = 270;
  std::string out;
  std::string dump_set;
  std::string contact_sheet;
  std::size_t reachability = 0;
  bool json = false;
};

void runSynthInhand(const SynthInhandArgs& a, const GlobalOptions& g) {
  if (a.reachability > 0) {
    // The reachable part of the view sphere (sec. 3.6): uniform joint samples within the limits.
    sim::InHandGeometryOptions go;
    go.grasp_rotation_deg = Eigen::Vector3d(a.grasp.at(0), a.grasp.at(1), a.grasp.at(2));
    const sim::ReachabilityReport r =
        sim::measureReachability(sim::InHandGeometry(go), a.reachability, a.seed);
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
  requireField(a.grasp.size() == 3, "--grasp-rotation", a.grasp.size(),
               "expected three angles rx,ry,rz [deg]");
  requireField(a.viewpoints >= 1 && a.viewpoints <= 10000, "--viewpoints", a.viewpoints,
               "must be in 1..10000");
  requireField(a.theta_min >= 0 && a.theta_max <= 180 && a.theta_min < a.theta_max,
               "--theta-min/--theta-max",
               std::to_string(a.theta_min) + "," + std::to_string(a.theta_max),
               "need 0 <= min < max <= 180");
  requireField(a.phi_min >= 0 && a.phi_max <= 360 && a.phi_min < a.phi_max, "--phi-min/--phi-max",
               std::to_string(a.phi_min) + "," + std::to_string(a.phi_max),
               "need 0 <= min < max <= 360");
  if (!a.contact_sheet.empty()) sim::checkContactSheetPath(a.contact_sheet);

  sim::InHandDatasetOptions o;
  if (!a.objects.empty()) o.objects = splitList(a.objects);
  o.viewpoints = a.viewpoints;
  o.band = {a.theta_min, a.theta_max, a.phi_min, a.phi_max};
  o.seed = a.seed;
  o.table_samples = a.table_samples;
  o.rig.geometry.grasp_rotation_deg = Eigen::Vector3d(a.grasp[0], a.grasp[1], a.grasp[2]);
  o.rig.encoder_noise_deg = a.encoder_noise_deg;
  o.rig.pixel_noise_sigma = a.pixel_noise;
  o.rig.render_second_eye = !a.no_stereo;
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
                  "mop-object-set JSON file "
                  "(required unless --reachability)");
  cmd->add_option("--objects", a->objects, "comma-separated subset of the set's objects");
  cmd->add_option("--viewpoints", a->viewpoints,
                  "viewpoints per object, area-uniform on the band (default 12)");
  cmd->add_option("--theta-min", a->theta_min, "lower elevation of the band [deg] (default 0)");
  cmd->add_option("--theta-max", a->theta_max, "upper elevation of the band [deg] (default 90)");
  cmd->add_option("--phi-min", a->phi_min, "lower azimuth of the band [deg] (default 160)");
  cmd->add_option("--phi-max", a->phi_max, "upper azimuth of the band [deg] (default 270)");
  cmd->add_option(
      "--joints", a->joints_file,
      "JSON file {\"joints_deg\": [[10 angles], …]}: render these configurations instead");
  cmd->add_option("--seed", a->seed, "seed of viewpoints, noise and the joint table (default 1)");
  cmd->add_option("--grasp-rotation", a->grasp, "object rotation about the hand's x,y,z axes [deg]")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--encoder-noise", a->encoder_noise_deg,
                  "std. dev. of the reported joint angles [deg]");
  cmd->add_option("--pixel-noise", a->pixel_noise,
                  "std. dev. of the colour noise [8-bit levels] (default 2.5)");
  cmd->add_flag("--no-stereo", a->no_stereo, "render only the left eye");
  cmd->add_option("--table-samples", a->table_samples,
                  "joint samples of the viewpoint->joint table (default 20000)");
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
