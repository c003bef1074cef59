// SPDX-License-Identifier: MIT
// Sign conventions and basic behaviour of every predicate in predicates.h.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "tessera/common/error.h"
#include "tessera/kernel/exact.h"
#include "tessera/kernel/predicates.h"

using namespace tessera;
using namespace tessera::kernel;

namespace {
const Point3 O{0, 0, 0}, X{1, 0, 0}, Y{0, 1, 0}, Z{0, 0, 1};
Point4 p4(double a, double b, double c, double d) { return Point4{{a, b, c, d}}; }
const Point4 O4 = p4(0, 0, 0, 0), E1 = p4(1, 0, 0, 0), E2 = p4(0, 1, 0, 0), E3 = p4(0, 0, 1, 0),
             E4 = p4(0, 0, 0, 1);
WeightedPoint3 wp(const Point3& p, double w = 0) { return WeightedPoint3{p, w}; }
WeightedPoint4 wp(const Point4& p, double w = 0) { return WeightedPoint4{p, w}; }
}  // namespace

TEST_CASE("predicates: orient3d sign convention") {
  CHECK(orient3d(O, X, Y, Z) == Sign::POSITIVE);
  CHECK(orient3d(O, Y, X, Z) == Sign::NEGATIVE);
  CHECK(orient3d(O, X, Y, Point3{3, -2, 0}) == Sign::ZERO);
  CHECK(orient3d(O, X, Y, Point3{0.5, 0.5, -1e-300}) == Sign::NEGATIVE);
}

TEST_CASE("predicates: insphere and power_test3 sign convention") {
  // sphere through O, X, Y, Z: centre (1/2,1/2,1/2), r^2 = 3/4
  CHECK(insphere(O, X, Y, Z, Point3{0.5, 0.5, 0.5}) == Sign::POSITIVE);
  CHECK(insphere(O, X, Y, Z, Point3{5, 5, 5}) == Sign::NEGATIVE);
  CHECK(insphere(O, X, Y, Z, Point3{1, 1, 0}) == Sign::ZERO);
  CHECK(insphere(O, Y, X, Z, Point3{0.5, 0.5, 0.5}) == Sign::NEGATIVE);  // flips with orientation
  CHECK(power_test3(wp(O), wp(X), wp(Y), wp(Z), wp(Point3{1, 1, 0})) == Sign::ZERO);
  CHECK(power_test3(wp(O), wp(X), wp(Y), wp(Z), wp(Point3{1, 1, 0}, 0.1)) == Sign::POSITIVE);
  CHECK(power_test3(wp(O), wp(X), wp(Y), wp(Z), wp(Point3{0.5, 0.5, 0.5}, -1)) == Sign::NEGATIVE);
  CHECK(power_test3(wp(O, 0.1), wp(X, 0.1), wp(Y, 0.1), wp(Z, 0.1), wp(Point3{1, 1, 0}, 0.1)) ==
        Sign::ZERO);
  // lowering the lift of O (weight up) raises the lifted plane at (1,1,0): O's barycentric
  // coordinate there is -1
  CHECK(power_test3(wp(O, 0.1), wp(X), wp(Y), wp(Z), wp(Point3{1, 1, 0})) == Sign::POSITIVE);
  CHECK(power_test3(wp(O, 1), wp(X, 1), wp(Y, 1), wp(Z, 1), wp(Point3{0.5, 0.5, 0.5})) ==
        Sign::NEGATIVE);
}

