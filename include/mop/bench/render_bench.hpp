#pragma once
//! \file render_bench.hpp
//! The scenes and the measurement behind `mop bench render` and bench/bench_render.cpp:
//! views per second for a 320×240 in-hand-like view of a small object (colour, depth and object
//! ids read back) and for a full turntable view (both 1388×1038 colour cameras + the 204×204
//! time-of-flight camera with its 3×3 sub-rays), with the triangle counts.

#include <memory>
#include <string>

#include "mop/core/json.hpp"
#include "mop/core/options.hpp"
#include "mop/sim/renderer.hpp"

namespace mop::sim {

//! A held cup (household library, instance 0) 0.3 m in front of a 320×240 eye camera
//! (fx = fy = 257 px), a table and a wall behind, two lights.
struct InHandBenchScene {
  Scene scene;
  PinholeCamera camera;
};
InHandBenchScene makeInHandBenchScene();

struct RenderBenchOptions {
  int inhand_views = 400;   //!< timed in-hand renders
  int turntable_views = 6;  //!< timed turntable views
  //! Timed whole in-hand rig views (InHandRig::render: both eyes, mask, blur, noise); 0 = skip.
  int inhand_rig_views = 100;
  double turntable_scale = 1.0;
  void validate() const;

  //! The flags of `mop bench render`.
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.inhand_views, field("--inhand-views", "timed in-hand renders").positive());
    v(o.inhand_rig_views, field("--inhand-rig-views",
                                "timed whole in-hand rig views (both eyes, "
                                "mask, noise); 0 = skip")
                              .atLeast(0));
    v(o.turntable_views, field("--turntable-views", "timed turntable views").positive());
    v(o.turntable_scale,
      field("--turntable-scale", "image size factor of the turntable sensors (1 = thesis)")
          .range(0.02, 4.0));
  }
};

//! Runs the measurements (after one untimed warm-up each) and returns
//! {"inhand_views_per_s", "inhand_cpu_ms_per_view", "inhand_triangles", "inhand_width",
//!  "inhand_height", "inhand_rig_views_per_s", "inhand_rig_cpu_ms_per_view",
//!  "inhand_rig_triangles", "turntable_views_per_s", "turntable_cpu_ms_per_view",
//!  "turntable_triangles", "turntable_scale", "renderer"}. `*_cpu_ms_per_view` is process CPU
//! time (all threads) per view: on a shared machine views/s depend on the load, CPU time much less.
Json measureRenderSpeed(const RenderBenchOptions& options = {});

//! `mop bench render`'s text: views/s, CPU ms per view and triangles of each measurement.
std::string renderSpeedText(const Json& result);

}  // namespace mop::sim
