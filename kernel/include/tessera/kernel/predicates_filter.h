// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Stage 1 of the predicates (predicates.h): semi-static floating-point filters.
///
/// Each filter evaluates the predicate's determinant in double on coordinates translated to one
/// of the points, and accepts its sign when |det| > eps, where eps = C * (product of the maximum
/// absolute values of the translated columns) is a certified bound on the rounding error. A filter
/// returns +1 or -1 when certain, 0 when it cannot decide (the caller then runs the exact stage,
/// exact.h). It also returns 0 whenever an input is NaN or infinite (the determinant or the
/// column maxima are then NaN or infinite, so no comparison succeeds), so the fast path needs no
/// separate finiteness test; the exact stage throws InvalidInput for such inputs.
///
/// ## Derivation of the constants (valid for IEEE double, round-to-nearest, no FMA contraction:
/// the build uses -ffp-contract=off)
///
/// u = 2^-53 is the unit roundoff. For each computed quantity q we track a bound V(q) on |q| and
/// a bound E(q) on |fl(q) - q_exact|, where q_exact uses the *exact* differences of the input
/// doubles. Inputs: a translated coordinate x = fl(b_k - a_k) has V = X (the column maximum, taken
/// over the computed values, which is what the code measures) and E = u X (fl(b-a) = (b-a)(1+d)).
/// To first order in u:
///   product  q = r*s : V = V(r)V(s),      E = V(r)E(s) + V(s)E(r) + u V(r)V(s)
///   sum      q = r±s : V = V(r)+V(s),     E = E(r) + E(s) + u (V(r)+V(s))
/// Every C below is (the first-order coefficient + 1) u: the extra u dominates all higher-order
/// terms (they are below (k u)^2 relative for a coefficient k < 3000, i.e. < 1e-25) and the at
/// most 10 roundings made while computing eps itself (relative 10 u of eps).
///
/// Underflow/overflow: the bound above ignores underflow. A product that underflows has an
/// absolute error of at most eta = 2^-1075 more; it is harmless when every column maximum is at
/// least `lo` (then each product node has V >= lo^2 and eta is < 1e-100 u V), and when eps itself
/// is a normal number. Overflow is excluded by an upper bound `hi` on every column maximum such
/// that V(det) stays below DBL_MAX. Outside [lo, hi] the filter answers 0 (undecided).
///
/// Per predicate (X, Y, Z, T: column maxima; L: bound of the lift column):
/// - orient2d (projected, 2x2): minor V = 2XY, E = 8uXY  => C = 9u,       lo = 1e-146, hi = 1e153.
/// - orient3d: det = (u_x m1 - v_x m2) + w_x m3, 2x2 minors m: V = 2YZ, E = 8uYZ; a term
///   x*m: V = 2XYZ, E = 12uXYZ; two terms: E = 28u, V = 4; three: V = 6XYZ, E = 46uXYZ
///   => C = 47u = 5.2180e-15. orient3d needs no range test (the cheapest filter, see
///   orient3d_value); instead:
///   * Floors: eps = C X'Y'Z' with X' = max(X, f), Y', Z' likewise, f = kOrient3dFloor = 1e-90.
///     With underflow a product has error <= u|p| + eta (a sum or difference that underflows is
///     exact), so E(det) <= 46uXYZ + 6X eta + 3 eta; C X'Y'Z' - 46uXYZ >= u X'Y'Z', and
///     (u/2) X' f^2 >= 6 X eta, (u/2) f^3 >= 3 eta: the extra u still covers the eta terms, the
///     higher-order terms and eps's own roundings (relative 3e-37 of it goes to the eta terms).
///   * Overflow sentinel: eps is computed as (C/8) (X' (Y' (8 Z'))), every factor >= f, every
///     partial product >= 8 f^2 and the result >= C f^3 = 5e-285, all normal (relative roundings
///     only; the scalings by 8 are exact). If eps is finite then 8 Y'Z' and 8 X'Y'Z' are at most
///     DBL_MAX (1 + 2u), so no product, minor or sum of det (<= 2YZ, <= 6XYZ) overflowed and the
///     bound holds; if eps is +inf, |det| > eps is false and the exact stage decides.
///   * NaN / infinite input: a NaN difference makes det NaN (every difference enters det); an
///     infinite one without NaN makes its column maximum, hence eps, +inf (no factor is 0).
/// - insphere: rows a..d translated by the query e, columns (x, y, z, l), lift
///   l = (x^2 + y^2) + z^2: V = L = X^2+Y^2+Z^2, E = 5uL. Evaluated (impl::sphere3_lanes) by
///   Laplace expansion on columns (x, z) | (y, l), two lanes at a time: packed minors
///   m_ij = (xz_ij, yl_ij) with xz_ij = x_i z_j - x_j z_i (V = 2XZ, E = 8uXZ) and yl_ij (y*l:
///   V = YL, E = (5 + 1 + 1)u = 7uYL; minor V = 2YL, E = 16uYL); a product xz * yl: V = 4XYZL,
///   E = (2*16 + 2*8 + 4)u = 52u; per lane (p1 - p2) + p3: V = 12, E = (104 + 8) + 52 + 12 = 176u;
///   det = lane0 + lane1: V = 24XYZL, E = 352u + 24u = 376u  => C = 377u.
///   (The scalar impl::sphere3_det, (t1 - t2) + (t3 - t4) over the lift column with xyz minors as
///   orient3d, used by the benchmark's naive baseline and by delaunay/'s static filter, has the
///   same V and C: term l*minor V = 6XYZL, E = (46 + 30 + 6)u = 82u, E = 2(164 + 12)u + 24u =
///   376u.) Range: lo = 1e-58 on X, Y, Z (eps >= 377u lo^5 is normal); the code measures the
///   squared maxima X^2, Y^2, Z^2 (the squares are already computed for the lifts, so no |.| is
///   needed) and checks X^2, Y^2, Z^2 >= lo^2 and L <= kSphere3MaxL = 3e102, which gives X, Y, Z
///   <= 1.8e51 (V(det) = 24*3*X^5 far below DBL_MAX) and X^2 Y^2 Z^2 <= (L/3)^3 <= 1e306; eps is
///   computed as C sqrt(X^2 Y^2 Z^2) L, whose roundings (about 8, each relative u: relative 8u of
///   eps) are covered by the extra u of C (relative 1/377 of eps, see above); the same holds for
///   the rounding of the squared maxima compared against lo^2 (a relative u, against the decades of
///   margin in lo and hi).
/// - power_test3: lift l = s - fl(w_i - w_q), s as above, Wt = max |fl(w_i - w_q)|:
///   V = L' = L + Wt, E = 5uL + uWt + u(L + Wt) <= 6uL'; y*l: E = (6 + 1 + 1)u = 8uYL', yl minor
///   E = 18uYL'; product xz * yl: E = (2*18 + 2*8 + 4)u = 56u; per lane (112 + 8) + 56 + 12 = 188u;
///   total E = 376u + 24u = 400u, V = 24XYZL'  => C = 401u; same range checks with L' in place
///   of L (L' <= 3e102 also gives Wt <= hi^2). (The scalar order has the same C: term 88u.)
/// - orient4d: Laplace expansion on columns (x,y) | (z,t): six products xy_ij * zt_kl, each
///   V = 4XYZT, E = (16 + 16 + 4)u = 36u. Evaluated two lanes at a time (impl::det4_lanes): per
///   lane (p1 - p2) + p3: V = 12, E = 72u + 8u + 36u + 12u = 128u; det = lane0 + lane1:
///   E = 256u + 24u = 280u, V = 24XYZT  => C = 281u, lo = 1e-73, hi = 1e76. (The scalar order
///   ((p1-p2)+(p3+p4)) - (p5-p6) of impl::det4 gives the same 280u.)
/// - insphere4: rows translated by the query, expansion along the lift column:
///   det = ((l_a D_a - l_b D_b) + (l_c D_c - l_d D_d)) + l_e D_e, D = 4x4 minors as orient4d
///   (V = 24XYZT, E = 280u, impl::det5_lift_lanes); lift (x^2+z^2) + (y^2+t^2): V = L,
///   E = 4u(X^2+Z^2) + 4u(Y^2+T^2) + uL = 5uL; term: V = 24XYZTL, E = (280 + 120 + 24)u = 424u;
///   l_a D_a - l_b D_b: E = 848u + 48u = 896u; the two differences: 1792u + 96u = 1888u; + l_e D_e:
///   E = 1888u + 424u + 120u = 2432u, V = 120XYZTL  => C = 2433u, lo = 1e-48, hi = 1e50
///   (120*4*hi^6 < DBL_MAX).
/// - power_test4: lift s - fl(w_i - w_q): E <= 5uL + uWt + u(L + Wt) <= 6uL', term
///   E = (280 + 144 + 24)u = 448u; differences 944u each, their sum 1984u, + term: 2552u
///   => C = 2553u, same lo/hi, Wt <= hi^2.
/// - compare_squared_distance: s1 - s2 with s = (x^2+y^2)+z^2: V = S1+S2, E = 6u(S1+S2)
///   => C = 7u; weighted (s1 - w1) - (s2 - w2): E <= 7u(S1+S2+|w1|+|w2|) => C = 8u;
///   accepted only when the bound B = S1+S2(+|w1|+|w2|) is in [1e-290, 1e300].
/// - side_of_diametric_sphere: t'.N - |t'|^2 |w|^2 (see exact.cpp), bounded with one maximum M
///   over all translated coordinates (V = M, E = uM for every input): w = u x v: V = 2M^2,
///   E = 8uM^2; v x w, w x u: V = 4M^3, E = 28uM^3; |u|^2: V = 3M^2, E = 5uM^2;
///   |u|^2 (v x w)_k + |v|^2 (w x u)_k: V = 24M^5, E = 256uM^5; t'.N: V = 72M^6, E = 1032uM^6;
///   |w|^2: V = 12M^4, E = 128uM^4; |t'|^2 |w|^2: V = 36M^6, E = 480uM^6; difference:
///   V = 108M^6, E = 1620uM^6  => C = 1621u, lo = 1e-48, hi = 1e50. (With a single M an
///   underflowing node of degree k costs at most eta M^(6-k), negligible against u M^6 when
///   M >= 1e-48.)
/// - The coplanar / cohyperplanar tests need no filter of their own: they are insphere/power
///   tests with an auxiliary apex (exact.cpp); the filtered versions build a double apex
///   a' = p + s n' (n' the normal computed in double, s > 0 a scale) and use the orient3d and
///   insphere filters on the actual doubles a', which is exact for any apex strictly off the
///   flat, since for a query in the flat the answer does not depend on the apex.
///
/// The tests (tests/kernel/test_filter_bounds.cpp) check each filter against the exact stage on
/// adversarial near-degenerate input: a filter may defer but must never give a wrong sign.

