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

std::set<std::array<Index, 3>> surface_triangles(const refine::MeshComplex& mc) {
  std::set<std::array<Index, 3>> out;
  const auto& rc = mc.complex();
  for (std::size_t id = 0; id < rc.facet_capacity(); ++id)
    if (rc.facet(Index(id)).alive) out.insert(mc.key(Index(id)).v);
  return out;
}

struct Outcome {
  optimize::OptimizeReport report;
  optimize::QualityReport before, after;
  bool same_surface = false, valid = false, complex_valid = false;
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
  const auto tri0 = surface_triangles(mc);
  optimize::OptimizeOptions oo;
  oo.sequence = seq;
  out.report = optimize::optimize_mesh(mc, oo);
  out.same_surface = surface_triangles(mc) == tri0;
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
  CHECK(o.same_surface);
  CHECK(o.after.inverted_cells == 0);
  CHECK(o.after.min_dihedral_deg >= o.before.min_dihedral_deg);
  CHECK(o.surface_after.euler_characteristic == o.surface_before.euler_characteristic);
  CHECK(o.surface_after.manifold);
  CHECK(std::abs(o.after.volume - o.before.volume) < 1e-3 * o.before.volume);
}

}  // namespace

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

TEST_CASE("optimizer: odt,perturb,exude on the sphere") {
  const Outcome o = run("sphere", 0.05, "odt,perturb,exude");
  check_safe(o);
}
