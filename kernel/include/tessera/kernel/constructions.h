// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Robust constructions: circumcenters, orthocenters (weighted circumcenters), their radii, the
/// dual Voronoi line of a triangle and points of a line equidistant from two or three points
/// (design guide, "Predicates": "constructions are computed in double; where the double result
/// is ill-conditioned they are recomputed ... and rounded once").
///
/// ## What is computed
/// For a k-simplex with vertices p0..pk (weights w0..wk, zero for the unweighted functions) the
/// orthocenter is the point c of the affine hull of the simplex with equal power distance to every
/// vertex: |c - pi|^2 - wi = |c - p0|^2 - w0 for all i. Writing c = p0 + x and di = pi - p0 this
/// is the linear system 2 di . x = |di|^2 - (wi - w0) (i = 1..k), plus x in span(d1..dk) when
/// k < dimension. The orthoradius^2 (the weight of the orthosphere, negative when the orthosphere
/// is imaginary) is |x|^2 - w0; with zero weights c is the circumcenter and that value the
/// squared circumradius. Closed forms (Cramer's rule on translated coordinates):
/// - triangle in 3D:  x = (r1 (d2 x n) + r2 (n x d1)) / (2 |n|^2), n = d1 x d2;
/// - tetrahedron:     x = (r1 (d2 x d3) + r2 (d3 x d1) + r3 (d1 x d2)) / (2 det[d1;d2;d3]);
/// - 4-simplex in 4D: x_j = det(D with column j replaced by r) / (2 det D), D = [d1;..;d4];
/// with ri = |di|^2 - (wi - w0).
///
/// ## Accuracy (every function below)
/// Stage 1 evaluates the closed form in double on translated coordinates scaled by a power of two
/// (so neither tiny nor huge inputs under/overflow) and, alongside, its permanent (the same
/// expression on absolute values). Higham's bound |fl(E) - E| <= gamma_depth * permanent gives
/// a rigorous forward error bound err_j for every coordinate of x. The double result is returned
/// only if, for every coordinate j,
///     err_j <= kAcceptUlps * u * max(|c_j|, |x|_inf)      (u = 2^-53, kAcceptUlps = 64),
/// and the radius' bound is within (2 kAcceptUlps + 8) u of it. Otherwise (ill-conditioned or
/// nearly flat simplex, overflow), stage 2 recomputes the closed form exactly with GMP integers
/// (coordinates scaled by a common power of two), and rounds each output once with MPFR
/// (round-to-nearest: the result is the correctly rounded exact value).
/// Guarantee, with R the circumradius (or |x|):
///     |c~_j - c_j| <= 0.5 ulp(c_j) + 64.1 u max(|c_j|, R)
/// (correctly rounded on the exact path). The bound is pessimistic by a factor 10..30: measured
/// against exact rationals (tests/kernel/test_constructions.cpp) the largest error is ~5 ulps of
/// max(|c_j|, R) for well-shaped simplices and ~9 for random 4-point tetrahedra; in ulps of c_j
/// itself it is that times R / |c_j| (large only for coordinates near 0 relative to the
/// simplex' size). Subnormal outputs may be off by one subnormal ulp.
///
/// Cost (tetrahedron, -O3, this machine): ~45 ns on the double stage, ~5x a bare double
/// circumcenter formula (permanents, bounds and checks); the exact stage costs 5-15 us and is
/// taken for nearly flat or badly shaped simplices: never for jittered-regular tetrahedra (2% of
/// jittered-regular 4-simplices), ~43% of random 4-point tetrahedra, ~90% of random 4-simplices.
/// Counters: construction_stats().
///
/// ## Degenerate and bad input
/// Non-finite coordinates or weights, an exactly flat simplex (collinear triangle, coplanar
/// tetrahedron, 4-simplex in a hyperplane), or an exact result outside the double range (center
/// or squared radius: the circumcenter() wrappers throw too when only the radius overflows)
/// throw tessera::InvalidInput. Callers that may meet flat simplices test orient3d/orient4d (exact)
/// first; cells of a Delaunay triangulation are never flat.

#include <cstdint>

#include "tessera/kernel/point.h"

