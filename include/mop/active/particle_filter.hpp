#pragma once
//! \file particle_filter.hpp
//! Recognition by localization (sec. 3.5.1, Algorithm 1): a bootstrap particle filter over
//! hypotheses x = (object o, viewpoint ϕ). Particles move with the viewpoint change the robot
//! measured through proprioception (Eq. 20), are weighted by how well the expected view V_est
//! matches the observation (Eq. 21–22), and are resampled by the current likelihood only.
//!
//! Beyond the printed algorithm (docs/active.md, "A filter whose confidence can be trusted"):
//! the observation model is heavy-tailed in the feature distance and its width is learned from
//! the object memory (leave-one-out, `estimateObservationSpread`); resampling by the current
//! likelihood keeps the posterior exact through an importance correction (the printed algorithm
//! multiplies the weights by p(z|x) *and* resamples by it, counting every view twice); particles
//! outside the learned region get the worst in-region likelihood, not more; and a small share of
//! the belief is re-drawn over all objects and viewpoints each step, so that an object whose
//! particles were all lost can be recovered.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mop/active/gaussian_sampler.hpp"
#include "mop/active/view_estimate_map.hpp"
#include "mop/core/rng.hpp"

namespace mop::active {

//! How the particles are resampled after each view.
enum class ResamplingScheme {
  //! Sec. 3.5.1: indices drawn ∝ the current likelihood p(z_t|x) only; each copy keeps the
  //! weight w_{t-1} of its source, the importance correction that keeps Σ w per object equal to
  //! the posterior of Eq. (18) (the default).
  kCurrentLikelihood,
  //! Algorithm 1 as printed: drawn ∝ p(z_t|x) and each copy keeps w_{t-1} · p(z_t|x), so every
  //! observation enters twice (kept for the ablation in docs/active.md).
  kAsPrinted,
  //! Textbook SIR [Gordon 93]: drawn ∝ the posterior weight, weights reset to 1/N.
  kPosterior,
};

//! How p(z | o, ϕ) compares an observation with what was learned (docs/active.md).
enum class ObservationModel {
  //! Σ_k w_k(ϕ) f(‖F_k − z‖): a mixture over the object's keyframes near ϕ (the default; on the
  //! rendered rig the appearance at one viewpoint varies with the hand's roll).
  kKeyframeMixture,
  //! f(‖V_est[ϕ] − z‖), Eq. (21): the distance to the interpolated expected view.
  kInterpolatedView,
};

struct ParticleFilterOptions {
  int particles_per_object = 150;      //!< N/K (sec. 3.6: "150 particles per object")
  double motion_noise = deg2rad(3.0);  //!< σ of the Gaussian of Eq. (20), per angle [rad]
  //! Width σ of the observation model [feature-distance units]; 0 = learned from the object
  //! memory (leave-one-out spread of the keyframes: ViewEstimateMap::mixtureSpread for the
  //! keyframe mixture, ViewEstimateMap::observationSpread for the interpolated view), as the
  //! maximum-likelihood scale of the observation model's own tail (ObservationSpread::scale).
  double likelihood_sigma = 0;
  //! Tail of the observation model in the feature distance d = ‖V_est[x] − z‖ (Eq. 21 prints
  //! the squared distance itself; a likelihood must fall with it):
  //! ν > 0: Student-t, p(z|x) = (1 + d² / (ν σ²))^(−(ν+1)/2), heavy-tailed so that one badly
  //! segmented view cannot eliminate the true object; ν = 0: Gaussian exp(−d² / 2σ²).
  //! ν = kLearnedTailDof (the default): learned_tail_scale × the ν of largest likelihood on the
  //! same leave-one-out distances the width is learned from (ObservationSpread::fitTailDof over
  //! defaultTailDofCandidates()). Chosen over the fixed ν = 1.5 of round 16 by the
  //! pooled log loss of the true object on fresh seeds (docs/active.md, round 17).
  double tail_dof = kLearnedTailDof;
  static constexpr double kLearnedTailDof = -1;
  //! The learned tail is this much heavier than the memory's own: recognition views meet
  //! grasps and segmentations the leave-one-out distances between keyframes do not. 0.5: on the
  //! development sets the fit gives ν = 3 and the cross-validated ν is 1.5 (docs/active.md).
  double learned_tail_scale = 0.5;
  //! Particles that left the learned part of the view sphere get the likelihood of this
  //! distance (sec. 3.5.1: "set to low weights but not discarded entirely"): √2 is the largest
  //! distance between two normalised histograms, so outside is never favoured over inside.
  double outside_distance = 1.4142135623730951;
  //! Hypotheses at most this far [rad] outside the learned region are rated by the region's
  //! nearest edge (the appearance there continued) instead of outside_distance; 0 = every
  //! hypothesis outside gets outside_distance.
  double outside_margin = 0;
  //! Share of the belief re-drawn uniformly over all objects and viewpoints before each view
  //! (recovery from lost hypotheses); 0 = off. Chosen with tail_dof (docs/active.md).
  double redraw_fraction = 0.05;
  ResamplingScheme resampling = ResamplingScheme::kCurrentLikelihood;
  ObservationModel observation = ObservationModel::kKeyframeMixture;
  std::uint64_t seed = 1;
  void validate() const;
};

struct Particle {
  int object = 0;       //!< π_i
  Viewpoint viewpoint;  //!< x^ϕ
  double weight = 0;    //!< w_i (normalised to sum 1 after every step)
};

class ParticleFilter {
 public:
  //! With options.likelihood_sigma = 0 the width is the map's learned spread of the chosen
  //! observation model.
  ParticleFilter(const ViewEstimateMap& map, const ParticleFilterOptions& options = {});

