#pragma once
//! \file recognizer_settings.hpp
//! The recogniser's parameters by name, as `mop active recognize` and the experiments take them
//! (`--particles-per-object`, `--criterion entropy`, ...) and mop_active_node reads them from its
//! ROS parameters: one set of names and defaults, turned into the filter's, planner's and
//! trial's options here.

#include <string>

#include "mop/active/recognition_trial.hpp"
#include "mop/core/options.hpp"

namespace mop::active {

struct RecognizerSettings {
  int particles_per_object = 150;
  int planning_particles = 300;
  std::string search = "raster";        //!< raster | grid
  std::string criterion = "entropy";    //!< entropy | variance
  std::string resampling = "current";   //!< current | printed | posterior
  std::string observation = "mixture";  //!< mixture | interpolated
  double sigma = 0;
  double tail_dof = ParticleFilterOptions{}.tail_dof,
         redraw = ParticleFilterOptions{}.redraw_fraction;
  double motion_noise_deg = 3;
  double outside_margin_deg = 0;  //!< ParticleFilterOptions::outside_margin [deg]
  double revisit_deg = 20;        //!< ActionPlannerOptions::revisit_angle [deg]
  int knn_k = 3;
  int mixture_prediction = 0;
  double stop_entropy = 0;
  int boost_views = 0;  //!< TrialOptions::boost_views
  //! InvalidArgument naming the field for an unknown name or a value out of range.
  ParticleFilterOptions filter() const;
  ActionPlannerOptions planner() const;
  //! The trial's options: `recognizer` "pf" or "knn", planned (false = random views), boosting.
  TrialOptions trial(const std::string& recognizer, bool planned, bool boosting,
                     int iterations) const;

  //! The settings' flags. `--tail-dof` also takes "learned" (ParticleFilterOptions::
  //! kLearnedTailDof, -1), which a front end maps to the number.
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.particles_per_object,
      field("--particles-per-object", "particle filter: particles per object (sec. 3.6: 150)")
          .range(1, 100000));
    v(o.planning_particles,
      field("--planning-particles",
            "planner: particles drawn by weight to rate an action (sec. 3.6: 300)")
          .range(2, 100000));
    v(o.search, field("--planner-search",
                      "raster: recursive 9 x 14 raster refined to +-1 deg "
                      "(sec. 3.6); grid: flat 10 deg grid")
                    .oneOf({"raster", "grid"}));
    v(o.criterion, field("--criterion",
                         "planner: entropy (expected information gain, Eq. 25-29, the default) or "
                         "variance (Eq. 30-32, the surrogate the dissertation's runs used)")
                       .oneOf({"variance", "entropy"}));
    v(o.sigma, field("--likelihood-sigma",
                     "observation width; 0 = learned from the object memory (leave-one-out)")
                   .range(0.0, 10.0));
    v(o.tail_dof, field("--tail-dof",
                        "observation model tail: Student-t degrees of freedom; 0 = Gaussian; "
                        "learned = half the most likely of 0.5 ... 30 on the memory's "
                        "leave-one-out distances"));
    v(o.redraw,
      field("--redraw", "share of the belief re-drawn over all objects each view").range(0.0, 0.5));
    v(o.outside_margin_deg,
      field("--outside-margin",
            "hypotheses up to this far outside the learned region are rated by its edge instead "
            "of the outside likelihood [deg]; 0 = all outside get it")
          .range(0.0, 180.0));
    v(o.revisit_deg,
      field("--revisit-angle",
            "planner: skip candidate views closer than this to a view already seen in the trial "
            "[deg]; 0 = off (the dissertation's planner)")
          .range(0.0, 180.0));
    v(o.resampling,
      field("--resampling",
            "current: by the current likelihood, importance-corrected (default); printed: "
            "Algorithm 1 as printed (each view counted twice); posterior: textbook SIR")
          .oneOf({"current", "printed", "posterior"}));
    v(o.observation,
      field("--observation",
            "mixture: compare with each keyframe near the hypothesised view (default); "
            "interpolated: with their interpolated average V_est (Eq. 21)")
          .oneOf({"mixture", "interpolated"}));
    v(o.motion_noise_deg,
      field("--motion-noise", "particle motion noise per angle [deg] (Eq. 20)").range(0.0, 45.0));
    v(o.mixture_prediction,
      field("--mixture-prediction",
            "expected-entropy planner: predict with the keyframe mixture while the memory has at "
            "most this many keyframes (keeps their n x n distances); 0 = interpolated views")
          .range(0, 20000));
    v(o.knn_k, field("--knn-k", "neighbours of the kNN baseline (sec. 3.6: 3)").range(1, 100));
    v(o.boost_views, field("--boost-views",
                           "boosting: apply the appearance clusters to the "
                           "first N views only (0 = every view, sec. 3.5.3)")
                         .range(0, 1000));
    v(o.stop_entropy,
      field("--stop-entropy",
            "stop a trial once the entropy is below this [nats] (Algorithm 1's H_des); 0 = never")
          .range(0.0, 10.0));
  }
};

}  // namespace mop::active
