#pragma once
// Shared pieces of the `mop` command-line tool. Each subcommand lives in its own cmd_<name>.cpp
// and registers itself from main.cpp through a register<Name>Command function declared below.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "mop/core/json.hpp"
#include "mop/core/options.hpp"
#include "mop/core/progress.hpp"

namespace mop::cli {

//! Options every subcommand sees.
struct GlobalOptions {
  bool quiet = false;  //!< --quiet: no progress output
  ProgressOptions progress() const {
    ProgressOptions p;
    p.quiet = quiet;
    return p;
  }
};

//! Thrown by a subcommand for a usage problem that CLI11 cannot see (exit status 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

//! Items of a comma-separated option value ("a,b,,c" → a, b, c).
using options::splitList;

//! Prints JSON to stdout (one document, pretty, newline-terminated).
void printJson(const Json& j);

//! Runs `mop ARGS…` in this process (a fresh command tree) and returns its exit status.
int runMop(const std::vector<std::string>& args);

//! The top-level command `name` (its help text is in the table of apps/mop/app.cpp, shared with
//! the front's --help); std::logic_error for a name not in the table.
CLI::App* topCommand(CLI::App& app, const std::string& name);

//! The shared `mop experiment` / `mop bench` commands: every experiment or benchmark adds its
//! own sub-subcommand to the one returned here, e.g.
//! `auto* cmd = experimentCommand(app)->add_subcommand("active", "...")`.
CLI::App* experimentCommand(CLI::App& app);
CLI::App* benchCommand(CLI::App& app);
//! The shared `mop synth` command; `turntable`, `inhand` and `tabletop`
//! add their sub-subcommands to it (apps/mop/cmd_synth.cpp).
CLI::App* synthCommand(CLI::App& app);

// One registration function per subcommand (keep alphabetical).
void registerClassifyCommand(CLI::App& app, const GlobalOptions& g);
void registerExperimentActiveCommands(CLI::App& app, const GlobalOptions& g);
//! `mop active learn|recognize|export` (cmd_active.cpp).
void registerActiveToolsCommand(CLI::App& app, const GlobalOptions& g);
void registerBenchCommand(CLI::App& app, const GlobalOptions& g);
void registerExperimentAllCommand(CLI::App& app, const GlobalOptions& g);
void registerExperimentCategorizationCommand(CLI::App& app, const GlobalOptions& g);
void registerDemoCommand(CLI::App& app, const GlobalOptions& g);
void registerEvalSegCommand(CLI::App& app, const GlobalOptions& g);
void registerFeaturesCommand(CLI::App& app, const GlobalOptions& g);
void registerFuseCommand(CLI::App& app, const GlobalOptions& g);
void registerExperimentSegmentationCommand(CLI::App& app, const GlobalOptions& g);
void registerInfoCommand(CLI::App& app, const GlobalOptions& g);
void registerReportCommand(CLI::App& app, const GlobalOptions& g);
void registerBenchRenderCommand(CLI::App& app, const GlobalOptions& g);
void registerBenchSceneCommand(CLI::App& app, const GlobalOptions& g);
void registerSynthTurntableCommand(CLI::App& app, const GlobalOptions& g);
void registerSceneCommand(CLI::App& app, const GlobalOptions& g);
void registerTrainCommand(CLI::App& app, const GlobalOptions& g);
void registerSynthInhandCommand(CLI::App& app, const GlobalOptions& g);
void registerSynthTabletopCommand(CLI::App& app, const GlobalOptions& g);

}  // namespace mop::cli
