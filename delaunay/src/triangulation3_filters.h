// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// In-line floating-point filters for the two predicates of the insertion hot loop (orient3d and
/// insphere), in front of the kernel's exact predicates. They only answer when the sign is
/// certified; otherwise they return ZERO and the caller asks kernel/predicates.h, which does its
/// own filter, the exact GMP evaluation and the perturbation. Private to delaunay/src.
///
/// Bounds: Shewchuk, "Adaptive precision floating-point arithmetic and fast robust geometric
/// predicates" (DCG 18, 1997), stage A of orient3d and insphere: with translated differences
/// computed in double, |det_computed - det_exact| <= (7 + 56 eps) eps * permanent (orient3d) and
/// <= (16 + 224 eps) eps * permanent (insphere), eps = 2^-53. orient3d uses a semi-static bound
/// on the permanent (X, Y, Z = the largest |difference| per axis; permanent <= 6 XYZ, hence
/// 50 eps XYZ); insphere keeps the permanent itself (17 eps: nearly cospherical inputs need the
/// tighter bound), the power test too (24 eps, see power_filter). Underflow: an answer is
/// accepted only when the bound exceeds 2^-700 and every difference is below 2^100 in magnitude,
/// so each of the (at most 60) products that may underflow contributes at most
/// 2^-1075 * (2^100)^3 = 2^-775, far below the bound's margin. Overflow gives inf/NaN and the
/// comparisons fail, so it falls through too.
///
/// Sign conventions are kernel/predicates.h's: orient3d(a,b,c,d) = sign det[b-a; c-a; d-a];
/// insphere POSITIVE when e is inside the sphere of positively oriented a, b, c, d.

#include <cmath>
#include <cstdint>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <utility>

#include "tessera/kernel/point.h"
#include "tessera/kernel/sign.h"

