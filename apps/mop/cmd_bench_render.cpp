// mop bench render [--json]: rendering speed of the simulator (in-hand and turntable views).

#include <iostream>

#include "bind_options.hpp"
#include "cli.hpp"
#include "mop/bench/render_bench.hpp"

namespace mop::cli {

void registerBenchRenderCommand(CLI::App& app, const GlobalOptions& /*g*/) {
  auto* cmd =
      benchCommand(app)->add_subcommand("render",
                                        "simulator rendering speed: 320x240 in-hand views/s and "
                                        "full turntable views/s (llvmpipe or GPU)");
  auto o = std::make_shared<sim::RenderBenchOptions>();
  auto json = std::make_shared<bool>(false);
  bindOptions(cmd, *o);
  cmd->add_flag("--json", *json, "print JSON on stdout");
  cmd->callback([o, json]() {
    const Json r = sim::measureRenderSpeed(*o);
    if (*json)
      printJson(r);
    else
      std::cout << sim::renderSpeedText(r);
  });
}

}  // namespace mop::cli
