// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "tessera/common/error.h"
#include "tessera/oracles/expression_function.h"
#include "tessera/oracles/implicit_oracle.h"

using namespace tessera;
using namespace tessera::oracles;

namespace {

Point3 random_in_ball(std::mt19937& rng, double r) {
  std::uniform_real_distribution<double> u(-r, r);
  for (;;) {
    Point3 p{u(rng), u(rng), u(rng)};
    if (squared_norm(p) <= r * r) return p;
  }
}

/// First-order distance of p to {f = 0}.
double implicit_distance(const ImplicitOracle& o, const Point3& p) {
  const double g = norm(*o.gradient(p));
  return std::abs(o.value(p)) / g;
}

std::size_t count_components(const std::vector<InitialPoint>& pts) {
  std::set<int> ids;
  for (const auto& p : pts) ids.insert(p.component);
  return ids.size();
}

}  // namespace

TEST_CASE("implicit_oracle: every catalog surface fits in its bounding ball of radius 1.6") {
  for (const CatalogSurface& s : implicit_catalog()) {
    CAPTURE(s.name);
    CHECK(s.bounding_radius == 1.6);
    // The constructor samples f on the bounding sphere and throws if f <= 0 anywhere.
    ImplicitOptions o;
    o.sphere_samples = 200000;
    CHECK_NOTHROW(ImplicitOracle::from_catalog(s.name, o));
    // And the catalog text is the same function as the compiled one.
    const ExpressionFunction e(s.formula);
    std::mt19937 rng(7);
    for (int i = 0; i < 200; ++i) {
      const Point3 p = random_in_ball(rng, 1.6);
      CHECK(e(p) == doctest::Approx(s.f(p)).epsilon(1e-9).scale(1.0));
    }
  }
}

TEST_CASE("implicit_oracle: the tangle cube's extent is 1.389 (diagonal), as documented") {
  const CatalogSurface& t = find_implicit("tangle");
  const double u = std::sqrt((5 + std::sqrt(25 - 4 * 11.8 / 3)) / 2) / 2.5;  // X = Y = Z root
  const Point3 diag{u, u, u};
  CHECK(norm(diag) == doctest::Approx(1.389).epsilon(1e-3));
  CHECK(std::abs(t.f(diag)) < 1e-9);
  ImplicitOptions o;
  o.bounding_sphere = {{0, 0, 0}, 1.395};
  CHECK_NOTHROW(ImplicitOracle(t.f, o, t.gradient));
  o.bounding_sphere = {{0, 0, 0}, 1.38};
  CHECK_THROWS_AS(ImplicitOracle(t.f, o, t.gradient), InvalidInput);
}

TEST_CASE("implicit_oracle: each catalog surface reaches exactly its documented extent") {
  // Extents derived by hand (see the catalog descriptions): the surface meets the sphere of
  // radius 0.995 e and not the one of radius 1.005 e.
  const std::pair<const char*, double> extents[] = {{"sphere", 1.0},
                                                    {"ellipsoid", 1.0},
                                                    {"torus", 1.0},
                                                    {"tangle", 1.389},
                                                    {"genus2", std::sqrt(1.1) / 1.2},
                                                    {"two-spheres", 0.9}};
  for (const auto& [name, e] : extents) {
    CAPTURE(name);
    const CatalogSurface& s = find_implicit(name);
    ImplicitOptions o;
    o.sphere_samples = 100000;
    o.bounding_sphere = {{0, 0, 0}, 1.005 * e};
    CHECK_NOTHROW(ImplicitOracle(s.f, o, s.gradient));
    o.bounding_sphere = {{0, 0, 0}, 0.995 * e};
    CHECK_THROWS_AS(ImplicitOracle(s.f, o, s.gradient), InvalidInput);
    CHECK(1.005 * e < 1.6);
  }
  CHECK_THROWS_AS(find_implicit("cube"), InvalidInput);
}

TEST_CASE("implicit_oracle: analytic catalog gradients match central differences") {
  std::mt19937 rng(3);
  for (const CatalogSurface& s : implicit_catalog()) {
    CAPTURE(s.name);
    ImplicitOracle fd(s.f, {{{0, 0, 0}, 1.6}});  // no analytic gradient given
    for (int i = 0; i < 100; ++i) {
      Point3 p = random_in_ball(rng, 1.5);
      if (s.name == "two-spheres" && std::abs(p.x) < 1e-3) continue;  // kink of min()
      if (s.name == "torus" && p.x * p.x + p.y * p.y < 1e-6) continue;
      const Point3 ga = s.gradient(p), gn = *fd.gradient(p);
      CHECK(norm(ga - gn) <= 1e-6 * (1 + norm(ga)));
    }
  }
}

