// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Batched evaluation of the double determinants of the 4D in-sphere and power tests for
/// Triangulation4's conflict search: several cells against one query point per vector
/// instruction. Private to delaunay/src.
///
/// The kernel's filters (kernel/predicates_filter.h: insphere4_value, power_test4_value,
/// impl::det5_lift_lanes) evaluate the determinant with two-lane SSE2 operations; the static
/// stage of triangulation4_filters.h bounds the error of exactly that sequence of IEEE
/// operations. The wide versions here run the SAME sequence, one cell per 128-bit lane: every
/// operation used (add, sub, mul, in-lane unpack and swap, and the horizontal add, i.e. an add of
/// the two halves of a 128-bit lane) acts on each 128-bit lane on its own, so each lane computes
/// bit for bit the kernel's determinant (no FMA: these TUs are built with -mno-fma and
/// -ffp-contract=off), and the kernel's bound applies unchanged. (IEEE addition and
/// multiplication are commutative, so the operand order inside one operation is free.)
///
/// The wide evaluators are compiled in their own files with their own -m flags
/// (triangulation4_avx2.cpp, triangulation4_avx512.cpp) and picked at run time
/// (triangulation4_lanes.cpp); this header's templates only ever see vector types local to
/// that file (internal linkage), so no code built for a wider set can be linked into the
/// SSE2 path.

#include <cstddef>
#include <cstdint>

#include "tessera/kernel/point.h"

