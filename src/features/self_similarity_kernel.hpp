#pragma once
// The inner loop of self-similarity (self_similarity.cpp): the correlation of a patch with a
// run of windows, out[k] = Σ_t patch[t] · src[t][k] for k < n, where src[t] points at the
// image pixel under patch tap t for the first window. The SSD of the patch against window k is
// then Σ patch² + Σ window² − 2 · out[k]; on 8-bit grey values every term is an integer below
// 2^24, so this equals the directly summed SSD exactly in float (and the order of the sums and
// a fused multiply-add do not matter).
//
// Blocks of 16 and 4 windows (OpenCV universal-intrinsic vectors of 4) keep their sums in
// registers across all taps: one load and one multiply-add per tap and 4 windows, instead of
// reloading and storing an accumulator per tap. A run that is not a multiple of 4 ends with one
// block overlapping the previous one (it writes the same values again). On a CPU with AVX2 and
// FMA (mop/core/cpu.hpp) the same blocks run 8 windows per vector: the sums are exact integers,
// so both variants give the same values.

#include <opencv2/core/hal/intrin.hpp>

#include "mop/core/cpu.hpp"
#if MOP_HAVE_AVX2_VARIANTS
#include <immintrin.h>
#endif

namespace mop::features::detail {

inline void correlateBlock16(const float* patch, const float* const* src, int taps, int k,
                             float* out) {
  cv::v_float32x4 a0 = cv::v_setzero_f32(), a1 = a0, a2 = a0, a3 = a0;
  for (int t = 0; t < taps; ++t) {
    const cv::v_float32x4 c = cv::v_setall_f32(patch[t]);
    const float* s = src[t] + k;
    a0 = cv::v_fma(c, cv::v_load(s), a0);
    a1 = cv::v_fma(c, cv::v_load(s + 4), a1);
    a2 = cv::v_fma(c, cv::v_load(s + 8), a2);
    a3 = cv::v_fma(c, cv::v_load(s + 12), a3);
  }
  cv::v_store(out + k, a0);
  cv::v_store(out + k + 4, a1);
  cv::v_store(out + k + 8, a2);
  cv::v_store(out + k + 12, a3);
}

inline void correlateBlock4(const float* patch, const float* const* src, int taps, int k,
                            float* out) {
  cv::v_float32x4 a = cv::v_setzero_f32();
  for (int t = 0; t < taps; ++t)
    a = cv::v_fma(cv::v_setall_f32(patch[t]), cv::v_load(src[t] + k), a);
  cv::v_store(out + k, a);
}

inline void correlateWindowsPortable(const float* patch, const float* const* src, int taps, int n,
                                     float* out) {
  if (n < 4) {
    for (int k = 0; k < n; ++k) {
      float a = 0.f;
      for (int t = 0; t < taps; ++t) a += patch[t] * src[t][k];
      out[k] = a;
    }
    return;
  }
  int k = 0;
  for (; k + 16 <= n; k += 16) correlateBlock16(patch, src, taps, k, out);
  for (; k + 4 <= n; k += 4) correlateBlock4(patch, src, taps, k, out);
  if (k < n) correlateBlock4(patch, src, taps, n - 4, out);
}
#if MOP_HAVE_AVX2_VARIANTS
__attribute__((target("avx2,fma"))) inline void correlateBlock8Avx2(const float* patch,
                                                                    const float* const* src,
                                                                    int taps, int k, float* out) {
  __m256 a = _mm256_setzero_ps();
  for (int t = 0; t < taps; ++t)
    a = _mm256_fmadd_ps(_mm256_set1_ps(patch[t]), _mm256_loadu_ps(src[t] + k), a);
  _mm256_storeu_ps(out + k, a);
}
// Blocks of 32 and 8 windows, 8 per vector; the tail as in the portable variant.
__attribute__((target("avx2,fma"))) inline void correlateWindowsAvx2(const float* patch,
                                                                     const float* const* src,
                                                                     int taps, int n, float* out) {
  if (n < 8) {
    correlateWindowsPortable(patch, src, taps, n, out);
    return;
  }
  int k = 0;
  for (; k + 32 <= n; k += 32) {
    __m256 a0 = _mm256_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
    for (int t = 0; t < taps; ++t) {
      const __m256 c = _mm256_set1_ps(patch[t]);
      const float* s = src[t] + k;
      a0 = _mm256_fmadd_ps(c, _mm256_loadu_ps(s), a0);
      a1 = _mm256_fmadd_ps(c, _mm256_loadu_ps(s + 8), a1);
      a2 = _mm256_fmadd_ps(c, _mm256_loadu_ps(s + 16), a2);
      a3 = _mm256_fmadd_ps(c, _mm256_loadu_ps(s + 24), a3);
    }
    _mm256_storeu_ps(out + k, a0);
    _mm256_storeu_ps(out + k + 8, a1);
    _mm256_storeu_ps(out + k + 16, a2);
    _mm256_storeu_ps(out + k + 24, a3);
  }
  for (; k + 8 <= n; k += 8) correlateBlock8Avx2(patch, src, taps, k, out);
  if (k < n) correlateBlock8Avx2(patch, src, taps, n - 8, out);  // overlaps the previous block
}
#endif
inline void correlateWindows(const float* patch, const float* const* src, int taps, int n,
                             float* out) {
#if MOP_HAVE_AVX2_VARIANTS
  if (useAvx2()) {
    correlateWindowsAvx2(patch, src, taps, n, out);
    return;
  }
#endif
  correlateWindowsPortable(patch, src, taps, n, out);
}
}  // namespace mop::features::detail