  //! Algorithm 1, initialisation: N/K particles per object drawn uniformly on its view sphere
  //! region, w_0 = p(z_0 | x_0).
  void initialize(const Eigen::VectorXf& z0);
  //! One iteration: move every particle by the action (Δθ, Δφ) plus noise, re-draw a share of
  //! the belief, weight by the new observation, normalise, resample (an empty observation only
  //! moves the particles).
  void update(double dtheta, double dphi, const Eigen::VectorXf& z);
  //! Multiplies the weight of every particle of object o by factor[o] (boosting, sec. 3.5.3).
  void reweightObjects(const Eigen::VectorXd& factor);

  //! p_t^k of Eq. (23).
  Eigen::VectorXd objectProbabilities() const;
  //! H_t = -Σ p log p of Eq. (24) [nats] (the dissertation prints the sum without the minus).
  double entropy() const;
  int mostProbableObject() const;

  const std::vector<Particle>& particles() const { return particles_; }
  const ViewEstimateMap& map() const { return map_; }
  const ParticleFilterOptions& options() const { return options_; }
  //! The width σ in use (learned or given).
  double sigma() const { return sigma_; }
  //! The tail ν in use (given, or learned when options().tail_dof = kLearnedTailDof; 0 = Gaussian).
  double tailDof() const { return nu_; }
  //! Whether a hypothesis at v is rated against the memory (inside the learned region widened
  //! by outside_margin); otherwise it gets likelihoodOfDistance(outside_distance).
  bool rates(const Viewpoint& v) const { return rated_.contains(v); }
  //! p(z | object o, viewpoint v), as used for the weights (up to a constant factor).
  double likelihood(int o, const Viewpoint& v, const Eigen::VectorXf& z) const;
  //! The likelihood of one observation for many hypotheses: prepared once per observation.
  class Evaluator {
   public:
    double operator()(int o, const Viewpoint& v) const;

   private:
    friend class ParticleFilter;
    const ParticleFilter* f_ = nullptr;
    const Eigen::VectorXf* z_ = nullptr;
    std::vector<double> per_keyframe_;  // f(‖F_k − z‖) for the keyframe mixture
    mutable std::vector<float>
        per_cell_;  // mixture per grid cell, computed on first use (< 0: not yet)
  };
  //! `z` must outlive the evaluator.
  Evaluator evaluator(const Eigen::VectorXf& z) const;
  //! f(‖V_est[x] − z‖) with the filter's width: the planner's prediction model (interpolated
  //! views for both the sampled observation and the hypotheses, whatever the filter's model).
  double interpolatedLikelihood(int o, const Viewpoint& v, const Eigen::VectorXf& z) const;
  //! The observation model as a function of the feature distance d.
  double likelihoodOfDistance(double d) const;

 private:
  void normalise();
  void checkDimension(const Eigen::VectorXf& z) const;
  void redraw();
  const ViewEstimateMap& map_;
  ParticleFilterOptions options_;
  ViewRegion rated_;  // the map's region grown by options_.outside_margin
  double sigma_ = 0;
  double nu_ = 0;
  Rng rng_;
  GaussianSampler normal_;
  std::vector<Particle> particles_;
  std::vector<double> scratch_;
};

//! True for an all-zero feature: the segmenter found no object pixels. The filter then only
//! predicts (no weighting), kNN casts no votes and learning keeps no keyframe.
bool isEmptyObservation(const Eigen::VectorXf& z);

//! Shannon entropy −Σ p log p [nats] of a probability vector (zeros contribute 0).
double entropyOf(const Eigen::VectorXd& p);

}  // namespace mop::active
