// SPDX-License-Identifier: MIT
/// \file
/// Triangulation4's batched conflict determinants (triangulation4_lanes.h) with AVX2: two cells
/// per 256-bit operation, one per 128-bit lane. Built with -mavx2 -mno-fma
/// (delaunay/CMakeLists.txt) and called only when the CPU has AVX2; every operation below acts
/// on each 128-bit lane on its own (vunpcklpd, vunpckhpd, vpermilpd, vhaddpd are in-lane), so
/// each lane runs the kernel's SSE2 sequence. Nothing here is inline code shared with other files
/// (the vector type has internal linkage; no C++ library code is used).

#include "triangulation4_glue_lanes.h"
#include "triangulation4_lanes.h"

#if defined(__AVX2__)
#include <immintrin.h>

namespace tessera::delaunay::detail {

namespace {

struct V4 {
  static constexpr int K = 2;
  __m256d v;
  static void rows(const double* const p[2], V4& xy, V4& zt) {
    xy = {_mm256_loadu2_m128d(p[1], p[0])};      // (p0[0], p0[1] | p1[0], p1[1])
    zt = {_mm256_loadu2_m128d(p[1] + 2, p[0] + 2)};  // (p0[2], p0[3] | p1[2], p1[3])
  }
  static V4 dup(const double* p) {
    const __m128d x = _mm_loadu_pd(p);
    return {_mm256_set_m128d(x, x)};
  }
  static V4 pairs(const double* const a[2], const double* const b[2]) {
    const __m128d l0 = _mm_loadh_pd(_mm_load_sd(a[0]), b[0]);
    const __m128d l1 = _mm_loadh_pd(_mm_load_sd(a[1]), b[1]);
    return {_mm256_set_m128d(l1, l0)};
  }
  static V4 pairs1(double a) { return {_mm256_set1_pd(a)}; }
  static V4 lo(V4 a, V4 b) { return {_mm256_unpacklo_pd(a.v, b.v)}; }
  static V4 hi(V4 a, V4 b) { return {_mm256_unpackhi_pd(a.v, b.v)}; }
  static V4 swap(V4 a) { return {_mm256_permute_pd(a.v, 5)}; }
  static V4 hadd(V4 a, V4 b) { return {_mm256_hadd_pd(a.v, b.v)}; }
  static void store_lo(V4 a, double* out) {
    _mm_storel_pd(out, _mm256_castpd256_pd128(a.v));
    _mm_storel_pd(out + 1, _mm256_extractf128_pd(a.v, 1));
  }
  TESSERA_T4_LANE_ARITHMETIC(V4)
};

using U8 = Index __attribute__((vector_size(32)));  // 8 lanes of the gluing arithmetic

}  // namespace

TESSERA_T4_LANE_EVALUATORS(avx2, V4, U8)

}  // namespace tessera::delaunay::detail

#endif  // __AVX2__
