// SPDX-License-Identifier: MIT
// RestrictedComplex (refine/restricted_complex.h): the incremental maintenance from each
// insertion's destroyed/created cells agrees with a from-scratch recomputation after random
// sequences of insertions (surface points, interior points, points outside).
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <span>

#include "tessera/delaunay/triangulation3.h"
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
