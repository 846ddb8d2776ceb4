#pragma once
//! \file rng.hpp
//! Seeded random numbers. Every random choice in mop takes a seed; the same seed gives the
//! same result on the same machine. Independent streams come from deriveSeed(seed, stream).

#include <cstdint>
#include <random>
#include <string_view>

namespace mop {

//! SplitMix64 finaliser: a well-mixed 64-bit hash, used to derive independent seeds.
inline std::uint64_t mixSeed(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

//! Seed of sub-stream `stream` of `seed` (e.g. one per view, per object, per thread).
inline std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream) {
  return mixSeed(seed ^ mixSeed(stream + 0x632be59bd9b4e019ULL));
}

//! 64-bit FNV-1a hash of a string: a seed derived from a name (a view key, a fusion mode). Unlike
//! std::hash, whose values the standard leaves to the implementation, it is the same on every
//! platform, compiler and build type, so the same seed gives byte-identical outputs everywhere.
inline std::uint64_t stableHash(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

//! A seeded 64-bit Mersenne Twister with convenience draws.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  std::mt19937_64& engine() { return engine_; }
  //! Uniform real in [lo, hi).
  double uniform(double lo = 0.0, double hi = 1.0) {
    return std::uniform_real_distribution<double>(lo, hi)(engine_);
  }
  //! Uniform integer in [lo, hi] (inclusive).
  std::int64_t uniformInt(std::int64_t lo, std::int64_t hi) {
    return std::uniform_int_distribution<std::int64_t>(lo, hi)(engine_);
  }
  double normal(double mean = 0.0, double stddev = 1.0) {
    return std::normal_distribution<double>(mean, stddev)(engine_);
  }
  bool bernoulli(double p) { return std::bernoulli_distribution(p)(engine_); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace mop
