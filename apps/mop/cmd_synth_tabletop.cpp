// mop synth tabletop --scenes N --kind K --seed S --out DIR [--sensor kinect|ideal] [--set FILE]:
// labelled synthetic table-top scenes in the mOSD layout (mop::sim::TableTopRig).

#include <filesystem>
#include <iostream>

#include "bind_options.hpp"
#include "cli.hpp"
#include "mop/sim/object_set.hpp"
#include "mop/sim/tabletop.hpp"

namespace mop::cli {

void registerSynthTabletopCommand(CLI::App& app, const GlobalOptions& g) {
  struct Args {
    int scenes = 10;
    sim::TableTopRigOptions rig;
    std::string out, set;
    std::uint64_t seed = 1;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd =
      synthCommand(app)->add_subcommand("tabletop",
                                        "labelled table-top scenes like mOSD's (boxes, stacked "
                                        "boxes, occlusions, cylinders and bowls, mixed, "
                                        "complex) seen by the Kinect model: DIR/<kind><n>.pcd (x y "
                                        "z rgb label) + dataset.json, scored by "
                                        "`mop eval-seg DIR`");
  cmd->add_option("--scenes", a->scenes, "number of scenes")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  bindOptions(cmd, a->rig);
  cmd->add_option("--seed", a->seed, "seed of the arrangements, the sensor noise and the looks")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "output directory (created)")->required();
  cmd->add_option("--set", a->set,
                  "draw the objects from this mop-object-set JSON file instead of the built-in "
                  "boxes, cylinders, "
                  "cups and bowls");
  cmd->add_flag("--json", a->json, "print dataset.json on stdout");
  cmd->callback([a, &g]() {
    sim::TableTopRigOptions o = a->rig;
    if (!a->set.empty()) {
      const Json doc = readJsonFile(a->set);
      o.object_set_dir = std::filesystem::path(a->set).parent_path().string();
      sim::objectSetFromJson(doc, a->set, o.object_set_dir);  // validate first, naming the file
      o.object_set = doc;
    }
    const Json doc = sim::writeTableTopDataset(a->out, o, a->scenes, a->seed, g.progress());
    if (a->json) {
      printJson(doc);
      return;
    }
    std::cout << a->out << ": " << a->scenes << " " << sim::toString(o.kind) << " scenes ("
              << (o.ideal_sensor ? "ideal" : "kinect") << " sensor, seed " << a->seed << ")\n";
  });
}

}  // namespace mop::cli