#include <cmath>
#include <cstddef>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

/// Forces inlining of the filters into their callers: a filter that is called (struct return
/// through memory) or compiled with data-dependent branches costs several times its arithmetic.
#define TESSERA_FILTER_INLINE inline __attribute__((always_inline))

#include "tessera/kernel/point.h"

namespace tessera::kernel::filter {

inline constexpr double kU = 0x1p-53;  ///< unit roundoff

inline constexpr double kOrient2dC = 9 * kU;
inline constexpr double kOrient2dLo = 1e-146, kOrient2dHi = 1e153;
inline constexpr double kOrient3dC = 47 * kU;
inline constexpr double kOrient3dFloor = 1e-90;  ///< f of the derivation: X' = max(X, f)
inline constexpr double kInsphereC = 377 * kU;
inline constexpr double kPower3C = 401 * kU;
inline constexpr double kSphere3Lo = 1e-58, kSphere3Hi = 1e61;
/// The range as the 3D sphere filters check it, on squared column maxima: X^2, Y^2, Z^2 >= lo^2
/// and L = X^2 + Y^2 + Z^2 (+ Wt) <= kSphere3MaxL, which gives X, Y, Z <= 1.8e51 < hi and
/// X^2 Y^2 Z^2 <= (L/3)^3 <= 1e306 (the product under the square root of eps does not overflow).
/// constexpr so that no rounding happens at run time even under -frounding-math (CGAL's flag).
inline constexpr double kSphere3Lo2 = kSphere3Lo * kSphere3Lo, kSphere3MaxL = 3e102;
inline constexpr double kOrient4dC = 281 * kU;
inline constexpr double kOrient4dLo = 1e-73, kOrient4dHi = 1e76;
inline constexpr double kInsphere4C = 2433 * kU;
inline constexpr double kPower4C = 2553 * kU;
inline constexpr double kSphere4Lo = 1e-48, kSphere4Hi = 1e50;
inline constexpr double kSphere4Hi2 = kSphere4Hi * kSphere4Hi;
inline constexpr double kDistC = 7 * kU;
inline constexpr double kPowerDistC = 8 * kU;
inline constexpr double kDistLo = 1e-290, kDistHi = 1e300;
inline constexpr double kDiametricC = 1621 * kU;
inline constexpr double kDiametricLo = 1e-48, kDiametricHi = 1e50;

/// max(a, b) and min(a, b) as single maxsd/minsd instructions: never a data-dependent branch
/// (GCC 12 -O3 turns some of these selects into unpredictable jumps, and the SSE intrinsics add
/// lane-clearing moves). NaN may be dropped: the determinant carries NaN instead.
TESSERA_FILTER_INLINE double vmax(double a, double b) {
#if defined(__SSE2__) && defined(__GNUC__)
  asm("maxsd %1, %0" : "+x"(a) : "xm"(b));  // a = a > b ? a : b
  return a;
#else
  return a > b ? a : b;
#endif
}
TESSERA_FILTER_INLINE double vmin(double a, double b) {
#if defined(__SSE2__) && defined(__GNUC__)
  asm("minsd %1, %0" : "+x"(a) : "xm"(b));  // a = a < b ? a : b
  return a;
#else
  return a < b ? a : b;
#endif
}
/// max(|a|, |b|).
TESSERA_FILTER_INLINE double amax(double a, double b) { return vmax(std::fabs(a), std::fabs(b)); }

/// Two-lane double arithmetic for the filters: SSE2 (baseline x86-64) when available, else a plain
/// pair of doubles with the same per-lane operations. Every lane operation is one IEEE double
/// operation, rounded to nearest, so the error analysis above applies lane by lane; only the
/// order of the operations differs from a scalar evaluation, and the constants are derived for
/// the order written here.
namespace simd {
/// A 16-byte constant for the memory operand of an SSE instruction.
struct alignas(16) Const2 {
  double v[2];
};
inline constexpr Const2 kAbsMask2{{__builtin_bit_cast(double, 0x7fffffffffffffffULL),
                                   __builtin_bit_cast(double, 0x7fffffffffffffffULL)}};
/// orient3d's floor f on the column maxima, in both lanes.
inline constexpr Const2 kOrient3dFloor2{{kOrient3dFloor, kOrient3dFloor}};
#if defined(__SSE2__)
struct D2 {
  __m128d v;
};
TESSERA_FILTER_INLINE D2 load2(const double* p) { return {_mm_loadu_pd(p)}; }      ///< (p[0], p[1])
TESSERA_FILTER_INLINE D2 load2(double a, double b) { return {_mm_set_pd(b, a)}; }  ///< (a, b)
TESSERA_FILTER_INLINE D2 dup(double a) { return {_mm_set1_pd(a)}; }                ///< (a, a)
TESSERA_FILTER_INLINE D2 operator+(D2 a, D2 b) { return {_mm_add_pd(a.v, b.v)}; }
TESSERA_FILTER_INLINE D2 operator-(D2 a, D2 b) { return {_mm_sub_pd(a.v, b.v)}; }
TESSERA_FILTER_INLINE D2 operator*(D2 a, D2 b) { return {_mm_mul_pd(a.v, b.v)}; }
/// (a1, a0). pshufd leaves its source intact, where shufpd needs a register copy (see hi()).
TESSERA_FILTER_INLINE D2 swap(D2 a) {
  return {_mm_castsi128_pd(_mm_shuffle_epi32(_mm_castpd_si128(a.v), 0x4e))};
}
TESSERA_FILTER_INLINE D2 lo_lo(D2 a, D2 b) { return {_mm_unpacklo_pd(a.v, b.v)}; }    ///< (a0, b0)
TESSERA_FILTER_INLINE D2 hi_hi(D2 a, D2 b) { return {_mm_unpackhi_pd(a.v, b.v)}; }    ///< (a1, b1)
TESSERA_FILTER_INLINE D2 lo_hi(D2 a, D2 b) { return {_mm_shuffle_pd(a.v, b.v, 2)}; }  ///< (a0, b1)
TESSERA_FILTER_INLINE D2 hi_lo(D2 a, D2 b) { return {_mm_shuffle_pd(a.v, b.v, 1)}; }  ///< (a1, b0)
/// |a| lane-wise (clears the sign bits). The mask is a memory operand: GCC otherwise rebuilds the
/// broadcast constant from a scalar (movsd + unpcklpd) inside loops that are short of registers.
TESSERA_FILTER_INLINE D2 abs2(D2 a) {
#if defined(__GNUC__)
  asm("andpd %1, %0" : "+x"(a.v) : "m"(kAbsMask2));
  return a;
#else
  return {_mm_and_pd(a.v, _mm_load_pd(kAbsMask2.v))};
#endif
}
/// Lane-wise max(a, c) with c a constant in memory (maxpd with a memory operand, see abs2).
TESSERA_FILTER_INLINE D2 max2(D2 a, const Const2& c) {
#if defined(__GNUC__)
  asm("maxpd %1, %0" : "+x"(a.v) : "m"(c));
  return a;
#else
  return {_mm_max_pd(a.v, _mm_load_pd(c.v))};
#endif
}
/// Lane-wise a > b ? a : b and a < b ? a : b (maxpd/minpd: no branch; NaN may be dropped, the
/// determinant carries it instead).
TESSERA_FILTER_INLINE D2 max2(D2 a, D2 b) { return {_mm_max_pd(a.v, b.v)}; }
TESSERA_FILTER_INLINE D2 min2(D2 a, D2 b) { return {_mm_min_pd(a.v, b.v)}; }
/// Correctly rounded square root of a >= 0 (one sqrtsd: no errno test).
TESSERA_FILTER_INLINE double sqrt1(double a) {
  asm("sqrtsd %0, %0" : "+x"(a));
  return a;
}
TESSERA_FILTER_INLINE double lo(D2 a) { return _mm_cvtsd_f64(a.v); }
/// Lane 1 as a scalar. pshufd leaves its source intact, where unpckhpd needs a register copy.
TESSERA_FILTER_INLINE double hi(D2 a) {
  return _mm_cvtsd_f64(_mm_castsi128_pd(_mm_shuffle_epi32(_mm_castpd_si128(a.v), 0xee)));
}
/// Both lanes of mn >= lo_bound and both lanes of mx <= hi_bound (false on NaN).
TESSERA_FILTER_INLINE bool in_range(D2 mn, D2 mx, double lo_bound, double hi_bound) {
  const __m128d c = _mm_and_pd(_mm_cmpge_pd(mn.v, _mm_set1_pd(lo_bound)),
                               _mm_cmple_pd(mx.v, _mm_set1_pd(hi_bound)));
  return _mm_movemask_pd(c) == 3;
}
/// Both lanes of a >= lo_bound (false on NaN).
TESSERA_FILTER_INLINE bool all_ge(D2 a, double lo_bound) {
  return _mm_movemask_pd(_mm_cmpge_pd(a.v, _mm_set1_pd(lo_bound))) == 3;
}
#else
struct D2 {
  double a, b;
};
TESSERA_FILTER_INLINE D2 load2(const double* p) { return {p[0], p[1]}; }
TESSERA_FILTER_INLINE D2 load2(double a, double b) { return {a, b}; }
TESSERA_FILTER_INLINE D2 dup(double a) { return {a, a}; }
TESSERA_FILTER_INLINE D2 operator+(D2 x, D2 y) { return {x.a + y.a, x.b + y.b}; }
TESSERA_FILTER_INLINE D2 operator-(D2 x, D2 y) { return {x.a - y.a, x.b - y.b}; }
TESSERA_FILTER_INLINE D2 operator*(D2 x, D2 y) { return {x.a * y.a, x.b * y.b}; }
TESSERA_FILTER_INLINE D2 swap(D2 x) { return {x.b, x.a}; }
TESSERA_FILTER_INLINE D2 lo_lo(D2 x, D2 y) { return {x.a, y.a}; }
TESSERA_FILTER_INLINE D2 hi_hi(D2 x, D2 y) { return {x.b, y.b}; }
TESSERA_FILTER_INLINE D2 lo_hi(D2 x, D2 y) { return {x.a, y.b}; }
TESSERA_FILTER_INLINE D2 hi_lo(D2 x, D2 y) { return {x.b, y.a}; }
TESSERA_FILTER_INLINE D2 abs2(D2 x) { return {std::fabs(x.a), std::fabs(x.b)}; }
TESSERA_FILTER_INLINE D2 max2(D2 x, D2 y) { return {x.a > y.a ? x.a : y.a, x.b > y.b ? x.b : y.b}; }
TESSERA_FILTER_INLINE D2 max2(D2 x, const Const2& c) { return max2(x, D2{c.v[0], c.v[1]}); }
TESSERA_FILTER_INLINE D2 min2(D2 x, D2 y) { return {x.a < y.a ? x.a : y.a, x.b < y.b ? x.b : y.b}; }
TESSERA_FILTER_INLINE double sqrt1(double a) { return std::sqrt(a); }
TESSERA_FILTER_INLINE double lo(D2 x) { return x.a; }
TESSERA_FILTER_INLINE double hi(D2 x) { return x.b; }
TESSERA_FILTER_INLINE bool in_range(D2 mn, D2 mx, double lo_bound, double hi_bound) {
  return (mn.a >= lo_bound) & (mn.b >= lo_bound) & (mx.a <= hi_bound) & (mx.b <= hi_bound);
}
TESSERA_FILTER_INLINE bool all_ge(D2 x, double lo_bound) {
  return (x.a >= lo_bound) & (x.b >= lo_bound);
}
#endif
}  // namespace simd

namespace impl {
using simd::D2;
/// Packed 2x2 minors of rows i, j on the column pairs carried by the lanes: with u = (p_i, r_i),
/// v = (q_i, s_i) (row i's entries in columns p, r and q, s), returns
/// (p_i q_j - p_j q_i, r_i s_j - r_j s_i).
TESSERA_FILTER_INLINE D2 minor2(D2 ui, D2 vi, D2 uj, D2 vj) {
  using namespace simd;
  return ui * vj - uj * vi;
}
/// 4x4 determinant from the packed minors m_ij = (A_ij, B_ij) of rows 0..3 on the column pairs
/// (1,2) -> lane 0 and (3,4) -> lane 1 (Laplace expansion on columns (1,2) | (3,4)):
///   det = A01 B23 - A02 B13 + A03 B12 + A12 B03 - A13 B02 + A23 B01,
/// evaluated as lane0 + lane1 of (m01 * swap(m23) - m02 * swap(m13)) + m03 * swap(m12).
TESSERA_FILTER_INLINE double det4_packed(D2 m01, D2 m02, D2 m03, D2 s12, D2 s13, D2 s23) {
  using namespace simd;
  const D2 q = (m01 * s23 - m02 * s13) + m03 * s12;
  return lo(q) + hi(q);
}
/// Lane form of det4_packed() before the final sum (lane0 + lane1 is the determinant).
TESSERA_FILTER_INLINE D2 det4_lanes_partial(D2 m01, D2 m02, D2 m03, D2 s12, D2 s13, D2 s23) {
  using namespace simd;
  return (m01 * s23 - m02 * s13) + m03 * s12;
}
/// det[rows a..d; columns (x, y, z, l)] from the (x, y) pairs of a..d, the z of (a, b) and
/// (c, d), and the lifts of (a, b) and (c, d): the insphere / power_test3 determinant, Laplace
/// expansion on columns (x, z) | (y, l) (the packed minors are (xz_ij, yl_ij), so the rows' (x, y)
/// pairs are used as they are loaded). With the column permutation (x, y, z, l) -> (x, z, y, l),
/// an odd one, det = -det4_packed(...).
TESSERA_FILTER_INLINE double sphere3_lanes(D2 axy, D2 bxy, D2 cxy, D2 dxy, D2 zab, D2 zcd, D2 lab,
                                           D2 lcd) {
  using namespace simd;
  const D2 va = lo_lo(zab, lab), vb = hi_hi(zab, lab);  // (z, l)
  const D2 vc = lo_lo(zcd, lcd), vd = hi_hi(zcd, lcd);
  const D2 mab = minor2(axy, va, bxy, vb), mac = minor2(axy, va, cxy, vc);
  const D2 mad = minor2(axy, va, dxy, vd), mbc = minor2(bxy, vb, cxy, vc);
  const D2 mbd = minor2(bxy, vb, dxy, vd), mcd = minor2(cxy, vc, dxy, vd);
  return -det4_packed(mab, mac, mad, swap(mbc), swap(mbd), swap(mcd));
}
/// det[rows 0..3; columns (x, y, z, t)] from each row's (x, y) and (z, t) pairs (orient4d).
TESSERA_FILTER_INLINE double det4_lanes(D2 xy0, D2 zt0, D2 xy1, D2 zt1, D2 xy2, D2 zt2, D2 xy3,
                                        D2 zt3) {
  using namespace simd;
  const D2 u0 = lo_lo(xy0, zt0), v0 = hi_hi(xy0, zt0);  // (x, z), (y, t)
  const D2 u1 = lo_lo(xy1, zt1), v1 = hi_hi(xy1, zt1);
  const D2 u2 = lo_lo(xy2, zt2), v2 = hi_hi(xy2, zt2);
  const D2 u3 = lo_lo(xy3, zt3), v3 = hi_hi(xy3, zt3);
  const D2 m01 = minor2(u0, v0, u1, v1), m02 = minor2(u0, v0, u2, v2);
  const D2 m03 = minor2(u0, v0, u3, v3), m12 = minor2(u1, v1, u2, v2);
  const D2 m13 = minor2(u1, v1, u3, v3), m23 = minor2(u2, v2, u3, v3);
  return det4_packed(m01, m02, m03, swap(m12), swap(m13), swap(m23));
}
/// Five translated 4D rows as (x, y) and (z, t) pairs.
struct Rows5 {
  D2 xy[5], zt[5];
};
/// det[rows 0..4; columns (x, y, z, t, l)] expanded along the lift column, given the lifts as
/// (l0, l2), (l1, l3), l4: ((l0 D0 - l1 D1) + (l2 D2 - l3 D3)) + l4 D4, D_k the 4x4 minor without
/// row k (det4_packed form, lanes summed pairwise: (D0, D2) and (D1, D3) in one operation each).
TESSERA_FILTER_INLINE double det5_lift_lanes(const Rows5& r, D2 l02, D2 l13, double l4) {
  using namespace simd;
  D2 u[5], v[5];
  for (int i = 0; i < 5; ++i) {
    u[i] = lo_lo(r.xy[i], r.zt[i]);  // (x, z)
    v[i] = hi_hi(r.xy[i], r.zt[i]);  // (y, t)
  }
  const D2 m01 = minor2(u[0], v[0], u[1], v[1]), m02 = minor2(u[0], v[0], u[2], v[2]);
  const D2 m03 = minor2(u[0], v[0], u[3], v[3]), m04 = minor2(u[0], v[0], u[4], v[4]);
  const D2 m12 = minor2(u[1], v[1], u[2], v[2]), m13 = minor2(u[1], v[1], u[3], v[3]);
  const D2 m14 = minor2(u[1], v[1], u[4], v[4]);
  const D2 s12 = swap(m12), s13 = swap(m13), s14 = swap(m14);
  const D2 s23 = swap(minor2(u[2], v[2], u[3], v[3])), s24 = swap(minor2(u[2], v[2], u[4], v[4]));
  const D2 s34 = swap(minor2(u[3], v[3], u[4], v[4]));
  const D2 q0 = det4_lanes_partial(m12, m13, m14, s23, s24, s34);  // rows 1 2 3 4
  const D2 q1 = det4_lanes_partial(m02, m03, m04, s23, s24, s34);  // rows 0 2 3 4
  const D2 q2 = det4_lanes_partial(m01, m03, m04, s13, s14, s34);  // rows 0 1 3 4
  const D2 q3 = det4_lanes_partial(m01, m02, m04, s12, s14, s24);  // rows 0 1 2 4
  const D2 q4 = det4_lanes_partial(m01, m02, m03, s12, s13, s23);  // rows 0 1 2 3
  const D2 d02 = lo_lo(q0, q2) + hi_hi(q0, q2);                    // (D0, D2)
  const D2 d13 = lo_lo(q1, q3) + hi_hi(q1, q3);                    // (D1, D3)
  const double d4 = lo(q4) + hi(q4);
  const D2 t = l02 * d02 - l13 * d13;  // (l0 D0 - l1 D1, l2 D2 - l3 D3)
  return (lo(t) + hi(t)) + l4 * d4;
}
}  // namespace impl

/// Certified sign of det, or 0 when |det| <= eps or the input is out of range (`ok` false).
/// Branch-free: the sign of a random determinant is unpredictable, a branch on it would cost a
/// misprediction per call; the caller's single test `!= 0` is almost always taken.
TESSERA_FILTER_INLINE int decide(double det, double eps, bool ok) {
  const int s = int(det > eps) - int(det < -eps);
  return s & -int(ok);
}

/// A filter's raw evaluation: the double determinant, its error bound, and whether the input is
/// in the range where the bound holds. Exposed so that the tests can check |det - exact| <= eps.
struct FilterValue {
  double det, eps;
  bool ok;
};

/// The public predicates' form of decide() (predicates.h): true when the sign of v.det is certain
/// (|det| > eps and in range; false on NaN). Only this almost-always-true test is a branch; the
/// sign itself is then taken branch-free by sign_of(). Fewer instructions than decide() + `!= 0`.
TESSERA_FILTER_INLINE bool certain(const FilterValue& v) {
  return (std::fabs(v.det) > v.eps) & v.ok;
}
/// Sign of a nonzero det as +1 / -1, branch-free: the sign bit, arithmetically shifted to 0 / -1,
/// or 1 (three integer instructions where a comparison needs a zeroed register, comisd and setcc).
TESSERA_FILTER_INLINE int sign_of(double det) {
  return int((__builtin_bit_cast(long long, det) >> 63) | 1);
}

/// Raw evaluation behind orient2d(): det = (q-p)_i (r-p)_j - (q-p)_j (r-p)_i.
TESSERA_FILTER_INLINE FilterValue orient2d_value(const Point3& p, const Point3& q, const Point3& r, int i, int j) {
  const double ux = q[i] - p[i], uy = q[j] - p[j];
  const double vx = r[i] - p[i], vy = r[j] - p[j];
  const double mx = amax(ux, vx), my = amax(uy, vy);
  const double det = ux * vy - uy * vx;
  const double lo = vmin(mx, my), hi = vmax(mx, my);
  return FilterValue{det, kOrient2dC * mx * my, bool((lo >= kOrient2dLo) & (hi <= kOrient2dHi))};
}

/// orient2d of p, q, r projected on coordinates (i, j).
TESSERA_FILTER_INLINE int orient2d(const Point3& p, const Point3& q, const Point3& r, int i, int j) {
  const FilterValue v = orient2d_value(p, q, r, i, j);
  return decide(v.det, v.eps, v.ok);
}

/// Raw evaluation behind orient3d() (determinant). The translations and the column maxima are
/// computed two lanes at a time ((x,y) and (y,z) pairs, simd2.h-style helpers above); the
/// determinant and eps are the derivation's expressions, each lane of each operation one of their
/// roundings (the same values as the scalar order, bit for bit: the y differences of both pairs
/// are the same roundings of the same operands). No range test: floors on the maxima and an
/// overflow sentinel in eps's product make |det| > eps certain for every input (derivation
/// above), which saves the compare-and-branch of the other filters on the most frequent
/// predicate.
TESSERA_FILTER_INLINE FilterValue orient3d_value(const Point3& a, const Point3& b, const Point3& c,
                                  const Point3& d) {
  using namespace simd;
  const D2 axy = load2(&a.x), ayz = load2(&a.y);
  const D2 bxy = load2(&b.x) - axy, byz = load2(&b.y) - ayz;
  const D2 cxy = load2(&c.x) - axy, cyz = load2(&c.y) - ayz;
  const D2 dxy = load2(&d.x) - axy, dyz = load2(&d.y) - ayz;
  // the expansion of the derivation, two products (or minors) per operation:
  // m1 = cay daz - caz day, m2 = bay daz - baz day, m3 = bay caz - baz cay,
  // det = (bax m1 - cax m2) + dax m3
  const D2 sd = swap(dyz), sc = swap(cyz);                 // (daz, day), (caz, cay)
  const D2 p = cyz * sd, q = byz * sd, r = byz * sc;      // (cay daz, caz day), ...
  // (lane 0 only below: a whole-register operation needs no copy of an operand still in use)
  const D2 m12 = lo_lo(p, q) - hi_hi(p, q);                // (m1, m2)
  const D2 m3 = r - swap(r);                               // (m3, -)
  const D2 t = lo_lo(bxy, cxy) * m12;                      // (bax m1, cax m2)
  const double det = lo((t - swap(t)) + m3 * dxy);
  const D2 mxy = max2(max2(max2(abs2(bxy), abs2(cxy)), abs2(dxy)), kOrient3dFloor2);  // (X', Y')
  const D2 myz = max2(max2(max2(abs2(byz), abs2(cyz)), abs2(dyz)), kOrient3dFloor2);  // (Y', Z')
  const D2 xyz8 = ((swap(myz) * dup(8)) * myz) * mxy;      // (X' (Y' (8 Z')), -)
  const double eps = (kOrient3dC / 8) * lo(xyz8);
  return FilterValue{det, eps, true};  // in range by construction: floors and overflow sentinel
}
/// orient3d(a,b,c,d) = sign det[b-a; c-a; d-a].
TESSERA_FILTER_INLINE int orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const FilterValue v = orient3d_value(a, b, c, d);
  return decide(v.det, v.eps, v.ok);
}

