// SPDX-License-Identifier: MIT
// RestrictedComplex (refine/restricted_complex.h): the incremental maintenance from each
// insertion's destroyed/created cells agrees with a from-scratch recomputation after random
// sequences of insertions (surface points, interior points, points outside).
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <set>
#include <random>
#include <span>

#include "tessera/delaunay/triangulation3.h"
#include "tessera/kernel/predicates.h"
#include "tessera/oracles/implicit_oracle.h"
#include "tessera/refine/restricted_complex.h"

using namespace tessera;

namespace {
class Collector : public delaunay::Triangulation3Observer {
 public:
  std::vector<Index> destroyed, created;
  void cells_destroyed(std::span<const Index> c) override { destroyed.insert(destroyed.end(), c.begin(), c.end()); }
  void cells_created(std::span<const Index> c) override { created.insert(created.end(), c.begin(), c.end()); }
};

struct Fixture {
  oracles::ImplicitOracle oracle;
  delaunay::Triangulation3 dt;
  refine::RestrictedComplex rc;
  Collector col;
  refine::ComplexChanges changes;

  explicit Fixture(const char* name) : oracle(oracles::ImplicitOracle::from_catalog(name)), rc(dt, oracle) {
    const double R = oracle.bounding_radius();
    std::vector<Point3> far;
    for (int i = 0; i < 8; ++i)
      far.push_back({(i & 1) ? 4 * R : -4 * R, (i & 2) ? 4 * R : -4 * R, (i & 4) ? 4 * R : -4 * R});
    for (Index v : dt.insert(std::span<const Point3>(far))) rc.set_vertex_kind(v, refine::VertexKind::Far);
    std::vector<Index> all;
    for (Index c = 0; c < dt.cell_capacity(); ++c)
      if (dt.is_cell_alive(c)) all.push_back(c);
    rc.update({}, all, changes);
    dt.set_observer(&col);
  }

  void insert(const Point3& p, refine::VertexKind kind) {
    col.destroyed.clear();
    col.created.clear();
    delaunay::InsertOutcome out;
    const Index v = dt.insert(p, NONE, &out);
    if (out != delaunay::InsertOutcome::inserted) return;
    rc.set_vertex_kind(v, kind);
    rc.update(col.destroyed, col.created, changes);
  }
};
}  // namespace

TEST_CASE("restricted_complex: incremental updates match a recomputation (random insertions)") {
  for (const char* name : {"sphere", "torus", "two-spheres"}) {
    CAPTURE(std::string(name));
    Fixture fx(name);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.2, 1.2);
    // Surface points (projected along the segment from a random point to the origin side).
    const auto init = fx.oracle.initial_points(200);
    for (const auto& ip : init) fx.insert(ip.point, refine::VertexKind::Surface);
    std::string msg;
    REQUIRE(fx.dt.validate());
    CHECK(fx.rc.validate(msg));
    INFO(msg);
    CHECK(fx.rc.number_of_facets() > 0);
    // Mixed random points: inside, outside, near the surface.
    for (int i = 0; i < 600; ++i) {
      const Point3 p{u(rng), u(rng), u(rng)};
      fx.insert(p, fx.oracle.label(p) ? refine::VertexKind::Volume : refine::VertexKind::Surface);
      if (i % 150 == 149) {
        REQUIRE(fx.dt.validate());
        CHECK(fx.rc.validate(msg));
      }
    }
    CHECK(fx.rc.missed_crossings() == 0);
    // Every live record: its centre lies on the dual segment's line within accuracy, and the
    // surface ball is empty of vertices of its cells.
    for (std::size_t id = 0; id < fx.rc.facet_capacity(); ++id) {
      const auto& f = fx.rc.facet(Index(id));
      if (!f.alive) continue;
      const double r = std::sqrt(f.radius2);
      for (Index v : f.v) CHECK(std::abs(distance(fx.dt.point(v), f.center) - r) <= 1e-9 + 1e-7 * r);
      CHECK(fx.rc.label(f.cell[0]) != fx.rc.label(f.cell[1]));
    }
  }
}

TEST_CASE("restricted_complex: vertex links of a refined sphere are disks") {
  Fixture fx("sphere");
  for (const auto& ip : fx.oracle.initial_points(40)) fx.insert(ip.point, refine::VertexKind::Surface);
  // A dense set of surface points (radial projections on the unit sphere) makes every link a disk.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  for (int i = 0; i < 1500; ++i) {
    Point3 p{g(rng), g(rng), g(rng)};
    p = (1.0 / norm(p)) * p;
    fx.insert(p, refine::VertexKind::Surface);
  }
  int bad = 0, with_facets = 0;
  for (Index v = 0; v < fx.dt.vertex_capacity(); ++v) {
    if (fx.rc.vertex_kind(v) != refine::VertexKind::Surface || !fx.dt.is_vertex(v)) continue;
    if (!fx.rc.vertex_facets(v).empty()) ++with_facets;
    if (!fx.rc.vertex_is_manifold(v)) ++bad;
  }
  CHECK(with_facets > 1500);
  CHECK(bad == 0);
}

