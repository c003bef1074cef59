// SPDX-License-Identifier: MIT
// Volume meshing by Delaunay refinement (Oudot-Rineau-Yvinec; refine/mesher.h): volume accuracy,
// orientation, cell criteria away from surface balls, and agreement of the tet complex's
// boundary with the restricted Delaunay surface. TESSERA_TEST_SCALE >= 2 runs the
// release-scale cases.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string>

#include "tessera/common/error.h"
#include "tessera/kernel/predicates.h"
#include "tessera/oracles/implicit_oracle.h"
#include "tessera/oracles/surface_oracle.h"
#include "tessera/refine/mesher.h"
#include "tessera/refine/restricted_complex.h"

using namespace tessera;

namespace {
double scale() {
  const char* s = std::getenv("TESSERA_TEST_SCALE");
  const double v = s ? std::atof(s) : 1.0;
  return v > 1 ? v : 1.0;  // never coarser than the defaults (topology needs them)
}

refine::MeshOptions volume_options(double size) {
  refine::MeshOptions o;
  o.facet.angle_deg = 30;
  o.facet.size = size;
  o.facet.distance = size / 10;
  o.cell.radius_edge_ratio = 2;
  o.cell.size = size;
  o.validate = true;
  o.budget.max_seconds = 300;
  return o;
}

using Tri = std::array<Index, 3>;
Tri sorted(Tri t) {
  std::sort(t.begin(), t.end());
  return t;
}

// Facets of the tet complex that are not shared by two tets of the same label.
std::set<Tri> complex_boundary(const TetMesh& m) {
  std::map<Tri, std::vector<int>> seen;
  for (std::size_t i = 0; i < m.tets.size(); ++i) {
    const auto& t = m.tets[i];
    for (int k = 0; k < 4; ++k) {
      Tri f;
      int j = 0;
      for (int l = 0; l < 4; ++l)
        if (l != k) f[j++] = t[l];
      seen[sorted(f)].push_back(m.tet_labels[i]);
    }
  }
  std::set<Tri> out;
  for (const auto& [f, labels] : seen)
    if (labels.size() == 1 || labels[0] != labels[1]) out.insert(f);
  return out;
}

void check_volume_mesh(const refine::MeshResult& r, const refine::MeshOptions& opt) {
  INFO(r.validation_message);
  CHECK(r.status == refine::MeshStatus::Done);
  CHECK(r.triangulation_valid);
  CHECK(r.complex_valid);
  const TetMesh& m = r.volume;
  REQUIRE(!m.tets.empty());
  REQUIRE(m.tet_labels.size() == m.tets.size());
  REQUIRE(m.triangle_patches.size() == m.triangles.size());
  // Positive orientation (exact predicate) and labels.
  int negative = 0, unlabeled = 0;
  for (std::size_t i = 0; i < m.tets.size(); ++i) {
    const auto& t = m.tets[i];
    if (kernel::orient3d(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], m.vertices[t[3]]) !=
        Sign::POSITIVE)
      ++negative;
    if (m.tet_labels[i] <= 0) ++unlabeled;
  }
  CHECK(negative == 0);
  CHECK(unlabeled == 0);
  // Boundary of the tet complex == the restricted Delaunay surface (as index triples).
  std::set<Tri> tris;
  for (const auto& t : m.triangles) tris.insert(sorted(t));
  CHECK(tris.size() == m.triangles.size());
  CHECK(complex_boundary(m) == tris);
  CHECK(m.triangles.size() == r.surface.triangles.size());
  // Cell criteria hold for every cell whose circumcenter is in no surface Delaunay ball.
  int bad = 0;
  const double rho = opt.cell.radius_edge_ratio;
  for (const auto& t : m.tets) {
    const Point3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]], &d = m.vertices[t[3]];
    const Point3 cc = refine::tetrahedron_circumcenter(a, b, c, d);
    const double R = distance(cc, a);
    const Point3 p[4] = {a, b, c, d};
    double lmin = INFINITY;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) lmin = std::min(lmin, distance(p[i], p[j]));
    if (R <= rho * lmin * (1 + 1e-9) && R <= opt.cell.size * (1 + 1e-9)) continue;
    bool encroaching = false;
    for (const auto& ball : r.surface_balls)
      if (squared_distance(cc, ball.center) < ball.radius * ball.radius * (1 + 1e-9)) {
        encroaching = true;
        break;
      }
    if (!encroaching) ++bad;
  }
  CHECK(bad == 0);
  CHECK(r.surface_stats.manifold);
  CHECK(r.surface_stats.min_facet_angle_deg >= opt.facet.angle_deg - 1e-9);
}
}  // namespace

