// SPDX-License-Identifier: MIT
// Surface meshing by Delaunay refinement (refine/mesher.h): topology on the implicit catalog,
// geometric guarantees of the criteria, sampling density. Sizes scale with TESSERA_TEST_SCALE
// (default 1: small meshes that run in a few seconds under sanitizers).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "tessera/common/error.h"
#include "tessera/oracles/implicit_oracle.h"
#include "tessera/refine/mesher.h"

using namespace tessera;

namespace {
double scale() {
  const char* s = std::getenv("TESSERA_TEST_SCALE");
  const double v = s ? std::atof(s) : 1.0;
  return v > 1 ? v : 1.0;  // never coarser than the defaults (topology needs them)
}

refine::MeshOptions surface_options(double size) {
  refine::MeshOptions o;
  o.facet.angle_deg = 30;
  o.facet.size = size;
  o.facet.distance = size / 10;
  o.surface_only = true;
  o.validate = true;
  o.budget.max_seconds = 120;
  return o;
}

void check_closed_manifold(const refine::MeshResult& r) {
  CHECK(r.status == refine::MeshStatus::Done);
  CHECK(r.triangulation_valid);
  CHECK(r.complex_valid);
  INFO(r.validation_message);
  CHECK(r.surface_stats.manifold);
  CHECK(r.surface_stats.watertight);
  CHECK(r.surface_stats.oriented);
  CHECK(r.missed_crossings == 0);
}

// Signed volume enclosed by an oriented closed surface (divergence theorem).
double enclosed_volume(const TriangleSurface& s) {
  double v = 0;
  for (const auto& t : s.triangles)
    v += dot(s.vertices[t[0]], cross(s.vertices[t[1]], s.vertices[t[2]])) / 6.0;
  return v;
}
}  // namespace

TEST_CASE("surface_mesher: catalog topology (sphere, ellipsoid, torus, tangle, genus2, two-spheres)") {
  struct Case {
    const char* name;
    int components;
    long euler;
  };
  const Case cases[] = {{"sphere", 1, 2},  {"ellipsoid", 1, 2}, {"torus", 1, 0},
                        {"tangle", 1, -8}, {"genus2", 1, -2},   {"two-spheres", 2, 4}};
  const double size = 0.1 / std::sqrt(scale());
  for (const Case& c : cases) {
    const std::string name = c.name;
    CAPTURE(name);
    const auto oracle = oracles::ImplicitOracle::from_catalog(c.name);
    const auto r = refine::mesh_domain(oracle, surface_options(size));
    check_closed_manifold(r);
    CHECK(r.surface_stats.components == c.components);
    CHECK(r.surface_stats.euler_characteristic == c.euler);
    // Outward orientation: the enclosed volume is positive.
    CHECK(enclosed_volume(r.surface) > 0);
  }
}

TEST_CASE("surface_mesher: a torus given as an expression") {
  oracles::ImplicitOptions io;
  io.bounding_sphere = {{0, 0, 0}, 1.5};
  const auto oracle = oracles::ImplicitOracle::from_expression("(sqrt(x^2+y^2)-0.8)^2+z^2-0.0625", io);
  const auto r = refine::mesh_domain(oracle, surface_options(0.1 / std::sqrt(scale())));
  check_closed_manifold(r);
  CHECK(r.surface_stats.components == 1);
  CHECK(r.surface_stats.euler_characteristic == 0);
  // Volume of the torus 2 pi^2 R r^2, up to the discretization.
  const double exact = 2 * M_PI * M_PI * 0.8 * 0.0625;
  CHECK(enclosed_volume(r.surface) == doctest::Approx(exact).epsilon(0.03));
}

