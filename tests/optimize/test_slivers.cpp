// SPDX-License-Identifier: MIT
// The sliver list (optimize/slivers.h): exactly the labelled cells below the bound, worst first,
// and stale entries recognised after a change.
#include "optimize_test_support.h"

#include "tessera/optimize/slivers.h"

using namespace optimize_test;

TEST_CASE("slivers: the list holds exactly the labelled cells below the bound, worst first") {
  Fixture f("torus", 0.12, false);
  optimize::Relocator r(*f.mc);
  const auto list = optimize::collect_slivers(r, 20.0);
  REQUIRE(!list.empty());
  for (std::size_t i = 1; i < list.size(); ++i) CHECK(list[i - 1].angle_deg <= list[i].angle_deg);
  std::size_t expected = 0;
  f.mc->triangulation().for_each_finite_cell([&](Index c) {
    if (f.mc->complex().label(c) != 0 && r.cell_min_dihedral(c) < 20.0) ++expected;
  });
  CHECK(list.size() == expected);
  for (const auto& s : list) CHECK(optimize::sliver_alive(r, s));
  CHECK(list.front().angle_deg == doctest::Approx(r.global_min_dihedral()));
  // Moving a vertex of the worst sliver re-creates its cell: the entry goes stale.
  const Index v = f.mc->triangulation().vertex(list.front().cell, 0);
  const Point3 p = f.mc->triangulation().point(v);
  f.mc->move(v, p + Point3{1e-4, 0, 0});
  CHECK(!optimize::sliver_alive(r, list.front()));
}
