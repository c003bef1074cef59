// SPDX-License-Identifier: MIT
// Triangulation3: the predicates of insertion (orient_, insphere_ with the batch's static filter,
// the conflict test of anatomy.h) and the Bowyer-Watson search of the conflict region.
// Layout and orientation: delaunay/anatomy.h. The star of the region: triangulation3_star.cpp.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "tessera/delaunay/triangulation3.h"
#include "tessera/kernel/predicates.h"
#include "triangulation3_filters.h"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#include <immintrin.h>  // GCC's intrinsics carry their own target attributes
#endif

namespace tessera::delaunay {

namespace kp = tessera::kernel;

Sign Triangulation3::orient_(const Point3& a, const Point3& b, const Point3& c,
                             const Point3& d) const {
  ++counters_.orient_calls;
  const Sign s = detail::orient3d_filter(a, b, c, d);
  if (s != Sign::ZERO) return s;
  ++counters_.orient_filter_failures;
  bool small = false;
  const Sign x = detail::orient3d_small_integer(a, b, c, d, small);
  return small ? x : kp::orient3d(a, b, c, d);
}

Sign Triangulation3::orient_slots_(const Point3& a, const Point3& b, const Point3& c,
                                   const Point3& d) const {
  if (static_exact_insphere_) {
    ++counters_.orient_calls;
    return detail::orient3d_small_batch(a, b, c, d);
  }
  return orient_(a, b, c, d);
}

namespace {
/// The determinant of predicates_filter.h's sphere3_det on a..d translated by e, with lifts
/// |x - e|^2 (W false) or |x - e|^2 - (w - w_e) (W true, the power test), bit for bit as the
/// kernel evaluates it (insphere_value / power_test3_value), so that its error bounds apply.
template <bool W>
[[gnu::always_inline]] inline double sphere_det(const Point3& a, const Point3& b, const Point3& c,
                                                const Point3& d, const Point3& e, double wa,
                                                double wb, double wc, double wd, double we) {
#if defined(__GNUC__) && !defined(__clang__) && defined(__SSE2__)
  // The same operations, two at a time (GCC vector extension: IEEE double per lane, same
  // rounding, same evaluation order as sphere3_det; negations are exact, so
  // u + v*w == u - (-v)*w bit for bit). Lane pairs: (a, c) and (b, d).
  typedef double v2 __attribute__((vector_size(16)));
  typedef long long m2 __attribute__((vector_size(16)));
  const v2 ex = {e.x, e.x}, ey = {e.y, e.y}, ez = {e.z, e.z};
  const v2 X_ac = v2{a.x, c.x} - ex, Y_ac = v2{a.y, c.y} - ey, Z_ac = v2{a.z, c.z} - ez;
  const v2 X_bd = v2{b.x, d.x} - ex, Y_bd = v2{b.y, d.y} - ey, Z_bd = v2{b.z, d.z} - ez;
  auto swap = [](v2 x) { return __builtin_shuffle(x, m2{1, 0}); };
  // minors: (ab, cd), (bc, da), (ac, bd)
  const v2 m_ab_cd = X_ac * Y_bd - X_bd * Y_ac;
  const v2 m_bc_da = X_bd * swap(Y_ac) - swap(X_ac) * Y_bd;
  const v2 X_ab = __builtin_shuffle(X_ac, X_bd, m2{0, 2});
  const v2 X_cd = __builtin_shuffle(X_ac, X_bd, m2{1, 3});
  const v2 Y_ab = __builtin_shuffle(Y_ac, Y_bd, m2{0, 2});
  const v2 Y_cd = __builtin_shuffle(Y_ac, Y_bd, m2{1, 3});
  const v2 m_ac_bd = X_ab * Y_cd - X_cd * Y_ab;
  const v2 neg1 = {1.0, -1.0};
  // (abc, cda) = (az*bc - bz*ac) + cz*ab  |  (cz*da - (-dz)*ac) + az*cd
  const v2 ac2 = v2{m_ac_bd[0], m_ac_bd[0]}, bd2 = v2{m_ac_bd[1], m_ac_bd[1]};
  const v2 t_abc_cda = (Z_ac * m_bc_da - (Z_bd * neg1) * ac2) + swap(Z_ac) * m_ab_cd;
  // (bcd, dab) = (bz*cd - cz*bd) + dz*bc  |  (dz*ab - (-az)*bd) + bz*da
  const v2 t_bcd_dab = (Z_bd * swap(m_ab_cd) - (swap(Z_ac) * neg1) * bd2) + swap(Z_bd) * m_bc_da;
  v2 L_ac = (X_ac * X_ac + Y_ac * Y_ac) + Z_ac * Z_ac;
  v2 L_bd = (X_bd * X_bd + Y_bd * Y_bd) + Z_bd * Z_bd;
  if constexpr (W) {
    const v2 w_e = {we, we};
    L_ac = L_ac - (v2{wa, wc} - w_e);
    L_bd = L_bd - (v2{wb, wd} - w_e);
  }
  // det = (dl*abc - cl*dab) + (bl*cda - al*bcd)
  const v2 h = swap(L_bd) * t_abc_cda - swap(L_ac) * swap(t_bcd_dab);
  return h[0] + h[1];
#else
  const double ax = a.x - e.x, ay = a.y - e.y, az = a.z - e.z;
  const double bx = b.x - e.x, by = b.y - e.y, bz = b.z - e.z;
  const double cx = c.x - e.x, cy = c.y - e.y, cz = c.z - e.z;
  const double dx = d.x - e.x, dy = d.y - e.y, dz = d.z - e.z;
  double al = (ax * ax + ay * ay) + az * az;
  double bl = (bx * bx + by * by) + bz * bz;
  double cl = (cx * cx + cy * cy) + cz * cz;
  double dl = (dx * dx + dy * dy) + dz * dz;
  if constexpr (W) {
    al = al - (wa - we);
    bl = bl - (wb - we);
    cl = cl - (wc - we);
    dl = dl - (wd - we);
  }
  return kp::filter::impl::sphere3_det(ax, ay, az, al, bx, by, bz, bl, cx, cy, cz, cl, dx, dy, dz,
                                       dl);
#endif
}

/// insphere(a,b,c,d,e) against a static error bound `eps` (see insert_batch_); 0 undecided.
[[gnu::always_inline]] inline int static_sphere_sign(const Point3& a, const Point3& b,
                                                     const Point3& c, const Point3& d,
                                                     const Point3& e, double eps) {
  const double det = sphere_det<false>(a, b, c, d, e, 0, 0, 0, 0, 0);
  return int(det < -eps) - int(det > eps);  // insphere is -sign(det)
}

/// power_test3 against a static error bound `eps` (see insert_batch_); 0 undecided.
[[gnu::always_inline]] inline int static_power_sign(const Point3& a, double wa, const Point3& b,
                                                    double wb, const Point3& c, double wc,
                                                    const Point3& d, double wd, const Point3& e,
                                                    double we, double eps) {
  const double det = sphere_det<true>(a, b, c, d, e, wa, wb, wc, wd, we);
  return int(det < -eps) - int(det > eps);  // power_test3 is -sign(det)
}

/// insphere_ on five points whose in-sphere determinant is exactly zero, given the perturbation's
/// decision `y` (the filters' form): `y`, or the kernel's perturbation when it could not decide.
inline Sign insphere_zero(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                          const Point3& e, Triangulation3Stats& cnt, Sign y) {
  ++cnt.insphere_perturbed;
  return y != Sign::ZERO ? y : kp::insphere_perturbed(a, b, c, d, e);
}

/// insphere_zero on five points of a small-integer batch (static_exact_insphere_), counted as
/// an undecided call of the filter; `y`: insphere_perturbation_small_batch's decision.
inline Sign insphere_zero_small_batch(const Point3& a, const Point3& b, const Point3& c,
                                      const Point3& d, const Point3& e, Triangulation3Stats& cnt,
                                      Sign y) {
  ++cnt.insphere_filter_failures;
  return insphere_zero(a, b, c, d, e, cnt, y);
}

/// The slow part of insphere_ (out of line): the tighter in-line filter with Shewchuk's
/// permanent (nearly cospherical input), the small-integer exact path, the kernel's exact stage.
template <class Orient>
[[gnu::noinline]] Sign insphere_slow(const Point3& a, const Point3& b, const Point3& c,
                                     const Point3& d, const Point3& e, Triangulation3Stats& cnt,
                                     Orient&& orient) {
  // Small integer differences first (integer grids, the common degenerate input: the value is
  // exact in double, zero included, so no filter can help there), then the tighter filter.
  bool small = false;
  const Sign x = detail::insphere_small_integer(a, b, c, d, e, small);
  if (!small) {
    const Sign s = detail::insphere_filter(a, b, c, d, e);
    if (s != Sign::ZERO) return s;
    ++cnt.insphere_filter_failures;
    return kp::insphere_perturbed(a, b, c, d, e);
  }
  ++cnt.insphere_filter_failures;
  if (x != Sign::ZERO) return x;
  return insphere_zero(a, b, c, d, e, cnt, detail::insphere_perturbation(a, b, c, d, e, orient));
}
}  // namespace

Sign Triangulation3::insphere_(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                               const Point3& e) const {
  ++counters_.insphere_calls;
  auto orient = [this](const Point3& p, const Point3& q, const Point3& r, const Point3& t) {
    return orient_(p, q, r, t);
  };
  // Stage 0 (batch insertion only): the same determinant against a static bound that holds for
  // every five points of the batch's bounding box (set in insert_batch_): no per-call maxima.
  if (static_insphere_eps_ > 0) {
    if (static_exact_insphere_) {
      // Exact in double (insert_batch_): the sign, or the perturbation on an exact zero.
      const double det = sphere_det<false>(a, b, c, d, e, 0, 0, 0, 0, 0);
      if (det != 0) return det < 0 ? Sign::POSITIVE : Sign::NEGATIVE;  // insphere is -sign(det)
      return insphere_zero_small_batch(a, b, c, d, e, counters_,
                                       detail::insphere_perturbation_small_batch(a, b, c, d, e));
    }
    const int s = static_sphere_sign(a, b, c, d, e, static_insphere_eps_);
    if (s != 0) [[likely]]
      return static_cast<Sign>(s);
  }
  // Stage 1: the kernel's semi-static filter (predicates_filter.h, C = 377u), the cheapest
  // certified test; it decides nearly every call on ordinary input.
  const kp::filter::FilterValue fv = kp::filter::insphere_value(a, b, c, d, e);
  const int s0 = kp::filter::decide(fv.det, fv.eps, fv.ok);
  if (s0 != 0) [[likely]]
    return static_cast<Sign>(-s0);
  return insphere_slow(a, b, c, d, e, counters_, orient);
}

// ---- conflict test (anatomy.h, "Conflict") ---------------------------------------------------

bool Triangulation3::in_conflict_(Index c, Index v) const {
  const Index* cv = &cell_vertex_[4 * c];
  const Point3& p = points_[v];
  int inf = -1;
  for (int k = 0; k < 4; ++k)
    if (cv[k] == INFINITE_VERTEX) inf = k;
  if (inf < 0) {
    const Point3& a = points_[cv[0]];
    const Point3& b = points_[cv[1]];
    const Point3& cc = points_[cv[2]];
    const Point3& d = points_[cv[3]];
    if (!is_regular()) return insphere_(a, b, cc, d, p) == Sign::POSITIVE;
    ++counters_.power_calls;
    if (static_power_eps_ > 0) {
      const int st = static_power_sign(a, weights_[cv[0]], b, weights_[cv[1]], cc, weights_[cv[2]],
                                       d, weights_[cv[3]], p, weights_[v], static_power_eps_);
      if (st != 0) [[likely]]
        return st > 0;
    }
    {
      // The kernel's semi-static filter (its sign is the predicate's), before the tighter one.
      const int k0 = kp::filter::power_test3({a, weights_[cv[0]]}, {b, weights_[cv[1]]},
                                             {cc, weights_[cv[2]]}, {d, weights_[cv[3]]},
                                             {p, weights_[v]});
      if (k0 != 0) return k0 > 0;
    }
    const Sign f = detail::power_filter(a, weights_[cv[0]], b, weights_[cv[1]], cc, weights_[cv[2]],
                                        d, weights_[cv[3]], p, weights_[v]);
    if (f != Sign::ZERO) return f == Sign::POSITIVE;
    ++counters_.power_filter_failures;
    return kp::power_test3_perturbed({a, weights_[cv[0]]}, {b, weights_[cv[1]]},
                                      {cc, weights_[cv[2]]}, {d, weights_[cv[3]]},
                                      {p, weights_[v]}) == Sign::POSITIVE;
  }
  Point3 q[4];
  for (int k = 0; k < 4; ++k) q[k] = k == inf ? p : points_[cv[k]];
  const Sign o = orient_slots_(q[0], q[1], q[2], q[3]);
  if (o != Sign::ZERO) return o == Sign::POSITIVE;
  const int* fv = FACET_VERTEX[inf];
  if (!is_regular()) {
    if (static_exact_insphere_) {  // slot points of a small-integer batch: exact in int64
      bool ok = false;
      const Sign y =
          detail::coplanar_circle_perturbed_small_batch(q[fv[0]], q[fv[1]], q[fv[2]], p, ok);
      if (ok) return y == Sign::POSITIVE;
    }
    return kp::coplanar_side_of_bounded_circle_perturbed(q[fv[0]], q[fv[1]], q[fv[2]], p) ==
           Sign::POSITIVE;
  }
  const Index a = cv[fv[0]], b = cv[fv[1]], d = cv[fv[2]];
  return kp::coplanar_power_test_perturbed({points_[a], weights_[a]}, {points_[b], weights_[b]},
                                           {points_[d], weights_[d]},
                                           {p, weights_[v]}) == Sign::POSITIVE;
}

// ---- Bowyer-Watson conflict region -----------------------------------------------------------

namespace {

#include "triangulation3_conflict_search.h"

/// True when none of the four vertex slots is INFINITE_VERTEX, tested on the top bit: finite
/// slots below 2^31 have it clear, INFINITE_VERTEX has it set (a false answer only sends the
/// cell to the general test, which is exact for every cell).
[[gnu::always_inline]] inline bool low_slots(const Index* nv) {
  return ((nv[0] | nv[1] | nv[2] | nv[3]) >> 31) == 0;
}

}  // namespace

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define TESSERA_T3_AVX2 1
// The AVX2 copy of the search (runtime dispatch in find_conflicts_). Only AVX2 is enabled, not
// FMA: the static error bound holds for the IEEE operations of sphere3_det, in its order.
#pragma GCC push_options
#pragma GCC target("avx2")
namespace {
namespace avx2 {

#include "triangulation3_conflict_search.h"

/// sphere_det (above) four lanes at a time: lane j computes the j-th of the quantities
/// (a, b, c, d) of impl::sphere3_det, with the same operations in the same order (negations
/// are exact, so x - (-y)*z == x + y*z bit for bit, up to the sign of a zero):
///   M1 = X*rot1(Y) - rot1(X)*Y             = (ab, bc, cd, da)
///   M2 = X*rot2(Y) - rot2(X)*Y             = (ac, bd, -ac, -bd)
///   T  = (Z*rot1(M1) - rot1(Z)*M2) + rot2(Z)*M1 = (abc, bcd, cda, dab)
///   L  = (X*X + Y*Y) + Z*Z  [- (w - w_e)]   = (al, bl, cl, dl)
///   P  = rot3(L) * T = (dl abc, al bcd, bl cda, cl dab); det = (P0 - P3) + (P2 - P1)
/// where rotk(v)_j = v_(j+k mod 4). Checked against sphere3_det on 8e6 random, cospherical,
/// wide-exponent and small-integer inputs (with and without weights): the same bits, except the
/// sign of an exactly zero result, which nothing reads (a call is decided only when
/// |det| > eps > 0); and the same cells as the SSE2 path (TESSERA_DISABLE_AVX2=1).
/// `key` and `orient` (optional, a small-integer batch, where every value here is an exact
/// integer): receive perturbation_positive4's input, the keys of a, b, c, d relative to e
/// (insphere_perturbation_small_batch's) and the orientations with e in place of a, b, c, d;
/// those are (bcd, -cda, dab, -abc): orient3d(e,b,c,d) = det[b-e; c-e; d-e] = bcd, orient3d(a,e,c,d) =
/// det[-(a-e); c-e; d-e] = -cda, orient3d(a,b,e,d) = det[b-e; -(a-e); d-e] = dab and
/// orient3d(a,b,c,e) = -abc (rows of det[u - a; v - a; w - a] minus a row, then permuted).
template <bool W>
[[gnu::always_inline]] inline double sphere_det4(const Point3& a, const Point3& b,
                                                 const Point3& c, const Point3& d, __m256d ex,
                                                 __m256d ey, __m256d ez, __m256d w4,
                                                 __m256d* key = nullptr,
                                                 __m256d* orient = nullptr) {
  // (ax ay cx cy), (bx by dx dy) -> X, Y; (ay az cy cz), (by bz dy dz) -> Z.
  const __m256d A = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(&a.x)),
                                         _mm_loadu_pd(&c.x), 1);
  const __m256d B = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(&b.x)),
                                         _mm_loadu_pd(&d.x), 1);
  const __m256d Az = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(&a.y)),
                                          _mm_loadu_pd(&c.y), 1);
  const __m256d Bz = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(&b.y)),
                                          _mm_loadu_pd(&d.y), 1);
  const __m256d X = _mm256_sub_pd(_mm256_unpacklo_pd(A, B), ex);
  const __m256d Y = _mm256_sub_pd(_mm256_unpackhi_pd(A, B), ey);
  const __m256d Z = _mm256_sub_pd(_mm256_unpackhi_pd(Az, Bz), ez);
  if (key != nullptr) {
    const __m256d s = _mm256_set1_pd(1024.0);
    *key = _mm256_add_pd(_mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(X, s), Y), s), Z);
  }
  const __m256d X1 = _mm256_permute4x64_pd(X, 0x39), Y1 = _mm256_permute4x64_pd(Y, 0x39);
  const __m256d X2 = _mm256_permute4x64_pd(X, 0x4E), Y2 = _mm256_permute4x64_pd(Y, 0x4E);
  const __m256d M1 = _mm256_sub_pd(_mm256_mul_pd(X, Y1), _mm256_mul_pd(X1, Y));
  const __m256d M2 = _mm256_sub_pd(_mm256_mul_pd(X, Y2), _mm256_mul_pd(X2, Y));
  const __m256d Z1 = _mm256_permute4x64_pd(Z, 0x39), Z2 = _mm256_permute4x64_pd(Z, 0x4E);
  const __m256d T = _mm256_add_pd(
      _mm256_sub_pd(_mm256_mul_pd(Z, _mm256_permute4x64_pd(M1, 0x39)), _mm256_mul_pd(Z1, M2)),
      _mm256_mul_pd(Z2, M1));
  __m256d L = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(X, X), _mm256_mul_pd(Y, Y)),
                            _mm256_mul_pd(Z, Z));
  if (orient != nullptr) {
    const __m256d flip = _mm256_set_pd(-0.0, 0.0, -0.0, 0.0);  // lanes 1 and 3
    *orient = _mm256_xor_pd(_mm256_permute4x64_pd(T, 0x39), flip);
  }
  if constexpr (W) L = _mm256_sub_pd(L, w4);
  else (void)w4;
  const __m256d P = _mm256_mul_pd(_mm256_permute4x64_pd(L, 0x93), T);
  const __m256d H = _mm256_sub_pd(P, _mm256_permute4x64_pd(P, 0x1B));  // (P0-P3, ., P2-P1, .)
  return _mm_cvtsd_f64(_mm_add_sd(_mm256_castpd256_pd128(H), _mm256_extractf128_pd(H, 1)));
}

