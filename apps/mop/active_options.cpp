#include "active_options.hpp"

#include <algorithm>
#include <map>
#include <string>

#include "cli.hpp"

namespace mop::cli {

active::WorldOptions WorldArgs::resolve() const {
  active::WorldOptions w = world;
  if (!region_deg.empty()) {
    if (region_deg.size() != 4)
      throw UsageError("--region takes four values: theta_min theta_max phi_min phi_max [deg]");
    active::ViewRegion r;
    r.theta_min = active::deg2rad(region_deg[0]);
    r.theta_max = active::deg2rad(region_deg[1]);
    r.phi_min = active::deg2rad(region_deg[2]);
    r.phi_max = active::deg2rad(region_deg[3]);
    w.region = r;
  }
  return w;
}

void addWorldOptions(CLI::App* cmd, WorldArgs& a) {
  active::WorldOptions& w = a.world;
  cmd->add_option("--world", w.kind,
                  "box: analytic coloured boxes; sim: the rendered iCub rig holding an object set")
      ->check(CLI::IsMember({"box", "sim"}))
      ->capture_default_str();
  cmd->add_option("--objects", w.objects,
                  "box: number of boxes; sim: at most this many objects of the set")
      ->check(CLI::Range(2, 2000))
      ->capture_default_str();
  cmd->add_option("--palette", w.palette, "box: number of side colours")
      ->check(CLI::Range(2, 64))
      ->capture_default_str();
  cmd->add_option("--noise", w.noise, "box: observation noise (std. dev. per histogram bin)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option(
         "--set", w.set,
         "sim: object set, a preset (boxes24, cups-dots, brown-cups, teaboxes, office8) or a "
         "mop-object-set JSON file")
      ->capture_default_str();
  cmd->add_flag("--truth-mask", w.truth_mask,
                "sim: describe the renderer's object mask instead of segmenting the eye image");
  cmd->add_option("--segmenter", w.segmenter,
                  "sim: in-hand segmenter, extended (segment::extendedOptions) or self-model "
                  "(dissertation pipeline + self mask, inner box 0.35: the earlier rig results)")
      ->check(CLI::IsMember({"extended", "self-model"}))
      ->capture_default_str();
  cmd->add_option("--encoder-noise", w.encoder_noise_deg, "sim: joint encoder noise [deg]")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--table-samples", w.table_samples, "sim: joint samples of each viewpoint table")
      ->check(CLI::Range(std::size_t{100}, std::size_t{10000000}))
      ->capture_default_str();
  cmd->add_option(
         "--region", a.region_deg,
         "reachable view-sphere region: theta_min theta_max phi_min phi_max [deg] (default "
         "0 90 160 270; 20 90 160 270 for office8, teaboxes, brown-cups: sec. 3.6)")
      ->expected(4);
  cmd->add_option("--seed", w.seed, "seed of the world, the learning and the trials")
      ->capture_default_str();
}

void addRecognizerOptions(CLI::App* cmd, RecognizerArgs& r) {
  cmd->add_option("--particles-per-object", r.particles_per_object,
                  "particle filter: particles per object (sec. 3.6: 150)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--planning-particles", r.planning_particles,
                  "planner: particles drawn by weight to rate an action (sec. 3.6: 300)")
      ->check(CLI::Range(2, 100000))
      ->capture_default_str();
  cmd->add_option(
         "--planner-search", r.search,
         "raster: recursive 9 x 14 raster refined to +-1 deg (sec. 3.6); grid: flat 10 deg grid")
      ->check(CLI::IsMember({"raster", "grid"}))
      ->capture_default_str();
  cmd->add_option("--criterion", r.criterion,
                  "planner: entropy (expected information gain, Eq. 25-29, the default) or "
                  "variance (Eq. 30-32, the surrogate the dissertation's runs used)")
      ->check(CLI::IsMember({"variance", "entropy"}))
      ->capture_default_str();
  cmd->add_option("--likelihood-sigma", r.sigma,
                  "observation width; 0 = learned from the object memory (leave-one-out)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--tail-dof", r.tail_dof,
                  "observation model tail: Student-t degrees of freedom; 0 = Gaussian; learned = "
                  "half the most likely of 0.5 ... 30 on the memory's leave-one-out distances")
      ->transform(CLI::Transformer(std::map<std::string, std::string>{{"learned", "-1"}}))
      ->check(CLI::Range(0.0, 1000.0) | CLI::IsMember({"-1"}))  // after the transform
      ->default_str(r.tail_dof == active::ParticleFilterOptions::kLearnedTailDof
                        ? "learned"
                        : std::to_string(r.tail_dof));
  cmd->add_option("--redraw", r.redraw, "share of the belief re-drawn over all objects each view")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  cmd->add_option("--outside-margin", r.outside_margin_deg,
                  "hypotheses up to this far outside the learned region are rated by its edge "
                  "instead of the outside likelihood [deg]; 0 = all outside get it")
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  cmd->add_option("--revisit-angle", r.revisit_deg,
                  "planner: skip candidate views closer than this to a view already seen in the "
                  "trial [deg]; 0 = off (the dissertation's planner)")
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  cmd->add_option("--resampling", r.resampling,
                  "current: by the current likelihood, importance-corrected (default); printed: "
                  "Algorithm 1 as printed (each view counted twice); posterior: textbook SIR")
      ->check(CLI::IsMember({"current", "printed", "posterior"}))
      ->capture_default_str();
  cmd->add_option("--observation", r.observation,
                  "mixture: compare with each keyframe near the hypothesised view (default); "
                  "interpolated: with their interpolated average V_est (Eq. 21)")
      ->check(CLI::IsMember({"mixture", "interpolated"}))
      ->capture_default_str();
  cmd->add_option("--motion-noise", r.motion_noise_deg,
                  "particle motion noise per angle [deg] (Eq. 20)")
      ->check(CLI::Range(0.0, 45.0))
      ->capture_default_str();
  cmd->add_option(
         "--mixture-prediction", r.mixture_prediction,
         "expected-entropy planner: predict with the keyframe mixture while the memory has at "
         "most this many keyframes (keeps their n x n distances); 0 = interpolated views")
      ->check(CLI::Range(0, 20000))
      ->capture_default_str();
  cmd->add_option("--knn-k", r.knn_k, "neighbours of the kNN baseline (sec. 3.6: 3)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_option("--boost-views", r.boost_views,
                  "boosting: apply the appearance clusters to the first N views only (0 = every "
                  "view, sec. 3.5.3)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd->add_option(
         "--stop-entropy", r.stop_entropy,
         "stop a trial once the entropy is below this [nats] (Algorithm 1's H_des); 0 = never")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
}

void capQuickObjects(active::WorldOptions& w) {
  w.objects = std::min(w.objects, w.kind == "sim" ? 4 : 8);
}
int quickViews(const active::WorldOptions& w) { return w.kind == "sim" ? 30 : 60; }

}  // namespace mop::cli
