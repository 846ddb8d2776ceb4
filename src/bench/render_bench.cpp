#include "mop/bench/render_bench.hpp"

#include <chrono>
#include <ctime>
#include <sstream>

#include "mop/core/check.hpp"
#include "mop/sim/household.hpp"
#include "mop/sim/inhand_presets.hpp"
#include "mop/sim/inhand_rig.hpp"
#include "mop/sim/object_set.hpp"
#include "mop/sim/turntable.hpp"

namespace mop::sim {

void RenderBenchOptions::validate() const {
  requireField(inhand_views >= 1, "RenderBenchOptions.inhand_views", inhand_views, "must be >= 1");
  requireField(inhand_rig_views >= 0, "RenderBenchOptions.inhand_rig_views", inhand_rig_views,
               "must be >= 0");
  requireField(turntable_views >= 1, "RenderBenchOptions.turntable_views", turntable_views,
               "must be >= 1");
  requireField(turntable_scale > 0.01 && turntable_scale <= 4, "RenderBenchOptions.turntable_scale",
               turntable_scale, "must be in (0.01, 4]");
}

InHandBenchScene makeInHandBenchScene() {
  InHandBenchScene b;
  const ObjectEntry cup = objectFromJson(householdObject("cups", 0, 1), "bench");
  // Eye camera at the origin looking along +y (world z up), the cup 0.3 m ahead, tilted.
  Eigen::Isometry3d T_cam = Eigen::Isometry3d::Identity();
  T_cam.linear() << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // camera x = world x, y = -z, z = +y
  b.camera = PinholeCamera(Intrinsics{257.0, 257.0, 159.5, 119.5, 320, 240}, {}, T_cam);
  Eigen::Isometry3d T_obj = Eigen::Isometry3d::Identity();
  T_obj.linear() =
      Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 0.3, 0).normalized()).toRotationMatrix();
  T_obj.translation() = Eigen::Vector3d(0.0, 0.3, -0.04);
  b.scene.objects.push_back({cup.model, T_obj, 1});
  auto plane = [](const Eigen::Vector3f& size, const Rgb& c) {
    auto m = std::make_shared<Model>();
    Part p;
    p.mesh = std::make_shared<Mesh>(makeBox(size));
    p.material.diffuse = c;
    m->parts.push_back(p);
    return m;
  };
  b.scene.objects.push_back({plane({1.5f, 1.0f, 0.02f}, Rgb(0.6f, 0.5f, 0.4f)),
                             Eigen::Isometry3d(Eigen::Translation3d(0, 0.6, -0.25)), 2});
  b.scene.objects.push_back({plane({2.0f, 0.02f, 1.5f}, Rgb(0.8f, 0.8f, 0.82f)),
                             Eigen::Isometry3d(Eigen::Translation3d(0, 1.2, 0.2)), 3});
  Light fill;
  fill.vector = Eigen::Vector3d(-0.5, 0.5, -0.3);
  fill.intensity = 0.3f;
  b.scene.lights.push_back(fill);
  return b;
}

namespace {
//! Process CPU time [s] (every thread, so llvmpipe's rasteriser threads count too).
double cpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }
}  // namespace

