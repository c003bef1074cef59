// SPDX-License-Identifier: MIT
// Sliver exudation (optimize/exude.h): points never move, weights stay within the bound,
// slivers go away, and a Delaunay (not regular) complex is refused.
#include "optimize_test_support.h"

#include "tessera/common/error.h"
#include "tessera/optimize/exude.h"

using namespace optimize_test;

TEST_CASE("exude: alone it is safe, moves no point and keeps weights below (alpha N)^2") {
  Fixture f("sphere", small_scale() ? 0.15 : 0.08, true);
  const auto& dt = f.mc->triangulation();
  std::vector<Point3> points;
  for (Index v = 0; v < dt.vertex_capacity(); ++v) points.push_back(dt.point(v));
  optimize::PassReport rep;
  optimize::ExudeOptions opt;
  const Outcome o = run_pass(f, [&](refine::MeshComplex& mc) {
    optimize::Relocator r(mc);
    rep = optimize::exude(r, opt);
  });
  print("exude sphere", o);
  check_safe(o, 3e-3);
  CHECK(rep.counters.accepted > 0);
  CHECK(o.after.min_dihedral_deg > o.before.min_dihedral_deg);
  CHECK(dt.number_of_hidden_points() == 0);
  std::size_t weighted = 0;
  for (Index v = 0; v < dt.vertex_capacity(); ++v) {
    CHECK(dt.point(v) == points[v]);
    if (!dt.is_vertex(v) || dt.weight(v) == 0) continue;
    ++weighted;
    double n2 = INFINITY;  // nearest other vertex, brute force
    for (Index u = 0; u < dt.vertex_capacity(); ++u)
      if (u != v && dt.is_vertex(u)) n2 = std::min(n2, squared_distance(dt.point(u), dt.point(v)));
    CHECK(dt.weight(v) > 0);
    CHECK(dt.weight(v) <= opt.alpha * opt.alpha * n2 * (1 + 1e-12));
  }
  CHECK(weighted > 0);
}

TEST_CASE("exude: a Delaunay complex is refused with a clear error") {
  Fixture f("sphere", 0.2, false);
  optimize::Relocator r(*f.mc);
  CHECK_THROWS_AS(optimize::exude(r), InvalidInput);
  optimize::ExudeOptions bad;
  bad.alpha = 0.5;
  Fixture g("sphere", 0.2, true);
  optimize::Relocator rg(*g.mc);
  CHECK_THROWS_AS(optimize::exude(rg, bad), InvalidInput);
}