TEST_CASE("predicates: 4D sign conventions") {
  CHECK(orient4d(O4, E1, E2, E3, E4) == Sign::POSITIVE);
  CHECK(orient4d(O4, E2, E1, E3, E4) == Sign::NEGATIVE);
  CHECK(orient4d(O4, E1, E2, E3, p4(1, 2, 3, 0)) == Sign::ZERO);
  // 3-sphere through O4, E1..E4: centre (1/2,...), r^2 = 1
  CHECK(insphere4(O4, E1, E2, E3, E4, p4(0.5, 0.5, 0.5, 0.5)) == Sign::POSITIVE);
  CHECK(insphere4(O4, E1, E2, E3, E4, p4(3, 3, 3, 3)) == Sign::NEGATIVE);
  CHECK(insphere4(O4, E1, E2, E3, E4, p4(1, 1, 0, 0)) == Sign::ZERO);
  CHECK(insphere4(O4, E2, E1, E3, E4, p4(0.5, 0.5, 0.5, 0.5)) == Sign::NEGATIVE);
  CHECK(power_test4(wp(O4), wp(E1), wp(E2), wp(E3), wp(E4), wp(p4(1, 1, 0, 0))) == Sign::ZERO);
  CHECK(power_test4(wp(O4), wp(E1), wp(E2), wp(E3), wp(E4), wp(p4(1, 1, 0, 0), 0.5)) ==
        Sign::POSITIVE);
  CHECK(power_test4(wp(O4, 1), wp(E1), wp(E2), wp(E3), wp(E4), wp(p4(1, 1, 0, 0))) ==
        Sign::POSITIVE);
  CHECK(power_test4(wp(O4, 2), wp(E1, 2), wp(E2, 2), wp(E3, 2), wp(E4, 2),
                    wp(p4(0.5, 0.5, 0.5, 0.5))) == Sign::NEGATIVE);
}

TEST_CASE("predicates: lower-dimensional 3D tests") {
  CHECK(compare_lexicographic(Point3{1, 2, 3}, Point3{1, 2, 4}) == Sign::NEGATIVE);
  CHECK(compare_lexicographic(Point3{2, 0, 0}, Point3{1, 9, 9}) == Sign::POSITIVE);
  CHECK(compare_lexicographic(Point3{1, 2, 3}, Point3{1, 2, 3}) == Sign::ZERO);
  // plane x + y + z = 1 (normal has no zero component) and plane x = 0 (xy projection degenerate)
  const Point3 a{1, 0, 0}, b{0, 1, 0}, c{0, 0, 1};
  CHECK(coplanar_orient(a, b, c) == -coplanar_orient(b, a, c));
  CHECK(coplanar_orient(a, b, c) != Sign::ZERO);
  CHECK(coplanar_orient(a, b, Point3{0.5, 0.5, 0}) == Sign::ZERO);
  const Point3 d{0, 0, 0}, e{0, 1, 0}, f{0, 0, 1};
  CHECK(coplanar_orient(d, e, f) != Sign::ZERO);
  CHECK(coplanar_orient(d, e, f, Point3{0, 1, 1}) == Sign::POSITIVE);
  CHECK(coplanar_orient(d, e, f, Point3{0, 1, -1}) == Sign::NEGATIVE);
  CHECK(coplanar_orient(d, e, f, Point3{0, 2, 0}) == Sign::ZERO);
  // circle through d, e, f: centre (0, 1/2, 1/2), r^2 = 1/2; both orientations give "bounded side"
  CHECK(coplanar_side_of_bounded_circle(d, e, f, Point3{0, 0.5, 0.5}) == Sign::POSITIVE);
  CHECK(coplanar_side_of_bounded_circle(e, d, f, Point3{0, 0.5, 0.5}) == Sign::POSITIVE);
  CHECK(coplanar_side_of_bounded_circle(d, e, f, Point3{0, 2, 2}) == Sign::NEGATIVE);
  CHECK(coplanar_side_of_bounded_circle(d, e, f, Point3{0, 1, 1}) == Sign::ZERO);
  CHECK(coplanar_side_of_bounded_circle_perturbed(d, e, f, Point3{0, 1, 1}) != Sign::ZERO);
  CHECK(coplanar_power_test(wp(d), wp(e), wp(f), wp(Point3{0, 1, 1})) == Sign::ZERO);
  CHECK(coplanar_power_test(wp(d), wp(e), wp(f), wp(Point3{0, 1, 1}, 0.01)) == Sign::POSITIVE);
  CHECK(coplanar_power_test(wp(d, 0.01), wp(e), wp(f), wp(Point3{0, 1, 1})) == Sign::POSITIVE);
  CHECK(coplanar_power_test(wp(d, 1), wp(e, 1), wp(f, 1), wp(Point3{0, 0.5, 0.5})) ==
        Sign::NEGATIVE);
  CHECK(coplanar_power_test(wp(e), wp(d), wp(f), wp(Point3{0, 0.5, 0.5})) == Sign::POSITIVE);
  CHECK(coplanar_power_test_perturbed(wp(d), wp(e), wp(f), wp(Point3{0, 1, 1})) != Sign::ZERO);
}

