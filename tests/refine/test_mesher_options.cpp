// SPDX-License-Identifier: MIT
// mesh_domain options (refine/mesher.h): sizing fields, progress reports, remeshing a polyhedral
// surface through SurfaceOracle, and surface_topology on hand-made surfaces.
#include <doctest/doctest.h>

#include <cmath>

#include "tessera/oracles/implicit_oracle.h"
#include "tessera/oracles/surface_oracle.h"
#include "tessera/refine/mesher.h"

using namespace tessera;

TEST_CASE("mesher_options: a facet sizing field bounds every surface ball") {
  const auto oracle = oracles::ImplicitOracle::from_catalog("sphere");
  refine::MeshOptions opt;
  opt.surface_only = true;
  opt.validate = true;
  // Finer towards +z: 0.05 at the north pole, 0.2 at the south pole.
  opt.facet.size_field = [](const Point3& p) { return 0.125 - 0.075 * p.z; };
  const auto r = refine::mesh_domain(oracle, opt);
  CHECK(r.status == refine::MeshStatus::Done);
  CHECK(r.complex_valid);
  CHECK(r.surface_stats.euler_characteristic == 2);
  REQUIRE(r.surface_balls.size() == r.surface.triangles.size());
  int violations = 0, north = 0, south = 0;
  for (std::size_t i = 0; i < r.surface_balls.size(); ++i) {
    const auto& b = r.surface_balls[i];
    if (b.radius > opt.facet.size_field(b.center) * (1 + 1e-12)) ++violations;
    if (b.center.z > 0.5) ++north;
    if (b.center.z < -0.5) ++south;
  }
  CHECK(violations == 0);
  // Same area at both caps, the north one with a ~3x smaller size: many more triangles there.
  CHECK(north > 4 * south);
}

TEST_CASE("mesher_options: progress is reported with growing vertex counts") {
  const auto oracle = oracles::ImplicitOracle::from_catalog("torus");
  refine::MeshOptions opt;
  opt.facet.size = 0.08;
  opt.cell.size = 0.08;
  opt.progress_seconds = 0;  // every step
  std::size_t calls = 0, last = 0;
  bool monotone = true, saw_volume = false;
  opt.progress = [&](const refine::MeshProgress& p) {
    ++calls;
    monotone = monotone && p.vertices >= last;
    last = p.vertices;
    saw_volume = saw_volume || std::string(p.phase) == "volume";
  };
  const auto r = refine::mesh_domain(oracle, opt);
  CHECK(r.status == refine::MeshStatus::Done);
  CHECK(calls > 100);
  CHECK(monotone);
  CHECK(saw_volume);
}

TEST_CASE("mesher_options: remeshing a polyhedral torus keeps its topology") {
  // A polyhedral torus from the implicit one, then remeshed coarser through SurfaceOracle.
  const auto implicit = oracles::ImplicitOracle::from_catalog("torus");
  refine::MeshOptions opt;
  opt.facet.size = 0.06;
  opt.facet.distance = 0.006;
  opt.surface_only = true;
  const auto fine = refine::mesh_domain(implicit, opt);
  REQUIRE(fine.surface_stats.manifold);
  const oracles::SurfaceOracle poly(fine.surface);
  opt.facet.size = 0.12;
  opt.facet.distance = 0.012;
  opt.validate = true;
  const auto r = refine::mesh_domain(poly, opt);
  CHECK(r.status == refine::MeshStatus::Done);
  CHECK(r.triangulation_valid);
  CHECK(r.complex_valid);
  CHECK(r.surface_stats.manifold);
  CHECK(r.surface_stats.oriented);
  CHECK(r.surface_stats.components == 1);
  CHECK(r.surface_stats.euler_characteristic == 0);
  CHECK(r.surface_stats.vertices < fine.surface_stats.vertices);
}

TEST_CASE("mesher_options: surface_topology on a tetrahedron and on broken copies") {
  TriangleSurface s;
  s.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  s.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  auto st = refine::surface_topology(s);
  CHECK(st.manifold);
  CHECK(st.watertight);
  CHECK(st.oriented);
  CHECK(st.components == 1);
  CHECK(st.euler_characteristic == 2);
  CHECK(st.min_facet_angle_deg == doctest::Approx(45.0));
  auto flipped = s;
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  st = refine::surface_topology(flipped);
  CHECK(st.manifold);
  CHECK_FALSE(st.oriented);
  auto open = s;
  open.triangles.pop_back();
  st = refine::surface_topology(open);
  CHECK_FALSE(st.watertight);
  CHECK_FALSE(st.manifold);
  CHECK(st.euler_characteristic == 1);
  // Two tetrahedra sharing only a vertex: watertight, every edge in two triangles, but the
  // shared vertex's link is two circles.
  auto bow = s;
  for (const Point3& p : {Point3{-1, 0, 0}, Point3{0, -1, 0}, Point3{0, 0, -1}}) bow.vertices.push_back(p);
  bow.triangles.push_back({0, 4, 5});
  bow.triangles.push_back({0, 6, 4});
  bow.triangles.push_back({4, 6, 5});
  bow.triangles.push_back({0, 5, 6});
  st = refine::surface_topology(bow);
  CHECK(st.watertight);
  CHECK_FALSE(st.manifold);
  CHECK(st.components == 2);  // components are counted through shared edges
}
