#include "mop/active/segmentation_source.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "mop/active/sim_environment.hpp"
#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/json.hpp"
#include "mop/core/rng.hpp"
#include "mop/io/image.hpp"
#include "mop/sim/inhand_dataset.hpp"
#include "mop/sim/inhand_geometry.hpp"
#include "mop/sim/inhand_presets.hpp"
#include "mop/sim/inhand_rig.hpp"

namespace mop::active {

namespace {
constexpr segment::RenderedSourceInfo kBand;  // the viewpoint band's defaults

// A viewpoint drawn area-uniformly from the band.
sim::Viewpoint drawViewpoint(Rng& rng) {
  return sim::sampleViewpoint(rng, {kBand.theta_band_deg[0], kBand.theta_band_deg[1],
                                    kBand.phi_band_deg[0], kBand.phi_band_deg[1]});
}
}  // namespace

void RigInHandSourceOptions::validate() const {
  for (const auto& n : sets)
    if (!sim::isInHandPreset(n)) sim::inHandPresetJson(n);  // throws, listing the names
  requireField(box_size_m == 0 || (box_size_m > 0 && box_size_m < 2), "box_size_m", box_size_m,
               "must be 0 (from the set) or in (0, 2) [m]");
  requireField(encoder_noise_deg >= 0 && encoder_noise_deg <= 10, "encoder_noise_deg",
               encoder_noise_deg, "must be in [0, 10] [deg]");
  requireField(table_samples >= 100, "table_samples", table_samples, "must be >= 100");
}

struct RigInHandSource::Impl {
  RigInHandSourceOptions o;
  std::vector<std::string> groups;
  std::unique_ptr<sim::InHandRig> rig;
  std::vector<std::unique_ptr<sim::ViewpointJointTable>> tables;
  sim::ObjectSet set;
  std::string preset;
  std::uint64_t seed = 0;
  double box_edge = 0;
  int replaced = 0;
  Rng retry_rng{0x4e7};
  std::size_t current = static_cast<std::size_t>(-1);
  std::vector<sim::Viewpoint> targets;
};

RigInHandSource::RigInHandSource(const RigInHandSourceOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->o = options;
  impl_->groups = options.sets.empty() ? sim::inHandPresetNames() : options.sets;
  sim::InHandRigOptions ro;
  ro.encoder_noise_deg = options.encoder_noise_deg;
  ro.render_second_eye = options.stereo;
  ro.validate();
  impl_->rig = std::make_unique<sim::InHandRig>(ro);  // UnavailableError without EGL
}

RigInHandSource::~RigInHandSource() = default;

std::vector<std::string> RigInHandSource::groups() const { return impl_->groups; }

void RigInHandSource::beginGroup(std::size_t group, std::uint64_t seed, int views) {
  requireField(group < impl_->groups.size(), "group", group, "must index groups()");
  Impl& m = *impl_;
  m.preset = m.groups[group];
  m.set = sim::loadInHandPreset(m.preset);
  m.seed = deriveSeed(seed, group);
  m.current = static_cast<std::size_t>(-1);
  Rng rng(deriveSeed(m.seed, 0x5e9));
  m.targets.clear();
  for (int i = 0; i < views; ++i) m.targets.push_back(drawViewpoint(rng));
  m.box_edge = m.o.box_size_m > 0 ? m.o.box_size_m : expectedBoxEdge(m.set);
  m.tables.clear();
  m.tables.resize(m.set.objects.size());
}

segment::InHandSample RigInHandSource::sample(int v) {
  Impl& m = *impl_;
  const std::size_t oi = static_cast<std::size_t>(v) % m.set.objects.size();
  if (oi != m.current) {
    m.rig->setObject(m.set.objects[oi].model);
    m.current = oi;
  }
  if (!m.tables[oi]) {  // one table per object: its palm offset depends on the object
    sim::ViewpointTableOptions to;
    to.samples = m.o.table_samples;
    to.seed = deriveSeed(m.seed, 0x7ab);
    m.tables[oi] = std::make_unique<sim::ViewpointJointTable>(m.rig->geometry(), to);
  }
  const sim::ViewpointJointTable& table = *m.tables[oi];
  constexpr int kMinVisible = 200;
  sim::Viewpoint target = m.targets.at(static_cast<std::size_t>(v));
  sim::InHandView view;
  for (int attempt = 0;; ++attempt) {
    const sim::JointSolution sol = table.solve(target);
    view = m.rig->render(sol.q, deriveSeed(m.seed, 1000 + v + 100000 * attempt));
    if (static_cast<int>(view.object_pixels) >= kMinVisible) break;
    ++m.replaced;
    if (attempt == 50)
      throw DataError("in-hand rig: object '" + m.set.objects[oi].name +
                      "' not visible in 50 viewpoints");
    target = drawViewpoint(m.retry_rng);
  }
  // Encoder noise may push a reading just past a limit; the robot's FK would still use it.
  const sim::InHandGeometry& geometry = m.rig->geometry();
  const Eigen::VectorXd q_believed = geometry.arm().clampToLimits(view.q_reported);
  const sim::InHandState believed = geometry.evaluate(q_believed);
  segment::InHandSample x;
  x.group = "sim-" + m.preset;
  x.left = view.color;
  x.right = view.second_color;
  x.truth = view.mask;
  x.camera = view.state.main_camera;
  x.baseline = geometry.options().baseline_m;
  // N's origin is the object centre (InHandRig::setObject), its axes the hand's.
  x.box.T_object_in_camera =
      view.state.main_camera.T_camera_in_world().inverse() * believed.T_N_in_root;
  x.box.size = Eigen::Vector3d::Constant(m.box_edge);
  x.object = m.set.objects[oi].name;
  if (m.o.self_model) x.self_mask = m.rig->selfMask(q_believed);
  x.robot_truth = view.robot_mask;
  x.viewpoint = {view.state.viewpoint.thetaDeg(), view.state.viewpoint.phiDeg()};
  return x;
}

std::string RigInHandSource::note() const {
  return "sim: the rendered in-hand rig (mop::sim::InHandRig: table, wall, robot arm and hand), "
         "box from forward kinematics of the noisy reported joints; mean_ms is wall-clock per "
         "image in this run (speed: bench_segment)";
}

std::optional<segment::RenderedSourceInfo> RigInHandSource::rendered() const {
  segment::RenderedSourceInfo r;
  r.encoder_noise_deg = impl_->o.encoder_noise_deg;
  r.self_model = impl_->o.self_model;
  r.views_replaced = impl_->replaced;
  return r;
}

segment::InHandExperimentResult runSegmentationRun(const SegmentationRun& run,
                                                   const ProgressOptions& progress) {
  namespace fs = std::filesystem;
  requireField(run.rig.box_size_m == 0 || (run.rig.box_size_m > 0 && run.rig.box_size_m < 2),
               "--box-size", run.rig.box_size_m, "must be 0 (default) or in (0, 2) [m]");
  segment::InHandExperimentOptions o = run.experiment;
  if (run.quick) o.views = std::min(o.views, 12);
  o.segmenter.use_disparity = !run.mono;
  o.segmenter.seed = o.seed;
  o.extended = run.extended;
  o.validate();
  std::unique_ptr<segment::InHandSampleSource> source;
  if (run.source == "sim") {
    RigInHandSourceOptions ro = run.rig;
    ro.sets = options::splitList(run.sets);
    requireField(run.sets.empty() || !ro.sets.empty(), "--sets", run.sets,
                 "names no in-hand preset");
    ro.stereo = !run.mono;
    source = std::make_unique<RigInHandSource>(ro);
  } else if (run.source == "synthetic") {
    source = std::make_unique<segment::SyntheticInHandSource>(run.rig.box_size_m);
  } else {
    throw InvalidArgument("--source " + run.source + ": expected synthetic or sim");
  }
  if (run.out.empty()) throw InvalidArgument("--out: an output directory is required");
  fs::create_directories(run.out);
  const segment::InHandExperimentResult r = segment::runInHandExperiment(o, *source, progress);
  const fs::path out(run.out);
  writeJsonFile((out / "segmentation_inhand.json").string(), r.toJson());
  if (!r.examples.empty())
    io::writeImageAtomic((out / "segmentation_inhand_examples.png").string(), r.examples,
                         std::vector<int>{});
  for (std::size_t page = 0; page < r.worst_pages.size(); ++page) {
    char name[64];
    std::snprintf(name, sizeof name, "segmentation_inhand_worst_%02zu.png", page);
    io::writeImageAtomic((out / name).string(), r.worst_pages[page], std::vector<int>{});
  }
  return r;
}

}  // namespace mop::active
