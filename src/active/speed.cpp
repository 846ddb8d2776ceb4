#include "mop/active/speed.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "mop/active/action_planner.hpp"
#include "mop/active/box_world.hpp"
#include "mop/core/check.hpp"

namespace mop::active {

void SpeedOptions::validate() const {
  requireField(!objects.empty(), "SpeedOptions.objects", "[]", "must not be empty");
  for (int k : objects) requireField(k >= 2, "SpeedOptions.objects", k, "every entry must be >= 2");
  requireField(particles_per_object >= 1, "SpeedOptions.particles_per_object", particles_per_object,
               "must be >= 1");
  requireField(planning_particles >= 2, "SpeedOptions.planning_particles", planning_particles,
               "must be >= 2");
  requireField(keyframes_per_object >= 2, "SpeedOptions.keyframes_per_object", keyframes_per_object,
               "must be >= 2");
  requireField(feature_dim >= 2, "SpeedOptions.feature_dim", feature_dim, "must be >= 2");
  requireField(repeats >= 1, "SpeedOptions.repeats", repeats, "must be >= 1");
}

namespace {

template <typename Fn>
double medianMs(int repeats, Fn fn) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto a = std::chrono::steady_clock::now();
    fn();
    t.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
  }
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

}  // namespace

SpeedReport measureSpeed(const SpeedOptions& options) {
  options.validate();
  SpeedReport report;
  report.options = options;
  for (int K : options.objects) {
    // A box world whose sides carry one of feature_dim colours: feature_dim-bin histograms.
    const BoxWorld world(K, options.feature_dim,
                         deriveSeed(options.seed, static_cast<std::uint64_t>(K)));
    const ViewRegion region;
    const ObjectMemory memory =
        world.learn(options.keyframes_per_object, region, options.seed, 0.01);
    const ViewEstimateMap map(memory);
    ParticleFilterOptions fo;
    fo.particles_per_object = options.particles_per_object;
    ParticleFilter pf(map, fo);
    Rng rng(deriveSeed(options.seed, 7));
    const Viewpoint start{0.8, 3.5};
    pf.initialize(world.observe(0, start, 0.01, &rng));
    SpeedRow row;
    row.objects = K;
    row.tail_dof = pf.tailDof();
    std::vector<Eigen::VectorXf> views;
    for (int r = 0; r < options.repeats; ++r)
      views.push_back(world.observe(0, start.moved(0.01 * r, 0), 0.01, &rng));
    int n = 0;
    row.update_ms = medianMs(options.repeats, [&] {
      pf.update(0.01, 0.0, views[static_cast<std::size_t>(n++ % options.repeats)]);
    });
    ActionPlannerOptions po;
    po.sampled_particles = options.planning_particles;
    po.criterion = PlanningCriterion::kVariance;
    ActionPlanner variance(po);
    row.variance_planning_ms = medianMs(options.repeats, [&] {
      row.candidates = static_cast<int>(variance.plan(pf, start, region).candidates.size());
    });
    if (K <= options.entropy_max_objects) {
      po.criterion = PlanningCriterion::kExpectedEntropy;
      ActionPlanner entropy(po);
      row.entropy_planning_ms = medianMs(options.repeats, [&] { entropy.plan(pf, start, region); });
    }
    row.memory_mb =
        static_cast<double>(map.memoryBytes() + pf.particles().size() * sizeof(Particle)) /
        (1024.0 * 1024.0);
    report.rows.push_back(row);
  }
  return report;
}

std::string SpeedReport::table() const {
  std::string out;
  char line[160];
  std::snprintf(line, sizeof line, "%8s %10s %12s %12s %10s %10s\n", "objects", "update ms",
                "variance ms", "entropy ms", "candidates", "memory MB");
  out += line;
  for (const auto& r : rows) {
    std::snprintf(line, sizeof line, "%8d %10.3f %12.3f %12.3f %10d %10.1f\n", r.objects,
                  r.update_ms, r.variance_planning_ms, r.entropy_planning_ms, r.candidates,
                  r.memory_mb);
    out += line;
  }
  return out;
}

Json SpeedReport::toJson() const {
  const SpeedRow& h = rows.front();
  Json scaling = Json::array();
  for (const auto& r : rows)
    scaling.push_back({{"objects", r.objects},
                       {"update_ms", r.update_ms},
                       {"variance_planning_ms", r.variance_planning_ms},
                       {"entropy_planning_ms", r.entropy_planning_ms},
                       {"candidates", r.candidates},
                       {"memory_mb", r.memory_mb},
                       {"tail_dof", r.tail_dof}});
  return {{"objects", h.objects},
          {"particles_per_object", options.particles_per_object},
          {"planning_particles", options.planning_particles},
          {"keyframes_per_object", options.keyframes_per_object},
          {"feature_dim", options.feature_dim},
          {"update_ms", h.update_ms},
          {"variance_planning_ms", h.variance_planning_ms},
          {"entropy_planning_ms", h.entropy_planning_ms},
          {"candidates", h.candidates},
          {"tail_dof", h.tail_dof},
          {"search", "recursive raster 9 x 14, refined to +-1 deg"},
          {"scaling", scaling}};
}

}  // namespace mop::active
