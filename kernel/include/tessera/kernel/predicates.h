// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Exact geometric predicates on double-precision input (design guide, "Predicates").
///
/// Every predicate is exact for every finite double input and returns a Sign. Each runs the same
/// stages: (1) a semi-static floating-point filter whose error bound is computed from the maximum
/// absolute translated coordinates (constants derived in predicates_filter.h), (2) if undecided,
/// an exact evaluation with GMP integers after exponent alignment, (3) for the `_perturbed`
/// in-sphere / power families only, and only when the exact value is zero, symbolic perturbation
/// (Devillers & Teillaud, "Perturbations for Delaunay and weighted Delaunay 3D triangulations",
/// CGAL's scheme: points perturbed in lexicographic order of their coordinates), so that the
/// answer is never ZERO on distinct points and flips sign with the parity of a permutation.
///
/// Perturbation in detail (exact.cpp): the lift |x_i|^2 - w_i of point i becomes
/// |x_i|^2 - w_i + eps^rank(i), rank 1 for the lexicographically largest point (for weighted points
/// this is a perturbation of the weights, w_i - eps^rank(i)); the sign of the perturbed determinant
/// is that of the first non-vanishing coefficient, which is a lower-dimensional orientation. The 4D
/// functions use the same scheme with one more row, and the coplanar / cohyperplanar ones the same
/// scheme with an unperturbed auxiliary apex off the flat (see "how a triangulation calls the
/// perturbed predicates" below). Checked against CGAL 5.5's Delaunay_triangulation_3::
/// side_of_sphere and Regular_triangulation_3::side_of_power_sphere with perturbation on.
///
/// NaN or infinite coordinates (or weights) throw tessera::InvalidInput; they are never evaluated.
/// The NaN/inf check costs nothing on the fast path: such input makes the filter undecided, and
/// the exact stage checks finiteness before anything else.
///
/// Cost: orient3d / insphere / power_test3 and the 4D ones are forced inline into their callers
/// (filter + one relaxed per-thread counter: no call, no argument spills, one well-predicted
/// branch); the exact stage is out of line and cold. Inputs whose coordinates (and weights) are
/// small integers, the usual degenerate test input, are evaluated exactly in double before GMP is
/// tried (predicates.cpp, "stage 1b"), perturbation included. Statistics:
/// predicate_stats.h (`exact` counts both exact evaluations, `filter_failures` the calls the
/// filter left undecided).
///
/// Sign conventions (the anatomy header delaunay/anatomy.h relies on them):
/// - orient3d(a,b,c,d) = sign det[b-a; c-a; d-a]: POSITIVE when d lies on the side of plane abc
///   toward which (b-a)x(c-a) points (CGAL's `orientation`). A positive cell has
///   orient3d(v0,v1,v2,v3) == POSITIVE.
/// - insphere(a,b,c,d,e): POSITIVE when e lies inside the sphere through a,b,c,d and
///   orient3d(a,b,c,d) is POSITIVE; the sign flips with the orientation (CGAL's
///   `side_of_oriented_sphere`). ZERO when cospherical.
/// - power_test3(a,b,c,d,e): POSITIVE when the power distance of e to the orthosphere of a..d is
///   negative (e "in conflict"), for positively oriented a..d; flips with orientation (CGAL's
///   `power_side_of_oriented_power_sphere_3`). With all weights zero it equals insphere.
/// - The 4D versions are the same with one more point (orient4d = sign det[b-a; ...; e-a]).

#include "tessera/kernel/exact.h"
#include "tessera/kernel/point.h"
#include "tessera/kernel/predicate_stats.h"
#include "tessera/kernel/predicates_filter.h"
#include "tessera/kernel/sign.h"