/// insphere_perturbation_small_batch_decide (triangulation3_filters.h) on the vectors of
/// sphere_det4 (keys and orientations of a, b, c, d as exact integers in double), without a
/// branch or a memory round trip, so that a small-integer batch can decide the perturbation on
/// every call and drop the branch on an exact zero (on a grid a third of the calls, a
/// mispredicted branch each). Returns bit 0: the decision is POSITIVE; bit 1: undecided (the
/// two largest points both have a zero coefficient; never for valid input, see
/// insphere_perturbation). The order is the decide function's: by (key, index), e last with
/// key 0, i.e. by 4 key + index (exact: |key| < 2^29), e's value 4; lane j's rank is the
/// number of the five values above its own, the top point has rank 0 and the second rank 1.
[[gnu::always_inline]] inline unsigned perturbation_positive4(__m256d key, __m256d orient) {
  const __m256d k = _mm256_add_pd(_mm256_mul_pd(key, _mm256_set1_pd(4.0)),
                                  _mm256_set_pd(3.0, 2.0, 1.0, 0.0));
  const __m256d g1 = _mm256_cmp_pd(_mm256_permute4x64_pd(k, 0x39), k, _CMP_GT_OQ);
  const __m256d g2 = _mm256_cmp_pd(_mm256_permute4x64_pd(k, 0x4E), k, _CMP_GT_OQ);
  const __m256d g3 = _mm256_cmp_pd(_mm256_permute4x64_pd(k, 0x93), k, _CMP_GT_OQ);
  const __m256d ge = _mm256_cmp_pd(_mm256_set1_pd(4.0), k, _CMP_GT_OQ);
  // minus the rank (a true compare is -1)
  const __m256i r = _mm256_add_epi64(
      _mm256_add_epi64(_mm256_castpd_si256(g1), _mm256_castpd_si256(g2)),
      _mm256_add_epi64(_mm256_castpd_si256(g3), _mm256_castpd_si256(ge)));
  const unsigned top = unsigned(_mm256_movemask_pd(_mm256_castsi256_pd(
      _mm256_cmpeq_epi64(r, _mm256_setzero_si256()))));  // none: e is the top point
  const unsigned sec = unsigned(_mm256_movemask_pd(_mm256_castsi256_pd(
      _mm256_cmpeq_epi64(r, _mm256_set1_epi64x(-1)))));  // none (with a top lane): e is second
  const unsigned pos = unsigned(_mm256_movemask_pd(
      _mm256_cmp_pd(orient, _mm256_setzero_pd(), _CMP_GT_OQ)));
  const unsigned nonzero = unsigned(_mm256_movemask_pd(
      _mm256_cmp_pd(orient, _mm256_setzero_pd(), _CMP_NEQ_OQ)));
  // the top point decides unless its coefficient is zero (e's is NEGATIVE); then the second
  const unsigned z = unsigned((top & ~nonzero) != 0);
  const unsigned positive = unsigned(((top | (sec & -z)) & pos) != 0);
  const unsigned undecided = z & unsigned(sec != 0) & unsigned((sec & nonzero) == 0);
  return positive | undecided << 1;
}