namespace tessera::kernel {

/// A sphere of R^3: center and squared radius (for orthospheres: the weight, possibly <= 0).
struct Sphere3 {
  Point3 center;
  double squared_radius = 0;
};

/// A sphere of R^4: center and squared radius (for orthospheres: the weight, possibly <= 0).
struct Sphere4 {
  Point4 center;
  double squared_radius = 0;
};

/// A line origin + t * direction of R^3.
struct Line3 {
  Point3 origin;
  Point3 direction;
};

// ---- circumspheres ----------------------------------------------------------------------------

/// Circumcircle of the triangle a, b, c of R^3: its center (in the plane of a, b, c) and squared
/// radius. Throws InvalidInput if a, b, c are collinear or not finite.
Sphere3 circumsphere(const Point3& a, const Point3& b, const Point3& c);

/// Circumsphere of the tetrahedron a, b, c, d (either orientation). Throws InvalidInput if the
/// points are coplanar or not finite.
Sphere3 circumsphere(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

/// Circumsphere of the 4-simplex a..e of R^4. Throws InvalidInput if the points lie in a
/// hyperplane or are not finite.
Sphere4 circumsphere(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                     const Point4& e);

/// Center of circumsphere(a, b, c).
inline Point3 circumcenter(const Point3& a, const Point3& b, const Point3& c) {
  return circumsphere(a, b, c).center;
}
/// Center of circumsphere(a, b, c, d).
inline Point3 circumcenter(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  return circumsphere(a, b, c, d).center;
}
/// Center of circumsphere(a, ..., e).
inline Point4 circumcenter(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                           const Point4& e) {
  return circumsphere(a, b, c, d, e).center;
}
/// Squared radius of circumsphere(a, b, c).
inline double squared_circumradius(const Point3& a, const Point3& b, const Point3& c) {
  return circumsphere(a, b, c).squared_radius;
}
/// Squared radius of circumsphere(a, b, c, d).
inline double squared_circumradius(const Point3& a, const Point3& b, const Point3& c,
                                   const Point3& d) {
  return circumsphere(a, b, c, d).squared_radius;
}
/// Squared radius of circumsphere(a, ..., e).
inline double squared_circumradius(const Point4& a, const Point4& b, const Point4& c,
                                   const Point4& d, const Point4& e) {
  return circumsphere(a, b, c, d, e).squared_radius;
}

// ---- orthospheres (weighted circumspheres) ----------------------------------------------------

/// Orthocircle of the weighted triangle a, b, c of R^3: the point of the plane of a, b, c with
/// equal power distance to the three (the weighted circumcenter) and the weight of the
/// orthosphere (|center - a|^2 - w_a; may be zero or negative). Throws as circumsphere().
Sphere3 orthosphere(const WeightedPoint3& a, const WeightedPoint3& b, const WeightedPoint3& c);

/// Orthosphere of the weighted tetrahedron a, b, c, d (the sphere orthogonal to the four
/// spheres; the dual Voronoi vertex of a cell of a regular triangulation).
Sphere3 orthosphere(const WeightedPoint3& a, const WeightedPoint3& b, const WeightedPoint3& c,
                    const WeightedPoint3& d);

/// Orthosphere of the weighted 4-simplex a..e of R^4.
Sphere4 orthosphere(const WeightedPoint4& a, const WeightedPoint4& b, const WeightedPoint4& c,
                    const WeightedPoint4& d, const WeightedPoint4& e);

/// Center of orthosphere(a, b, c, d).
inline Point3 orthocenter(const WeightedPoint3& a, const WeightedPoint3& b,
                          const WeightedPoint3& c, const WeightedPoint3& d) {
  return orthosphere(a, b, c, d).center;
}
/// Weight (squared orthoradius) of orthosphere(a, b, c, d).
inline double squared_orthoradius(const WeightedPoint3& a, const WeightedPoint3& b,
                                  const WeightedPoint3& c, const WeightedPoint3& d) {
  return orthosphere(a, b, c, d).squared_radius;
}

// ---- dual Voronoi line and equidistant points ------------------------------------------------

/// The Voronoi line of the triangle a, b, c: origin = circumcenter(a, b, c) (accuracy as above),
/// direction = (b - a) x (c - a), not normalised (pointing to the side where
/// orient3d(a, b, c, x) is POSITIVE), each component within 64 u |direction|_inf (recomputed
/// exactly and rounded once when the double bound is worse). Throws if collinear.
Line3 dual_line(const Point3& a, const Point3& b, const Point3& c);

/// The point of the line o + t d equidistant from p and q (the intersection of the line with the
/// bisector plane of p, q): t = (|q - o|^2 - |p - o|^2) / (2 (q - p) . d). Accuracy as above
/// with R = |t d|_inf (the distance travelled along the line). Throws InvalidInput if p == q, d == 0, the line is exactly parallel to the
/// bisector plane, or an input is not finite.
Point3 line_bisector_point(const Point3& o, const Point3& d, const Point3& p, const Point3& q);

/// The refiners' dual-edge helper: a point of the line o + t d equidistant from the vertices of
/// the triangle a, b, c, defined precisely as line_bisector_point(o, d, p, q) for the pair {p, q}
/// of {a, b, c} (tried in the order ab, bc, ca) that maximises |(q - p) . d| / |q - p|
/// (floating-point score; ties keep the first), i.e. the bisector plane most transverse to the
/// line, which is the best conditioned choice. If the line meets the Voronoi line of a, b, c, the
/// point is their intersection (equidistant from all three). NOTE: a line that *is* the triangle's
/// Voronoi line lies in all three bisector planes, so every one of its points is equidistant and
/// this problem is ill-posed; use circumsphere(a, b, c) or the cell circumcenters in that case.
/// Throws InvalidInput if the line is exactly parallel to all three bisector planes.
Point3 equidistant_point_on_line(const Point3& a, const Point3& b, const Point3& c,
                                 const Point3& o, const Point3& d);

// ---- statistics -------------------------------------------------------------------------------

/// Counters of the constructions of the calling thread (plain thread_local integers).
struct ConstructionCounters {
  std::uint64_t calls = 0;  ///< constructions evaluated
  std::uint64_t exact = 0;  ///< of which fell back to the exact (GMP + MPFR) path
};

/// This thread's construction counters.
ConstructionCounters construction_stats();

/// Resets this thread's construction counters.
void reset_construction_stats();

}  // namespace tessera::kernel
