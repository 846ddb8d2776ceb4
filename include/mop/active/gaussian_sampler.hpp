#pragma once
//! \file gaussian_sampler.hpp
//! Standard normal samples by the ziggurat method (Marsaglia & Tsang, "The Ziggurat Method for
//! Generating Random Variables", J. Stat. Software 5(8), 2000; 128 layers), drawing its bits
//! from a seeded mop::Rng. The particle filter moves every particle with Gaussian noise
//! (Eq. 20): with hundreds of objects that is 10⁵ samples per step, where std::normal_
//! distribution's polar method (a logarithm and a square root per pair) dominated the update.

#include <array>
#include <cstdint>

#include "mop/core/rng.hpp"

namespace mop::active {

class GaussianSampler {
 public:
  GaussianSampler();
  //! One N(0, 1) sample.
  double operator()(Rng& rng) const {
    const auto hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(rng.engine()() >> 32));
    const std::uint32_t iz = static_cast<std::uint32_t>(hz) & 127u;
    if (static_cast<std::uint32_t>(hz < 0 ? -static_cast<std::int64_t>(hz) : hz) < kn_[iz])
      return hz * wn_[iz];
    return tail(rng, hz, iz);
  }

 private:
  double tail(Rng& rng, std::int32_t hz, std::uint32_t iz) const;
  std::array<std::uint32_t, 128> kn_{};
  std::array<double, 128> wn_{}, fn_{};
};

}  // namespace mop::active