Json measureRenderSpeed(const RenderBenchOptions& o) {
  o.validate();
  using clock = std::chrono::steady_clock;
  Json out;
  {
    Renderer renderer;
    const InHandBenchScene b = makeInHandBenchScene();
    renderer.render(b.scene, b.camera);  // warm-up: uploads meshes, compiles shaders
    const double c0 = cpuSeconds();
    const auto t0 = clock::now();
    std::size_t checksum = 0;
    for (int i = 0; i < o.inhand_views; ++i) {
      const RenderResult r = renderer.render(b.scene, b.camera);
      checksum += r.object_id.at<int>(120, 160);
    }
    const double s = std::chrono::duration<double>(clock::now() - t0).count();
    out["inhand_views_per_s"] = o.inhand_views / s;
    out["inhand_cpu_ms_per_view"] = 1000.0 * (cpuSeconds() - c0) / o.inhand_views;
    out["inhand_triangles"] = b.scene.triangleCount();
    out["inhand_width"] = b.camera.width();
    out["inhand_height"] = b.camera.height();
    out["inhand_views"] = o.inhand_views;
    out["renderer"] = renderer.description();
    (void)checksum;
  }
  if (o.inhand_rig_views > 0) {
    // The whole in-hand rig view (InHandRig::render): robot, table and wall, both eyes (colour,
    // main eye also depth + ids -> mask), optics blur and sensor noise; cups-dots object 0.
    InHandRig rig;
    rig.setObject(loadInHandPreset("cups-dots").objects.at(0).model);
    const Eigen::VectorXd q = rig.geometry().homePose();
    rig.render(q, 1);  // warm-up
    const double c0 = cpuSeconds();
    const auto t0 = clock::now();
    std::size_t pixels = 0;
    for (int i = 0; i < o.inhand_rig_views; ++i)
      pixels += rig.render(q, static_cast<std::uint64_t>(i)).object_pixels;
    const double s = std::chrono::duration<double>(clock::now() - t0).count();
    out["inhand_rig_views_per_s"] = o.inhand_rig_views / s;
    out["inhand_rig_cpu_ms_per_view"] = 1000.0 * (cpuSeconds() - c0) / o.inhand_rig_views;
    out["inhand_rig_triangles"] = rig.triangleCount();
    out["inhand_rig_views"] = o.inhand_rig_views;
    (void)pixels;
  }
  {
    TurntableRigOptions ro;
    ro.scale = o.turntable_scale;
    TurntableRig rig(ro);
    const ObjectEntry obj = objectFromJson(householdObject("coffee_pots", 0, 1), "bench");
    std::size_t triangles = rig.renderView(obj, 0, 1).triangles;  // warm-up
    const double c0 = cpuSeconds();
    const auto t0 = clock::now();
    for (int i = 0; i < o.turntable_views; ++i)
      triangles = rig.renderView(obj, i % ro.views, i).triangles;
    const double s = std::chrono::duration<double>(clock::now() - t0).count();
    out["turntable_views_per_s"] = o.turntable_views / s;
    out["turntable_cpu_ms_per_view"] = 1000.0 * (cpuSeconds() - c0) / o.turntable_views;
    out["turntable_triangles"] = triangles;
    out["turntable_scale"] = o.turntable_scale;
    out["turntable_views"] = o.turntable_views;
    auto size = [](const PinholeCamera& c) {
      return std::to_string(c.width()) + "x" + std::to_string(c.height());
    };
    out["turntable_sensors"] =
        Json::array({"left " + size(rig.leftCamera()), "right " + size(rig.rightCamera()),
                     "tof " + size(rig.tofCamera()) + " (3x3 sub-rays)"});
  }
  return out;
}

std::string renderSpeedText(const Json& r) {
  std::ostringstream s;
  s << "renderer: " << r["renderer"].get<std::string>() << "\n"
    << "in-hand " << r["inhand_width"] << "x" << r["inhand_height"] << ": "
    << r["inhand_views_per_s"].get<double>() << " views/s, "
    << r["inhand_cpu_ms_per_view"].get<double>() << " CPU ms/view (" << r["inhand_triangles"]
    << " triangles)\n";
  if (r.contains("inhand_rig_views_per_s"))
    s << "in-hand rig (stereo + mask + noise): " << r["inhand_rig_views_per_s"].get<double>()
      << " views/s, " << r["inhand_rig_cpu_ms_per_view"].get<double>() << " CPU ms/view ("
      << r["inhand_rig_triangles"] << " triangles)\n";
  s << "turntable (scale " << r["turntable_scale"]
    << "): " << r["turntable_views_per_s"].get<double>() << " views/s, "
    << r["turntable_cpu_ms_per_view"].get<double>() << " CPU ms/view (" << r["turntable_triangles"]
    << " triangles)\n";
  return s.str();
}

}  // namespace mop::sim
