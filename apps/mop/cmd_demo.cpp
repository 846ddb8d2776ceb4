// mop demo [--quick] [--out DIR]: the main job (report::runDemo). On built-in defaults it
// synthesises a small training set, trains the composite classifier, labels the objects of real
// table-top scenes (../shared/data; synthetic scenes when it is absent) and draws them, runs the
// in-hand segmentation and active recognition on the rendered iCub rig, and ends with the report:
// DIR/report/ and its page DIR/report.html (figures linked into report/), the last line on
// stdout. The first step that fails stops the demo.

#include <iostream>
#include <memory>

#include "bind_options.hpp"
#include "cli.hpp"
#include "mop/report/runs.hpp"

namespace mop::cli {

void registerDemoCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = topCommand(app, "demo");
  auto o = std::make_shared<report::DemoOptions>();
  bindOptions(cmd, *o);
  cmd->callback([o, &g]() { std::cout << report::runDemo(*o, g.progress()) << "\n"; });
}

}  // namespace mop::cli