TEST_CASE("implicit_oracle: segment intersections are within the accuracy bound") {
  std::mt19937 rng(11);
  for (const CatalogSurface& s : implicit_catalog()) {
    CAPTURE(s.name);
    const ImplicitOracle o = ImplicitOracle::from_catalog(s.name);
    CHECK(o.accuracy() == doctest::Approx(1.6e-6));
    int tested = 0;
    for (int i = 0; i < 4000 && tested < 300; ++i) {
      const Point3 a = random_in_ball(rng, 1.6), b = random_in_ball(rng, 1.6);
      if (!o.bipolar(a, b)) continue;
      ++tested;
      const auto x = o.intersect(a, b);
      REQUIRE(x.has_value());
      CHECK(x->label_before == o.label(a));
      CHECK(x->label_after == o.label(b));
      CHECK(x->patch == 0);
      // Within accuracy along the segment: the sign flips between p -/+ accuracy * u.
      const Point3 u = (1.0 / distance(a, b)) * (b - a);
      const Point3 before = x->point - 1.001 * o.accuracy() * u;
      const Point3 after = x->point + 1.001 * o.accuracy() * u;
      const bool flip = (o.value(before) < 0) != (o.value(after) < 0);
      CHECK(flip);
      CHECK(implicit_distance(o, x->point) <= 1.001 * o.accuracy());
      CHECK(distance(a + x->t * (b - a), x->point) < 1e-12);
    }
    CHECK(tested > 50);
  }
  // Exact check on the sphere: | |p| - 1 | <= accuracy.
  const ImplicitOracle sphere = ImplicitOracle::from_catalog("sphere");
  for (int i = 0; i < 500; ++i) {
    const Point3 a = random_in_ball(rng, 0.99);
    Point3 d = random_in_ball(rng, 1.0);
    if (norm(d) < 1e-3) continue;
    const Point3 b = a + (3.0 / norm(d)) * d;  // leaves the ball of radius 1.6 too
    const auto x = sphere.intersect(a, b);
    REQUIRE(x.has_value());
    CHECK(std::abs(norm(x->point) - 1.0) <= sphere.accuracy());
  }
}

TEST_CASE("implicit_oracle: a segment with two crossings returns the first one") {
  const ImplicitOracle o = ImplicitOracle::from_catalog("sphere");
  const auto x = o.intersect({-1.5, 0.1, 0}, {1.5, 0.1, 0});
  REQUIRE(x.has_value());
  CHECK(x->point.x < 0);
  CHECK(x->label_before == 0);
  CHECK(x->label_after == 1);
  CHECK(std::abs(norm(x->point) - 1) <= o.accuracy());
  CHECK_FALSE(o.bipolar({-1.5, 0.1, 0}, {1.5, 0.1, 0}));
  // Misses entirely.
  CHECK_FALSE(o.intersect({-1.5, 1.2, 0}, {1.5, 1.2, 0}).has_value());
}

TEST_CASE("implicit_oracle: intersect_ray stops at the first hit inside the box") {
  const ImplicitOracle o = ImplicitOracle::from_catalog("torus");
  const auto x = o.intersect_ray({0, 0, 0}, {1, 0, 0});
  REQUIRE(x.has_value());
  CHECK(x->point.x == doctest::Approx(0.4).epsilon(1e-5));
  CHECK_FALSE(o.intersect_ray({0, 0, 0}, {0, 0, 1}).has_value());
  const auto n = o.normal({1.0, 0, 0});
  REQUIRE(n.has_value());
  CHECK(n->x == doctest::Approx(1.0));
}

