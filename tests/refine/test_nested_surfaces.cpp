// SPDX-License-Identifier: MIT
// Volume meshing of two nested closed triangle surfaces as two labels (NestedSurfaceOracle):
// both labels present, per-label volumes near the exact ones, every interface watertight and
// separating the right labels. The spheres are written to OFF files and read back, as the tool
// does.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "../oracles/sphere_surface.h"
#include "tessera/io/surface.h"
#include "tessera/oracles/nested_surface_oracle.h"
#include "tessera/refine/mesher.h"

using namespace tessera;

namespace {
double scale() {
  const char* s = std::getenv("TESSERA_TEST_SCALE");
  const double v = s ? std::atof(s) : 1.0;
  return v > 0 ? v : 1.0;
}
}  // namespace

TEST_CASE("nested_surfaces: two nested spheres meshed as a shell and a ball") {
  const auto dir = std::filesystem::temp_directory_path() / "tessera_nested_surfaces";
  std::filesystem::create_directories(dir);
  const auto outer_path = (dir / "outer.off").string(), inner_path = (dir / "inner.off").string();
  // Level-4 icospheres (5120 triangles): the polyhedra are within 0.2% of the spheres' volumes.
  io::write_surface(outer_path, test::icosphere({0, 0, 0}, 1.0, 4));
  io::write_surface(inner_path, test::icosphere({0.15, 0, 0}, 0.5, 4));
  const TriangleSurface outer = io::read_surface(outer_path), inner = io::read_surface(inner_path);
  const double v_outer = test::enclosed_volume(outer), v_inner = test::enclosed_volume(inner);
  const oracles::NestedSurfaceOracle oracle({outer, inner});

  refine::MeshOptions o;
  // Size 0.06 at scale 1, 0.13 under sanitizers (scale 0.1).
  const double size = 0.06 / std::cbrt(std::min(scale(), 4.0));
  o.facet.size = size;
  o.facet.distance = size / 10;
  o.cell.size = size;
  o.validate = true;
  o.budget.max_seconds = 120;
  const auto r = refine::mesh_domain(oracle, o);
  INFO(r.validation_message);
  REQUIRE(r.status == refine::MeshStatus::Done);
  CHECK(r.triangulation_valid);
  CHECK(r.complex_valid);
  CHECK(r.surface_stats.components == 2);
  CHECK(r.surface_stats.euler_characteristic == 4);
  CHECK(r.surface_stats.manifold);
  CHECK(r.surface_stats.oriented);

  // Per-label volumes vs the exact polyhedral shell and ball (and the spheres, looser).
  std::map<int, double> vol;
  const TetMesh& m = r.volume;
  for (std::size_t i = 0; i < m.tets.size(); ++i) {
    const auto& t = m.tets[i];
    const Point3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]], &d = m.vertices[t[3]];
    vol[m.tet_labels[i]] += dot(b - a, cross(c - a, d - a)) / 6;
  }
  REQUIRE(vol.size() == 2);
  REQUIRE(vol.count(1));
  REQUIRE(vol.count(2));
  MESSAGE("shell " << vol[1] << " (polyhedral " << v_outer - v_inner << "), ball " << vol[2]
                   << " (polyhedral " << v_inner << "), " << m.tets.size() << " cells");
  // Inscribed facets lose about area * distance / 2 (see test_volume_integrals.cpp): for the
  // ball 3 size / 2 * 0.1 * (3 / 0.5) ~ 0.15 size relative when facets are as large as allowed
  // (measured 2.2% at size 0.1); bound 0.3 size, plus 0.5% against the true spheres.
  const double tol = 0.3 * size;
  CHECK(vol[1] == doctest::Approx(v_outer - v_inner).epsilon(tol));
  CHECK(vol[2] == doctest::Approx(v_inner).epsilon(tol));
  const double exact_ball = 4.0 / 3.0 * M_PI * 0.125, exact_shell = 4.0 / 3.0 * M_PI - exact_ball;
  CHECK(vol[1] == doctest::Approx(exact_shell).epsilon(tol + 0.005));
  CHECK(vol[2] == doctest::Approx(exact_ball).epsilon(tol + 0.005));

  // Interfaces: patch 0 (the outer surface) separates label 1 from the outside, patch 1 (the
  // inner one) label 1 from label 2; each patch is a closed surface (every edge in exactly two
  // of its triangles).
  std::map<std::array<Index, 3>, std::vector<int>> sides;
  for (std::size_t i = 0; i < m.tets.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      std::array<Index, 3> f;
      int j = 0;
      for (int l = 0; l < 4; ++l)
        if (l != k) f[j++] = m.tets[i][l];
      std::sort(f.begin(), f.end());
      sides[f].push_back(m.tet_labels[i]);
    }
  REQUIRE(m.triangle_patches.size() == m.triangles.size());
  int wrong = 0;
  std::map<int, std::map<std::pair<Index, Index>, int>> edges;  // patch -> edge -> count
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    auto f = m.triangles[i];
    const int patch = m.triangle_patches[i];
    for (int k = 0; k < 3; ++k) {
      const Index a = f[k], b = f[(k + 1) % 3];
      ++edges[patch][{std::min(a, b), std::max(a, b)}];
    }
    std::sort(f.begin(), f.end());
    auto labels = sides[f];
    std::sort(labels.begin(), labels.end());
    const std::vector<int> expect = patch == 0 ? std::vector<int>{1} : std::vector<int>{1, 2};
    if (patch > 1 || labels != expect) ++wrong;
  }
  CHECK(wrong == 0);
  REQUIRE(edges.size() == 2);
  for (const auto& [patch, e] : edges) {
    CAPTURE(patch);
    int open = 0;
    for (const auto& [edge, count] : e) open += count != 2;
    CHECK(open == 0);
  }
  // No label-0 cell inside the outer surface: the mesh fills it (volumes above), and no cell of
  // label 2 outside the inner surface (its circumcentre label is the oracle's, by construction).
  std::filesystem::remove_all(dir);
}
