#include "mop/active/gaussian_sampler.hpp"

#include <cmath>

namespace mop::active {

namespace {
constexpr double kR = 3.442619855899;       // start of the tail (128 layers)
constexpr double kV = 9.91256303526217e-3;  // area of every layer
constexpr double kM = 2147483648.0;         // 2^31
}  // namespace

GaussianSampler::GaussianSampler() {
  // Layer boundaries x_i (x_127 = r, going down to x_1), the rejection thresholds k_i = x_{i-1}/x_i
  // scaled to 31-bit integers, the widths w_i = x_i / 2^31 and f_i = exp(−x_i²/2).
  double dn = kR, tn = kR;
  const double q = kV / std::exp(-0.5 * dn * dn);
  kn_[0] = static_cast<std::uint32_t>((dn / q) * kM);
  kn_[1] = 0;
  wn_[0] = q / kM;
  wn_[127] = dn / kM;
  fn_[0] = 1.0;
  fn_[127] = std::exp(-0.5 * dn * dn);
  for (int i = 126; i >= 1; --i) {
    dn = std::sqrt(-2.0 * std::log(kV / dn + std::exp(-0.5 * dn * dn)));
    kn_[static_cast<std::size_t>(i) + 1] = static_cast<std::uint32_t>((dn / tn) * kM);
    tn = dn;
    fn_[static_cast<std::size_t>(i)] = std::exp(-0.5 * dn * dn);
    wn_[static_cast<std::size_t>(i)] = dn / kM;
  }
}

double GaussianSampler::tail(Rng& rng, std::int32_t hz, std::uint32_t iz) const {
  for (;;) {
    const double x = hz * wn_[iz];
    if (iz == 0) {  // the base layer's tail beyond r: Marsaglia's exponential rejection
      double xt, y;
      do {
        xt = -std::log(1.0 - rng.uniform(0, 1)) / kR;
        y = -std::log(1.0 - rng.uniform(0, 1));
      } while (y + y < xt * xt);
      return hz > 0 ? kR + xt : -kR - xt;
    }
    // The wedge between layers iz and iz − 1: accept under the density.
    if (fn_[iz] + rng.uniform(0, 1) * (fn_[iz - 1] - fn_[iz]) < std::exp(-0.5 * x * x)) return x;
    hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(rng.engine()() >> 32));
    iz = static_cast<std::uint32_t>(hz) & 127u;
    if (static_cast<std::uint32_t>(hz < 0 ? -static_cast<std::int64_t>(hz) : hz) < kn_[iz])
      return hz * wn_[iz];
  }
}

}  // namespace mop::active