TEST_CASE("predicates: distance comparisons and diametric sphere") {
  CHECK(compare_squared_distance(O, Point3{2, 0, 0}, Point3{0, 1, 1}) == Sign::POSITIVE);
  CHECK(compare_squared_distance(O, Point3{1, 1, 0}, Point3{0, 1, 1}) == Sign::ZERO);
  CHECK(compare_squared_distance(O, Point3{1, 0, 0}, Point3{0, 1, 1}) == Sign::NEGATIVE);
  CHECK(compare_power_distance(O, wp(Point3{2, 0, 0}, 1), wp(Point3{0, 1, 1}, 0)) ==
        Sign::POSITIVE);
  CHECK(compare_power_distance(O, wp(Point3{2, 0, 0}, 2), wp(Point3{0, 1, 1}, 0)) == Sign::ZERO);
  CHECK(compare_power_distance(O, wp(Point3{2, 0, 0}, 5), wp(Point3{0, 1, 1}, 0)) ==
        Sign::NEGATIVE);
  // triangle X, Y, -X: circumcentre O, radius 1
  const Point3 mx{-1, 0, 0};
  CHECK(side_of_diametric_sphere(X, Y, mx, Point3{0, 0, 0.5}) == Sign::POSITIVE);
  CHECK(side_of_diametric_sphere(X, Y, mx, Point3{0, 0, 1}) == Sign::ZERO);
  CHECK(side_of_diametric_sphere(X, Y, mx, Point3{0, 0.8, 0.8}) == Sign::NEGATIVE);
  CHECK(side_of_diametric_sphere(Y, X, mx, Point3{0, 0, 0.5}) == Sign::POSITIVE);
}

TEST_CASE("predicates: lower-dimensional 4D tests") {
  // 3-flat t = 0 (dropping t is non-degenerate) and 3-flat x = 0 (only dropping x works)
  CHECK(cohyperplanar_orient(O4, E1, E2, E3) != Sign::ZERO);
  CHECK(cohyperplanar_orient(O4, E1, E2, E3) == -cohyperplanar_orient(E1, O4, E2, E3));
  CHECK(cohyperplanar_orient(O4, E1, E2, p4(1, 1, 0, 0)) == Sign::ZERO);
  CHECK(cohyperplanar_orient(O4, E2, E3, E4) != Sign::ZERO);
  // sphere through O4, E1, E2, E3 in t = 0: centre (1/2,1/2,1/2,0), r^2 = 3/4
  CHECK(cohyperplanar_side_of_bounded_sphere(O4, E1, E2, E3, p4(0.5, 0.5, 0.5, 0)) ==
        Sign::POSITIVE);
  CHECK(cohyperplanar_side_of_bounded_sphere(E1, O4, E2, E3, p4(0.5, 0.5, 0.5, 0)) ==
        Sign::POSITIVE);
  CHECK(cohyperplanar_side_of_bounded_sphere(O4, E1, E2, E3, p4(1, 1, 0, 0)) == Sign::ZERO);
  CHECK(cohyperplanar_side_of_bounded_sphere(O4, E1, E2, E3, p4(2, 2, 0, 0)) == Sign::NEGATIVE);
  CHECK(cohyperplanar_side_of_bounded_sphere(O4, E2, E3, E4, p4(0, 0.5, 0.5, 0.5)) ==
        Sign::POSITIVE);
  CHECK(cohyperplanar_side_of_bounded_sphere_perturbed(O4, E1, E2, E3, p4(1, 1, 0, 0)) !=
        Sign::ZERO);
  CHECK(cohyperplanar_power_test(wp(O4), wp(E1), wp(E2), wp(E3), wp(p4(1, 1, 0, 0))) == Sign::ZERO);
  CHECK(cohyperplanar_power_test(wp(O4), wp(E1), wp(E2), wp(E3), wp(p4(1, 1, 0, 0), 0.1)) ==
        Sign::POSITIVE);
  CHECK(cohyperplanar_power_test(wp(O4, 0.1), wp(E1), wp(E2), wp(E3), wp(p4(1, 1, 0, 0))) ==
        Sign::POSITIVE);
  CHECK(cohyperplanar_power_test(wp(O4, 1), wp(E1, 1), wp(E2, 1), wp(E3, 1),
                                 wp(p4(0.5, 0.5, 0.5, 0))) == Sign::NEGATIVE);
  CHECK(cohyperplanar_power_test_perturbed(wp(O4), wp(E1), wp(E2), wp(E3), wp(p4(1, 1, 0, 0))) !=
        Sign::ZERO);
}

