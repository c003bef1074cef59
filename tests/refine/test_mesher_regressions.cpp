// SPDX-License-Identifier: MIT
// Regression fixtures of the mesher, each named after what broke.
#include <doctest/doctest.h>

#include "tessera/oracles/surface_oracle.h"
#include "tessera/refine/mesher.h"

using namespace tessera;

TEST_CASE("mesher regression: octahedron_planar_faces_infinite_circumcenter") {
  // Refinement points on the exactly planar faces of a polyhedron made a thin cell whose
  // double-precision circumcenter was infinite; the dual segment handed to the oracle then
  // had an infinite end and orient3d rejected it ("argument 4 has a infinite coordinate").
  TriangleSurface s;
  s.vertices = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  s.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  const oracles::SurfaceOracle oracle(s);
  refine::MeshOptions o;
  o.facet.size = 0.2;
  o.facet.distance = 0.02;
  o.surface_only = true;
  o.validate = true;
  const refine::MeshResult r = refine::mesh_domain(oracle, o);
  CHECK(r.status == refine::MeshStatus::Done);
  CHECK(r.triangulation_valid);
  CHECK(r.surface_stats.components == 1);
  CHECK(r.surface_stats.euler_characteristic == 2);
  CHECK(r.surface_stats.manifold);
  CHECK(r.surface_stats.watertight);
  CHECK(r.surface_stats.min_facet_angle_deg >= 30.0 - 1e-9);
}
