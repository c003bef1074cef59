// SPDX-License-Identifier: MIT
// The exact stage (exact.h) on coordinates spanning 1e-150 .. 1e150, far outside every filter's
// range: results are checked against configurations whose sign is known by construction.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

#include "kernel/rational_reference.h"
#include "tessera/kernel/exact.h"
#include "tessera/kernel/predicates.h"

using namespace tessera;
using namespace tessera::kernel;

TEST_CASE("exact: orientation with mixed huge and tiny coordinates") {
  for (int k = -500; k <= 500; k += 50) {
    const double s = std::ldexp(1.0, k);
    const Point3 o{0, 0, 0}, x{s, 0, 0}, y{0, s, 0};
    // z component tiny compared with s: still exactly POSITIVE / NEGATIVE / ZERO
    for (int j : {-1074, -600, -150, 0}) {
      const double t = std::ldexp(1.0, j);
      CHECK(orient3d(o, x, y, Point3{s, s, t}) == Sign::POSITIVE);
      CHECK(orient3d(o, x, y, Point3{s, s, -t}) == Sign::NEGATIVE);
      CHECK(exact::orient3d(o, x, y, Point3{s, s, t}) == Sign::POSITIVE);
    }
    CHECK(orient3d(o, x, y, Point3{3 * s, -7 * s, 0}) == Sign::ZERO);
  }
  // 1e150 and 1e-150 in one call: d = (1e150, 1e150, 1e-150) above the plane z = 0
  CHECK(orient3d(Point3{0, 0, 0}, Point3{1e150, 0, 0}, Point3{0, 1e150, 0},
                 Point3{1e150, 1e150, 1e-150}) == Sign::POSITIVE);
  // a plane through huge points that a tiny offset decides: b - a and c - a cancel in double
  const Point3 a{1e150, 1e150, 1e150}, b{-1e150, 1e150, 1e150}, c{1e150, -1e150, 1e150};
  CHECK(orient3d(a, b, c, Point3{0, 0, 1e150 + std::ldexp(1e150, -52)}) == Sign::POSITIVE);
  CHECK(orient3d(a, b, c, Point3{0, 0, 1e150}) == Sign::ZERO);
  CHECK(orient3d(a, b, c, Point3{1e-150, 0, std::nextafter(1e150, 0.0)}) == Sign::NEGATIVE);
}

TEST_CASE("exact: in-sphere with mixed huge and tiny coordinates") {
  for (int k = -480; k <= 480; k += 60) {
    const double s = std::ldexp(1.0, k);
    const Point3 o{0, 0, 0}, x{s, 0, 0}, y{0, s, 0}, z{0, 0, s};
    // (s, s, 0) is on the sphere through o, x, y, z; an offset t inward / outward decides
    CHECK(insphere(o, x, y, z, Point3{s, s, 0}) == Sign::ZERO);
    for (int j : {-1074, -500, -150}) {
      const double t = std::ldexp(1.0, j);
      // |p - c|^2 = r^2 - s t + t^2 for p = (s, s, t): inside when 0 < t < s
      if (t < s) CHECK(insphere(o, x, y, z, Point3{s, s, t}) == Sign::POSITIVE);
      CHECK(insphere(o, x, y, z, Point3{s, s, -t}) == Sign::NEGATIVE);
      const WeightedPoint3 wo{o, 0}, wx{x, 0}, wy{y, 0}, wz{z, 0};
      // weights: on the sphere, a tiny positive query weight puts it in conflict
      CHECK(power_test3(wo, wx, wy, wz, {Point3{s, s, 0}, t}) == Sign::POSITIVE);
      CHECK(power_test3(wo, wx, wy, wz, {Point3{s, s, 0}, -t}) == Sign::NEGATIVE);
    }
  }
  // 1e150 scale sphere, 1e-150 offset
  const double s = 1e150, t = 1e-150;
  const Point3 o{0, 0, 0}, x{s, 0, 0}, y{0, s, 0}, z{0, 0, s};
  CHECK(insphere(o, x, y, z, Point3{s, s, 0}) == Sign::ZERO);
  CHECK(insphere(o, x, y, z, Point3{s, s, t}) == Sign::POSITIVE);
  CHECK(insphere_perturbed(o, x, y, z, Point3{s, s, 0}) != Sign::ZERO);
}

TEST_CASE("exact: 4D predicates with mixed huge and tiny coordinates") {
  for (int k = -400; k <= 400; k += 100) {
    const double s = std::ldexp(1.0, k);
    const Point4 o{{0, 0, 0, 0}}, e1{{s, 0, 0, 0}}, e2{{0, s, 0, 0}}, e3{{0, 0, s, 0}},
        e4{{0, 0, 0, s}};
    for (int j : {-1074, -300}) {
      const double t = std::ldexp(1.0, j);
      CHECK(orient4d(o, e1, e2, e3, Point4{{s, s, s, t}}) == Sign::POSITIVE);
      CHECK(orient4d(o, e1, e2, e3, Point4{{s, s, s, -t}}) == Sign::NEGATIVE);
      if (t < s) CHECK(insphere4(o, e1, e2, e3, e4, Point4{{s, s, 0, t}}) == Sign::POSITIVE);
      CHECK(insphere4(o, e1, e2, e3, e4, Point4{{s, s, 0, -t}}) == Sign::NEGATIVE);
      const WeightedPoint4 w[5] = {{o, 0}, {e1, 0}, {e2, 0}, {e3, 0}, {e4, 0}};
      CHECK(power_test4(w[0], w[1], w[2], w[3], w[4], {Point4{{s, s, 0, 0}}, t}) == Sign::POSITIVE);
      CHECK(power_test4(w[0], w[1], w[2], w[3], w[4], {Point4{{s, s, 0, 0}}, -t}) ==
            Sign::NEGATIVE);
    }
    CHECK(insphere4(o, e1, e2, e3, e4, Point4{{s, s, 0, 0}}) == Sign::ZERO);
  }
}

