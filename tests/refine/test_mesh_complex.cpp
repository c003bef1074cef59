// SPDX-License-Identifier: MIT
// MeshComplex (refine/mesh_complex.h): the complex follows insert, move and set_weight, the
// released/created facet multisets describe the surface change, and undoing restores.
#include <doctest/doctest.h>

#include <algorithm>
#include <set>
#include <string>

#include "tessera/oracles/implicit_oracle.h"
#include "tessera/refine/mesh_complex.h"
#include "tessera/refine/mesher.h"

using namespace tessera;

namespace {
refine::MeshOptions coarse() {
  refine::MeshOptions o;
  o.facet.size = 0.2;
  o.facet.distance = 0.02;
  o.cell.size = 0.2;
  return o;
}
std::multiset<std::array<Index, 3>> facets(const refine::MeshComplex& mc) {
  std::multiset<std::array<Index, 3>> out;
  for (std::size_t id = 0; id < mc.complex().facet_capacity(); ++id)
    if (mc.complex().facet(Index(id)).alive) out.insert(mc.key(Index(id)).v);
  return out;
}
}  // namespace

TEST_CASE("mesh_complex: refining into a complex gives the same mesh as mesh_domain") {
  const auto oracle = oracles::ImplicitOracle::from_catalog("torus");
  const auto a = refine::mesh_domain(oracle, coarse());
  refine::MeshComplex mc(oracle);
  const auto b = refine::mesh_domain(mc, coarse());
  CHECK(a.volume.tets.size() == b.volume.tets.size());
  CHECK(a.surface.triangles.size() == b.surface.triangles.size());
  CHECK(mc.far_vertices() == 8);
  CHECK_THROWS(refine::mesh_domain(mc, coarse()));  // not empty any more
}

TEST_CASE("mesh_complex: moves report the surface change and moving back restores it") {
  const auto oracle = oracles::ImplicitOracle::from_catalog("sphere");
  refine::MeshComplex mc(oracle, delaunay::Triangulation3::Kind::regular);
  refine::mesh_domain(mc, coarse());
  const auto& dt = mc.triangulation();
  const auto f0 = facets(mc);
  std::size_t changed = 0, moves = 0;
  for (Index v = 0; v < dt.vertex_capacity() && moves < 40; ++v) {
    if (!dt.is_vertex(v) || mc.complex().vertex_kind(v) != refine::VertexKind::Surface) continue;
    const Point3 p = dt.point(v);
    ++moves;
    REQUIRE(mc.move(v, 0.8 * p) == v);  // well inside: its facets usually change
    // before + created == after + released, as multisets (a move in several steps releases
    // and creates the facets of its intermediate cells too).
    const auto f1 = facets(mc);
    std::multiset<std::array<Index, 3>> lhs = f0, rhs = f1;
    for (const auto& k : mc.created_facets()) lhs.insert(k.v);
    for (const auto& k : mc.released_facets()) rhs.insert(k.v);
    CHECK(lhs == rhs);
    // The report says whether the restricted surface changed, as the facets say.
    CHECK(mc.surface_changed() == (f1 != f0));
    changed += mc.surface_changed();
    CHECK(mc.destroyed_cells().size() == mc.destroyed_labels().size());
    CHECK(mc.destroyed_cells().size() == mc.destroyed_vertices().size());
    for (Index c : mc.created_cells()) CHECK(dt.is_cell_alive(c));
    mc.move(v, p);
    CHECK(facets(mc) == f0);
  }
  CHECK(moves == 40);
  // Pulled 0.2 (one element) inward, a vertex can keep all its restricted facets (their dual
  // Voronoi edges still cross the sphere): it happens, rarely (1 of these 40 moves).
  CHECK(changed >= 35);
  // Weights: a small weight on a vertex and back.
  const Index v = mc.far_vertices() + 3;
  mc.set_weight(v, 1e-4);
  mc.set_weight(v, 0);
  CHECK(facets(mc) == f0);
  CHECK(dt.validate());
  std::string msg;
  CHECK_MESSAGE(mc.complex().validate(msg), msg);
}

TEST_CASE("mesh_complex: without history the complex changes the same way, and the history is empty") {
  const auto oracle = oracles::ImplicitOracle::from_catalog("sphere");
  refine::MeshComplex a(oracle), b(oracle);
  refine::mesh_domain(a, coarse());
  refine::mesh_domain(b, coarse());
  CHECK(a.records_history());  // mesh_domain turns it off while refining and restores it
  CHECK(b.records_history());
  b.record_history(false);
  const auto& dt = a.triangulation();
  std::size_t moves = 0;
  for (Index v = 0; v < dt.vertex_capacity() && moves < 20; ++v) {
    if (!dt.is_vertex(v) || a.complex().vertex_kind(v) != refine::VertexKind::Surface) continue;
    ++moves;
    const Point3 p = 0.9 * dt.point(v);
    REQUIRE(a.move(v, p) == v);
    REQUIRE(b.move(v, p) == v);
    CHECK(!a.released_facets().empty());
    CHECK(!a.destroyed_cells().empty());
    CHECK(b.released_facets().empty());
    CHECK(b.created_facets().empty());
    CHECK(b.destroyed_cells().empty());
    CHECK(b.created_cells().empty());
    CHECK(a.changes().new_facets.size() == b.changes().new_facets.size());
    CHECK(a.changes().new_cells == b.changes().new_cells);
    CHECK(facets(a) == facets(b));
  }
  CHECK(moves == 20);
  b.record_history(true);
  const Index v = a.far_vertices() + 5;
  a.move(v, 0.5 * dt.point(v));
  b.move(v, 0.5 * b.triangulation().point(v));
  CHECK(a.released_facets() == b.released_facets());
  CHECK(a.created_facets() == b.created_facets());
  CHECK(a.destroyed_cells() == b.destroyed_cells());
}
