// SPDX-License-Identifier: MIT
// Lloyd relaxation (optimize/lloyd.h): the Voronoi-cell centroid, and Lloyd alone on a sphere.
#include "optimize_test_support.h"

#include "tessera/optimize/lloyd.h"

using namespace optimize_test;

TEST_CASE("lloyd: alone it is safe and does not lower the minimum dihedral angle") {
  Fixture f("sphere", small_scale() ? 0.15 : 0.08, false);
  optimize::PassReport rep;
  const Outcome o = run_pass(f, [&](refine::MeshComplex& mc) {
    optimize::Relocator r(mc);
    rep = optimize::lloyd(r);
  });
  print("lloyd sphere", o);
  check_safe(o, 3e-3);
  CHECK(rep.counters.accepted > 0);
}

TEST_CASE("lloyd: the Voronoi centroid lies in the vertex's Voronoi cell and is a convex combination") {
  // For an interior vertex the centroid of its Voronoi cell is a convex combination of the
  // cell's vertices (the circumcenters of the incident cells): inside their bounding box, and
  // nearer to v than to any neighbour (the Voronoi cell is exactly that set).
  Fixture f("sphere", 0.15, false);
  optimize::Relocator r(*f.mc);
  const auto& dt = f.mc->triangulation();
  int checked = 0;
  for (Index v = 0; v < dt.vertex_capacity() && checked < 50; ++v) {
    if (!dt.is_vertex(v) || r.role(v) != optimize::VertexRole::Interior) continue;
    const auto g = optimize::lloyd_target(r, v, optimize::VertexRole::Interior);
    REQUIRE(g);
    std::vector<Index> cells, adj;
    dt.incident_cells(v, cells);
    Point3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (Index c : cells)
      for (int i = 0; i < 3; ++i) {
        const Point3& cc = f.mc->complex().circumcenter(c);
        lo[i] = std::min(lo[i], cc[i]);
        hi[i] = std::max(hi[i], cc[i]);
      }
    for (int i = 0; i < 3; ++i) {
      CHECK((*g)[i] >= lo[i] - 1e-12);
      CHECK((*g)[i] <= hi[i] + 1e-12);
    }
    dt.adjacent_vertices(v, adj);
    const double dv = squared_distance(*g, dt.point(v));
    for (Index u : adj)
      if (dt.is_vertex(u)) CHECK(dv <= squared_distance(*g, dt.point(u)) * (1 + 1e-9));
    ++checked;
  }
  CHECK(checked == 50);
}
