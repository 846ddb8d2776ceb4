#include "mop/active/recognizer_settings.hpp"

#include "mop/core/check.hpp"

namespace mop::active {

ParticleFilterOptions RecognizerSettings::filter() const {
  requireField(resampling == "current" || resampling == "printed" || resampling == "posterior",
               "resampling", resampling, "must be current, printed or posterior");
  requireField(observation == "mixture" || observation == "interpolated", "observation",
               observation, "must be mixture or interpolated");
  ParticleFilterOptions f;
  f.particles_per_object = particles_per_object;
  f.likelihood_sigma = sigma;
  f.tail_dof = tail_dof;
  f.redraw_fraction = redraw;
  f.outside_margin = deg2rad(outside_margin_deg);
  f.motion_noise = deg2rad(motion_noise_deg);
  f.resampling = resampling == "printed"     ? ResamplingScheme::kAsPrinted
                 : resampling == "posterior" ? ResamplingScheme::kPosterior
                                             : ResamplingScheme::kCurrentLikelihood;
  f.observation = observation == "interpolated" ? ObservationModel::kInterpolatedView
                                                : ObservationModel::kKeyframeMixture;
  f.validate();
  return f;
}

ActionPlannerOptions RecognizerSettings::planner() const {
  requireField(search == "raster" || search == "grid", "planner_search", search,
               "must be raster or grid");
  requireField(criterion == "entropy" || criterion == "variance", "criterion", criterion,
               "must be entropy or variance");
  ActionPlannerOptions p;
  p.revisit_angle = deg2rad(revisit_deg);
  p.sampled_particles = planning_particles;
  p.search = search == "grid" ? CandidateSearch::kGrid : CandidateSearch::kRecursiveRaster;
  p.criterion =
      criterion == "entropy" ? PlanningCriterion::kExpectedEntropy : PlanningCriterion::kVariance;
  p.mixture_prediction_max_keyframes = mixture_prediction;
  p.validate();
  return p;
}

TrialOptions RecognizerSettings::trial(const std::string& recognizer, bool planned, bool boosting,
                                       int iterations) const {
  requireField(recognizer == "pf" || recognizer == "knn", "recognizer", recognizer,
               "must be pf or knn");
  requireField(knn_k >= 1, "knn_k", knn_k, "must be >= 1");
  requireField(stop_entropy >= 0, "stop_entropy", stop_entropy, "must be >= 0");
  requireField(boost_views >= 0, "boost_views", boost_views, "must be >= 0 (0: every view)");
  TrialOptions to;
  to.recognizer = recognizer == "knn" ? Recognizer::kKnn : Recognizer::kParticleFilter;
  to.planned = planned;
  to.boosting = boosting;
  to.iterations = iterations;
  to.filter = filter();
  to.planner = planner();
  to.knn_k = knn_k;
  to.stop_entropy = stop_entropy;
  to.boost_views = boost_views;
  return to;
}

}  // namespace mop::active
