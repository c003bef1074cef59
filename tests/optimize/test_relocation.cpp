// SPDX-License-Identifier: MIT
// The Relocator (optimize/relocation.h): vertex roles, refused moves are undone exactly, the
// surface rule, and the quality rules.
#include "optimize_test_support.h"

#include <map>
#include <set>

#include "tessera/optimize/relocation.h"

using namespace optimize_test;

namespace {
std::set<std::array<Index, 4>> cell_set(const delaunay::Triangulation3& dt) {
  std::set<std::array<Index, 4>> out;
  dt.for_each_finite_cell([&](Index c) {
    std::array<Index, 4> t{dt.vertex(c, 0), dt.vertex(c, 1), dt.vertex(c, 2), dt.vertex(c, 3)};
    std::sort(t.begin(), t.end());
    out.insert(t);
  });
  return out;
}
std::set<std::array<Index, 3>> facet_set(const refine::MeshComplex& mc) {
  std::set<std::array<Index, 3>> out;
  for (std::size_t id = 0; id < mc.complex().facet_capacity(); ++id)
    if (mc.complex().facet(Index(id)).alive) out.insert(mc.key(Index(id)).v);
  return out;
}
}  // namespace

TEST_CASE("relocation: roles follow the vertex kinds and the restricted facets") {
  Fixture f("sphere", 0.15, false);
  optimize::Relocator r(*f.mc);
  const auto& dt = f.mc->triangulation();
  std::size_t interior = 0, surface = 0;
  for (Index v = 0; v < dt.vertex_capacity(); ++v) {
    if (!dt.is_vertex(v)) continue;
    const auto kind = f.mc->complex().vertex_kind(v);
    const auto role = r.role(v);
    if (kind == refine::VertexKind::Far) CHECK(role == optimize::VertexRole::Fixed);
    if (role == optimize::VertexRole::Surface) {
      ++surface;
      CHECK(kind == refine::VertexKind::Surface);
      CHECK(std::abs(norm(dt.point(v)) - 1) < 1e-5);  // on the unit sphere
      const auto n = r.surface_normal(v);
      REQUIRE(n);
      CHECK(dot(*n, dt.point(v)) > 0.9);  // outward, close to the radial direction
    }
    if (role == optimize::VertexRole::Interior) {
      ++interior;
      CHECK(kind == refine::VertexKind::Volume);
    }
  }
  CHECK(interior > 0);
  CHECK(surface > 0);
}

TEST_CASE("relocation: a refused move is undone exactly; the surface rule refuses leaving the surface") {
  Fixture f("sphere", 0.15, false);
  optimize::Relocator r(*f.mc);
  const auto& dt = f.mc->triangulation();
  std::size_t refused = 0;
  for (Index v = 0; v < dt.vertex_capacity() && refused < 10; ++v) {
    if (!dt.is_vertex(v) || r.role(v) != optimize::VertexRole::Surface) continue;
    // Pull a surface vertex a third of its shortest edge inward: its restricted facets lose
    // their vertex on the surface; the Relocator must refuse and restore the same cells.
    const auto cells0 = cell_set(dt);
    const auto facets0 = facet_set(*f.mc);
    const Point3 p = dt.point(v);
    const double h = r.shortest_edge(v);
    const std::size_t surface_refusals = r.counters.refused_surface;
    if (r.try_move(v, p - (0.33 * h) * (*r.surface_normal(v)), {optimize::Acceptance::Mode::not_below, 0}))
      continue;  // kept: a move that left the surface as it was (possible, rare)
    ++refused;
    CHECK(r.counters.refused_surface == surface_refusals + 1);
    CHECK(dt.point(v) == p);
    CHECK(cell_set(dt) == cells0);
    CHECK(facet_set(*f.mc) == facets0);
  }
  CHECK(refused == 10);
  CHECK(dt.validate());
  std::string msg;
  CHECK_MESSAGE(f.mc->complex().validate(msg), msg);
}

