// SPDX-License-Identifier: MIT
// Regression fixtures of the mesher, each named after what broke.
#include <doctest/doctest.h>

#include <cmath>

#include "tessera/common/error.h"
#include "tessera/oracles/surface_oracle.h"
#include "tessera/refine/mesher.h"

using namespace tessera;

namespace {
// [-0.5, 0.5]^3 as 12 outward triangles (the OFF file that caught the cube bugs).
TriangleSurface axis_aligned_cube() {
  TriangleSurface cube;
  for (int i = 0; i < 8; ++i)
    cube.vertices.push_back({(i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5});
  cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return cube;
}
}  // namespace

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

// Caught two bugs on an axis-aligned cube (OFF, 12 triangles): a plain-double circumcenter of a
// nearly flat cell mislabelled it (missed crossings, runaway refinement), and, once the
// surface oracle's inside ray left through the nearest face of the bounding box, every
// circumcenter lying exactly on a face was labelled outside and the mesh came out empty.
TEST_CASE("mesher regressions: axis-aligned cube (boundary points, flat cells)") {
  const TriangleSurface cube = axis_aligned_cube();
  const oracles::SurfaceOracle oracle(cube);
  CHECK(oracle.label({0, 0, 0.5}) == 1);  // on a face: the closed inside
  CHECK(oracle.label({0.5, 0.5, 0}) == 1);
  CHECK(oracle.label({0, 0, 0.5000001}) == 0);
  refine::MeshOptions opt;
  opt.facet.size = 0.1;
  opt.facet.distance = 0.01;
  opt.surface_only = true;
  opt.budget.max_seconds = 30;
  const auto s = refine::mesh_domain(oracle, opt);
  CHECK(s.status == refine::MeshStatus::Done);
  CHECK(s.surface_stats.euler_characteristic == 2);
  CHECK(s.surface_stats.manifold);
  opt.surface_only = false;
  opt.facet.size = 0.2;
  opt.facet.distance = 0.02;
  opt.cell.size = 0.2;
  opt.validate = true;
  const auto v = refine::mesh_domain(oracle, opt);
  CHECK(v.status == refine::MeshStatus::Done);
  CHECK(v.triangulation_valid);
  CHECK(v.complex_valid);
  CHECK(v.surface_stats.euler_characteristic == 2);
  CHECK(v.volume_measure == doctest::Approx(1.0).epsilon(0.01));
}

// Caught on the same cube at facet sizes 0.05 and 0.04 (0.1 and 0.2 were fine): samples one ulp
// inside its faces and beside its edges (a + t (b - a) in the oracle, facet and cell centers
// rounded off the exact double) made the restricted Delaunay triangulation collapse into facets
// of radius 1e-16: 10^4 vertices and a non-manifold surface reported done at 0.05 surface-only,
// 1.2 M vertices in the time budget for the volume. Now: the expected sample (about
// area / (s^2 sqrt 3 / 4 ... ) vertices), manifold, and the volume of the cube.
TEST_CASE("mesher regression: axis_aligned_cube_ulp_off_face_samples") {
  const TriangleSurface cube = axis_aligned_cube();
  const oracles::SurfaceOracle oracle(cube);
  for (const double s : {0.05, 0.04}) {
    CAPTURE(s);
    refine::MeshOptions opt;
    opt.facet.size = s;
    opt.facet.distance = s / 10;
    opt.surface_only = true;
    opt.budget.max_seconds = 60;
    opt.budget.max_vertices = 20000;
    const auto r = refine::mesh_domain(oracle, opt);
    CHECK(r.status == refine::MeshStatus::Done);
    CHECK(r.surface_stats.manifold);
    CHECK(r.surface_stats.watertight);
    CHECK(r.surface_stats.euler_characteristic == 2);
    CHECK(r.surface_stats.min_facet_angle_deg >= 30.0 - 1e-9);
    // Facets of circumradius <= s on area 6: at least 6 / (3 sqrt3 / 4 s^2) triangles, and a
    // few times that with the size criterion's grid-like sampling; not 10^4 vertices.
    const double lower = 6.0 / (3 * std::sqrt(3.0) / 4 * s * s) / 2;
    CHECK(double(r.surface.vertices.size()) > lower);
    CHECK(double(r.surface.vertices.size()) < 8 * lower);
  }
  refine::MeshOptions opt;
  opt.facet.size = 0.05;
  opt.facet.distance = 0.005;
  opt.cell.size = 0.05;
  opt.validate = true;
  opt.budget.max_seconds = 60;
  opt.budget.max_vertices = 100000;
  const auto v = refine::mesh_domain(oracle, opt);
  CHECK(v.status == refine::MeshStatus::Done);
  CHECK(v.triangulation_valid);
  CHECK(v.complex_valid);
  CHECK(v.surface_stats.manifold);
  CHECK(v.surface_stats.euler_characteristic == 2);
  CHECK(v.missed_crossings == 0);
  CHECK(v.volume_measure == doctest::Approx(1.0).epsilon(1e-9));
}

TEST_CASE("mesher regression: octahedron_scaled_beyond_double_range") {
  // Caught bug: the octahedron scaled by 2^k meshed identically for |k| <= 125 and then silently
  // wrong (other vertex counts, minimum dihedral 90 or 0 degrees at 2^135 and 2^-130), failed an
  // assertion (2^-180) or gave a "done" mesh of 4 cells and no surface (2^260). Such a domain
  // is refused; inside the range a power-of-two scale gives the same mesh.
  auto octahedron = [](double s) {
    TriangleSurface o;
    o.vertices = {{s, 0, 0}, {-s, 0, 0}, {0, s, 0}, {0, -s, 0}, {0, 0, s}, {0, 0, -s}};
    o.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    return o;
  };
  auto mesh = [&](double s) {
    const oracles::SurfaceOracle oracle(octahedron(s));
    refine::MeshOptions opt;
    opt.facet.size = 0.3 * s;
    opt.facet.distance = 0.03 * s;
    opt.cell.size = 0.3 * s;
    return refine::mesh_domain(oracle, opt);
  };
  const auto unit = mesh(1);
  for (const double s : {0x1p-90, 0x1p90}) {
    const auto r = mesh(s);
    CHECK(r.volume.vertices.size() == unit.volume.vertices.size());
    CHECK(r.volume.tets == unit.volume.tets);
  }
  for (const double s : {0x1p-110, 0x1p110, 0x1p-1000, 1e300}) {
    INFO("scale " << s);
    CHECK_THROWS_WITH_AS(mesh(s), doctest::Contains("outside the supported scale"), InvalidInput);
  }
}
