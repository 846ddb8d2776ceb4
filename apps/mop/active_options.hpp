#pragma once
// Flags shared by the chapter-3 commands (`mop experiment active|rotation|vtm`, `mop active
// learn|recognize`): the in-hand world and the recogniser's parameters, from their own field
// descriptions, plus the two that need more than one value or a name for a number.

#include <CLI/CLI.hpp>
#include <map>
#include <string>
#include <vector>

#include "bind_options.hpp"
#include "mop/active/recognizer_settings.hpp"
#include "mop/active/world.hpp"

namespace mop::cli {

//! The world's fields, and --region (four angles in degrees) into `w.region`.
inline void addWorldOptions(CLI::App* cmd, active::WorldOptions& w) {
  bindOptions(cmd, w);
  cmd->add_option_function<std::vector<double>>(
         "--region",
         [&w](const std::vector<double>& d) {
           active::ViewRegion r;
           r.theta_min = active::deg2rad(d.at(0));
           r.theta_max = active::deg2rad(d.at(1));
           r.phi_min = active::deg2rad(d.at(2));
           r.phi_max = active::deg2rad(d.at(3));
           w.region = r;
         },
         "reachable view-sphere region: theta_min theta_max phi_min phi_max [deg] (default "
         "0 90 160 270; 20 90 160 270 for office8, teaboxes, brown-cups: sec. 3.6)")
      ->expected(4);
}

//! The recogniser's fields; --tail-dof also takes "learned".
inline void addRecognizerOptions(CLI::App* cmd, active::RecognizerSettings& r) {
  bindOptions(cmd, r, {"tail-dof"});
  const options::Field tail = options::fieldNamed<active::RecognizerSettings>("tail-dof");
  cmd->add_option(tail.flag, r.tail_dof, tail.help)
      ->transform(CLI::Transformer(std::map<std::string, std::string>{{"learned", "-1"}}))
      ->check(CLI::Range(0.0, 1000.0) | CLI::IsMember({"-1"}))  // after the transform
      ->default_str(r.tail_dof == active::ParticleFilterOptions::kLearnedTailDof
                        ? "learned"
                        : std::to_string(r.tail_dof));
}

}  // namespace mop::cli
