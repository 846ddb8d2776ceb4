#pragma once
// Options shared by the chapter-3 commands (`mop experiment active|rotation|vtm`, `mop active
// learn|recognize`): the in-hand world and the recogniser's parameters.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "mop/active/world.hpp"

namespace mop::cli {

struct WorldArgs {
  active::WorldOptions world;
  std::vector<double> region_deg;  // θmin θmax φmin φmax, empty = the set's default
  active::WorldOptions resolve() const;
};
void addWorldOptions(CLI::App* cmd, WorldArgs& w);

struct RecognizerArgs {
  int particles_per_object = 150;
  int planning_particles = 300;
  std::string search = "raster", criterion = "entropy", resampling = "current",
              observation = "mixture";
  double sigma = 0, tail_dof = 3, redraw = 0.02, motion_noise_deg = 3;
  int knn_k = 3;
  int mixture_prediction = 0;
  double stop_entropy = 0;
  active::ParticleFilterOptions filter() const;
  active::ActionPlannerOptions planner() const;
};
void addRecognizerOptions(CLI::App* cmd, RecognizerArgs& r);

//! --quick: fewer objects (rendering makes the sim world the slow one) and exploration views.
void capQuickObjects(active::WorldOptions& w);
int quickViews(const active::WorldOptions& w);

}  // namespace mop::cli