TEST_CASE("surface_mesher: vertices on the surface, facet distance and angle bounds hold") {
  const double size = 0.08 / std::sqrt(scale());
  for (const std::string name : {"torus", "genus2"}) {
    CAPTURE(name);
    const auto oracle = oracles::ImplicitOracle::from_catalog(name);
    const auto opt = surface_options(size);
    const auto r = refine::mesh_domain(oracle, opt);
    check_closed_manifold(r);
    const double acc = oracle.accuracy();
    // Every vertex is within the oracle's accuracy of a sign change of f.
    int off = 0;
    for (const Point3& p : r.surface.vertices) {
      const auto n = oracle.normal(p);
      REQUIRE(n.has_value());
      if (oracle.label(p - 2 * acc * *n) == oracle.label(p + 2 * acc * *n)) ++off;
    }
    CHECK(off == 0);
    // Every facet: min angle >= the bound (all vertices are on the surface); its circumcenter is
    // within the distance bound of the surface along the facet normal; r_f within the size bound.
    REQUIRE(r.surface_balls.size() == r.surface.triangles.size());
    int far_centers = 0, big = 0;
    for (std::size_t i = 0; i < r.surface.triangles.size(); ++i) {
      const auto& t = r.surface.triangles[i];
      const Point3 &a = r.surface.vertices[t[0]], &b = r.surface.vertices[t[1]], &c = r.surface.vertices[t[2]];
      const Point3 ba = b - a, ca = c - a, n = cross(ba, ca);
      const Point3 cc = a + (0.5 / squared_norm(n)) * (squared_norm(ba) * cross(ca, n) + squared_norm(ca) * cross(n, ba));
      const Point3 u = (1.0 / norm(n)) * n;
      const double d = opt.facet.distance * (1 + 1e-9) + 2 * acc;
      if (!oracle.intersect(cc, cc + d * u) && !oracle.intersect(cc, cc - d * u)) ++far_centers;
      if (r.surface_balls[i].radius > opt.facet.size * (1 + 1e-12)) ++big;
      if (std::abs(distance(r.surface_balls[i].center, a) - r.surface_balls[i].radius) > 1e-9) ++big;
    }
    CHECK(far_centers == 0);
    CHECK(big == 0);
    CHECK(r.surface_stats.min_facet_angle_deg >= opt.facet.angle_deg - 1e-9);
    CHECK(r.surface_stats.max_center_distance <= opt.facet.distance * (1 + 1e-9));
    // The centroid's distance is not bounded by the criterion (it bounds the circumcenter's),
    // but it is of the same order.
    CHECK(r.surface_stats.max_surface_distance <= 2 * opt.facet.distance);
  }
}

TEST_CASE("surface_mesher: halving the facet size multiplies the vertex count by about 4") {
  const auto oracle = oracles::ImplicitOracle::from_catalog("sphere");
  auto opt = surface_options(0.2 / std::sqrt(scale()));
  opt.facet.distance = 0;  // size-driven only
  const auto coarse = refine::mesh_domain(oracle, opt);
  opt.facet.size /= 2;
  const auto fine = refine::mesh_domain(oracle, opt);
  check_closed_manifold(coarse);
  check_closed_manifold(fine);
  const double ratio = double(fine.surface_stats.vertices) / double(coarse.surface_stats.vertices);
  CAPTURE(coarse.surface_stats.vertices);
  CAPTURE(fine.surface_stats.vertices);
  CHECK(ratio > 3.2);
  CHECK(ratio < 4.8);
}

TEST_CASE("surface_mesher: budgets stop the refinement and say so") {
  const auto oracle = oracles::ImplicitOracle::from_catalog("torus");
  auto opt = surface_options(0.01);
  opt.validate = false;
  opt.budget.max_vertices = 300;
  const auto r = refine::mesh_domain(oracle, opt);
  CHECK(r.status == refine::MeshStatus::VertexBudget);
  CHECK(std::string(refine::to_string(r.status)) == "vertex budget");
  CHECK(r.surface_vertices_inserted <= 301);
  opt.budget.max_vertices = 50'000'000;
  opt.budget.max_seconds = 0.05;
  const auto t = refine::mesh_domain(oracle, opt);
  CHECK(t.status == refine::MeshStatus::TimeBudget);
  CHECK(std::string(refine::to_string(t.status)) == "time budget");
  CHECK(std::string(refine::to_string(refine::MeshStatus::Done)) == "done");
  CHECK(std::string(refine::to_string(refine::MeshStatus::NotManifold)) == "not manifold");
}

TEST_CASE("surface_mesher: invalid criteria are rejected") {
  const auto oracle = oracles::ImplicitOracle::from_catalog("sphere");
  auto opt = surface_options(0.1);
  opt.facet.angle_deg = 75;
  CHECK_THROWS_AS(refine::mesh_domain(oracle, opt), InvalidInput);
  opt.facet.angle_deg = 30;
  opt.facet.size = -1;
  CHECK_THROWS_AS(refine::mesh_domain(oracle, opt), InvalidInput);
}