namespace impl {
/// Shared core of insphere / power_test3: rows a..d translated by e, lifts given.
TESSERA_FILTER_INLINE double sphere3_det(double ax, double ay, double az, double al, double bx, double by,
                          double bz, double bl, double cx, double cy, double cz, double cl,
                          double dx, double dy, double dz, double dl) {
  const double ab = ax * by - bx * ay;
  const double bc = bx * cy - cx * by;
  const double cd = cx * dy - dx * cy;
  const double da = dx * ay - ax * dy;
  const double ac = ax * cy - cx * ay;
  const double bd = bx * dy - dx * by;
  const double abc = (az * bc - bz * ac) + cz * ab;
  const double bcd = (bz * cd - cz * bd) + dz * bc;
  const double cda = (cz * da + dz * ac) + az * cd;
  const double dab = (dz * ab + az * bd) + bz * da;
  return (dl * abc - cl * dab) + (bl * cda - al * bcd);
}
}  // namespace impl

/// Raw evaluation behind insphere() (det4 of the rows (x - e, |x - e|^2), a..d; the answer is
/// -sign). Evaluated as impl::sphere3_lanes (Laplace expansion, two lanes at a time); the column
/// maxima come from the squares already computed for the lifts (see the derivation above).
TESSERA_FILTER_INLINE FilterValue insphere_value(const Point3& a, const Point3& b, const Point3& c,
                                  const Point3& d, const Point3& e) {
  using namespace simd;
  const D2 exy = load2(&e.x), ez = dup(e.z);
  const D2 axy = load2(&a.x) - exy, bxy = load2(&b.x) - exy;
  const D2 cxy = load2(&c.x) - exy, dxy = load2(&d.x) - exy;
  const D2 zab = load2(a.z, b.z) - ez, zcd = load2(c.z, d.z) - ez;
  const D2 sa = axy * axy, sb = bxy * bxy, sc = cxy * cxy, sd = dxy * dxy;
  const D2 tab = zab * zab, tcd = zcd * zcd;
  const D2 lab = (lo_lo(sa, sb) + hi_hi(sa, sb)) + tab;  // ((x^2 + y^2) + z^2) of a, b
  const D2 lcd = (lo_lo(sc, sd) + hi_hi(sc, sd)) + tcd;
  const double det = impl::sphere3_lanes(axy, bxy, cxy, dxy, zab, zcd, lab, lcd);
  const D2 qxy = max2(max2(sa, sb), max2(sc, sd));  // (X^2, Y^2)
  const D2 qz2 = max2(tab, tcd);
  const D2 qz = max2(qz2, swap(qz2));  // (Z^2, Z^2)
  const double x2 = lo(qxy), y2 = hi(qxy), z2 = lo(qz);
  const double L = (x2 + y2) + z2;
  const double eps = (kInsphereC * sqrt1((x2 * y2) * z2)) * L;  // C XYZ L
  const bool ok = all_ge(min2(qxy, qz), kSphere3Lo2) & (L <= kSphere3MaxL);
  return FilterValue{det, eps, ok};
}
/// insphere(a,b,c,d,e) (POSITIVE = inside for positive orientation).
TESSERA_FILTER_INLINE int insphere(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                    const Point3& e) {
  const FilterValue v = insphere_value(a, b, c, d, e);
  return -decide(v.det, v.eps, v.ok);
}