TEST_CASE("relocation: the improve rule refuses any move that does not raise the region minimum") {
  // The region of a move is what it changed: the labelled cells that are gone or new (as vertex
  // sets) and those incident to the moved vertex (same vertices, new shape). Computed here from
  // the cells before and after, independently of the Relocator's bookkeeping.
  Fixture f("sphere", 0.15, false);
  optimize::Relocator r(*f.mc);
  const auto& dt = f.mc->triangulation();
  auto shapes = [&] {
    std::map<std::array<Index, 4>, double> m;  // labelled cell -> smallest dihedral angle
    dt.for_each_finite_cell([&](Index c) {
      if (f.mc->complex().label(c) == 0) return;
      std::array<Index, 4> t{dt.vertex(c, 0), dt.vertex(c, 1), dt.vertex(c, 2), dt.vertex(c, 3)};
      std::sort(t.begin(), t.end());  // the angles of the sorted tuple: independent of the cell
      const auto a = optimize::dihedral_angles_deg(dt.point(t[0]), dt.point(t[1]), dt.point(t[2]),
                                                   dt.point(t[3]));
      m[t] = *std::min_element(a.begin(), a.end());
    });
    return m;
  };
  auto region_min = [](const auto& mine, const auto& other, Index v) {
    double m = 180;
    for (const auto& [t, angle] : mine)
      if (!other.count(t) || std::find(t.begin(), t.end(), v) != t.end()) m = std::min(m, angle);
    return m;
  };
  int kept = 0, tried = 0, wider = 0;
  for (Index v = 0; v < dt.vertex_capacity() && tried < 200; ++v) {
    if (!dt.is_vertex(v) || r.role(v) != optimize::VertexRole::Interior) continue;
    ++tried;
    const auto cells0 = shapes();
    const double star_before = r.star_min_dihedral(v);
    double after = 0;
    const Point3 p = dt.point(v);
    if (r.try_move(v, p + Point3{0.01, -0.007, 0.004}, {optimize::Acceptance::Mode::improve, 0}, &after)) {
      ++kept;
      const auto cells1 = shapes();
      const double region_before = region_min(cells0, cells1, v);
      const double region_after = region_min(cells1, cells0, v);
      CHECK(region_after > region_before);
      CHECK(after == doctest::Approx(region_after).epsilon(1e-9));  // the Relocator's own region minimum
      // A move can destroy cells beyond the star of v, so the region's old minimum may be
      // below the star's (then a kept move may leave the star's minimum lower than before).
      wider += region_before < star_before;
    } else {
      CHECK(dt.point(v) == p);
      CHECK(shapes() == cells0);
    }
  }
  CHECK(tried == 200);
  CHECK(kept > 0);
  CHECK(kept < tried);
  CHECK(dt.validate());
  MESSAGE("improve rule: " << kept << " of " << tried << " moves kept, " << wider
                           << " with a region wider than the star's minimum");
}

TEST_CASE("relocation: without surface flips the surface triangles stay identical") {
  Fixture f("torus", 0.1, true);
  const auto before = facet_set(*f.mc);
  optimize::Relocator r(*f.mc);
  r.allow_surface_flips = false;
  const double m0 = r.global_min_dihedral();
  optimize::OdtOptions odt;
  odt.sweep.max_iterations = 3;
  const auto a = optimize::odt(r, odt);
  const auto b = optimize::perturb(r);
  const auto c = optimize::exude(r);
  CHECK(facet_set(*f.mc) == before);
  CHECK(a.counters.accepted > 0);
  CHECK(b.counters.accepted > 0);
  CHECK(r.global_min_dihedral() >= m0);
  CHECK(c.min_dihedral_after >= b.min_dihedral_after);
  CHECK(f.mc->triangulation().validate());
  std::string msg;
  CHECK_MESSAGE(f.mc->complex().validate(msg), msg);
}