/// The batch search of a Delaunay (W false) or regular (W true) triangulation with the static
/// bound `eps` in front; `slow(n)` (the exact test of cell n) for infinite cells and undecided
/// calls. EXACT (Delaunay, small-integer batch: the determinant is exact, `eps` is 0): every
/// call decides the perturbation too (perturbation_positive4), which answers an exact zero
/// (counted in `zeros`); in the never seen case that it cannot, `zero(nv, ZERO)` does.
/// Returns the number of calls the static stage decided (the tests minus the undecided ones,
/// zeros included: no counter in the loop, whose register pressure kept it in memory).
template <bool W, bool EXACT, class Slow, class Zero>
[[gnu::noinline]] std::uint64_t search(std::vector<Index>& cells, std::vector<Index>& facets,
                                       std::vector<Index>& scratch, std::size_t nq,
                                       const Index* cnb, const Index* cvx,
                                       std::uint8_t* cmk, const Point3* pts, const double* wts,
                                       const Point3& p, double wp, double eps,
                                       std::uint64_t& zeros, Slow&& slow, Zero&& zero) {
  const __m256d ex = _mm256_set1_pd(p.x), ey = _mm256_set1_pd(p.y), ez = _mm256_set1_pd(p.z);
  const __m256d we = _mm256_set1_pd(wp);
  std::uint64_t undecided = 0;
  const std::size_t tested =
      conflict_search(cells, facets, scratch, nq, cnb, cvx, cmk, W, [&](Index n, const Index* nv) {
    if (low_slots(nv)) [[likely]] {
      __m256d w4 = we;
      if constexpr (W)  // lane j: w_j - w_e, as the scalar (w - we)
        w4 = _mm256_sub_pd(_mm256_set_pd(wts[nv[3]], wts[nv[2]], wts[nv[1]], wts[nv[0]]), we);
      __m256d key, orient;
      const double det =
          sphere_det4<W>(pts[nv[0]], pts[nv[1]], pts[nv[2]], pts[nv[3]], ex, ey, ez, w4,
                         EXACT ? &key : nullptr, EXACT ? &orient : nullptr);
      if constexpr (EXACT) {
        // The sign, or on an exact zero the perturbation's decision, as flags: no branch on
        // the zeros (a third of the calls on a grid, unpredictable; the scalar decision behind
        // that branch measured 15% slower when made on every call, this one faster).
        const unsigned y = perturbation_positive4(key, orient);
        const bool flat = det == 0;
        if ((y >> 1) & unsigned(flat)) [[unlikely]] {
          ++undecided;
          return zero(nv, Sign::ZERO);
        }
        zeros += std::uint64_t(flat);
        return bool((det < 0) | (flat & bool(y & 1u)));  // the predicate is -sign(det)
      }
      // One predictable branch (decided or not); the answer itself is a flag, not a branch.
      if (std::fabs(det) > eps) [[likely]]
        return det < 0;  // the predicate is -sign(det)
      ++undecided;
    } else {
      ++undecided;
    }
    return slow(n);
  });
  return tested - undecided;
}

}  // namespace avx2
}  // namespace
#pragma GCC pop_options