namespace tessera::delaunay::detail {

/// det[j] = kernel::filter::insphere4_value(p0..p4, q).det (bit for bit) for the five points of
/// cell ns[j] (cells: 10 entries per cell, the five vertex numbers first), j < k. Vertex
/// numbers are read as signed 32-bit numbers: pts[-8..-1] (and wts[-2], wts[-1]) must be NaN,
/// the entries of the infinite vertex (-2), so that its cells get NaN and the caller runs the
/// full predicate. Points as 4 doubles each (pts: the Point4 array, q: the query's
/// coordinates), so that the wide evaluators use no C++ library code at all.
using SphereDets4 = void (*)(const Index* cells, const double* pts, const Index* ns, std::size_t k,
                             const double* q, double* det);
/// As SphereDets4 for power_test4_value (weights wts, query weight wq).
using PowerDets4 = void (*)(const Index* cells, const double* pts, const double* wts,
                            const Index* ns, std::size_t k, const double* q, double wq,
                            double* det);

/// The evaluators per instruction set (the wide ones exist only on x86-64 builds).
void sphere4_dets_sse2(const Index* cells, const double* pts, const Index* ns, std::size_t k,
                       const double* q, double* det);
void power4_dets_sse2(const Index* cells, const double* pts, const double* wts, const Index* ns,
                      std::size_t k, const double* q, double wq, double* det);
#if defined(TESSERA_T4_AVX2)
void sphere4_dets_avx2(const Index* cells, const double* pts, const Index* ns, std::size_t k,
                       const double* q, double* det);
void power4_dets_avx2(const Index* cells, const double* pts, const double* wts, const Index* ns,
                      std::size_t k, const double* q, double wq, double* det);
#endif
#if defined(TESSERA_T4_AVX512)
void sphere4_dets_avx512(const Index* cells, const double* pts, const Index* ns, std::size_t k,
                         const double* q, double* det);
void power4_dets_avx512(const Index* cells, const double* pts, const double* wts,
                        const Index* ns, std::size_t k, const double* q, double wq, double* det);
#endif

/// For the floating-point walk (triangulation4_locate.cpp): bit f (f = 0..4) set when the walk's
/// orient4d_inexact of the points p[0..4] (four doubles each) with q in place of p[f] is
/// negative, computed bit for bit as that function does (the same operations, one facet per
/// lane), so the walk takes the same steps.
using WalkOrients4 = unsigned (*)(const double* const* p, const double* q);
#if defined(TESSERA_T4_AVX512)
unsigned walk_orients4_avx512(const double* const* p, const double* q);
#endif
/// The AVX-512 walk orientations when this build and CPU have them (as pick_sphere_dets4()),
/// else nullptr: the walk then evaluates one facet at a time.
WalkOrients4 pick_walk_orients4();

/// For the conflict search (triangulation4_insert.cpp): the answers of one batch of k <= 64
/// pending cells pn[t] from their determinants det[t] and the static bound eps. When every
/// |det[t]| > eps, appends in order the cells with det > 0 to cq[nq..], advances nq and returns
/// true; otherwise returns false and changes nothing (the caller answers the batch itself).
using SplitBatch4 = bool (*)(const double* det, std::size_t k, double eps, const Index* pn,
                             Index* cq, std::size_t& nq);
#if defined(TESSERA_T4_AVX512)
bool split_batch4_avx512(const double* det, std::size_t k, double eps, const Index* pn,
                         Index* cq, std::size_t& nq);
#endif
/// The AVX-512 split (compress stores) when this build and CPU have it (as pick_sphere_dets4()),
/// else nullptr: the search then answers one cell at a time.
SplitBatch4 pick_split_batch4();

/// The evaluators for this CPU: AVX-512 (4 cells per operation), else AVX2 (2), else SSE2 (1).
/// The environment variable TESSERA_DISABLE_AVX2 (set to anything) forces the baseline,
/// TESSERA_DISABLE_AVX512 at most AVX2 (to compare the paths).
SphereDets4 pick_sphere_dets4();
PowerDets4 pick_power_dets4();

namespace lanes {
// Internal linkage: each evaluator file gets its own copy, built with its own instruction set.
namespace {

/// The kernel's insphere4 / power_test4 determinant, V::K cells at a time. V provides: K (cells
/// per vector), rows(const double* const p[K], V& xy, V& zt) (the K pairs p[k][0..1] and the K
/// pairs p[k][2..3], one per 128-bit lane),
/// dup(const double* p) (the pair p[0..1] in every lane), pairs(a, b) (pointers a[K], b[K]:
/// lane k = (*a[k], *b[k])), pairs1(x) (x everywhere),
/// the lane-wise + - *, lo / hi unpacks and hadd (per 128-bit lane: (a0, b0), (a1, b1),
/// (a0 + a1, b0 + b1)), and store_lo(V, double* out) (out[k] = element 0 of lane k).
/// Rows: xy[i], zt[i] translated (x, y) and (z, t) pairs of the five points; l02, l13, l4 the
/// lifts as the kernel pairs them ((l0, l2), (l1, l3), (l4, l4)).
template <class V>
inline V det5_lift(const V* xy, const V* zt, V l02, V l13, V l4) {
  V u[5], v[5];
  for (int i = 0; i < 5; ++i) {
    u[i] = V::lo(xy[i], zt[i]);  // (x, z)
    v[i] = V::hi(xy[i], zt[i]);  // (y, t)
  }
  auto minor2 = [&](int i, int j) { return u[i] * v[j] - u[j] * v[i]; };
  const V m01 = minor2(0, 1), m02 = minor2(0, 2), m03 = minor2(0, 3), m04 = minor2(0, 4);
  const V m12 = minor2(1, 2), m13 = minor2(1, 3), m14 = minor2(1, 4);
  const V s12 = V::swap(m12), s13 = V::swap(m13), s14 = V::swap(m14);
  const V s23 = V::swap(minor2(2, 3)), s24 = V::swap(minor2(2, 4)), s34 = V::swap(minor2(3, 4));
  // impl::det4_lanes_partial(a, b, c, sa, sb, sc) = (a * sc - b * sb) + c * sa.
  const V q0 = (m12 * s34 - m13 * s24) + m14 * s23;  // rows 1 2 3 4
  const V q1 = (m02 * s34 - m03 * s24) + m04 * s23;  // rows 0 2 3 4
  const V q2 = (m01 * s34 - m03 * s14) + m04 * s13;  // rows 0 1 3 4
  const V q3 = (m01 * s24 - m02 * s14) + m04 * s12;  // rows 0 1 2 4
  const V q4 = (m01 * s23 - m02 * s13) + m03 * s12;  // rows 0 1 2 3
  const V d02 = V::hadd(q0, q2);                     // (D0, D2)
  const V d13 = V::hadd(q1, q3);                     // (D1, D3)
  const V d4 = V::hadd(q4, q4);                      // (D4, D4)
  const V t = l02 * d02 - l13 * d13;                 // (l0 D0 - l1 D1, l2 D2 - l3 D3)
  return V::hadd(t, t) + l4 * d4;
}

/// Vertex numbers of cell n as signed numbers: the infinite vertex (INFINITE_VERTEX4) is -2,
/// whose point and weight are NaN (Triangulation4's SentinelArray), so the determinant of a cell
/// with it is NaN without a test.
inline void cell_ids(const Index* cells, Index n, std::ptrdiff_t id[5]) {
  const Index* cv = cells + 10 * std::size_t(n);
  for (int i = 0; i < 5; ++i) id[i] = std::int32_t(cv[i]);
}

/// The translated rows and lifts of V::K cells (the kernel's insphere4_value / power_test4_value
/// prologue), then det5_lift(); weighted when W.
template <class V, bool W>
inline void dets_group(const Index* cells, const double* pts, const double* wts, const Index* ns,
                       const double* q, double wq, double* out) {
  constexpr int K = V::K;
  std::ptrdiff_t id[K][5];
  for (int k = 0; k < K; ++k) cell_ids(cells, ns[k], id[k]);
  // The weight terms first, while the vertex numbers are fresh (fewer live registers).
  V w02{}, w13{}, w44{};
  if constexpr (W) {
    const double* w0[K];
    const double* w1[K];
    const double* w2[K];
    const double* w3[K];
    const double* w4[K];
    for (int k = 0; k < K; ++k) {
      w0[k] = wts + id[k][0];
      w1[k] = wts + id[k][1];
      w2[k] = wts + id[k][2];
      w3[k] = wts + id[k][3];
      w4[k] = wts + id[k][4];
    }
    const V wf = V::pairs1(wq);
    w02 = V::pairs(w0, w2) - wf;  // w_i - w_q
    w13 = V::pairs(w1, w3) - wf;
    w44 = V::pairs(w4, w4) - wf;
  }
  const V qxy = V::dup(q), qzt = V::dup(q + 2);
  V xy[5], zt[5], s[5];
  for (int i = 0; i < 5; ++i) {
    const double* pa[K];
    for (int k = 0; k < K; ++k) pa[k] = pts + 4 * id[k][i];
    V a, b;
    V::rows(pa, a, b);
    xy[i] = a - qxy;
    zt[i] = b - qzt;
    s[i] = xy[i] * xy[i] + zt[i] * zt[i];  // (x^2 + z^2, y^2 + t^2)
  }
  V l02 = V::hadd(s[0], s[2]), l13 = V::hadd(s[1], s[3]), l4 = V::hadd(s[4], s[4]);
  if constexpr (W) {
    l02 = l02 - w02;  // lifts - (w_i - w_q)
    l13 = l13 - w13;
    l4 = l4 - w44;
  }
  V::store_lo(det5_lift(xy, zt, l02, l13, l4), out);
}

/// All k cells of ns, V::K at a time (the last group padded with copies of the last cell).
template <class V, bool W>
inline void dets(const Index* cells, const double* pts, const double* wts, const Index* ns,
                 std::size_t k, const double* q, double wq, double* det) {
  constexpr std::size_t K = std::size_t(V::K);
  std::size_t j = 0;
  for (; j + K <= k; j += K) dets_group<V, W>(cells, pts, wts, ns + j, q, wq, det + j);
  if (j < k) {
    Index pad[K];
    double d[K];
    for (std::size_t t = 0; t < K; ++t) pad[t] = ns[j + t < k ? j + t : k - 1];
    dets_group<V, W>(cells, pts, wts, pad, q, wq, d);
    for (std::size_t t = 0; j + t < k; ++t) det[j + t] = d[t];
  }
}

}  // namespace
}  // namespace lanes
}  // namespace tessera::delaunay::detail