/// Raw evaluation behind power_test3() (det4 of the rows (x - e, |x - e|^2 - (w - w_e)); the answer
/// is -sign). Same evaluation as insphere_value(); (z, w) is loaded as one pair.
TESSERA_FILTER_INLINE FilterValue power_test3_value(const WeightedPoint3& A, const WeightedPoint3& B,
                                     const WeightedPoint3& C, const WeightedPoint3& D,
                                     const WeightedPoint3& E) {
  using namespace simd;
  static_assert(sizeof(WeightedPoint3) == 4 * sizeof(double) && offsetof(WeightedPoint3, w) == 24,
                "(z, w) is loaded as one pair");
  const D2 exy = load2(&E.p.x), ezw = load2(&E.p.z);
  const D2 axy = load2(&A.p.x) - exy, bxy = load2(&B.p.x) - exy;
  const D2 cxy = load2(&C.p.x) - exy, dxy = load2(&D.p.x) - exy;
  const D2 azw = load2(&A.p.z) - ezw, bzw = load2(&B.p.z) - ezw;  // (z - z_e, w - w_e)
  const D2 czw = load2(&C.p.z) - ezw, dzw = load2(&D.p.z) - ezw;
  const D2 zab = lo_lo(azw, bzw), zcd = lo_lo(czw, dzw);
  const D2 sa = axy * axy, sb = bxy * bxy, sc = cxy * cxy, sd = dxy * dxy;
  const D2 tab = zab * zab, tcd = zcd * zcd;
  const D2 lab = ((lo_lo(sa, sb) + hi_hi(sa, sb)) + tab) - hi_hi(azw, bzw);
  const D2 lcd = ((lo_lo(sc, sd) + hi_hi(sc, sd)) + tcd) - hi_hi(czw, dzw);
  const double det = impl::sphere3_lanes(axy, bxy, cxy, dxy, zab, zcd, lab, lcd);
  const D2 qxy = max2(max2(sa, sb), max2(sc, sd));  // (X^2, Y^2)
  const D2 qz2 = max2(tab, tcd);
  const D2 qz = max2(qz2, swap(qz2));  // (Z^2, Z^2)
  const D2 mw2 = max2(abs2(hi_hi(azw, bzw)), abs2(hi_hi(czw, dzw)));
  const double wt = vmax(lo(mw2), hi(mw2));  // Wt
  const double x2 = lo(qxy), y2 = hi(qxy), z2 = lo(qz);
  const double L = ((x2 + y2) + z2) + wt;
  const double eps = (kPower3C * sqrt1((x2 * y2) * z2)) * L;  // C XYZ L'
  // as insphere_value(); L' <= kSphere3MaxL also gives Wt <= hi^2
  const bool ok = all_ge(min2(qxy, qz), kSphere3Lo2) & (L <= kSphere3MaxL);
  return FilterValue{det, eps, ok};
}
/// power_test3(a,b,c,d,e) (POSITIVE = e in conflict for positive orientation).
TESSERA_FILTER_INLINE int power_test3(const WeightedPoint3& A, const WeightedPoint3& B, const WeightedPoint3& C,
                       const WeightedPoint3& D, const WeightedPoint3& E) {
  const FilterValue v = power_test3_value(A, B, C, D, E);
  return -decide(v.det, v.eps, v.ok);
}