namespace tessera::kernel {

// ---- 3D -------------------------------------------------------------------------------------

/// Orientation of d with respect to the plane through a, b, c (see convention above).
inline Sign orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

/// Side of e with respect to the oriented sphere through a, b, c, d (see convention above).
inline Sign insphere(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                     const Point3& e);

/// insphere() made total by symbolic perturbation. Precondition: a..e pairwise distinct and
/// orient3d(a,b,c,d) != ZERO. Never returns ZERO.
inline Sign insphere_perturbed(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                               const Point3& e);

/// Power test of e against the oriented orthosphere of a, b, c, d (see convention above).
inline Sign power_test3(const WeightedPoint3& a, const WeightedPoint3& b, const WeightedPoint3& c,
                        const WeightedPoint3& d, const WeightedPoint3& e);

/// power_test3() made total by symbolic perturbation (Devillers-Teillaud). Precondition: points
/// pairwise distinct (as points) and orient3d(a,b,c,d) != ZERO. Never returns ZERO.
inline Sign power_test3_perturbed(const WeightedPoint3& a, const WeightedPoint3& b,
                                  const WeightedPoint3& c, const WeightedPoint3& d,
                                  const WeightedPoint3& e);

// ---- lower-dimensional 3D tests (hull facets, coplanar cases) --------------------------------

/// Lexicographic comparison (x, then y, then z): sign of a - b in that order. ZERO iff a == b.
Sign compare_lexicographic(const Point3& a, const Point3& b);

/// Orientation of the triangle p, q, r inside its own plane, seen from a fixed side: for all
/// calls with points of one plane the answers are coherent as a 2D orientation of that plane
/// (CGAL's `coplanar_orientation(p,q,r)`). ZERO iff collinear.
Sign coplanar_orient(const Point3& p, const Point3& q, const Point3& r);

/// For coplanar p, q, r, s with p, q, r not collinear: POSITIVE if s and r lie on the same side
/// of line pq, NEGATIVE if opposite, ZERO if s is on the line (CGAL's
/// `coplanar_orientation(p,q,r,s)`).
Sign coplanar_orient(const Point3& p, const Point3& q, const Point3& r, const Point3& s);

/// For coplanar p, q, r, s with p, q, r not collinear: POSITIVE if s is inside the circle through
/// p, q, r, ZERO on it, NEGATIVE outside (CGAL's `coplanar_side_of_bounded_circle`). Independent
/// of the order of p, q, r. If s is not exactly coplanar the answer is unspecified.
Sign coplanar_side_of_bounded_circle(const Point3& p, const Point3& q, const Point3& r,
                                     const Point3& s);

/// coplanar_side_of_bounded_circle() made total by the same lexicographic perturbation as
/// insphere_perturbed (consistent with it for a point coplanar with a hull facet).
Sign coplanar_side_of_bounded_circle_perturbed(const Point3& p, const Point3& q, const Point3& r,
                                               const Point3& s);

/// Weighted analogue for coplanar weighted points (CGAL's
/// `power_side_of_bounded_power_circle_3`): POSITIVE when s is in conflict with the power circle
/// of p, q, r. Independent of the order of p, q, r; unspecified if s is not exactly coplanar.
Sign coplanar_power_test(const WeightedPoint3& p, const WeightedPoint3& q, const WeightedPoint3& r,
                         const WeightedPoint3& s);

/// coplanar_power_test() made total by perturbation, consistent with power_test3_perturbed.
Sign coplanar_power_test_perturbed(const WeightedPoint3& p, const WeightedPoint3& q,
                                   const WeightedPoint3& r, const WeightedPoint3& s);

// ---- comparisons for the refiners -------------------------------------------------------------

/// Sign of |p - q|^2 - |p - r|^2 (is q farther from p than r?).
Sign compare_squared_distance(const Point3& p, const Point3& q, const Point3& r);

/// Sign of pow(p, q) - pow(p, r) where pow(p, (x, w)) = |p - x|^2 - w.
Sign compare_power_distance(const Point3& p, const WeightedPoint3& q, const WeightedPoint3& r);

/// Side of t with respect to the smallest (diametric) sphere through p, q, r: POSITIVE inside,
/// ZERO on, NEGATIVE outside (CGAL's `side_of_bounded_sphere(p,q,r,t)`). Precondition: p, q, r
/// not collinear.
Sign side_of_diametric_sphere(const Point3& p, const Point3& q, const Point3& r, const Point3& t);

// ---- 4D ---------------------------------------------------------------------------------------

/// sign det[b-a; c-a; d-a; e-a].
inline Sign orient4d(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                     const Point4& e);

/// POSITIVE when f is inside the 3-sphere through a..e and orient4d(a..e) is POSITIVE; flips with
/// orientation. ZERO when cospherical.
inline Sign insphere4(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                      const Point4& e, const Point4& f);

/// insphere4() made total by lexicographic symbolic perturbation. Preconditions as in 3D.
inline Sign insphere4_perturbed(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                                const Point4& e, const Point4& f);

/// Weighted 4D power test (POSITIVE = f in conflict, for positively oriented a..e).
inline Sign power_test4(const WeightedPoint4& a, const WeightedPoint4& b, const WeightedPoint4& c,
                        const WeightedPoint4& d, const WeightedPoint4& e, const WeightedPoint4& f);

/// power_test4() made total by perturbation.
inline Sign power_test4_perturbed(const WeightedPoint4& a, const WeightedPoint4& b,
                                  const WeightedPoint4& c, const WeightedPoint4& d,
                                  const WeightedPoint4& e, const WeightedPoint4& f);

/// Lexicographic comparison of 4D points.
Sign compare_lexicographic(const Point4& a, const Point4& b);

/// Orientation of the tetrahedron p,q,r,s inside its own affine 3-flat, coherent for all calls
/// with points of one 3-flat. ZERO iff p,q,r,s are coplanar.
Sign cohyperplanar_orient(const Point4& p, const Point4& q, const Point4& r, const Point4& s);

/// For p..t in one 3-flat with p..s affinely independent: POSITIVE if t is inside the sphere
/// through p..s (within the flat), ZERO on it, NEGATIVE outside. Independent of the order of
/// p..s; unspecified if t is not exactly in the 3-flat of p..s.
Sign cohyperplanar_side_of_bounded_sphere(const Point4& p, const Point4& q, const Point4& r,
                                          const Point4& s, const Point4& t);
/// Perturbed version, consistent with insphere4_perturbed.
Sign cohyperplanar_side_of_bounded_sphere_perturbed(const Point4& p, const Point4& q,
                                                    const Point4& r, const Point4& s,
                                                    const Point4& t);
/// Weighted analogue in a 3-flat (POSITIVE = t in conflict with the power sphere of p..s);
/// same preconditions.
Sign cohyperplanar_power_test(const WeightedPoint4& p, const WeightedPoint4& q,
                              const WeightedPoint4& r, const WeightedPoint4& s,
                              const WeightedPoint4& t);
/// Perturbed version, consistent with power_test4_perturbed.
Sign cohyperplanar_power_test_perturbed(const WeightedPoint4& p, const WeightedPoint4& q,
                                        const WeightedPoint4& r, const WeightedPoint4& s,
                                        const WeightedPoint4& t);

// ---- how a triangulation calls the perturbed predicates ----------------------------------------
//
// Finite cell (a, b, c, d), positively oriented, query p:
//   p conflicts with the cell  <=>  insphere_perturbed(a, b, c, d, p) == POSITIVE
//   (weighted: power_test3_perturbed(a, b, c, d, p) == POSITIVE).
//
// Infinite cell, i.e. a cell (v0, v1, v2, v3) of the combinatorially positive triangulation one of
// whose vertices, v_k, is the infinite vertex (the hull facet opposite to it, seen from outside,
// is what is left), query p. Let q_j = v_j for j != k and q_k = p (replace the infinite vertex by
// the query, keeping positions). Exactly as CGAL's Delaunay_triangulation_3::side_of_sphere
// (and Regular_triangulation_3::side_of_power_sphere) decide it with perturbation on:
//   o = orient3d(q0, q1, q2, q3)
//   o == POSITIVE  -> conflict      (p is strictly outside the hull facet)
//   o == NEGATIVE  -> no conflict
//   o == ZERO      -> p is coplanar with the facet's vertices f0, f1, f2 (the three finite
//                     vertices, in any order: the test below is independent of their order):
//                     conflict <=> coplanar_side_of_bounded_circle_perturbed(f0, f1, f2, p)
//                              == POSITIVE
//                     (weighted: coplanar_power_test_perturbed(f0, f1, f2, p) == POSITIVE).
// For the cell written (inf, a, b, c): o = orient3d(p, a, b, c).
// The coplanar perturbed test perturbs the lifts of f0, f1, f2, p in the same lexicographic order
// as insphere_perturbed (Devillers-Teillaud); the only non-perturbed row is an auxiliary point
// off the plane, which plays the part of the infinite vertex. Hence the set of cells in conflict
// with p is the conflict region of the unique perturbed Delaunay (regular) triangulation and is
// star-shaped (connected) whatever the input.
//
// 4D is the same with one more vertex: for an infinite cell (v0..v4) with v_k infinite, replace it
// by p, o = orient4d(q0..q4); POSITIVE -> conflict, NEGATIVE -> none, ZERO -> conflict iff
// cohyperplanar_side_of_bounded_sphere_perturbed(f0, f1, f2, f3, p) == POSITIVE (weighted:
// cohyperplanar_power_test_perturbed). For the cell written (inf, a, b, c, d):
// o = orient4d(p, a, b, c, d).
//
// Do not mix this with CGAL's dD Delaunay_triangulation rule for o == ZERO ("conflict iff the
// finite neighbour across the hull facet is in conflict"): there the neighbour's real apex takes
// part in the perturbation with its own lexicographic rank, here the apex is unperturbed (as if it
// were the lexicographically smallest point; tests/kernel/test_perturbation.cpp checks exactly
// this identity), so the two rules can differ on degenerate input. Our finite-cell rule is the
// same as CGAL dD's perturbed_side_of_positive_sphere, term by term.
//
// Degenerate preconditions (duplicate points, a flat finite cell, collinear facet vertices) are
// caller bugs: the perturbed tests may then return ZERO.

// ---- inline fast paths
// ---------------------------------------------------------------------------

namespace detail {
// Out-of-line cold paths: count the filter failure, run the exact stage (and perturbation).
// orient3d_slow also counts the call (orient3d counts it only once its filter has decided).
[[gnu::cold, gnu::noinline]] Sign orient3d_slow(const Point3&, const Point3&, const Point3&,
                                                const Point3&);
[[gnu::cold, gnu::noinline]] Sign insphere_slow(const Point3&, const Point3&, const Point3&,
                                                const Point3&, const Point3&, bool perturb);
[[gnu::cold, gnu::noinline]] Sign power_test3_slow(const WeightedPoint3&, const WeightedPoint3&,
                                                   const WeightedPoint3&, const WeightedPoint3&,
                                                   const WeightedPoint3&, bool perturb);
[[gnu::cold, gnu::noinline]] Sign orient4d_slow(const Point4&, const Point4&, const Point4&,
                                                const Point4&, const Point4&);
[[gnu::cold, gnu::noinline]] Sign insphere4_slow(const Point4&, const Point4&, const Point4&,
                                                 const Point4&, const Point4&, const Point4&,
                                                 bool perturb);
[[gnu::cold, gnu::noinline]] Sign power_test4_slow(const WeightedPoint4&, const WeightedPoint4&,
                                                   const WeightedPoint4&, const WeightedPoint4&,
                                                   const WeightedPoint4&, const WeightedPoint4&,
                                                   bool perturb);
TESSERA_FILTER_INLINE void count_call(PredicateId id) { count(id, CounterKind::calls); }
}  // namespace detail

TESSERA_FILTER_INLINE Sign orient3d(const Point3& a, const Point3& b, const Point3& c,
                                    const Point3& d) {
  detail::ThreadPredicateCounters* const counters = detail::tl_predicate_counters;
  const filter::FilterValue v = filter::orient3d_value(a, b, c, d);
  if (filter::certain(v)) [[likely]]
    return static_cast<Sign>(
        detail::count_call_returning(counters, PredicateId::orient3d, filter::sign_of(v.det)));
  return detail::orient3d_slow(a, b, c, d);  // counts the call
}

TESSERA_FILTER_INLINE Sign insphere(const Point3& a, const Point3& b, const Point3& c,
                                    const Point3& d, const Point3& e) {
  detail::count_call(PredicateId::insphere);
  const filter::FilterValue v = filter::insphere_value(a, b, c, d, e);
  if (filter::certain(v)) [[likely]]
    return static_cast<Sign>(-filter::sign_of(v.det));
  return detail::insphere_slow(a, b, c, d, e, false);
}

TESSERA_FILTER_INLINE Sign insphere_perturbed(const Point3& a, const Point3& b, const Point3& c,
                                              const Point3& d, const Point3& e) {
  detail::count_call(PredicateId::insphere);
  const filter::FilterValue v = filter::insphere_value(a, b, c, d, e);
  if (filter::certain(v)) [[likely]]
    return static_cast<Sign>(-filter::sign_of(v.det));
  return detail::insphere_slow(a, b, c, d, e, true);
}

TESSERA_FILTER_INLINE Sign power_test3(const WeightedPoint3& a, const WeightedPoint3& b,
                                       const WeightedPoint3& c, const WeightedPoint3& d,
                                       const WeightedPoint3& e) {
  detail::count_call(PredicateId::power_test3);
  const filter::FilterValue v = filter::power_test3_value(a, b, c, d, e);
  if (filter::certain(v)) [[likely]]
    return static_cast<Sign>(-filter::sign_of(v.det));
  return detail::power_test3_slow(a, b, c, d, e, false);
}

TESSERA_FILTER_INLINE Sign power_test3_perturbed(const WeightedPoint3& a, const WeightedPoint3& b,
                                                 const WeightedPoint3& c, const WeightedPoint3& d,
                                                 const WeightedPoint3& e) {
  detail::count_call(PredicateId::power_test3);
  const filter::FilterValue v = filter::power_test3_value(a, b, c, d, e);
  if (filter::certain(v)) [[likely]]
    return static_cast<Sign>(-filter::sign_of(v.det));
  return detail::power_test3_slow(a, b, c, d, e, true);
}

TESSERA_FILTER_INLINE Sign orient4d(const Point4& a, const Point4& b, const Point4& c,
                                    const Point4& d, const Point4& e) {
  detail::count_call(PredicateId::orient4d);
  const filter::FilterValue v = filter::orient4d_value(a, b, c, d, e);
  if (filter::certain(v)) [[likely]]
    return static_cast<Sign>(filter::sign_of(v.det));
  return detail::orient4d_slow(a, b, c, d, e);
}

TESSERA_FILTER_INLINE Sign insphere4(const Point4& a, const Point4& b, const Point4& c,
                                     const Point4& d, const Point4& e, const Point4& f) {
  detail::count_call(PredicateId::insphere4);
  const filter::FilterValue v = filter::insphere4_value(a, b, c, d, e, f);
  if (filter::certain(v)) [[likely]]
    return static_cast<Sign>(filter::sign_of(v.det));
  return detail::insphere4_slow(a, b, c, d, e, f, false);
}

TESSERA_FILTER_INLINE Sign insphere4_perturbed(const Point4& a, const Point4& b, const Point4& c,
                                               const Point4& d, const Point4& e, const Point4& f) {
  detail::count_call(PredicateId::insphere4);
  const filter::FilterValue v = filter::insphere4_value(a, b, c, d, e, f);
  if (filter::certain(v)) [[likely]]
    return static_cast<Sign>(filter::sign_of(v.det));
  return detail::insphere4_slow(a, b, c, d, e, f, true);
}

TESSERA_FILTER_INLINE Sign power_test4(const WeightedPoint4& a, const WeightedPoint4& b,
                                       const WeightedPoint4& c, const WeightedPoint4& d,
                                       const WeightedPoint4& e, const WeightedPoint4& f) {
  detail::count_call(PredicateId::power_test4);
  const filter::FilterValue v = filter::power_test4_value(a, b, c, d, e, f);
  if (filter::certain(v)) [[likely]]
    return static_cast<Sign>(filter::sign_of(v.det));
  return detail::power_test4_slow(a, b, c, d, e, f, false);
}

TESSERA_FILTER_INLINE Sign power_test4_perturbed(const WeightedPoint4& a, const WeightedPoint4& b,
                                                 const WeightedPoint4& c, const WeightedPoint4& d,
                                                 const WeightedPoint4& e, const WeightedPoint4& f) {
  detail::count_call(PredicateId::power_test4);
  const filter::FilterValue v = filter::power_test4_value(a, b, c, d, e, f);
  if (filter::certain(v)) [[likely]]
    return static_cast<Sign>(filter::sign_of(v.det));
  return detail::power_test4_slow(a, b, c, d, e, f, true);
}

}  // namespace tessera::kernel