// vertex_is_manifold walks the link once; the reference here counts link degrees and link
// components separately (manifold iff every link vertex has degree 2 and the link is connected).
TEST_CASE("restricted_complex: vertex_is_manifold agrees with degrees and components of the link") {
  int manifold = 0, not_manifold = 0;
  for (const char* name : {"torus", "tangle", "genus2"}) {
    Fixture fx(name);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1.3, 1.3);
    for (const auto& ip : fx.oracle.initial_points(60)) fx.insert(ip.point, refine::VertexKind::Surface);
    for (int round = 0; round < 6; ++round) {
      for (int i = 0; i < 60; ++i) {
        const Point3 p{u(rng), u(rng), u(rng)};
        fx.insert(p, fx.oracle.label(p) ? refine::VertexKind::Volume : refine::VertexKind::Surface);
      }
      for (Index v = 0; v < fx.dt.vertex_capacity(); ++v) {
        if (!fx.dt.is_vertex(v)) continue;
        const auto& list = fx.rc.vertex_facets(v);
        if (list.empty()) continue;
        std::vector<std::array<Index, 2>> link;
        for (Index id : list) {
          std::array<Index, 2> e{};
          int j = 0;
          for (Index w : fx.rc.facet(id).v)
            if (w != v) e[std::size_t(j++)] = w;
          link.push_back(e);
        }
        std::map<Index, int> degree;
        std::map<Index, Index> parent;
        auto find = [&](Index x) {
          while (parent[x] != x) x = parent[x];
          return x;
        };
        for (const auto& e : link)
          for (Index w : e) {
            ++degree[w];
            parent.emplace(w, w);
          }
        for (const auto& e : link) parent[find(e[0])] = find(e[1]);
        bool expected = true;
        for (const auto& [w, d] : degree) expected = expected && d == 2;
        std::set<Index> roots;
        for (const auto& [w, d] : degree) roots.insert(find(w));
        expected = expected && roots.size() == 1;
        const bool got = fx.rc.vertex_is_manifold(v);
        CHECK(got == expected);
        (got ? manifold : not_manifold) += 1;
      }
    }
  }
  // Coarse samples: both answers occur.
  CHECK(manifold > 100);
  CHECK(not_manifold > 20);
}

// An exactly flat cell (four coplanar cocircular vertices, admitted by symbolic perturbation)
// has no circumcenter; its degenerate Voronoi vertex is taken where the normal line through the
// circle's center meets their plane. It used to be "no center" (infinite): labelled outside,
// a hole in every region such a cell lies in.
TEST_CASE("restricted_complex: an exactly flat cell's center is the center of its circle") {
  const Point3 c = refine::tetrahedron_circumcenter({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0});
  CHECK(c == Point3{0.5, 0.5, 0});
  const Point3 w = refine::tetrahedron_orthocenter({{0, 0, 0}, 0.25}, {{1, 0, 0}, 0.25},
                                                   {{0, 1, 0}, 0.25}, {{1, 1, 0}, 0.25});
  CHECK(w == Point3{0.5, 0.5, 0});
  // A tilted square: the center of its circle, equidistant from the four vertices.
  const Point3 a{0.1, 0.2, 0.3}, b{1.1, 0.2, 0.3}, d{0.1, 1.2, 1.3}, e{1.1, 1.2, 1.3};
  const Point3 t = refine::tetrahedron_circumcenter(a, b, d, e);
  REQUIRE(is_finite(t));
  for (const Point3& p : {b, d, e})
    CHECK(squared_distance(t, p) == doctest::Approx(squared_distance(t, a)).epsilon(1e-12));
  CHECK(std::abs(dot(t - a, cross(b - a, d - a))) < 1e-12);  // in their plane

  // The Delaunay triangulation of an integer grid (every unit square cocircular): every finite
  // cell gets a finite center equidistant from its four vertices.
  std::vector<Point3> pts;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) pts.push_back({double(i), double(j), double(k)});
  delaunay::Triangulation3 dt;
  dt.insert(pts);
  std::size_t cells = 0, flat = 0;
  dt.for_each_finite_cell([&](Index cell) {
    Point3 v[4];
    for (int k = 0; k < 4; ++k) v[k] = dt.point(dt.vertex(cell, k));
    if (kernel::orient3d(v[0], v[1], v[2], v[3]) == Sign::ZERO) ++flat;
    const Point3 x = refine::tetrahedron_circumcenter(v[0], v[1], v[2], v[3]);
    REQUIRE(is_finite(x));
    for (int k = 1; k < 4; ++k)
      CHECK(squared_distance(x, v[k]) == doctest::Approx(squared_distance(x, v[0])).epsilon(1e-12));
    ++cells;
  });
  CHECK(cells > 0);
  MESSAGE("grid 5^3: " << cells << " finite cells, " << flat << " flat");
}
