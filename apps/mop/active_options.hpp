#pragma once
// Options shared by the chapter-3 commands (`mop experiment active|rotation|vtm`, `mop active
// learn|recognize`): the in-hand world and the recogniser's parameters.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "mop/active/recognizer_settings.hpp"
#include "mop/active/world.hpp"

namespace mop::cli {

struct WorldArgs {
  active::WorldOptions world;
  std::vector<double> region_deg;  // θmin θmax φmin φmax, empty = the set's default
  active::WorldOptions resolve() const;
};
void addWorldOptions(CLI::App* cmd, WorldArgs& w);

using RecognizerArgs = active::RecognizerSettings;
void addRecognizerOptions(CLI::App* cmd, RecognizerArgs& r);

//! --quick: fewer objects (rendering makes the sim world the slow one) and exploration views.
void capQuickObjects(active::WorldOptions& w);
int quickViews(const active::WorldOptions& w);

}  // namespace mop::cli
