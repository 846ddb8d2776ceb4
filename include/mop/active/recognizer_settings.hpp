#pragma once
//! \file recognizer_settings.hpp
//! The recogniser's parameters by name, as `mop active recognize` and the experiments take them
//! (`--particles-per-object`, `--criterion entropy`, ...) and mop_active_node reads them from its
//! ROS parameters: one set of names and defaults, turned into the filter's, planner's and
//! trial's options here.

#include <string>

#include "mop/active/recognition_trial.hpp"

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
};

}  // namespace mop::active