/// The lane-wise + - * of a vector struct V (one member v of a GCC/Clang vector type): IEEE
/// operations, never contracted (these files are built with -mno-fma -ffp-contract=off).
#define TESSERA_T4_LANE_ARITHMETIC(V)                       \
  friend V operator+(V a, V b) { return {a.v + b.v}; }      \
  friend V operator-(V a, V b) { return {a.v - b.v}; }      \
  friend V operator*(V a, V b) { return {a.v * b.v}; }

/// The evaluators of one wide instruction set (triangulation4_avx2.cpp, triangulation4_avx512.cpp),
/// from its file's determinant vector V and gluing vector U (triangulation4_glue_lanes.h).
#define TESSERA_T4_LANE_EVALUATORS(SUFFIX, V, U)                                                 \
  void glue_ridges4_##SUFFIX(const Index* lid, const Index* facets, const Index* ids,             \
                             std::size_t n, std::size_t stride, Index* entry, Index* ref,      \
                             Index* slot) {                                                    \
    lanes::glue_ridges<U>(lid, facets, ids, n, stride, entry, ref, slot);                      \
  }                                                                                            \
  void sphere4_dets_##SUFFIX(const Index* cells, const double* pts, const Index* ns,           \
                             std::size_t k, const double* q, double* det) {                    \
    lanes::dets<V, false>(cells, pts, nullptr, ns, k, q, 0.0, det);                            \
  }                                                                                            \
  void power4_dets_##SUFFIX(const Index* cells, const double* pts, const double* wts,          \
                            const Index* ns, std::size_t k, const double* q, double wq,        \
                            double* det) {                                                     \
    lanes::dets<V, true>(cells, pts, wts, ns, k, q, wq, det);                                  \
  }