TEST_CASE("volume_mesher: sphere volume, orientation, cell criteria, boundary agreement") {
  const auto oracle = oracles::ImplicitOracle::from_catalog("sphere");
  // Default scale: size 0.1 (the surface chord error alone is ~0.6% of the volume there);
  // release scale: size 0.05, within 0.5% of 4 pi / 3.
  const bool release = scale() >= 2;
  const double size = release ? 0.05 : 0.1;
  const double tol = release ? 0.005 : 0.01;
  const auto opt = volume_options(size);
  const auto r = refine::mesh_domain(oracle, opt);
  check_volume_mesh(r, opt);
  const double exact = 4.0 * M_PI / 3.0;
  CAPTURE(r.volume_measure);
  CHECK(std::abs(r.volume_measure - exact) <= tol * exact);
  CHECK(r.volume_vertices_inserted > 0);
}

TEST_CASE("volume_mesher: two spheres and a torus") {
  for (const std::string name : {"two-spheres", "torus"}) {
    CAPTURE(name);
    const auto oracle = oracles::ImplicitOracle::from_catalog(name);
    const auto opt = volume_options(0.15 / std::sqrt(scale()));
    const auto r = refine::mesh_domain(oracle, opt);
    check_volume_mesh(r, opt);
    CHECK(r.surface_stats.components == (name == "two-spheres" ? 2 : 1));
    CHECK(r.surface_stats.euler_characteristic == (name == "two-spheres" ? 4 : 0));
  }
}

TEST_CASE("volume_mesher: radius-edge only (no cell size) still terminates and holds") {
  const auto oracle = oracles::ImplicitOracle::from_catalog("genus2");
  auto opt = volume_options(0.1 / std::sqrt(scale()));
  opt.cell.size = 0;
  const auto r = refine::mesh_domain(oracle, opt);
  opt.cell.size = INFINITY;  // for the check only
  check_volume_mesh(r, opt);
  CHECK(r.surface_stats.euler_characteristic == -2);
}

TEST_CASE("volume_mesher: results do not depend on scale and position") {
  // The same off-centre ball at three scales: same topology, same relative volume.
  std::vector<double> volumes;
  for (double s : {1e-3, 1.0, 1e3}) {
    CAPTURE(s);
    oracles::ImplicitOptions io;
    io.bounding_sphere = {{5 * s, -3 * s, 2 * s}, 1.6 * s};
    char expr[256];
    std::snprintf(expr, sizeof expr, "((x-%.17g)^2+(y+%.17g)^2+(z-%.17g)^2)/%.17g^2-1", 5 * s, 3 * s,
                  2 * s, s);
    const auto oracle = oracles::ImplicitOracle::from_expression(expr, io);
    auto opt = volume_options(0.15 * s);
    const auto r = refine::mesh_domain(oracle, opt);
    check_volume_mesh(r, opt);
    CHECK(r.surface_stats.euler_characteristic == 2);
    volumes.push_back(r.volume_measure / (s * s * s));
  }
  for (double v : volumes) CHECK(v == doctest::Approx(4.0 * M_PI / 3.0).epsilon(0.03));
}