namespace impl {
/// 4x4 determinant of rows r0..r3 (x,y,z,t) by Laplace expansion on columns (x,y) | (z,t).
struct Minors4 {
  double xy[5][5], zt[5][5];
};
TESSERA_FILTER_INLINE double det4_from_minors(const Minors4& m, int r0, int r1, int r2, int r3) {
  const double p1 = m.xy[r0][r1] * m.zt[r2][r3];
  const double p2 = m.xy[r0][r2] * m.zt[r1][r3];
  const double p3 = m.xy[r0][r3] * m.zt[r1][r2];
  const double p4 = m.xy[r1][r2] * m.zt[r0][r3];
  const double p5 = m.xy[r1][r3] * m.zt[r0][r2];
  const double p6 = m.xy[r2][r3] * m.zt[r0][r1];
  return ((p1 - p2) + (p3 + p4)) - (p5 - p6);
}
TESSERA_FILTER_INLINE double det4(const double (*r)[4]) {
  Minors4 m;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      m.xy[i][j] = r[i][0] * r[j][1] - r[j][0] * r[i][1];
      m.zt[i][j] = r[i][2] * r[j][3] - r[j][2] * r[i][3];
    }
  return det4_from_minors(m, 0, 1, 2, 3);
}
/// 5x5 determinant [rows (x,y,z,t,l)] expanded along the lift column.
TESSERA_FILTER_INLINE double det5_lift(const double (*r)[4], const double* l) {
  Minors4 m;
  for (int i = 0; i < 5; ++i)
    for (int j = i + 1; j < 5; ++j) {
      m.xy[i][j] = r[i][0] * r[j][1] - r[j][0] * r[i][1];
      m.zt[i][j] = r[i][2] * r[j][3] - r[j][2] * r[i][3];
    }
  // cofactor of (row i, column 5) is (-1)^(i+5) D_i (1-based i): + - + - + for i = 1..5
  const double t1 = l[0] * det4_from_minors(m, 1, 2, 3, 4);
  const double t2 = l[1] * det4_from_minors(m, 0, 2, 3, 4);
  const double t3 = l[2] * det4_from_minors(m, 0, 1, 3, 4);
  const double t4 = l[3] * det4_from_minors(m, 0, 1, 2, 4);
  const double t5 = l[4] * det4_from_minors(m, 0, 1, 2, 3);
  return ((t1 - t2) + (t3 - t4)) + t5;
}
}  // namespace impl