TEST_CASE("implicit_oracle: initial points lie on the surface and cover every component") {
  for (const CatalogSurface& s : implicit_catalog()) {
    CAPTURE(s.name);
    const ImplicitOracle o = ImplicitOracle::from_catalog(s.name);
    const auto pts = o.initial_points(20);
    CHECK(pts.size() >= 20);
    for (const auto& p : pts) CHECK(implicit_distance(o, p.point) <= o.accuracy());
    CHECK(count_components(pts) == std::size_t(s.components));
    // Every component gets min_points_per_component points even with a hint of 1.
    const auto few = o.initial_points(1);
    CHECK(few.size() == std::size_t(4 * s.components));
  }
  const ImplicitOracle two = ImplicitOracle::from_catalog("two-spheres");
  bool left = false, right = false;
  for (const auto& p : two.initial_points(1)) {
    if (std::abs(distance(p.point, {0.5, 0, 0}) - 0.4) <= two.accuracy()) right = true;
    if (std::abs(distance(p.point, {-0.5, 0, 0}) - 0.4) <= two.accuracy()) left = true;
  }
  CHECK(left);
  CHECK(right);
}

TEST_CASE("implicit_oracle: a tiny third sphere between grid nodes is found by the descent") {
  // Grid 48 over [-1.6, 1.6]: h = 1/15. The centre is a cell centre, so the nearest node is
  // h * sqrt(3) / 2 = 0.0577 away: the sphere of radius 0.05 contains no grid node.
  const double h = 3.2 / 48;
  const Point3 c{-1.6 + 24.5 * h, -1.6 + 36.5 * h, -1.6 + 31.5 * h};
  const std::string expr = "min(min((x-0.5)^2+y^2+z^2-0.16,(x+0.5)^2+y^2+z^2-0.16),(x-" +
                           std::to_string(c.x) + ")^2+(y-" + std::to_string(c.y) + ")^2+(z-" +
                           std::to_string(c.z) + ")^2-0.0025)";
  ImplicitOptions opt;
  opt.bounding_sphere = {{0, 0, 0}, 1.6};
  opt.grid_resolution = 48;
  opt.extremum_search = false;
  const auto grid_only = ImplicitOracle::from_expression(expr, opt).initial_points(1);
  CHECK(count_components(grid_only) == 2);  // the grid alone misses it
  opt.extremum_search = true;
  const ImplicitOracle o = ImplicitOracle::from_expression(expr, opt);
  const auto pts = o.initial_points(1);
  CHECK(count_components(pts) == 3);
  int tiny = 0;
  for (const auto& p : pts)
    if (std::abs(distance(p.point, c) - 0.05) <= 2e-6) ++tiny;
  CHECK(tiny >= opt.min_points_per_component);  // enough for restricted facets around it
  for (const auto& p : pts) CHECK(implicit_distance(o, p.point) <= o.accuracy());
  // A tiny bubble (positive f) inside a big ball is found by the ascent.
  const std::string bubble = "max(x^2+y^2+z^2-1, 0.0025-(x-" + std::to_string(c.x / 2) + ")^2-(y-" +
                             std::to_string(c.y / 2) + ")^2-(z-" + std::to_string(c.z / 2) + ")^2)";
  const auto pb = ImplicitOracle::from_expression(bubble, opt).initial_points(1);
  CHECK(count_components(pb) == 2);
}

TEST_CASE("implicit_oracle: expression parse errors point at the offending character") {
  auto position_of = [](const std::string& e) {
    try {
      ExpressionFunction f(e);
    } catch (const ExpressionError& err) {
      const std::string w = err.what();
      CHECK(w.find("implicit expression") != std::string::npos);
      CHECK(w.find("\n  " + e + "\n") != std::string::npos);
      CHECK(w.find("\n  " + std::string(std::size_t(err.position()), ' ') + "^") !=
            std::string::npos);
      return err.position();
    }
    return -1;
  };
  CHECK(position_of("x^2+*y") == 4);
  CHECK(position_of("x^2 + w") == 6);
  CHECK(position_of("sin(x") >= 4);
  CHECK(position_of("x,y") == 1);
  CHECK(position_of("") == 0);
  CHECK_THROWS_AS(ImplicitOracle::from_expression("x^^2", {{{0, 0, 0}, 2}}), InvalidInput);
}

TEST_CASE("implicit_oracle: expression functions evaluate the documented built-ins") {
  CHECK(ExpressionFunction("log(x)")({std::exp(1.0), 0, 0}) == doctest::Approx(1.0));
  CHECK(ExpressionFunction("sqrt(x)+exp(y)+abs(z)")({4, 0, -2}) == doctest::Approx(5.0));
  CHECK(ExpressionFunction("min(x,y,z)+max(x,y)")({1, 2, 3}) == doctest::Approx(3.0));
  CHECK(ExpressionFunction("sin(x)^2+cos(x)^2")({0.7, 0, 0}) == doctest::Approx(1.0));
  CHECK(ExpressionFunction("2^3")({0, 0, 0}) == doctest::Approx(8.0));
}

