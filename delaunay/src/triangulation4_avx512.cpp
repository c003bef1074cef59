// SPDX-License-Identifier: MIT
/// \file
/// Triangulation4's batched conflict determinants (triangulation4_lanes.h) with AVX-512 (F +
/// DQ): four cells per 512-bit operation, one per 128-bit lane. Built with -mavx512f -mavx512dq
/// -mno-fma (delaunay/CMakeLists.txt) and called only when the CPU has both; every arithmetic
/// operation below acts on each 128-bit lane on its own (the loads place whole points and
/// regroup them by 128-bit halves, vshuff64x2; vunpcklpd, vunpckhpd and vpermilpd are in-lane;
/// there is no 512-bit vhaddpd, so hadd(a, b) is unpacklo(a, b) + unpackhi(a, b), which per lane
/// is (a0 + a1, b0 + b1), the same two IEEE sums), so each lane runs the kernel's SSE2 sequence.
/// Nothing here is inline code shared with other files (the vector type has internal linkage;
/// no C++ library code is used).

#include "triangulation4_glue_lanes.h"
#include "triangulation4_lanes.h"

#if defined(__AVX512F__) && defined(__AVX512DQ__)
// GCC 12 flags the deliberately undefined pass-through operand inside its own AVX-512 intrinsics
// (-Wuninitialized, a known false positive of <avx512fintrin.h>).
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>

namespace tessera::delaunay::detail {

namespace {

struct V8 {
  static constexpr int K = 4;
  __m512d v;
  static void rows(const double* const p[4], V8& xy, V8& zt) {
    // Whole points: a = (p0 | p1), b = (p2 | p3), then the 128-bit halves regrouped.
    const __m512d a = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(p[0])),
                                         _mm256_loadu_pd(p[1]), 1);
    const __m512d b = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(p[2])),
                                         _mm256_loadu_pd(p[3]), 1);
    xy = {_mm512_shuffle_f64x2(a, b, 0x88)};  // (p0[0..1], p1[0..1], p2[0..1], p3[0..1])
    zt = {_mm512_shuffle_f64x2(a, b, 0xDD)};  // (p0[2..3], p1[2..3], p2[2..3], p3[2..3])
  }
  static V8 dup(const double* p) { return {_mm512_broadcast_f64x2(_mm_loadu_pd(p))}; }
  static V8 pairs(const double* const a[4], const double* const b[4]) {
    __m128d l[4];
    for (int k = 0; k < 4; ++k) l[k] = _mm_loadh_pd(_mm_load_sd(a[k]), b[k]);
    const __m256d lo = _mm256_set_m128d(l[1], l[0]), hi = _mm256_set_m128d(l[3], l[2]);
    return {_mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1)};
  }
  static V8 pairs1(double a) { return {_mm512_set1_pd(a)}; }
  static V8 lo(V8 a, V8 b) { return {_mm512_unpacklo_pd(a.v, b.v)}; }
  static V8 hi(V8 a, V8 b) { return {_mm512_unpackhi_pd(a.v, b.v)}; }
  static V8 swap(V8 a) { return {_mm512_permute_pd(a.v, 0x55)}; }
  static V8 hadd(V8 a, V8 b) {
    return {_mm512_add_pd(_mm512_unpacklo_pd(a.v, b.v), _mm512_unpackhi_pd(a.v, b.v))};
  }
  static void store_lo(V8 a, double* out) {
    // Elements 0, 2, 4, 6 (element 0 of each 128-bit lane).
    const __m512i idx = _mm512_set_epi64(7, 5, 3, 1, 6, 4, 2, 0);
    _mm256_storeu_pd(out, _mm512_castpd512_pd256(_mm512_permutexvar_pd(idx, a.v)));
  }
  TESSERA_T4_LANE_ARITHMETIC(V8)
};

using U16 = Index __attribute__((vector_size(64)));  // 16 lanes of the gluing arithmetic

}  // namespace

TESSERA_T4_LANE_EVALUATORS(avx512, V8, U16)

