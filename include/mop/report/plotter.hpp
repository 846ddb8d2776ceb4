#pragma once
//! \file plotter.hpp
//! Runs the plotting script embedded in mop (src/report/plot.py) with a Python interpreter
//! that has matplotlib. Nothing is downloaded; a missing interpreter or matplotlib is an
//! UnavailableError naming what is missing.

#include <string>

#include "mop/core/json.hpp"

namespace mop::report {

//! The text of the embedded plotting script.
const std::string& plotScript();

//! Writes `work_dir`/plot.py and `work_dir`/figures.json (= `spec`: {"dpi", "figures": [{"file",
//! "size", "grid", "title", "panels"}]}) and runs `python plot.py figures.json out_dir`; every
//! figure's "file" is relative to out_dir. Throws UnavailableError when `python` is not an
//! executable file or cannot import matplotlib, Error with the script's messages otherwise, and
//! IoError when a figure's PNG was not written.
void plotWithMatplotlib(const Json& spec, const std::string& work_dir, const std::string& out_dir,
                        const std::string& python);

}  // namespace mop::report