TEST_CASE("implicit_oracle: a bounding radius that cuts the surface is rejected") {
  try {
    ImplicitOracle::from_expression("x^2+y^2+z^2-1", {{{0, 0, 0}, 0.9}});
    FAIL("expected InvalidInput");
  } catch (const InvalidInput& e) {
    CHECK(std::string(e.what()).find("surface meets the bounding sphere of radius 0.9") !=
          std::string::npos);
  }
  // The surface only pokes out near one pole.
  CHECK_THROWS_AS(ImplicitOracle::from_expression("x^2+y^2+(z-0.5)^2-1", {{{0, 0, 0}, 1.3}}),
                  InvalidInput);
  CHECK_THROWS_AS(ImplicitOracle::from_expression("x^2+y^2+z^2-1", {{{0, 0, 0}, 0.0}}),
                  InvalidInput);
  CHECK_NOTHROW(ImplicitOracle::from_expression("x^2+y^2+(z-0.5)^2-1", {{{0, 0, 0}, 1.6}}));
  // Nothing inside.
  const auto empty = ImplicitOracle::from_expression("x^2+y^2+z^2+1", {{{0, 0, 0}, 1.0}});
  CHECK_THROWS_AS(empty.initial_points(4), InvalidInput);
}

TEST_CASE("implicit_oracle: expression evaluation is safe from several threads") {
  const ImplicitOracle o =
      ImplicitOracle::from_expression("x^2+(y/0.6)^2+(z/0.4)^2-1", {{{0, 0, 0}, 1.6}});
  const ImplicitOracle ref = ImplicitOracle::from_catalog("ellipsoid");
  std::vector<int> bad(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      std::mt19937 rng{unsigned(t)};
      for (int i = 0; i < 20000; ++i) {
        const Point3 p = random_in_ball(rng, 1.6);
        if (std::abs(o.value(p) - ref.value(p)) > 1e-12 * (1 + std::abs(ref.value(p)))) ++bad[t];
      }
    });
  for (auto& th : threads) th.join();
  for (int b : bad) CHECK(b == 0);
}

TEST_CASE("implicit_oracle: intersect_all returns every crossing in order") {
  const ImplicitOracle two = ImplicitOracle::from_catalog("two-spheres");
  Intersection x[8];
  const std::size_t n = two.intersect_all({-1.5, 0.01, 0.02}, {1.5, 0.01, 0.02}, x, 8);
  REQUIRE(n == 4);
  const double expect[4] = {-0.9, -0.1, 0.1, 0.9};
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(x[i].point.x == doctest::Approx(expect[i]).epsilon(1e-3));
    CHECK(x[i].label_before == int(i % 2));
    CHECK(x[i].label_after == int(1 - i % 2));
    if (i > 0) CHECK(x[i].t > x[i - 1].t);
  }
  // Capacity smaller than the count: the first ones are written, all are counted.
  Intersection y[1];
  CHECK(two.intersect_all({-1.5, 0.01, 0.02}, {1.5, 0.01, 0.02}, y, 1) == 4);
  CHECK(y[0].point.x == doctest::Approx(-0.9).epsilon(1e-3));
  CHECK(two.intersect_all({-1.5, 1.0, 0}, {1.5, 1.0, 0}, nullptr, 0) == 0);
}

TEST_CASE("implicit oracle regression: initial_points_many_hints_grid_node_on_sphere") {
  // The unit sphere passes through grid nodes such as (0.6, 0.8, 0) of the 48^3 grid over the
  // radius-1.6 cube. The edge's far end used to be recomputed as a + h, which rounds differently
  // from the node value that classified the edge, so a sign change had no crossing and
  // initial_points(400) tripped an internal assertion.
  const auto o = ImplicitOracle::from_catalog("sphere");
  for (std::size_t n : {200u, 400u, 1000u}) {
    const auto pts = o.initial_points(n);
    CHECK(pts.size() >= std::min<std::size_t>(n, 200));
    for (const auto& p : pts) CHECK(std::abs(norm(p.point) - 1.0) <= 4 * o.accuracy());
  }
}