namespace tessera::delaunay::detail {

/// AVX2 usable (CPU and OS) for Triangulation3's vector copies (conflict search, walk);
/// TESSERA_DISABLE_AVX2 set in the environment forces the SSE2 paths (to check that both give
/// the same triangulation). Defined in triangulation3_conflict.cpp.
bool use_avx2();

inline constexpr double FILTER_EPS = 1.1102230246251565e-16;  // 2^-53
inline constexpr double POWER_BOUND = 24.0 * FILTER_EPS;
inline constexpr double ORIENT_STATIC = 50.0 * FILTER_EPS;
inline constexpr double INSPHERE_BOUND = 17.0 * FILTER_EPS;
inline constexpr double MIN_BOUND = 0x1p-700;
inline constexpr double MAX_DIFF = 0x1p100;

/// max without std::fmax's NaN rules (which cost a libm call under -fno-fast-math); a NaN
/// operand makes the caller's range test fail, which is all we need.
inline double max2(double a, double b) { return a > b ? a : b; }

/// Plain double orient3d value (no guarantee); used by the inexact walk.
inline double orient3d_value(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const double bax = b.x - a.x, bay = b.y - a.y, baz = b.z - a.z;
  const double cax = c.x - a.x, cay = c.y - a.y, caz = c.z - a.z;
  const double dax = d.x - a.x, day = d.y - a.y, daz = d.z - a.z;
  return dax * (bay * caz - baz * cay) + day * (baz * cax - bax * caz) +
         daz * (bax * cay - bay * cax);
}

/// Certified sign of orient3d, or ZERO when undecided. Semi-static bound: with X, Y, Z the
/// largest |difference| per axis, Shewchuk's permanent is <= 6 XYZ, so 8 eps * permanent <=
/// 48 eps XYZ; we use ORIENT_STATIC = 50 eps (the margin covers rounding of the bound itself).
inline Sign orient3d_filter(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const double bax = b.x - a.x, bay = b.y - a.y, baz = b.z - a.z;
  const double cax = c.x - a.x, cay = c.y - a.y, caz = c.z - a.z;
  const double dax = d.x - a.x, day = d.y - a.y, daz = d.z - a.z;
  const double det = dax * (bay * caz - baz * cay) + day * (baz * cax - bax * caz) +
                     daz * (bax * cay - bay * cax);
  const double mx = max2(max2(std::fabs(bax), std::fabs(cax)), std::fabs(dax));
  const double my = max2(max2(std::fabs(bay), std::fabs(cay)), std::fabs(day));
  const double mz = max2(max2(std::fabs(baz), std::fabs(caz)), std::fabs(daz));
  const double bound = ORIENT_STATIC * mx * my * mz;
  if (!(bound > MIN_BOUND) || !(max2(max2(mx, my), mz) < MAX_DIFF)) return Sign::ZERO;
  if (det > bound) return Sign::POSITIVE;
  if (-det > bound) return Sign::NEGATIVE;
  return Sign::ZERO;
}

/// Certified sign of insphere(a,b,c,d,e) (kernel convention), or ZERO when undecided.
inline Sign insphere_filter(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                            const Point3& e) {
  const double aex = a.x - e.x, aey = a.y - e.y, aez = a.z - e.z;
  const double bex = b.x - e.x, bey = b.y - e.y, bez = b.z - e.z;
  const double cex = c.x - e.x, cey = c.y - e.y, cez = c.z - e.z;
  const double dex = d.x - e.x, dey = d.y - e.y, dez = d.z - e.z;

  const double aexbey = aex * bey, bexaey = bex * aey;
  const double bexcey = bex * cey, cexbey = cex * bey;
  const double cexdey = cex * dey, dexcey = dex * cey;
  const double dexaey = dex * aey, aexdey = aex * dey;
  const double aexcey = aex * cey, cexaey = cex * aey;
  const double bexdey = bex * dey, dexbey = dex * bey;
  const double ab = aexbey - bexaey, bc = bexcey - cexbey, cd = cexdey - dexcey;
  const double da = dexaey - aexdey, ac = aexcey - cexaey, bd = bexdey - dexbey;

  const double abc = aez * bc - bez * ac + cez * ab;
  const double bcd = bez * cd - cez * bd + dez * bc;
  const double cda = cez * da + dez * ac + aez * cd;
  const double dab = dez * ab + aez * bd + bez * da;

  const double alift = aex * aex + aey * aey + aez * aez;
  const double blift = bex * bex + bey * bey + bez * bez;
  const double clift = cex * cex + cey * cey + cez * cez;
  const double dlift = dex * dex + dey * dey + dez * dez;
  // Shewchuk's determinant is positive for "inside" when a,b,c,d have *his* positive
  // orientation, which is the opposite of ours: negate.
  const double det = (clift * dab - dlift * abc) + (alift * bcd - blift * cda);

  // Shewchuk's permanent (not a semi-static bound: nearly cospherical inputs, e.g. points on a
  // sphere, need the tighter dynamic bound to stay out of the exact stage).
  const double az = std::fabs(aez), bz = std::fabs(bez), cz = std::fabs(cez), dz = std::fabs(dez);
  const double p_ab = std::fabs(aexbey) + std::fabs(bexaey);
  const double p_bc = std::fabs(bexcey) + std::fabs(cexbey);
  const double p_cd = std::fabs(cexdey) + std::fabs(dexcey);
  const double p_da = std::fabs(dexaey) + std::fabs(aexdey);
  const double p_ac = std::fabs(aexcey) + std::fabs(cexaey);
  const double p_bd = std::fabs(bexdey) + std::fabs(dexbey);
  const double perm = (p_cd * bz + p_bd * cz + p_bc * dz) * alift +
                      (p_da * cz + p_ac * dz + p_cd * az) * blift +
                      (p_ab * dz + p_bd * az + p_da * bz) * clift +
                      (p_bc * az + p_ac * bz + p_ab * cz) * dlift;
  const double bound = INSPHERE_BOUND * perm;
  if (!(bound > MIN_BOUND)) return Sign::ZERO;
  if (!(max2(max2(alift, blift), max2(clift, dlift)) < MAX_DIFF * MAX_DIFF)) return Sign::ZERO;
  if (det > bound) return Sign::POSITIVE;
  if (-det > bound) return Sign::NEGATIVE;
  return Sign::ZERO;
}

/// Certified sign of power_test3((a,wa),...,(e,we)) (kernel convention), or ZERO when undecided.
/// The lifted coordinate is |q|^2 - (w - we) with q the translated point; the permanent uses
/// |q|^2 + |w - we| as the lift's magnitude, and the constant grows from 17 eps to 24 eps for the
/// two extra roundings of the weight difference (lift error <= (|q|^2 + |dw|) * (3 eps + 2 eps)
/// instead of |q|^2 * 3 eps in Shewchuk's derivation).
inline Sign power_filter(const Point3& a, double wa, const Point3& b, double wb, const Point3& c,
                         double wc, const Point3& d, double wd, const Point3& e, double we) {
  const double aex = a.x - e.x, aey = a.y - e.y, aez = a.z - e.z;
  const double bex = b.x - e.x, bey = b.y - e.y, bez = b.z - e.z;
  const double cex = c.x - e.x, cey = c.y - e.y, cez = c.z - e.z;
  const double dex = d.x - e.x, dey = d.y - e.y, dez = d.z - e.z;

  const double aexbey = aex * bey, bexaey = bex * aey;
  const double bexcey = bex * cey, cexbey = cex * bey;
  const double cexdey = cex * dey, dexcey = dex * cey;
  const double dexaey = dex * aey, aexdey = aex * dey;
  const double aexcey = aex * cey, cexaey = cex * aey;
  const double bexdey = bex * dey, dexbey = dex * bey;
  const double ab = aexbey - bexaey, bc = bexcey - cexbey, cd = cexdey - dexcey;
  const double da = dexaey - aexdey, ac = aexcey - cexaey, bd = bexdey - dexbey;

  const double abc = aez * bc - bez * ac + cez * ab;
  const double bcd = bez * cd - cez * bd + dez * bc;
  const double cda = cez * da + dez * ac + aez * cd;
  const double dab = dez * ab + aez * bd + bez * da;

  const double asq = aex * aex + aey * aey + aez * aez, adw = wa - we;
  const double bsq = bex * bex + bey * bey + bez * bez, bdw = wb - we;
  const double csq = cex * cex + cey * cey + cez * cez, cdw = wc - we;
  const double dsq = dex * dex + dey * dey + dez * dez, ddw = wd - we;
  const double alift = asq - adw, blift = bsq - bdw, clift = csq - cdw, dlift = dsq - ddw;
  const double amag = asq + std::fabs(adw), bmag = bsq + std::fabs(bdw);
  const double cmag = csq + std::fabs(cdw), dmag = dsq + std::fabs(ddw);
  // Shewchuk's determinant is positive for "inside" when a,b,c,d have *his* positive
  // orientation, which is the opposite of ours: negate.
  const double det = (clift * dab - dlift * abc) + (alift * bcd - blift * cda);

  const double az = std::fabs(aez), bz = std::fabs(bez), cz = std::fabs(cez), dz = std::fabs(dez);
  const double p_ab = std::fabs(aexbey) + std::fabs(bexaey);
  const double p_bc = std::fabs(bexcey) + std::fabs(cexbey);
  const double p_cd = std::fabs(cexdey) + std::fabs(dexcey);
  const double p_da = std::fabs(dexaey) + std::fabs(aexdey);
  const double p_ac = std::fabs(aexcey) + std::fabs(cexaey);
  const double p_bd = std::fabs(bexdey) + std::fabs(dexbey);
  const double perm = (p_cd * bz + p_bd * cz + p_bc * dz) * amag +
                      (p_da * cz + p_ac * dz + p_cd * az) * bmag +
                      (p_ab * dz + p_bd * az + p_da * bz) * cmag +
                      (p_bc * az + p_ac * bz + p_ab * cz) * dmag;
  const double bound = POWER_BOUND * perm;
  if (!(bound > MIN_BOUND)) return Sign::ZERO;
  const double m = max2(max2(asq, bsq), max2(csq, dsq));
  if (!(m < MAX_DIFF * MAX_DIFF)) return Sign::ZERO;  // |difference| < 2^100 on every axis
  if (det > bound) return Sign::POSITIVE;
  if (-det > bound) return Sign::NEGATIVE;
  return Sign::ZERO;
}

// ---- exact fast path for small integer input ----------------------------------------------------
//
// When every input coordinate is an integer (of magnitude <= 2^31, so that every difference of
// two coordinates is exact) and every difference is at most 2^16 (orient3d) or 2^8 (insphere) in
// magnitude, every intermediate of the double evaluations below is an integer below 2^53
// (orient3d: <= 6 * 2^48; insphere: <= 72 * 2^40), so the double result is exact, zero included.
// Integer grids (the worst case of the perturbation) take this path instead of the GMP evaluation.
// The coordinates themselves must be checked, not only the computed differences: a rounded
// difference can be an integer when the exact one is not (1.1 - 0.1 == 1.0 in double), and the
// determinant of the rounded differences is then not the exact one (regression test in
// tests/delaunay/test_triangulation3_regular.cpp).

/// True when x is an integer of magnitude < 2^31 (the cast is evaluated only in int32's range:
/// no UB; 2^31 itself is refused, as by the SSE2 test below).
inline bool small_integer_coordinate(double x) {
  return std::fabs(x) < 0x1p31 && double(static_cast<std::int32_t>(x)) == x;
}

/// True when every coordinate of the N points is an integer of magnitude <= 2^31 and every
/// coordinate difference to the last point is at most `limit` in magnitude; then every such
/// difference is an exact integer (a difference of two integers below 2^52 is exact). Checking
/// only the computed differences would not do: 1.1 - 0.1 == 1.0 in double.
/// SSE2: two coordinates per operation, no branch; x is an integer of magnitude <= 2^31 iff
/// cvtdq2pd(cvttpd2dq(x)) == x (out of range and NaN convert to -2^31, which compares equal only
/// to -2^31 itself, an integer in range).
template <int N>
inline bool small_integer_points(const Point3* const (&p)[N], double limit) {
  const Point3& o = *p[N - 1];
#if defined(__SSE2__)
  auto integer = [](__m128d v) { return _mm_cmpeq_pd(_mm_cvtepi32_pd(_mm_cvttpd_epi32(v)), v); };
  const __m128d absmask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  const __m128d lim = _mm_set1_pd(limit);
  auto near = [&](__m128d v, __m128d w) {
    return _mm_cmple_pd(_mm_and_pd(_mm_sub_pd(v, w), absmask), lim);
  };
  const __m128d oxy = _mm_loadu_pd(&o.x), oz = _mm_set1_pd(o.z);
  __m128d ok = integer(oxy);
  for (int i = 0; i + 1 < N; ++i) {
    const __m128d xy = _mm_loadu_pd(&p[i]->x);
    ok = _mm_and_pd(ok, _mm_and_pd(integer(xy), near(xy, oxy)));
  }
  for (int i = 0; i < N; i += 2) {  // z coordinates in pairs (the last one with o's again)
    const __m128d z = _mm_set_pd(i + 1 < N ? p[i + 1]->z : o.z, p[i]->z);
    ok = _mm_and_pd(ok, _mm_and_pd(integer(z), near(z, oz)));
  }
  return _mm_movemask_pd(ok) == 3;
#else
  const auto integer = small_integer_coordinate;
  if (!(integer(o.x) && integer(o.y) && integer(o.z))) return false;
  for (int i = 0; i + 1 < N; ++i) {
    const Point3& q = *p[i];
    if (!(integer(q.x) && integer(q.y) && integer(q.z))) return false;
    if (!(std::fabs(q.x - o.x) <= limit && std::fabs(q.y - o.y) <= limit &&
          std::fabs(q.z - o.z) <= limit))
      return false;
  }
  return true;
#endif
}

/// Exact sign of orient3d when the input is small integers (differences to a at most 2^16);
/// `ok` false otherwise.
inline Sign orient3d_small_integer(const Point3& a, const Point3& b, const Point3& c,
                                   const Point3& d, bool& ok) {
  const Point3* p[4] = {&b, &c, &d, &a};
  ok = small_integer_points(p, 65536.0);
  if (!ok) return Sign::ZERO;
  return sign_of(orient3d_value(a, b, c, d));
}

/// Exact sign of insphere when the input is small integers (differences to e at most 2^8);
/// `ok` false otherwise.
inline Sign insphere_small_integer(const Point3& a, const Point3& b, const Point3& c,
                                   const Point3& d, const Point3& e, bool& ok) {
  const Point3* p[5] = {&a, &b, &c, &d, &e};
  ok = small_integer_points(p, 256.0);
  if (!ok) return Sign::ZERO;
  const Point3 q[4] = {a - e, b - e, c - e, d - e};
  const double l[4] = {squared_norm(q[0]), squared_norm(q[1]), squared_norm(q[2]),
                       squared_norm(q[3])};
  // det[q_i, l_i] expanded along the lift column; orient3d_value(0, x, y, z) = det[x; y; z].
  const Point3 o{0, 0, 0};
  const double det = -l[0] * orient3d_value(o, q[1], q[2], q[3]) +
                     l[1] * orient3d_value(o, q[0], q[2], q[3]) -
                     l[2] * orient3d_value(o, q[0], q[1], q[3]) +
                     l[3] * orient3d_value(o, q[0], q[1], q[2]);
  // det[q_i | l_i] is negative for e inside positively oriented a..d (checked against
  // kernel::insphere by tests/delaunay/test_triangulation3_regular.cpp).
  return sign_of(-det);
}

/// The two largest of five points p_0..p_4 in the order of a stable ascending sort by `less(i,
/// j)` (p_i < p_j; ties: the later argument is the larger), largest first: 7 comparisons instead
/// of a sort.
template <class Less>
inline std::pair<int, int> two_largest_of_five(Less&& less) {
  int m1 = 0;
  for (int i = 1; i < 5; ++i)
    if (!less(i, m1)) m1 = i;
  int m2 = m1 == 0 ? 1 : 0;
  for (int i = m2 + 1; i < 5; ++i)
    if (i != m1 && !less(i, m2)) m2 = i;
  return {m1, m2};
}

/// The decision of insphere_perturbation (below) once the two largest points m1, m2 (indices
/// into a, b, c, d, e) are known: the first of them whose perturbation has a nonzero
/// coefficient decides.
template <class Orient>
inline Sign insphere_perturbation_decide(const Point3& a, const Point3& b, const Point3& c,
                                         const Point3& d, const Point3& e, std::pair<int, int> m,
                                         Orient&& orient) {
  for (const int x : {m.first, m.second}) {
    Sign o = Sign::ZERO;
    if (x == 4) return Sign::NEGATIVE;
    if (x == 3) o = orient(a, b, c, e);
    else if (x == 2) o = orient(a, b, e, d);
    else if (x == 1) o = orient(a, e, c, d);
    else o = orient(e, b, c, d);
    if (o != Sign::ZERO) return o;
  }
  return Sign::ZERO;
}

/// Symbolic perturbation of an exactly cospherical insphere test, CGAL's scheme (Devillers &
/// Teillaud 2011; CGAL's Delaunay_triangulation_3::side_of_oriented_sphere): the points are
/// perturbed in lexicographic order, largest first; the two largest decide. `orient` is an exact
/// orient3d. Precondition: a..d positively oriented, the five points pairwise distinct,
/// insphere(a,b,c,d,e) == ZERO. Never returns ZERO (returns ZERO only if the precondition fails).
template <class Orient>
Sign insphere_perturbation(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                           const Point3& e, Orient&& orient) {
  const Point3* p[5] = {&a, &b, &c, &d, &e};
  const auto m = two_largest_of_five([&](int i, int j) {
    const Point3 &x = *p[i], &y = *p[j];
    return x.x < y.x || (x.x == y.x && (x.y < y.y || (x.y == y.y && x.z < y.z)));
  });
  return insphere_perturbation_decide(a, b, c, d, e, m, orient);
}

// ---- small-integer batch (Triangulation3::static_exact_insphere_) ------------------------------
//
// Every coordinate is an integer and the batch's box is at most 256 = 2^8 wide on every axis, so
// every coordinate difference is an exact integer of magnitude <= 2^8.

/// orient3d on four points of a small-integer batch: orient3d_value is exact. Its differences
/// are <= 2^8, the products <= 2^16, the 2x2 minors <= 2^17, the three terms <= 2^25 and the sum
/// and its partial sums <= 3 * 2^25 < 2^53: integers below 2^53, every operation exact, so the
/// sign is the exact sign, zero included.
inline Sign orient3d_small_batch(const Point3& a, const Point3& b, const Point3& c,
                                 const Point3& d) {
  return sign_of(orient3d_value(a, b, c, d));
}

/// The decision of insphere_perturbation (above) on five points of a small-integer batch, from
/// exact integers: `key[j]` orders point j of a, b, c, d lexicographically (e's key is 0, see
/// insphere_perturbation_small_batch) and `orient[j]` is orient3d's value on a, b, c, d with
/// point j replaced by e, i.e. (e,b,c,d), (a,e,c,d), (a,b,e,d), (a,b,c,e). No data-dependent
/// branch (selects and table reads): the two largest by (key, index) as two_largest_of_five,
/// then the first of them with a nonzero coefficient, e's being NEGATIVE. ZERO when undecided.
inline Sign insphere_perturbation_small_batch_decide(const std::int32_t* key,
                                                     const std::int32_t* orient) {
  int m1 = 0, m2 = 0;
  std::int32_t k1 = key[0], k2 = INT32_MIN;
#pragma GCC unroll 4
  for (int i = 1; i < 5; ++i) {
    const std::int32_t ki = i < 4 ? key[i] : 0;
    const bool top = ki >= k1, second = ki >= k2;  // ties: the later point is the larger
    m2 = top ? m1 : second ? i : m2;
    k2 = top ? k1 : second ? ki : k2;
    m1 = top ? i : m1;
    k1 = top ? ki : k1;
  }
  int s[5];
  for (int j = 0; j < 4; ++j) s[j] = int(orient[j] > 0) - int(orient[j] < 0);
  s[4] = -1;
  const int s1 = s[m1];
  return static_cast<Sign>(s1 + int(s1 == 0) * s[m2]);
}

/// insphere_perturbation on five points of a small-integer batch: the same decisions, with the
/// lexicographic order read from one exact key per point and exact orientations
/// (orient3d_small_batch), via insphere_perturbation_small_batch_decide. Key of q:
/// (dx * 2^10 + dy) * 2^10 + dz with d = q - e (integers of magnitude <= 2^8, so every step is
/// exact: |key| < 2^29). It orders as (x, y, z) lexicographically: dx1 > dx2 gives key1 - key2
/// >= 2^20 - 2^9 * 2^10 - 2^9 > 0 (the y and z differences are at most 2^9), and likewise for
/// equal dx and dy1 > dy2 (>= 2^10 - 2^9). The orientations are below 3 * 2^25 in magnitude
/// (orient3d_small_batch).
inline Sign insphere_perturbation_small_batch(const Point3& a, const Point3& b, const Point3& c,
                                              const Point3& d, const Point3& e) {
  auto key_of = [&](const Point3& q) {
    return std::int32_t(((q.x - e.x) * 1024.0 + (q.y - e.y)) * 1024.0 + (q.z - e.z));
  };
  const std::int32_t k[4] = {key_of(a), key_of(b), key_of(c), key_of(d)};
  const std::int32_t o[4] = {
      std::int32_t(orient3d_value(e, b, c, d)), std::int32_t(orient3d_value(a, e, c, d)),
      std::int32_t(orient3d_value(a, b, e, d)), std::int32_t(orient3d_value(a, b, c, e))};
  return insphere_perturbation_small_batch_decide(k, o);
}

/// kernel::coplanar_side_of_bounded_circle_perturbed(p, q, r, s) on four points of a
/// small-integer batch, s exactly coplanar with p, q, r: the kernel's closed forms
/// (kernel/src/exact_coplanar.cpp, integer_stage: with e1 = q - p, e2 = r - p, t = s - p,
/// n = e1 x e2, l = |.|^2, the answer is -sign(l_t |n|^2 - l_1 n.(t x e2) - l_2 n.(e1 x t)), or
/// on zero the orientation coefficient of the first of p, q, r, s in decreasing lexicographic
/// order, s giving NEGATIVE) in int64. Widths, with every difference <= 2^8: n_k and the cross
/// components <= 2^17, |n|^2 and the triple products <= 3 * 2^34, the lifts <= 3 * 2^16, each
/// product of the determinant <= 9 * 2^50 and the sum <= 27 * 2^50 < 2^55; the perturbation's
/// coefficients < 3 * 2^36: no overflow. `ok` false (and ZERO) when s is not exactly coplanar;
/// ZERO when p, q, r are collinear (as the kernel).
inline Sign coplanar_circle_perturbed_small_batch(const Point3& p, const Point3& q,
                                                  const Point3& r, const Point3& s, bool& ok) {
  struct V {
    std::int64_t x, y, z;
  };
  auto diff = [&](const Point3& a) {
    return V{std::int64_t(a.x - p.x), std::int64_t(a.y - p.y), std::int64_t(a.z - p.z)};
  };
  auto sub = [](const V& a, const V& b) { return V{a.x - b.x, a.y - b.y, a.z - b.z}; };
  auto cross = [](const V& a, const V& b) {
    return V{a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
  };
  auto dot = [](const V& a, const V& b) { return a.x * b.x + a.y * b.y + a.z * b.z; };
  auto sgn = [](std::int64_t v) { return int(v > 0) - int(v < 0); };
  const V e1 = diff(q), e2 = diff(r), t = diff(s);
  const V n = cross(e1, e2);
  ok = true;
  if (n.x == 0 && n.y == 0 && n.z == 0) return Sign::ZERO;
  if (dot(n, t) != 0) {
    ok = false;
    return Sign::ZERO;
  }
  const std::int64_t det = dot(t, t) * dot(n, n) - dot(e1, e1) * dot(n, cross(t, e2)) -
                           dot(e2, e2) * dot(n, cross(e1, t));
  if (det != 0) return static_cast<Sign>(-sgn(det));
  // Rows 0 (p), 1 (q), 2 (r), 3 (s) in decreasing lexicographic order (the kernel's stable
  // insertion sort), from the keys of insphere_perturbation_small_batch (relative to s here).
  auto key = [&](const Point3& a) {
    return ((a.x - s.x) * 1024.0 + (a.y - s.y)) * 1024.0 + (a.z - s.z);
  };
  const double k[4] = {key(p), key(q), key(r), 0.0};
  int idx[4] = {0, 1, 2, 3};
  for (int i = 1; i < 4; ++i)
    for (int j = i; j > 0 && k[idx[j]] > k[idx[j - 1]]; --j) std::swap(idx[j], idx[j - 1]);
  for (const int i : idx) {
    int o = 0;
    if (i == 0) o = -sgn(dot(sub(e2, e1), cross(n, sub(t, e1))));
    else if (i == 1) o = sgn(dot(e2, cross(n, t)));
    else if (i == 2) o = -sgn(dot(e1, cross(n, t)));
    else return Sign::NEGATIVE;
    if (o != 0) return static_cast<Sign>(o);
  }
  return Sign::NEGATIVE;  // not reached: s decides
}

}  // namespace tessera::delaunay::detail