TEST_CASE("exact: scale invariance on random input across the exponent range") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 200; ++i) {
    Point3 p[5];
    for (auto& q : p) q = {u(rng), u(rng), u(rng)};
    const Sign o = exact::orient3d(p[0], p[1], p[2], p[3]);
    const Sign s = exact::insphere(p[0], p[1], p[2], p[3], p[4]);
    for (int k : {-1000, -498, 300, 490}) {
      Point3 q[5];
      for (int j = 0; j < 5; ++j)
        q[j] = {std::ldexp(p[j].x, k), std::ldexp(p[j].y, k), std::ldexp(p[j].z, k)};
      CHECK(orient3d(q[0], q[1], q[2], q[3]) == o);
      CHECK(insphere(q[0], q[1], q[2], q[3], q[4]) == s);
    }
  }
}

TEST_CASE("exact: diametric sphere and distance comparisons far from unit scale") {
  for (int k : {-500, -150, 0, 150, 500}) {
    const double s = std::ldexp(1.0, k);
    const Point3 x{s, 0, 0}, y{0, s, 0}, mx{-s, 0, 0};
    CHECK(side_of_diametric_sphere(x, y, mx, Point3{0, 0, s}) == Sign::ZERO);
    CHECK(side_of_diametric_sphere(x, y, mx, Point3{0, 0, std::nextafter(s, 0.0)}) ==
          Sign::POSITIVE);
    CHECK(side_of_diametric_sphere(x, y, mx, Point3{std::ldexp(1.0, -1074), 0, s}) ==
          Sign::NEGATIVE);
    CHECK(compare_squared_distance(Point3{0, 0, 0}, x, Point3{0, std::nextafter(s, 0.0), 0}) ==
          Sign::POSITIVE);
    CHECK(compare_squared_distance(Point3{0, 0, 0}, x, y) == Sign::ZERO);
    CHECK(compare_power_distance(Point3{0, 0, 0}, {x, s * s}, {Point3{0, 0, 0}, 0}) == Sign::ZERO);
    CHECK(compare_power_distance(Point3{0, 0, 0}, {x, s * s},
                                 {Point3{0, 0, 0}, std::ldexp(1.0, -1074)}) == Sign::POSITIVE);
  }
}

// The fixed-width orient3d (exact_fixed.cpp: a narrow __int128 path for differences below 2^62,
// the general limbs beyond) and the fixed-width perturbation of the in-sphere test (exact.cpp)
// against the rational reference, on near-coplanar, exactly coplanar and cospherical dyadic
// input at several scales, narrow and wide.
TEST_CASE("exact: fixed-width orient3d and perturbed in-sphere against the rational reference") {
  std::mt19937_64 rng(29);
  std::uniform_int_distribution<int> small(-3, 3);
  const char* sc = std::getenv("TESSERA_TEST_SCALE");  // 0.1 under the sanitizers
  const int n = int(100000 * std::min(1.0, std::max(0.1, sc ? std::atof(sc) : 1.0)));
  int zero = 0, perturbed = 0;
  for (int it = 0; it < n; ++it) {
    // dyadic grid points (spacing 2^-s, offset), large spans reach the wide path
    const int sh = int(rng() % 6) * 16 - 40;  // 2^-40 .. 2^40
    const double span = std::ldexp(1.0, sh);
    const double off = it % 3 == 0 ? std::ldexp(1.0, sh + 70) : 0.375;  // wide: |diff| ~ 2^(sh+70)
    auto pt = [&]() {
      return Point3{off + span * small(rng), span * small(rng), -off + span * small(rng)};
    };
    Point3 p[5] = {pt(), pt(), pt(), pt(), pt()};
    if (it % 7 == 0) {  // nearly coplanar: nudge d by one ulp
      p[3].x = std::nextafter(p[3].x, INFINITY);
    }
    if (it % 3 == 0 && it % 2 == 0) p[1].x += std::ldexp(span, 75);  // far point: wide differences
    const Sign o = exact::orient3d(p[0], p[1], p[2], p[3]);
    REQUIRE(o == tessera::test::ref_orient3d(p[0], p[1], p[2], p[3]));
    if (o == Sign::ZERO) {
      ++zero;
      continue;
    }
    if (o == Sign::NEGATIVE) std::swap(p[0], p[1]);
    bool distinct = true;
    for (int i = 0; i < 5; ++i)
      for (int j = i + 1; j < 5; ++j) distinct &= !(p[i] == p[j]);
    if (!distinct) continue;
    bool used = false;
    const Sign s = exact::insphere_perturbed(p[0], p[1], p[2], p[3], p[4], &used);
    perturbed += used;
    REQUIRE(s == tessera::test::ref_insphere_perturbed(p[0], p[1], p[2], p[3], p[4]));
  }
  MESSAGE("coplanar ", zero, ", perturbed in-sphere ", perturbed, " of ", n);
  CHECK(zero > n / 50);
  CHECK(perturbed > n / 1000);
}
