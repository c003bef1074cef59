// SPDX-License-Identifier: MIT
// Mesh optimizers (optimize/optimizer.h): each pass alone never lowers the minimum dihedral
// angle, never inverts a cell, keeps the restricted surface identical and the triangulation
// valid; the full sequence odt,perturb,exude reaches the angle bounds.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "tessera/common/error.h"
#include "tessera/oracles/implicit_oracle.h"
#include "tessera/optimize/optimizer.h"
#include "tessera/optimize/quality.h"
#include "tessera/refine/mesh_complex.h"
#include "tessera/refine/mesher.h"

using namespace tessera;

namespace {

refine::MeshOptions options(double size) {
  refine::MeshOptions o;
  o.facet.angle_deg = 30;
  o.facet.size = size;
  o.facet.distance = size / 10;
  o.cell.radius_edge_ratio = 2;
  o.cell.size = size;
  o.budget.max_seconds = 120;
  return o;
}

struct Outcome {
  optimize::OptimizeReport report;
  optimize::QualityReport before, after;
  bool valid = false, complex_valid = false;
  refine::SurfaceStats surface_before, surface_after;
};

Outcome run(const char* name, double size, const std::string& list) {
  const auto oracle = oracles::ImplicitOracle::from_catalog(name);
  const auto seq = optimize::parse_optimizers(list);
  refine::MeshComplex mc(oracle, optimize::needs_regular(seq) ? delaunay::Triangulation3::Kind::regular
                                                              : delaunay::Triangulation3::Kind::delaunay);
  const refine::MeshOptions mo = options(size);
  refine::MeshResult res = refine::mesh_domain(mc, mo);
  REQUIRE(res.status == refine::MeshStatus::Done);
  Outcome out;
  out.before = optimize::mesh_quality(res.volume);
  out.surface_before = res.surface_stats;
  optimize::OptimizeOptions oo;
  oo.sequence = seq;
  out.report = optimize::optimize_mesh(mc, oo);
  refine::MeshOptions check = mo;
  check.validate = true;
  refine::extract_result(mc, check, res);
  out.valid = res.triangulation_valid;
  out.complex_valid = res.complex_valid;
  out.after = optimize::mesh_quality(res.volume);
  out.surface_after = res.surface_stats;
  std::printf("%-8s %-20s min dihedral %6.2f -> %6.2f, max %6.2f -> %6.2f, <15deg %zu -> %zu, "
              "volume %.6f -> %.6f, %.2f s\n",
              name, list.c_str(), out.before.min_dihedral_deg, out.after.min_dihedral_deg,
              out.before.max_dihedral_deg, out.after.max_dihedral_deg, out.before.cells_below_15deg,
              out.after.cells_below_15deg, out.before.volume, out.after.volume, out.report.seconds);
  for (const auto& p : out.report.passes)
    std::printf("   %-8s %zu it, %.2f s, %.2f -> %.2f, tried %zu accepted %zu (surface %zu quality %zu "
                "projection %zu lost %zu), %s\n",
                p.name.c_str(), p.iterations, p.seconds, p.min_dihedral_before, p.min_dihedral_after,
                p.counters.tried, p.counters.accepted, p.counters.refused_surface,
                p.counters.refused_quality, p.counters.refused_projection, p.counters.refused_lost,
                p.stop.c_str());
  return out;
}

void check_safe(const Outcome& o) {
  CHECK(o.valid);
  CHECK(o.complex_valid);
  // The surface may be re-triangulated locally (relocation.h) but keeps its topology, its
  // triangle count, its vertices, and the facet-angle criterion (30 degrees).
  CHECK(o.surface_after.facets == o.surface_before.facets);
  CHECK(o.surface_after.vertices == o.surface_before.vertices);
  CHECK(o.surface_after.components == o.surface_before.components);
  CHECK(o.surface_after.watertight);
  CHECK(o.surface_after.oriented);
  CHECK(o.surface_after.min_facet_angle_deg >= std::min(o.surface_before.min_facet_angle_deg, 30.0));
  CHECK(o.after.inverted_cells == 0);
  CHECK(o.after.min_dihedral_deg >= o.before.min_dihedral_deg);
  CHECK(o.surface_after.euler_characteristic == o.surface_before.euler_characteristic);
  CHECK(o.surface_after.manifold);
  CHECK(std::abs(o.after.volume - o.before.volume) < 1e-3 * o.before.volume);
}

}  // namespace

TEST_CASE("optimizer: without surface flips every pass keeps the surface triangles identical") {
  const auto oracle = oracles::ImplicitOracle::from_catalog("torus");
  refine::MeshComplex mc(oracle, delaunay::Triangulation3::Kind::regular);
  refine::mesh_domain(mc, options(0.1));
  auto triangles = [&] {
    std::set<std::array<Index, 3>> out;
    const auto& rc = mc.complex();
    for (std::size_t id = 0; id < rc.facet_capacity(); ++id)
      if (rc.facet(Index(id)).alive) out.insert(mc.key(Index(id)).v);
    return out;
  };
  const auto before = triangles();
  optimize::Relocator r(mc);
  r.allow_surface_flips = false;
  const double m0 = r.global_min_dihedral();
  optimize::OdtOptions odt;
  odt.sweep.max_iterations = 3;
  const auto a = optimize::odt(r, odt);
  const auto b = optimize::perturb(r);
  const auto c = optimize::exude(r);
  CHECK(triangles() == before);
  CHECK(a.counters.accepted > 0);
  CHECK(b.counters.accepted > 0);
  CHECK(r.global_min_dihedral() >= m0);
  CHECK(c.min_dihedral_after >= b.min_dihedral_after);
  CHECK(mc.triangulation().validate());
  std::string msg;
  CHECK_MESSAGE(mc.complex().validate(msg), msg);
}

TEST_CASE("optimizer: parse_optimizers keeps the canonical order and rejects bad names") {
  const auto s = optimize::parse_optimizers("exude,odt");
  REQUIRE(s.size() == 2);
  CHECK(s[0] == optimize::Optimizer::odt);
  CHECK(s[1] == optimize::Optimizer::exude);
  CHECK_THROWS_AS(optimize::parse_optimizers("odt,smooth"), InvalidInput);
  CHECK_THROWS_AS(optimize::parse_optimizers("odt,odt"), InvalidInput);
  CHECK_THROWS_AS(optimize::parse_optimizers(""), InvalidInput);
}

TEST_CASE("optimizer: each pass alone is safe and does not lower the minimum dihedral angle") {
  for (const char* list : {"odt", "lloyd", "perturb", "exude"}) check_safe(run("sphere", 0.1, list));
}

// The bounds: after odt,perturb,exude at cell size 0.05 no dihedral angle below 15 or
// above 165 degrees. Under TESSERA_TEST_SCALE < 1 (the sanitizer stage) only the sphere at a
// coarser size runs, with the safety checks.
TEST_CASE("optimizer: odt,perturb,exude on sphere, torus and tangle reach 15..165 degrees") {
  const char* s = std::getenv("TESSERA_TEST_SCALE");
  const bool small = s && std::atof(s) < 1;
  for (const char* name : {"sphere", "torus", "tangle"}) {
    if (small && std::string(name) != "sphere") continue;
    const Outcome o = run(name, small ? 0.1 : 0.05, "odt,perturb,exude");
    check_safe(o);
    if (small) continue;
    CHECK(o.after.min_dihedral_deg >= 15.0);
    CHECK(o.after.max_dihedral_deg <= 165.0);
  }
}
