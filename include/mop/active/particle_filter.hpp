#pragma once
//! \file particle_filter.hpp
//! Recognition by localization (sec. 3.5.1, Algorithm 1): a bootstrap particle filter over
//! hypotheses x = (object o, viewpoint ϕ). Particles move with the viewpoint change the robot
//! measured through proprioception (Eq. 20), are weighted by how well the expected view V_est
//! matches the observation (Eq. 21–22), and are resampled by the current likelihood only.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mop/active/view_estimate_map.hpp"
#include "mop/core/rng.hpp"

namespace mop::active {

struct ParticleFilterOptions {
  int particles = 3000;                   //!< N, split evenly over the K objects
  double motion_noise = deg2rad(3.0);     //!< σ of the Gaussian of Eq. (20), per angle [rad]
  //! Scale of the observation likelihood: p(z|x) = exp(-‖V_est[x] - z‖² / (2 σ²)). Eq. (21)
  //! prints the squared distance itself; a likelihood must fall with that distance.
  double likelihood_sigma = 0.08;
  //! Likelihood floor (robustness to segmentation failures): p ← max(p, floor).
  double likelihood_floor = 1e-4;
  //! Likelihood of particles that left the learned part of the view sphere: low, not zero
  //! (sec. 3.5.1: "set to low weights but not discarded entirely").
  double outside_likelihood = 1e-3;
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
  ParticleFilter(const ViewEstimateMap& map, const ParticleFilterOptions& options = {});

  //! Algorithm 1, initialisation: N/K particles per object drawn uniformly on its view sphere
  //! region, w_0 = p(z_0 | x_0).
  void initialize(const Eigen::VectorXf& z0);
  //! One iteration: move every particle by the action (Δθ, Δφ) plus noise, weight by the new
  //! observation, normalise, resample proportional to the current likelihood.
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
  //! p(z | object o, viewpoint v), as used for the weights.
  double likelihood(int o, const Viewpoint& v, const Eigen::VectorXf& z) const;

 private:
  void normalise();
  const ViewEstimateMap& map_;
  ParticleFilterOptions options_;
  Rng rng_;
  std::vector<Particle> particles_;
  std::vector<double> scratch_;
};

//! Shannon entropy −Σ p log p [nats] of a probability vector (zeros contribute 0).
double entropyOf(const Eigen::VectorXd& p);

}  // namespace mop::active
