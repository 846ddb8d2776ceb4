#include "active_options.hpp"

#include <algorithm>
#include <map>
#include <string>

#include "bind_options.hpp"
#include "cli.hpp"

namespace mop::cli {

active::WorldOptions WorldArgs::resolve() const {
  active::WorldOptions w = world;
  if (!region_deg.empty()) {
    if (region_deg.size() != 4)
      throw UsageError("--region takes four values: theta_min theta_max phi_min phi_max [deg]");
    active::ViewRegion r;
    r.theta_min = active::deg2rad(region_deg[0]);
    r.theta_max = active::deg2rad(region_deg[1]);
    r.phi_min = active::deg2rad(region_deg[2]);
    r.phi_max = active::deg2rad(region_deg[3]);
    w.region = r;
  }
  return w;
}

void addWorldOptions(CLI::App* cmd, WorldArgs& a) {
  bindOptions(cmd, a.world);
  cmd->add_option(
         "--region", a.region_deg,
         "reachable view-sphere region: theta_min theta_max phi_min phi_max [deg] (default "
         "0 90 160 270; 20 90 160 270 for office8, teaboxes, brown-cups: sec. 3.6)")
      ->expected(4);
}

void addRecognizerOptions(CLI::App* cmd, RecognizerArgs& r) {
  bindOptions(cmd, r, {"tail-dof"});
  const options::Field tail = options::fieldNamed<RecognizerArgs>("tail-dof");
  cmd->add_option(tail.flag, r.tail_dof, tail.help)
      ->transform(CLI::Transformer(std::map<std::string, std::string>{{"learned", "-1"}}))
      ->check(CLI::Range(0.0, 1000.0) | CLI::IsMember({"-1"}))  // after the transform
      ->default_str(r.tail_dof == active::ParticleFilterOptions::kLearnedTailDof
                        ? "learned"
                        : std::to_string(r.tail_dof));
}

void capQuickObjects(active::WorldOptions& w) {
  w.objects = std::min(w.objects, w.kind == "sim" ? 4 : 8);
}
int quickViews(const active::WorldOptions& w) { return w.kind == "sim" ? 30 : 60; }

}  // namespace mop::cli
