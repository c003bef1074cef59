// SPDX-License-Identifier: MIT
// ODT relaxation (optimize/odt.h): the target formula, and ODT alone on curved domains.
#include "optimize_test_support.h"

#include "tessera/kernel/constructions.h"
#include "tessera/optimize/odt.h"

using namespace optimize_test;

TEST_CASE("odt: alone it is safe and raises the minimum dihedral angle (sphere, torus)") {
  for (const char* name : {"sphere", "torus"}) {
    Fixture f(name, small_scale() ? 0.15 : 0.08, false);
    optimize::PassReport rep;
    const Outcome o = run_pass(f, [&](refine::MeshComplex& mc) {
      optimize::Relocator r(mc);
      rep = optimize::odt(r);
    });
    print((std::string("odt ") + name).c_str(), o);
    check_safe(o, 3e-3);
    CHECK(rep.counters.accepted > 0);
    CHECK(rep.iterations >= 1);
    // ODT does not remove every sliver, but it must help on a fresh Delaunay-refinement mesh.
    CHECK(o.after.min_dihedral_deg > o.before.min_dihedral_deg);
    CHECK(o.after.cells_below_15deg < o.before.cells_below_15deg);
  }
}

TEST_CASE("odt: the target of a vertex is the volume-weighted mean of its cells' circumcenters") {
  Fixture f("sphere", 0.15, false);
  optimize::Relocator r(*f.mc);
  const auto& dt = f.mc->triangulation();
  int checked = 0;
  for (Index v = 0; v < dt.vertex_capacity() && checked < 20; ++v) {
    if (!dt.is_vertex(v) || r.role(v) != optimize::VertexRole::Interior) continue;
    std::vector<Index> cells;
    dt.incident_cells(v, cells);
    Point3 sum{0, 0, 0};
    double total = 0;
    for (Index c : cells) {
      const Point3 &a = dt.point(dt.vertex(c, 0)), &b = dt.point(dt.vertex(c, 1)),
                   &p = dt.point(dt.vertex(c, 2)), &d = dt.point(dt.vertex(c, 3));
      const double vol = dot(b - a, cross(p - a, d - a)) / 6;
      const Point3 cc = kernel::circumcenter(a, b, p, d);
      sum = sum + vol * cc;
      total += vol;
    }
    const auto t = optimize::odt_target(r, v, optimize::VertexRole::Interior);
    REQUIRE(t);
    CHECK(norm(*t - (1.0 / total) * sum) < 1e-9);
    ++checked;
  }
  CHECK(checked == 20);
}