TEST_CASE("predicates: NaN and infinite input throw InvalidInput") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {nan, inf, -inf}) {
    const Point3 b3{0.25, bad, 0.5};
    CHECK_THROWS_AS(orient3d(O, X, Y, b3), InvalidInput);
    CHECK_THROWS_AS(orient3d(b3, b3, Y, Z), InvalidInput);
    CHECK_THROWS_AS(insphere(O, X, b3, Z, Y), InvalidInput);
    CHECK_THROWS_AS(insphere_perturbed(O, X, Y, Z, b3), InvalidInput);
    CHECK_THROWS_AS(power_test3(wp(O), wp(X), wp(Y), wp(Z), wp(Point3{1, 1, 1}, bad)),
                    InvalidInput);
    CHECK_THROWS_AS(power_test3_perturbed(wp(O, bad), wp(X), wp(Y), wp(Z), wp(Point3{1, 1, 1})),
                    InvalidInput);
    CHECK_THROWS_AS(compare_lexicographic(b3, O), InvalidInput);
    CHECK_THROWS_AS(coplanar_orient(O, X, b3), InvalidInput);
    CHECK_THROWS_AS(coplanar_orient(O, X, Y, b3), InvalidInput);
    CHECK_THROWS_AS(coplanar_side_of_bounded_circle(O, X, Y, b3), InvalidInput);
    CHECK_THROWS_AS(coplanar_side_of_bounded_circle_perturbed(O, X, Y, b3), InvalidInput);
    CHECK_THROWS_AS(coplanar_power_test(wp(O), wp(X), wp(Y), wp(b3)), InvalidInput);
    CHECK_THROWS_AS(coplanar_power_test_perturbed(wp(O), wp(X), wp(Y), wp(Z, bad)), InvalidInput);
    CHECK_THROWS_AS(compare_squared_distance(O, X, b3), InvalidInput);
    CHECK_THROWS_AS(compare_power_distance(O, wp(X), wp(Y, bad)), InvalidInput);
    CHECK_THROWS_AS(side_of_diametric_sphere(O, X, Y, b3), InvalidInput);
    const Point4 b4 = p4(0.5, 0.25, bad, 0.125);
    CHECK_THROWS_AS(orient4d(O4, E1, E2, E3, b4), InvalidInput);
    CHECK_THROWS_AS(insphere4(O4, E1, E2, E3, E4, b4), InvalidInput);
    CHECK_THROWS_AS(insphere4_perturbed(b4, E1, E2, E3, E4, O4), InvalidInput);
    CHECK_THROWS_AS(power_test4(wp(O4), wp(E1), wp(E2), wp(E3), wp(E4), wp(E1, bad)), InvalidInput);
    CHECK_THROWS_AS(power_test4_perturbed(wp(O4), wp(E1), wp(E2), wp(E3), wp(E4), wp(b4)),
                    InvalidInput);
    CHECK_THROWS_AS(compare_lexicographic(b4, O4), InvalidInput);
    CHECK_THROWS_AS(cohyperplanar_orient(O4, E1, E2, b4), InvalidInput);
    CHECK_THROWS_AS(cohyperplanar_side_of_bounded_sphere(O4, E1, E2, E3, b4), InvalidInput);
    CHECK_THROWS_AS(cohyperplanar_side_of_bounded_sphere_perturbed(O4, E1, E2, E3, b4),
                    InvalidInput);
    CHECK_THROWS_AS(cohyperplanar_power_test(wp(O4), wp(E1), wp(E2), wp(E3), wp(b4)), InvalidInput);
    CHECK_THROWS_AS(cohyperplanar_power_test_perturbed(wp(O4), wp(E1), wp(E2), wp(E3), wp(E4, bad)),
                    InvalidInput);
  }
  // overflow in the filter is not bad input: huge but finite coordinates are exact
  const double big = 1e300;
  CHECK(orient3d(Point3{-big, 0, 0}, Point3{big, 0, 0}, Point3{0, big, 0}, Point3{0, 0, big}) ==
        Sign::POSITIVE);
}