/// Raw evaluation behind orient4d() (determinant): impl::det4_lanes of the rows b-a..e-a.
TESSERA_FILTER_INLINE FilterValue orient4d_value(const Point4& a, const Point4& b, const Point4& c,
                                  const Point4& d, const Point4& e) {
  using namespace simd;
  const D2 axy = load2(&a.c[0]), azt = load2(&a.c[2]);
  const D2 bxy = load2(&b.c[0]) - axy, bzt = load2(&b.c[2]) - azt;
  const D2 cxy = load2(&c.c[0]) - axy, czt = load2(&c.c[2]) - azt;
  const D2 dxy = load2(&d.c[0]) - axy, dzt = load2(&d.c[2]) - azt;
  const D2 exy = load2(&e.c[0]) - axy, ezt = load2(&e.c[2]) - azt;
  const double det = impl::det4_lanes(bxy, bzt, cxy, czt, dxy, dzt, exy, ezt);
  const D2 mxy = max2(max2(abs2(bxy), abs2(cxy)), max2(abs2(dxy), abs2(exy)));  // (X, Y)
  const D2 mzt = max2(max2(abs2(bzt), abs2(czt)), max2(abs2(dzt), abs2(ezt)));  // (Z, T)
  const D2 p = mxy * mzt;                                                       // (XZ, YT)
  const double eps = (kOrient4dC * lo(p)) * hi(p);
  const bool ok = in_range(min2(mxy, mzt), max2(mxy, mzt), kOrient4dLo, kOrient4dHi);
  return FilterValue{det, eps, ok};
}
/// orient4d(a..e) = sign det[b-a; c-a; d-a; e-a].
TESSERA_FILTER_INLINE int orient4d(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                    const Point4& e) {
  const FilterValue v = orient4d_value(a, b, c, d, e);
  return decide(v.det, v.eps, v.ok);
}

