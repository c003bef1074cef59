// SPDX-License-Identifier: MIT
// NestedSurfaceOracle: labels of nested and side-by-side closed surfaces, first and all
// crossings, and the rejection of surfaces that meet.
#include <doctest/doctest.h>

#include <functional>
#include <random>
#include <string>

#include "sphere_surface.h"
#include "tessera/common/error.h"
#include "tessera/oracles/nested_surface_oracle.h"

using namespace tessera;
using oracles::NestedSurfaceOracle;
using test::icosphere;

namespace {
std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("nested_surface_oracle: two nested spheres give labels 0, 1, 2 and patch = surface") {
  const NestedSurfaceOracle o({icosphere({0, 0, 0}, 1.0, 2), icosphere({0.1, 0, 0}, 0.5, 2)});
  CHECK(o.surfaces() == 2);
  CHECK(o.parent(0) == -1);
  CHECK(o.parent(1) == 0);
  CHECK(o.depth(1) == 1);
  CHECK(o.label({2, 0, 0}) == 0);
  CHECK(o.label({0, 0.8, 0}) == 1);
  CHECK(o.label({0.1, 0, 0}) == 2);
  CHECK(o.label({-0.7, 0, 0}) == 1);
  // From outside to the centre: the outer sphere first.
  auto h = o.intersect({2, 0.01, 0.02}, {0.1, 0.01, 0.02});
  REQUIRE(h);
  CHECK(h->patch == 0);
  CHECK(h->label_before == 0);
  CHECK(h->label_after == 1);
  CHECK(h->point.x == doctest::Approx(1.0).epsilon(0.02));
  // From the shell to the centre: the inner sphere.
  h = o.intersect({0.9, 0.01, 0.02}, {0.1, 0.01, 0.02});
  REQUIRE(h);
  CHECK(h->patch == 1);
  CHECK(h->label_before == 1);
  CHECK(h->label_after == 2);
  CHECK(h->point.x == doctest::Approx(0.6).epsilon(0.02));
  CHECK(!o.intersect({0.7, 0.01, 0}, {0.7, 0.3, 0}));  // inside the shell only
  // Straight through: 0 -> 1 -> 2 -> 1 -> 0.
  oracles::Intersection all[8];
  const std::size_t n = o.intersect_all({-2, 0.01, 0.02}, {2, 0.01, 0.02}, all, 8);
  REQUIRE(n == 4);
  const int patches[4] = {0, 1, 1, 0}, after[4] = {1, 2, 1, 0};
  for (std::size_t k = 0; k < 4; ++k) {
    CAPTURE(k);
    CHECK(all[k].patch == patches[k]);
    CHECK(all[k].label_after == after[k]);
    CHECK(all[k].label_before == (k == 0 ? 0 : after[k - 1]));
    if (k > 0) CHECK(all[k].t > all[k - 1].t);
  }
  // Initial points: on every surface, components numbered 0 and 1.
  const auto pts = o.initial_points(20);
  bool seen[2] = {false, false};
  for (const auto& p : pts) {
    REQUIRE(p.component >= 0);
    REQUIRE(p.component < 2);
    seen[p.component] = true;
    CHECK(norm(p.point - (p.component == 0 ? Point3{0, 0, 0} : Point3{0.1, 0, 0})) ==
          doctest::Approx(p.component == 0 ? 1.0 : 0.5));
  }
  CHECK(seen[0]);
  CHECK(seen[1]);
}

TEST_CASE("nested_surface_oracle: the label does not depend on the nesting order given") {
  // Inner surface first: the ball is label 1, the shell label 2.
  const NestedSurfaceOracle o({icosphere({0, 0, 0}, 0.5, 1), icosphere({0, 0, 0}, 1.0, 1)});
  CHECK(o.parent(0) == 1);
  CHECK(o.label({0, 0, 0.1}) == 1);
  CHECK(o.label({0, 0, 0.8}) == 2);
  CHECK(o.label({0, 0, 1.5}) == 0);
}

TEST_CASE("nested_surface_oracle: two balls side by side in a third give three labels") {
  const NestedSurfaceOracle o({icosphere({0, 0, 0}, 1.0, 2), icosphere({-0.45, 0, 0}, 0.3, 1),
                               icosphere({0.45, 0, 0}, 0.3, 1), icosphere({3, 0, 0}, 0.3, 1)});
  CHECK(o.parent(1) == 0);
  CHECK(o.parent(2) == 0);
  CHECK(o.parent(3) == -1);
  CHECK(o.label({-0.45, 0, 0}) == 2);
  CHECK(o.label({0.45, 0, 0}) == 3);
  CHECK(o.label({0, 0, 0}) == 1);
  CHECK(o.label({3, 0, 0}) == 4);
  CHECK(o.label({2, 0, 0}) == 0);
  const auto h = o.intersect({-0.45, 0.01, 0.01}, {0.45, 0.01, 0.01});
  REQUIRE(h);
  CHECK(h->patch == 1);
  CHECK(h->label_before == 2);
  CHECK(h->label_after == 1);
  CHECK(o.bbox().hi.x == doctest::Approx(3.3).epsilon(0.01));
}

TEST_CASE("nested_surface_oracle: surfaces that meet are rejected with both names") {
  oracles::NestedSurfaceOptions opt;
  opt.names = {"a.off", "b.off"};
  // Crossing spheres.
  std::string msg = what_of([&] { NestedSurfaceOracle({icosphere({0, 0, 0}, 1, 2), icosphere({0.8, 0, 0}, 0.5, 2)}, opt); });
  CHECK(msg.find("a.off and b.off intersect") != std::string::npos);
  // The same surface twice (coincident triangles).
  msg = what_of([&] { NestedSurfaceOracle({icosphere({0, 0, 0}, 1, 1), icosphere({0, 0, 0}, 1, 1)}, opt); });
  CHECK(msg.find("intersect") != std::string::npos);
  // Spheres touching at one point: (1, 0, 0) is a vertex of both.
  // The icosphere is centrally symmetric, so vertex v of the unit sphere is also a vertex of the
  // unit sphere centred at 2v (bit for bit: 2v - v == v in double).
  const Point3 v = icosphere({0, 0, 0}, 1, 1).vertices[0];
  msg = what_of([&] { NestedSurfaceOracle({icosphere({0, 0, 0}, 1, 1), icosphere(2.0 * v, 1, 1)}, opt); });
  CHECK(msg.find("intersect") != std::string::npos);
  // Apart (not touching): accepted, two roots.
  CHECK(what_of([&] { NestedSurfaceOracle({icosphere({0, 0, 0}, 1, 1), icosphere(2.1 * v, 1, 1)}, opt); }).empty());
  // One surface invalid on its own: named.
  TriangleSurface open = icosphere({0, 0, 0}, 1, 1);
  open.triangles.pop_back();
  msg = what_of([&] { NestedSurfaceOracle({icosphere({0, 0, 0}, 2, 1), open}, opt); });
  CHECK(msg.rfind("b.off: ", 0) == 0);
  CHECK(msg.find("edge") != std::string::npos);
  // Nothing given.
  CHECK(!what_of([] { NestedSurfaceOracle(std::vector<TriangleSurface>{}); }).empty());
}

TEST_CASE("nested_surface_oracle: a hollow surface and a ball inside its cavity") {
  // Surface 0 has two components (radius 1 and 0.6): its solid is the shell 0.6 < r < 1. A ball
  // of radius 0.3 in the cavity is outside that solid: a root of its own, label 2.
  TriangleSurface hollow = icosphere({0, 0, 0}, 1.0, 1);
  const TriangleSurface inner = icosphere({0, 0, 0}, 0.6, 1);
  const Index off = Index(hollow.vertices.size());
  for (const auto& p : inner.vertices) hollow.vertices.push_back(p);
  for (const auto& t : inner.triangles) hollow.triangles.push_back({t[0] + off, t[2] + off, t[1] + off});
  const NestedSurfaceOracle o({hollow, icosphere({0, 0, 0}, 0.3, 1)});
  CHECK(o.parent(1) == -1);
  CHECK(o.label({0, 0, 0.8}) == 1);
  CHECK(o.label({0, 0, 0.45}) == 0);
  CHECK(o.label({0, 0, 0.1}) == 2);
  // Interleaved: a sphere between the two components of the hollow surface contains one of its
  // components and not the other.
  const std::string msg = what_of([&] { NestedSurfaceOracle({hollow, icosphere({0, 0, 0}, 0.8, 1)}); });
  CHECK(msg.find("interleave") != std::string::npos);
}

TEST_CASE("nested_surface_oracle: label_near agrees with label") {
  const NestedSurfaceOracle o({icosphere({0, 0, 0}, 1.0, 2), icosphere({-0.45, 0, 0}, 0.3, 1),
                               icosphere({0.45, 0, 0}, 0.3, 1)});
  CHECK(o.label_near_uses_hint());  // the restricted complex then passes its hint
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.2, 1.2), v(-0.3, 0.3);
  int differ = 0;
  for (int i = 0; i < 4000; ++i) {
    const Point3 q{u(rng), u(rng), u(rng)};
    const Point3 p = q + Point3{v(rng), v(rng), v(rng)};
    REQUIRE(o.label_near(p, q, o.label(q)) == o.label(p));
    differ += o.label(p) != o.label(q);
  }
  CHECK(differ > 200);
}
