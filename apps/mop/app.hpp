#pragma once
// The root of the `mop` command line, shared by the full tool (main.cpp, every command) and the
// front (front.cpp: --help, --version and `mop info` without loading the heavy libraries).
// Both build the same root from one table of top-level commands, so their --help is the same.

#include <memory>
#include <string>
#include <vector>

#include "cli.hpp"

namespace mop::cli {

//! The root command: --help, --version, -q/--quiet (bound to g.quiet) and every top-level
//! command, each still empty; the register*Command functions fill them in through topCommand()
//! (cli.hpp).
std::unique_ptr<CLI::App> makeRootApp(GlobalOptions& g);

//! Parses ARGS (argv[1..]) and runs the selected callbacks; errors on stderr. Exit status: 0 ok,
//! 1 bad data or failed run, 2 bad usage.
int parseAndRun(CLI::App& app, const std::vector<std::string>& args);

}  // namespace mop::cli