/// Raw evaluation behind insphere4() (determinant): impl::det5_lift_lanes of the rows a-f..e-f
/// with lifts (x^2 + z^2) + (y^2 + t^2).
TESSERA_FILTER_INLINE FilterValue insphere4_value(const Point4& a, const Point4& b, const Point4& c,
                                   const Point4& d, const Point4& e, const Point4& f) {
  using namespace simd;
  const D2 fxy = load2(&f.c[0]), fzt = load2(&f.c[2]);
  impl::Rows5 r;
  const Point4* p[5] = {&a, &b, &c, &d, &e};
  for (int i = 0; i < 5; ++i) {
    r.xy[i] = load2(&p[i]->c[0]) - fxy;
    r.zt[i] = load2(&p[i]->c[2]) - fzt;
  }
  D2 s[5];
  for (int i = 0; i < 5; ++i) s[i] = r.xy[i] * r.xy[i] + r.zt[i] * r.zt[i];  // (x^2+z^2, y^2+t^2)
  const D2 l02 = lo_lo(s[0], s[2]) + hi_hi(s[0], s[2]);
  const D2 l13 = lo_lo(s[1], s[3]) + hi_hi(s[1], s[3]);
  const double l4 = lo(s[4]) + hi(s[4]);
  const double det = impl::det5_lift_lanes(r, l02, l13, l4);
  const D2 mxy = max2(max2(max2(abs2(r.xy[0]), abs2(r.xy[1])), max2(abs2(r.xy[2]), abs2(r.xy[3]))),
                      abs2(r.xy[4]));
  const D2 mzt = max2(max2(max2(abs2(r.zt[0]), abs2(r.zt[1])), max2(abs2(r.zt[2]), abs2(r.zt[3]))),
                      abs2(r.zt[4]));
  const D2 p2 = mxy * mzt;  // (XZ, YT)
  const D2 q2 = mxy * mxy + mzt * mzt;
  const double L = lo(q2) + hi(q2);
  const double eps = (kInsphere4C * lo(p2)) * hi(p2) * L;
  const bool ok = in_range(min2(mxy, mzt), max2(mxy, mzt), kSphere4Lo, kSphere4Hi);
  return FilterValue{det, eps, ok};
}
/// insphere4(a..e, f) (POSITIVE = inside for positive orientation). With the rows translated by
/// the query, Det6 = -det5, hence the answer is +sign(det5) (see exact.cpp for Det6).
TESSERA_FILTER_INLINE int insphere4(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                     const Point4& e, const Point4& f) {
  const FilterValue v = insphere4_value(a, b, c, d, e, f);
  return decide(v.det, v.eps, v.ok);
}

