// mop bench render [--json]: rendering speed of the simulator (in-hand and turntable views).

#include <iostream>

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
  cmd->add_option("--inhand-views", o->inhand_views, "timed in-hand renders")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--inhand-rig-views", o->inhand_rig_views,
                  "timed whole in-hand rig views (both eyes, mask, noise); 0 = skip")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--turntable-views", o->turntable_views, "timed turntable views")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--turntable-scale", o->turntable_scale,
                  "image size factor of the turntable sensors (1 = thesis)")
      ->check(CLI::Range(0.02, 4.0));
  cmd->add_flag("--json", *json, "print JSON on stdout");
  cmd->callback([o, json]() {
    const Json r = sim::measureRenderSpeed(*o);
    if (*json) {
      printJson(r);
    } else {
      std::cout << "renderer: " << r["renderer"].get<std::string>() << "\n"
                << "in-hand " << r["inhand_width"] << "x" << r["inhand_height"] << ": "
                << r["inhand_views_per_s"].get<double>() << " views/s, "
                << r["inhand_cpu_ms_per_view"].get<double>() << " CPU ms/view ("
                << r["inhand_triangles"] << " triangles)\n";
      if (r.contains("inhand_rig_views_per_s"))
        std::cout << "in-hand rig (stereo + mask + noise): "
                  << r["inhand_rig_views_per_s"].get<double>() << " views/s, "
                  << r["inhand_rig_cpu_ms_per_view"].get<double>() << " CPU ms/view ("
                  << r["inhand_rig_triangles"] << " triangles)\n";
      std::cout << "turntable (scale " << r["turntable_scale"]
                << "): " << r["turntable_views_per_s"].get<double>() << " views/s, "
                << r["turntable_cpu_ms_per_view"].get<double>() << " CPU ms/view ("
                << r["turntable_triangles"] << " triangles)\n";
    }
  });
}

}  // namespace mop::cli
