#pragma once
//! \file cpu.hpp
//! Run-time CPU dispatch for the few inner loops that have a wider (AVX2 + FMA) variant beside
//! the portable one. mop is built for baseline x86-64 (or any other architecture); on a CPU with
//! AVX2 and FMA those loops take their 8-lane variant, which gives the same results as the
//! portable one (each variant's header says why). MOP_SIMD=portable in the environment forces
//! the portable loops (to compare, or to rule the wide ones out).

#include <cstdlib>
#include <cstring>

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define MOP_HAVE_AVX2_VARIANTS 1
#else
#define MOP_HAVE_AVX2_VARIANTS 0
#endif

namespace mop {

//! True when the wide variants run: the CPU has AVX2 and FMA and MOP_SIMD is not "portable".
//! Decided once per process.
inline bool useAvx2() {
#if MOP_HAVE_AVX2_VARIANTS
  static const bool use = [] {
    const char* env = std::getenv("MOP_SIMD");
    if (env && std::strcmp(env, "portable") == 0) return false;
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  }();
  return use;
#else
  return false;
#endif
}

}  // namespace mop