namespace {
const bool kUseAvx2 = detail::use_avx2();
}  // namespace
#endif

namespace detail {
bool use_avx2() {
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
  static const bool yes = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && std::getenv("TESSERA_DISABLE_AVX2") == nullptr;
  }();
  return yes;
#else
  return false;
#endif
}
}  // namespace detail

void Triangulation3::find_conflicts_(Index seed, Index v) {
  static_assert(MARK_CONFLICT == 1 && MARK_TESTED == 2 && MARK_BOUNDARY == 16,
                "conflict_search's constants");
  std::size_t nq = conflict_cells_.size();  // seed == NONE: grow the pre-filled region
  if (seed != NONE) {
    conflict_cells_.clear();
    cell_mark_[seed] |= MARK_CONFLICT;
    conflict_cells_.push_back(seed);
    nq = 1;
  }
  const bool regular = is_regular();
  const Point3 p = points_[v];
  const Index* const cnb = cell_neighbor_.data();
  const Index* const cvx = cell_vertex_.data();
  std::uint8_t* const cmk = cell_mark_.data();
  const Point3* const pts = points_.data();
  const double* const wts = weights_.data();
  auto slow = [this, v](Index n) { return in_conflict_(n, v); };
  // Small-integer batch: the static stage's determinant is exact, so it decides every nonzero
  // value (eps 0) and an undecided call is an exact zero: the perturbation right away (what
  // insphere_ would do after computing the determinant again).
  const bool exact = !regular && static_exact_insphere_;
  auto zero = [&](const Index* nv, Sign y) {
    ++counters_.insphere_calls;
    return insphere_zero_small_batch(pts[nv[0]], pts[nv[1]], pts[nv[2]], pts[nv[3]], p,
                                     counters_, y) == Sign::POSITIVE;
  };
  // Calls decided by the in-line static stage, added to counters_ at the end.
  std::uint64_t fast_sphere = 0, fast_power = 0;
#ifdef TESSERA_T3_AVX2
  if (kUseAvx2) {
    if (!regular && static_insphere_eps_ > 0) {
      std::uint64_t zeros = 0;  // exact zeros decided by the perturbation (EXACT)
      fast_sphere =
          exact ? avx2::search<false, true>(conflict_cells_, boundary_facets_, search_scratch_,
                                            nq, cnb, cvx, cmk, pts, wts, p, 0.0, 0.0, zeros,
                                            slow, zero)
                : avx2::search<false, false>(conflict_cells_, boundary_facets_, search_scratch_,
                                             nq, cnb, cvx, cmk, pts, wts, p, 0.0,
                                             static_insphere_eps_, zeros, slow, zero);
      counters_.insphere_calls += fast_sphere;
      counters_.insphere_filter_failures += zeros;  // as zero() counts them
      counters_.insphere_perturbed += zeros;
      return;
    }
    if (regular && static_power_eps_ > 0) {
      std::uint64_t zeros = 0;  // (unused: not EXACT)
      fast_power = avx2::search<true, false>(conflict_cells_, boundary_facets_, search_scratch_,
                                             nq, cnb, cvx, cmk, pts, wts, p, wts[v],
                                             static_power_eps_, zeros, slow, zero);
      counters_.power_calls += fast_power;
      return;
    }
  }
#endif
  const bool staged = static_insphere_eps_ > 0;  // batch insertion (always so when `exact`)
  const double static_eps = exact ? 0.0 : static_insphere_eps_;
  const double static_peps = static_power_eps_;
  conflict_search(conflict_cells_, boundary_facets_, search_scratch_, nq, cnb, cvx, cmk, regular,
                  [&](Index n, const Index* nv) {
    if (!regular && low_slots(nv)) [[likely]] {
      const Point3 &qa = pts[nv[0]], &qb = pts[nv[1]], &qc = pts[nv[2]], &qd = pts[nv[3]];
      // The static stage in line (batch insertion); insphere_ for everything else.
      const int st = staged ? static_sphere_sign(qa, qb, qc, qd, p, static_eps) : 0;
      if (st != 0) [[likely]] {
        ++fast_sphere;
        return st > 0;
      }
      if (exact) return zero(nv, detail::insphere_perturbation_small_batch(qa, qb, qc, qd, p));
      return insphere_(qa, qb, qc, qd, p) == Sign::POSITIVE;
    }
    if (regular && static_peps > 0 && low_slots(nv)) {
      const int st = static_power_sign(pts[nv[0]], wts[nv[0]], pts[nv[1]], wts[nv[1]],
                                       pts[nv[2]], wts[nv[2]], pts[nv[3]], wts[nv[3]], p, wts[v],
                                       static_peps);
      if (st != 0) [[likely]] {
        ++fast_power;
        return st > 0;
      }
    }
    return slow(n);
  });
  counters_.insphere_calls += fast_sphere;
  counters_.power_calls += fast_power;
}

}  // namespace tessera::delaunay