unsigned walk_orients4_avx512(const double* const* p, const double* q) {
  // Lane f: the five points with q in place of p[f]; then orient4d_inexact's operations
  // (triangulation4_locate.cpp) in the same order, each on all lanes.
  __m512d a[5][4];
  for (int k = 0; k < 5; ++k)
    for (int d = 0; d < 4; ++d)
      a[k][d] = _mm512_mask_blend_pd(__mmask8(1u << k), _mm512_set1_pd(p[k][d]),
                                     _mm512_set1_pd(q[d]));
  __m512d r[4][4];
  for (int i = 0; i < 4; ++i)
    for (int d = 0; d < 4; ++d) r[i][d] = _mm512_sub_pd(a[i + 1][d], a[0][d]);
  auto m2 = [](const __m512d* x, const __m512d* y, int i, int j) {
    return _mm512_sub_pd(_mm512_mul_pd(x[i], y[j]), _mm512_mul_pd(x[j], y[i]));
  };
  const __m512d s0 = m2(r[0], r[1], 0, 1), s1 = m2(r[0], r[1], 0, 2), s2 = m2(r[0], r[1], 0, 3);
  const __m512d s3 = m2(r[0], r[1], 1, 2), s4 = m2(r[0], r[1], 1, 3), s5 = m2(r[0], r[1], 2, 3);
  const __m512d c5 = m2(r[2], r[3], 2, 3), c4 = m2(r[2], r[3], 1, 3), c3 = m2(r[2], r[3], 1, 2);
  const __m512d c2 = m2(r[2], r[3], 0, 3), c1 = m2(r[2], r[3], 0, 2), c0 = m2(r[2], r[3], 0, 1);
  __m512d t = _mm512_sub_pd(_mm512_mul_pd(s0, c5), _mm512_mul_pd(s1, c4));
  t = _mm512_add_pd(t, _mm512_mul_pd(s2, c3));
  t = _mm512_add_pd(t, _mm512_mul_pd(s3, c2));
  t = _mm512_sub_pd(t, _mm512_mul_pd(s4, c1));
  t = _mm512_add_pd(t, _mm512_mul_pd(s5, c0));
  return unsigned(_mm512_cmp_pd_mask(t, _mm512_setzero_pd(), _CMP_LT_OQ)) & 31u;
}

// POPCNT: every AVX-512 processor has it.
__attribute__((target("popcnt"))) bool split_batch4_avx512(const double* det, std::size_t k,
                                                           double eps, const Index* pn,
                                                           Index* cq, std::size_t& nq) {
  // The answers as bit masks, four determinants per load (as the evaluators store them): ordered
  // > 0, and "not greater" than eps in magnitude (NaN included).
  const __m256d zero = _mm256_setzero_pd(), e = _mm256_set1_pd(eps);
  const __m256d magnitude = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffll));
  std::uint64_t in = 0, unsure = 0;
  std::size_t j = 0;
  for (; j + 4 <= k; j += 4) {
    const __m256d d = _mm256_loadu_pd(det + j);
    in |= std::uint64_t(_mm256_movemask_pd(_mm256_cmp_pd(d, zero, _CMP_GT_OQ))) << j;
    unsure |= std::uint64_t(_mm256_movemask_pd(
                  _mm256_cmp_pd(_mm256_and_pd(d, magnitude), e, _CMP_NGT_UQ))) << j;
  }
  for (; j < k; ++j) {
    in |= std::uint64_t(det[j] > 0) << j;
    unsure |= std::uint64_t(!(__builtin_fabs(det[j]) > eps)) << j;
  }
  if (unsure != 0) return false;
  // Sixteen cells at a time, compressed in order.
  for (std::size_t t = 0; t < k; t += 16) {
    const __mmask16 live = __mmask16(k - t >= 16 ? 0xffffu : (1u << (k - t)) - 1u);
    const __mmask16 yes = __mmask16(in >> t) & live;
    _mm512_mask_compressstoreu_epi32(cq + nq, yes, _mm512_maskz_loadu_epi32(live, pn + t));
    nq += std::size_t(__builtin_popcount(unsigned(yes)));
  }
  return true;
}

}  // namespace tessera::delaunay::detail

#endif  // __AVX512F__ && __AVX512DQ__