// Planar faces and sharp (also reflex) edges without feature protection: a box with non-dyadic
// coordinates and an L-shaped prism. Before refinement points were kept exactly on axis-aligned
// faces and edges (see the cube fixture in test_mesher_regressions.cpp), such domains collapsed
// into ulp-sized facets.
TEST_CASE("volume_mesher: axis-aligned polyhedra (non-dyadic box, L-shaped prism)") {
  auto prism = [](const std::vector<std::array<double, 2>>& poly, const std::vector<Tri>& cap,
                  double z0, double z1) {
    TriangleSurface s;
    const Index n = Index(poly.size());
    for (double z : {z0, z1})
      for (const auto& p : poly) s.vertices.push_back({p[0], p[1], z});
    for (const Tri& t : cap) {
      s.triangles.push_back({t[0], t[2], t[1]});
      s.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
    }
    for (Index i = 0; i < n; ++i) {
      const Index j = (i + 1) % n;
      s.triangles.push_back({i, j, j + n});
      s.triangles.push_back({i, j + n, i + n});
    }
    return s;
  };
  struct Case {
    const char* name;
    TriangleSurface surface;
    double volume, area;
  };
  const std::vector<Case> cases = {
      {"box", prism({{-0.33, -0.71}, {0.9, -0.71}, {0.9, 0.43}, {-0.33, 0.43}}, {{0, 1, 2}, {0, 2, 3}},
                    -0.2, 0.61),
       1.23 * 1.14 * 0.81, 2 * (1.23 * 1.14 + 1.23 * 0.81 + 1.14 * 0.81)},
      {"L prism",
       prism({{-0.5, -0.5}, {0.5, -0.5}, {0.5, -0.1}, {-0.1, -0.1}, {-0.1, 0.5}, {-0.5, 0.5}},
             {{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {3, 4, 5}}, -0.3, 0.3),
       0.64 * 0.6, 2 * 0.64 + 4.0 * 0.6},  // perimeter 4, height 0.6
  };
  for (const Case& c : cases) {
    CAPTURE(c.name);
    const oracles::SurfaceOracle oracle(c.surface);
    refine::MeshOptions opt = volume_options(0.05 * scale());
    opt.budget.max_seconds = 60;
    const auto r = refine::mesh_domain(oracle, opt);
    check_volume_mesh(r, opt);
    CHECK(r.surface_stats.euler_characteristic == 2);
    CHECK(r.surface_stats.components == 1);
    // The restricted surface cuts the sharp edges: the volume is a little smaller, within
    // area x facet distance / 2.
    CHECK(r.volume_measure <= c.volume + 1e-12);
    CHECK(r.volume_measure >= c.volume - c.area * opt.facet.distance / 2);
  }
}

namespace {
// Smallest dihedral angle of tetrahedron (a, b, c, d), degrees (independent of the refiner's
// squared-sine test: angles between face normals).
double min_dihedral_deg(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const Point3 q[4] = {a, b, c, d};
  double m = 180;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      int k = 0;
      while (k == i || k == j) ++k;
      int l = k + 1;
      while (l == i || l == j) ++l;
      const Point3 e = q[j] - q[i];
      const Point3 n1 = cross(e, q[k] - q[i]), n2 = cross(e, q[l] - q[i]);
      const double cs = dot(n1, n2) / std::sqrt(squared_norm(n1) * squared_norm(n2));
      m = std::min(m, std::acos(std::clamp(cs, -1.0, 1.0)) * 180 / M_PI);
    }
  return m;
}
double mesh_min_dihedral(const TetMesh& m) {
  double r = 180;
  for (const auto& t : m.tets)
    r = std::min(r, min_dihedral_deg(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], m.vertices[t[3]]));
  return r;
}
}  // namespace

TEST_CASE("volume_mesher: the dihedral bound leaves no cell below it; 0 gives CGAL's criteria") {
  int below_without = 0;
  for (const char* name : {"sphere", "torus", "genus2"}) {
    CAPTURE(std::string(name));
    const auto oracle = oracles::ImplicitOracle::from_catalog(name);
    refine::MeshOptions o = volume_options(0.1);
    REQUIRE(o.cell.min_dihedral_deg == 5.0);  // the default
    const auto with = refine::mesh_domain(oracle, o);
    REQUIRE(with.status == refine::MeshStatus::Done);
    CHECK(with.triangulation_valid);
    CHECK(!with.sliver_budget_reached);
    CHECK(with.sliver_steps > 0);
    CHECK(mesh_min_dihedral(with.volume) >= 5.0 - 1e-9);
    o.cell.min_dihedral_deg = 0;
    const auto without = refine::mesh_domain(oracle, o);
    REQUIRE(without.status == refine::MeshStatus::Done);
    CHECK(without.sliver_steps == 0);
    below_without += mesh_min_dihedral(without.volume) < 5.0;
    // The bound costs few vertices (measured 1-5%), and keeps the topology.
    CHECK(with.volume.vertices.size() < 1.15 * without.volume.vertices.size());
    CHECK(with.surface_stats.euler_characteristic == without.surface_stats.euler_characteristic);
  }
  CHECK(below_without >= 2);  // refinement alone leaves slivers
  // An unreachable bound is dropped after its insertion budget, and the run still ends.
  const auto oracle = oracles::ImplicitOracle::from_catalog("genus2");
  refine::MeshOptions o = volume_options(0.1);
  o.cell.min_dihedral_deg = 30;
  const auto r = refine::mesh_domain(oracle, o);
  CHECK(r.status == refine::MeshStatus::Done);
  CHECK(r.sliver_budget_reached);
  CHECK(r.triangulation_valid);
  o.cell.min_dihedral_deg = 31;
  CHECK_THROWS_AS(refine::mesh_domain(oracle, o), InvalidInput);
  o.cell.min_dihedral_deg = -1;
  CHECK_THROWS_AS(refine::mesh_domain(oracle, o), InvalidInput);
}