/// Raw evaluation behind power_test4() (determinant): as insphere4_value() with the lifts
/// ((x^2 + z^2) + (y^2 + t^2)) - (w - w_f).
TESSERA_FILTER_INLINE FilterValue power_test4_value(const WeightedPoint4& a, const WeightedPoint4& b,
                                     const WeightedPoint4& c, const WeightedPoint4& d,
                                     const WeightedPoint4& e, const WeightedPoint4& f) {
  using namespace simd;
  const D2 fxy = load2(&f.p.c[0]), fzt = load2(&f.p.c[2]);
  impl::Rows5 r;
  const WeightedPoint4* p[5] = {&a, &b, &c, &d, &e};
  for (int i = 0; i < 5; ++i) {
    r.xy[i] = load2(&p[i]->p.c[0]) - fxy;
    r.zt[i] = load2(&p[i]->p.c[2]) - fzt;
  }
  D2 s[5];
  for (int i = 0; i < 5; ++i) s[i] = r.xy[i] * r.xy[i] + r.zt[i] * r.zt[i];  // (x^2+z^2, y^2+t^2)
  const D2 fw = dup(f.w);
  const D2 w02 = load2(a.w, c.w) - fw, w13 = load2(b.w, d.w) - fw;
  const double w4 = e.w - f.w;
  const D2 l02 = (lo_lo(s[0], s[2]) + hi_hi(s[0], s[2])) - w02;
  const D2 l13 = (lo_lo(s[1], s[3]) + hi_hi(s[1], s[3])) - w13;
  const double l4 = (lo(s[4]) + hi(s[4])) - w4;
  const double det = impl::det5_lift_lanes(r, l02, l13, l4);
  const D2 mxy = max2(max2(max2(abs2(r.xy[0]), abs2(r.xy[1])), max2(abs2(r.xy[2]), abs2(r.xy[3]))),
                      abs2(r.xy[4]));
  const D2 mzt = max2(max2(max2(abs2(r.zt[0]), abs2(r.zt[1])), max2(abs2(r.zt[2]), abs2(r.zt[3]))),
                      abs2(r.zt[4]));
  const D2 mw2 = max2(abs2(w02), abs2(w13));
  const double mw = vmax(vmax(lo(mw2), hi(mw2)), std::fabs(w4));
  const D2 p2 = mxy * mzt;  // (XZ, YT)
  const D2 q2 = mxy * mxy + mzt * mzt;
  const double L = (lo(q2) + hi(q2)) + mw;
  const double eps = (kPower4C * lo(p2)) * hi(p2) * L;
  const bool ok =
      in_range(min2(mxy, mzt), max2(mxy, mzt), kSphere4Lo, kSphere4Hi) & (mw <= kSphere4Hi2);
  return FilterValue{det, eps, ok};
}
/// power_test4(a..e, f) (POSITIVE = f in conflict for positive orientation).
TESSERA_FILTER_INLINE int power_test4(const WeightedPoint4& a, const WeightedPoint4& b, const WeightedPoint4& c,
                       const WeightedPoint4& d, const WeightedPoint4& e, const WeightedPoint4& f) {
  const FilterValue v = power_test4_value(a, b, c, d, e, f);
  return decide(v.det, v.eps, v.ok);
}

/// Raw evaluation behind compare_squared_distance() (determinant).
TESSERA_FILTER_INLINE FilterValue compare_squared_distance_value(const Point3& p, const Point3& q,
                                                  const Point3& r) {
  const double ux = q.x - p.x, uy = q.y - p.y, uz = q.z - p.z;
  const double vx = r.x - p.x, vy = r.y - p.y, vz = r.z - p.z;
  const double s1 = (ux * ux + uy * uy) + uz * uz;
  const double s2 = (vx * vx + vy * vy) + vz * vz;
  const double B = s1 + s2;
  return FilterValue{s1 - s2, kDistC * B, bool((B >= kDistLo) & (B <= kDistHi))};
}
/// sign(|p-q|^2 - |p-r|^2).
TESSERA_FILTER_INLINE int compare_squared_distance(const Point3& p, const Point3& q, const Point3& r) {
  const FilterValue v = compare_squared_distance_value(p, q, r);
  return decide(v.det, v.eps, v.ok);
}

/// Raw evaluation behind compare_power_distance() (determinant).
TESSERA_FILTER_INLINE FilterValue compare_power_distance_value(const Point3& p, const WeightedPoint3& q,
                                                const WeightedPoint3& r) {
  const double ux = q.p.x - p.x, uy = q.p.y - p.y, uz = q.p.z - p.z;
  const double vx = r.p.x - p.x, vy = r.p.y - p.y, vz = r.p.z - p.z;
  const double s1 = (ux * ux + uy * uy) + uz * uz;
  const double s2 = (vx * vx + vy * vy) + vz * vz;
  const double B = (s1 + s2) + (std::fabs(q.w) + std::fabs(r.w));
  return FilterValue{(s1 - q.w) - (s2 - r.w), kPowerDistC * B,
                     bool((B >= kDistLo) & (B <= kDistHi))};
}
/// sign((|p-q|^2 - wq) - (|p-r|^2 - wr)).
TESSERA_FILTER_INLINE int compare_power_distance(const Point3& p, const WeightedPoint3& q,
                                  const WeightedPoint3& r) {
  const FilterValue v = compare_power_distance_value(p, q, r);
  return decide(v.det, v.eps, v.ok);
}

/// Raw evaluation behind side_of_diametric_sphere(): t'.N - |t'|^2 |w|^2 (POSITIVE inside).
TESSERA_FILTER_INLINE FilterValue side_of_diametric_sphere_value(const Point3& p, const Point3& q, const Point3& r,
                                                  const Point3& t) {
  const Point3 u = q - p, v = r - p, tp = t - p;
  const Point3 w = cross(u, v);
  const Point3 vw = cross(v, w), wu = cross(w, u);
  const double uu = (u.x * u.x + u.y * u.y) + u.z * u.z;
  const double vv = (v.x * v.x + v.y * v.y) + v.z * v.z;
  const double tt = (tp.x * tp.x + tp.y * tp.y) + tp.z * tp.z;
  const double ww = (w.x * w.x + w.y * w.y) + w.z * w.z;
  const double nx = uu * vw.x + vv * wu.x, ny = uu * vw.y + vv * wu.y, nz = uu * vw.z + vv * wu.z;
  const double tn = (tp.x * nx + tp.y * ny) + tp.z * nz;
  const double det = tn - tt * ww;
  const double m = amax(amax(amax(u.x, u.y), amax(u.z, v.x)),
                        amax(amax(v.y, v.z), amax(amax(tp.x, tp.y), tp.z)));
  const double m2 = m * m;
  return FilterValue{det, kDiametricC * (m2 * m2) * m2,
                     bool((m >= kDiametricLo) & (m <= kDiametricHi))};
}

/// side_of_diametric_sphere(p, q, r, t): POSITIVE inside.
TESSERA_FILTER_INLINE int side_of_diametric_sphere(const Point3& p, const Point3& q, const Point3& r,
                                    const Point3& t) {
  const FilterValue v = side_of_diametric_sphere_value(p, q, r, t);
  return decide(v.det, v.eps, v.ok);
}

}  // namespace tessera::kernel::filter
