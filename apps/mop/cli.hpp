#pragma once
// Shared pieces of the `mop` command-line tool. Each subcommand lives in its own cmd_<name>.cpp
// and registers itself from main.cpp through a register<Name>Command function declared below.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "mop/core/json.hpp"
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

//! Prints JSON to stdout (one document, pretty, newline-terminated).
void printJson(const Json& j);

//! Runs `mop ARGS…` in this process (a fresh command tree each call) and returns its exit
//! status; `mop demo` uses it to chain the other subcommands.
int runMop(const std::vector<std::string>& args);

// One registration function per subcommand (keep alphabetical).
void registerDemoCommand(CLI::App& app, const GlobalOptions& g);
void registerEvalSegCommand(CLI::App& app, const GlobalOptions& g);
void registerFeaturesCommand(CLI::App& app, const GlobalOptions& g);
void registerInfoCommand(CLI::App& app, const GlobalOptions& g);
void registerSceneCommand(CLI::App& app, const GlobalOptions& g);

}  // namespace mop::cli
