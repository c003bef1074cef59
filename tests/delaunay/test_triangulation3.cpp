// SPDX-License-Identifier: MIT
// Triangulation3 (Delaunay): batch and single insertion on random and degenerate inputs,
// validate() after each, location, queries and the observer.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <set>

#include "tessera/common/error.h"
#include "tessera/delaunay/point_sets.h"
#include "tessera/delaunay/triangulation3.h"
#include "tessera/kernel/predicates.h"

using namespace tessera;
using namespace tessera::delaunay;

namespace {
/// TESSERA_TEST_SCALE (default 1) scales test sizes; sanitizer runs set it below 1.
double scale() {
  const char* s = std::getenv("TESSERA_TEST_SCALE");
  return s ? std::max(0.01, std::atof(s)) : 1.0;
}
std::size_t scaled(std::size_t n) { return std::max<std::size_t>(8, std::size_t(double(n) * scale())); }

void check_valid(const Triangulation3& t) {
  Triangulation3Report r;
  const bool ok = t.validate(&r);
  INFO(r.message);
  CHECK(ok);
}

/// Number of distinct points of a set.
std::size_t distinct(std::vector<Point3> p) {
  std::sort(p.begin(), p.end(), [](const Point3& a, const Point3& b) {
    return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
  });
  return std::size_t(std::unique(p.begin(), p.end()) - p.begin());
}
}  // namespace

TEST_CASE("triangulation3: anatomy tables are positively oriented") {
  const Point3 v[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  REQUIRE(kernel::orient3d(v[0], v[1], v[2], v[3]) == Sign::POSITIVE);
  for (int k = 0; k < 4; ++k)
    CHECK(kernel::orient3d(v[FACET_VERTEX[k][0]], v[FACET_VERTEX[k][1]], v[FACET_VERTEX[k][2]],
                           v[k]) == Sign::POSITIVE);
  for (int e = 0; e < 6; ++e) CHECK(EDGE_VERTEX[e][0] + EDGE_VERTEX[5 - e][0] + EDGE_VERTEX[e][1] + EDGE_VERTEX[5 - e][1] == 6);
}

TEST_CASE("triangulation3: uniform random points") {
  const std::size_t n = scaled(20000);
  const auto pts = random_points3(n, Distribution::uniform, 1);
  Triangulation3 t;
  const auto ids = t.insert(pts);
  REQUIRE(ids.size() == n);
  std::vector<Index> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < n; ++i) {
    CHECK_EQ(sorted[i], Index(i));  // a permutation of 0..n-1
    CHECK(t.point(ids[i]) == pts[i]);
  }
  CHECK(t.number_of_vertices() == n);
  check_valid(t);
  const auto s = t.stats();
  CHECK(s.finite_cells > 5 * n);
  CHECK(s.duplicates == 0);
  MESSAGE("cells/vertex " << double(s.finite_cells) / double(n) << ", bytes/vertex "
                          << double(s.memory_bytes) / double(n));
}

TEST_CASE("triangulation3: gaussian clusters and sphere points") {
  for (const Distribution d : {Distribution::gaussian, Distribution::sphere}) {
    const auto pts = random_points3(scaled(10000), d, 7);
    Triangulation3 t;
    t.insert(pts);
    CHECK(t.number_of_vertices() == distinct(pts));
    check_valid(t);
  }
}

TEST_CASE("triangulation3: integer grids (cospherical everywhere)") {
  const std::size_t m = scale() >= 1 ? 40 : 10;
  const auto pts = random_points3(m * m * m, Distribution::grid, 0);
  Triangulation3 t;
  t.insert(pts);
  CHECK(t.number_of_vertices() == m * m * m);
  check_valid(t);
  // Volume of the hull is (m-1)^3: the cells tile the cube.
  double vol = 0;
  t.for_each_finite_cell([&](Index c) {
    const Point3 a = t.point(t.vertex(c, 0));
    vol += dot(t.point(t.vertex(c, 1)) - a, cross(t.point(t.vertex(c, 2)) - a, t.point(t.vertex(c, 3)) - a)) / 6.0;
  });
  CHECK(vol == doctest::Approx(double((m - 1) * (m - 1) * (m - 1))));
}

TEST_CASE("triangulation3: points on a few planes") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Point3> pts;
  for (int plane = 0; plane < 4; ++plane)
    for (std::size_t i = 0; i < scaled(1500); ++i) {
      const double a = u(rng), b = u(rng);
      if (plane == 0) pts.push_back({a, b, 0.0});
      if (plane == 1) pts.push_back({a, b, 0.5});
      if (plane == 2) pts.push_back({a, 0.25, b});
      if (plane == 3) pts.push_back({std::round(a * 16) / 16, std::round(b * 16) / 16, 1.0});
    }
  Triangulation3 t;
  t.insert(pts);
  CHECK(t.number_of_vertices() == distinct(pts));
  CHECK(t.number_of_duplicates() == pts.size() - distinct(pts));
  check_valid(t);
}

TEST_CASE("triangulation3: many duplicates are merged and counted") {
  const auto base = random_points3(scaled(500), Distribution::uniform, 11);
  std::vector<Point3> pts;
  for (int r = 0; r < 5; ++r) pts.insert(pts.end(), base.begin(), base.end());
  Triangulation3 t;
  const auto ids = t.insert(pts);
  CHECK(t.number_of_vertices() == base.size());
  CHECK(t.number_of_duplicates() == 4 * base.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    REQUIRE(t.is_vertex(ids[i]));
    CHECK(t.point(ids[i]) == pts[i]);
  }
  check_valid(t);
  InsertOutcome o;
  const Index v = t.insert(base[3], NONE, &o);
  CHECK(o == InsertOutcome::duplicate);
  CHECK(t.point(v) == base[3]);
}

TEST_CASE("triangulation3: tiny and huge coordinates") {
  for (const double s : {1e-100, 1e100, 1e-300, 1e300}) {
    auto pts = random_points3(scaled(2000), Distribution::uniform, 5);
    auto grid = random_points3(125, Distribution::grid, 0);
    pts.insert(pts.end(), grid.begin(), grid.end());
    for (auto& p : pts) p = s * p;
    Triangulation3 t;
    t.insert(pts);
    CHECK(t.number_of_vertices() == distinct(pts));
    check_valid(t);
  }
}

TEST_CASE("triangulation3: degenerate inputs are rejected with InvalidInput") {
  std::vector<Point3> plane;
  for (int i = 0; i < 50; ++i) plane.push_back({double(i % 7), double(i / 7), 0.0});
  Triangulation3 t;
  CHECK_THROWS_AS(t.insert(plane), InvalidInput);
  CHECK(t.number_of_vertices() == 0);
  std::vector<Point3> line = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}, {4, 4, 4}};
  CHECK_THROWS_AS(t.insert(line), InvalidInput);
  std::vector<Point3> three = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 0}};
  CHECK_THROWS_AS(t.insert(three), InvalidInput);
  std::vector<Point3> bad = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, std::nan("")}};
  try {
    t.insert(bad);
    CHECK(false);
  } catch (const InvalidInput& e) {
    CHECK(std::string(e.what()).find("point 3") != std::string::npos);
  }
  std::vector<Point3> inf = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, HUGE_VAL}};
  CHECK_THROWS_AS(t.insert(inf), InvalidInput);
  CHECK_THROWS_AS(t.insert(Point3{0, std::nan(""), 0}), InvalidInput);
}

TEST_CASE("triangulation3: single-point insertion from a degenerate start") {
  Triangulation3 t;
  InsertOutcome o;
  // Collinear, then coplanar, then a duplicate, then the first point off the plane.
  const std::vector<Point3> start = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0},
                                     {1, 0, 0}, {3, 3, 0}, {0.5, 0.5, 1}};
  std::vector<Index> ids;
  for (const auto& p : start) ids.push_back(t.insert(p, NONE, &o));
  CHECK(ids[4] == ids[1]);
  CHECK(t.dimension() == 3);
  CHECK(t.number_of_vertices() == 6);
  check_valid(t);
  const auto more = random_points3(scaled(3000), Distribution::gaussian, 2);
  Index hint = NONE;
  for (const auto& p : more) {
    const Index v = t.insert(p, hint, &o);
    hint = t.vertex_cell(v);
  }
  check_valid(t);
  CHECK(t.number_of_vertices() == 6 + distinct(more));
}

TEST_CASE("triangulation3: points outside the hull one by one") {
  Triangulation3 t;
  std::vector<Point3> pts;
  // A growing spiral: nearly every point is outside the current hull.
  for (int i = 0; i < int(scaled(2000)); ++i) {
    const double r = 1 + 0.01 * i, a = 0.37 * i;
    pts.push_back({r * std::cos(a), r * std::sin(a), 0.001 * i * ((i % 3) - 1)});
  }
  for (const auto& p : pts) t.insert(p);
  check_valid(t);
  CHECK(t.number_of_vertices() == pts.size());
}

TEST_CASE("triangulation3: locate classifies vertices, edges, facets and the outside") {
  const auto pts = random_points3(27, Distribution::grid, 0);  // 3x3x3 grid
  Triangulation3 t;
  t.insert(pts);
  Location l = t.locate({1, 1, 1});
  CHECK(l.type == LocateType::on_vertex);
  CHECK(t.point(t.vertex(l.cell, l.li)) == Point3{1, 1, 1});
  l = t.locate({5, 5, 5});
  CHECK(l.type == LocateType::outside_hull);
  CHECK(t.is_infinite_cell(l.cell));
  l = t.locate({0.3, 0.4, 0.1234});
  CHECK(l.type == LocateType::in_cell);
  l = t.locate({0.5, 0, 0});  // on a hull edge between grid points
  CHECK(l.type == LocateType::on_edge);
  l = t.locate({0.25, 0.5, 0});  // inside a hull square: on a facet or an edge (diagonal)
  CHECK((l.type == LocateType::on_facet || l.type == LocateType::on_edge));
}

TEST_CASE("triangulation3: nearest vertex agrees with brute force") {
  const auto pts = random_points3(scaled(3000), Distribution::uniform, 21);
  Triangulation3 t;
  t.insert(pts);
  const auto q = random_points3(200, Distribution::uniform, 22);
  for (const auto& p : q) {
    Point3 pp = 1.4 * p - Point3{0.2, 0.2, 0.2};
    const Index v = t.nearest_vertex(pp);
    double best = 1e300;
    for (const auto& x : pts) best = std::min(best, squared_distance(pp, x));
    CHECK(squared_distance(pp, t.point(v)) == best);
  }
}

TEST_CASE("triangulation3: incident cells, facets, edges and iteration are consistent") {
  const auto pts = random_points3(scaled(2000), Distribution::uniform, 31);
  Triangulation3 t;
  t.insert(pts);
  std::size_t facets = 0;
  t.for_each_finite_facet([&](Index) { ++facets; });
  const auto edges = t.finite_edges();
  const std::size_t cells = t.number_of_finite_cells();
  std::vector<Index> hull;
  t.incident_cells(INFINITE_VERTEX, hull);
  std::vector<Index> hull_v;
  t.adjacent_vertices(INFINITE_VERTEX, hull_v);
  // Euler for the finite complex (a 3-ball): V - E + F - C == 1.
  CHECK((long long)t.number_of_vertices() - (long long)edges.size() + (long long)facets -
            (long long)cells == 1);
  CHECK(hull.size() == 2 * hull_v.size() - 4);  // hull triangles of a sphere: F = 2V - 4
  std::vector<Index> cs, fs;
  for (Index v = 0; v < 50; ++v) {
    t.incident_cells(v, cs);
    for (const Index c : cs) CHECK(t.index_in_cell(c, v) >= 0);
    t.incident_facets(v, fs);
    CHECK(fs.size() == 3 * cs.size() / 2);
  }
}

TEST_CASE("triangulation3: Voronoi duals of facets") {
  const auto pts = random_points3(scaled(500), Distribution::uniform, 41);
  Triangulation3 t;
  t.insert(pts);
  std::size_t rays = 0;
  t.for_each_finite_facet([&](Index f) {
    const DualOfFacet d = t.dual(f);
    const Index c = f >> 2;
    const int k = int(f & 3u);
    const Point3& a = t.point(t.vertex(c, FACET_VERTEX[k][0]));
    const Point3& b = t.point(t.vertex(c, FACET_VERTEX[k][1]));
    const Point3& e = t.point(t.vertex(c, FACET_VERTEX[k][2]));
    // The source is equidistant from the facet's vertices.
    CHECK(distance(d.source, a) == doctest::Approx(distance(d.source, b)).epsilon(1e-6));
    CHECK(distance(d.source, a) == doctest::Approx(distance(d.source, e)).epsilon(1e-6));
    if (d.is_ray) {
      ++rays;
      // The ray points away from the hull: the interior is on the other side.
      const Point3 centroid{0.5, 0.5, 0.5};
      CHECK(dot(d.direction, centroid - a) < 0);
    }
  });
  CHECK(rays > 0);
}

TEST_CASE("triangulation3: observer reports destroyed then created cells") {
  struct Recorder : Triangulation3Observer {
    const Triangulation3* t = nullptr;
    std::set<Index> alive;  // finite and infinite cells as the observer sees them
    bool ok = true;
    void cells_destroyed(std::span<const Index> cells) override {
      for (const Index c : cells) {
        ok &= t->is_cell_alive(c);  // still intact
        ok &= alive.erase(c) == 1;
      }
    }
    void cells_created(std::span<const Index> cells) override {
      for (const Index c : cells) ok &= alive.insert(c).second;
    }
  } rec;
  Triangulation3 t;
  rec.t = &t;
  const auto pts = random_points3(scaled(2000), Distribution::uniform, 51);
  t.insert(std::span<const Point3>(pts).first(10));
  for (Index c = 0; c < t.cell_capacity(); ++c)
    if (t.is_cell_alive(c)) rec.alive.insert(c);
  t.set_observer(&rec);
  for (std::size_t i = 10; i < pts.size(); ++i) t.insert(pts[i]);
  t.insert(std::span<const Point3>(pts).first(5));  // duplicates: no change
  CHECK(rec.ok);
  std::set<Index> now;
  for (Index c = 0; c < t.cell_capacity(); ++c)
    if (t.is_cell_alive(c)) now.insert(c);
  CHECK(now == rec.alive);
  check_valid(t);
}

TEST_CASE("triangulation3: a point whose cavity is the whole triangulation (large star)") {
  // Points on a sphere, then its centre: every cell is in conflict, the star has one cell per
  // hull facet (far more boundary vertices than the small local-id table holds).
  const auto sphere = random_points3(scaled(3000), Distribution::sphere, 61);
  Triangulation3 t;
  t.insert(sphere);
  InsertOutcome o;
  const Index c = t.insert(Point3{0, 0, 0}, NONE, &o);
  CHECK(o == InsertOutcome::inserted);
  check_valid(t);
  std::vector<Index> nb;
  t.adjacent_vertices(c, nb);
  CHECK(nb.size() == t.number_of_vertices() - 1);  // the centre sees every sphere point
}

TEST_CASE("triangulation3: insert_unless shows the exact conflict region; a veto changes nothing") {
  Triangulation3 t;
  const auto pts = random_points3(scaled(800), Distribution::uniform, 77);
  t.insert(std::span<const Point3>(pts));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.2, 0.8);  // inside the hull: no infinite cell in conflict
  std::size_t vetoed = 0, inserted = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Point3 p{u(rng), u(rng), u(rng)};
    const std::size_t nv = t.number_of_vertices(), nc = t.number_of_finite_cells();
    const Index vcap = t.vertex_capacity();
    std::set<Index> seen;
    const bool refuse = trial % 2 == 0;
    const ConflictVeto veto = [&](std::span<const Index> cells) {
      seen.insert(cells.begin(), cells.end());
      return refuse;
    };
    // Brute force, before: the finite cells whose circumsphere holds p.
    std::set<Index> conflict;
    t.for_each_finite_cell([&](Index c) {
      if (kernel::insphere(t.point(t.vertex(c, 0)), t.point(t.vertex(c, 1)), t.point(t.vertex(c, 2)),
                           t.point(t.vertex(c, 3)), p) == Sign::POSITIVE)
        conflict.insert(c);
    });
    InsertOutcome o = InsertOutcome::inserted;
    const Index v = t.insert_unless(p, NONE, veto, &o);
    CHECK(seen == conflict);
    if (refuse) {
      CHECK(o == InsertOutcome::vetoed);
      CHECK(v == NONE);
      CHECK(t.number_of_vertices() == nv);
      CHECK(t.number_of_finite_cells() == nc);
      CHECK(t.vertex_capacity() == vcap);  // the slot was dropped
      ++vetoed;
    } else {
      CHECK(o == InsertOutcome::inserted);
      CHECK(v == vcap);
      CHECK(t.number_of_vertices() == nv + 1);
      ++inserted;
    }
    check_valid(t);
  }
  // After the vetoes (whose marks must be gone) plain insertions still give a valid triangulation.
  for (int i = 0; i < 20; ++i) t.insert(Point3{u(rng), u(rng), u(rng)});
  check_valid(t);
  CHECK(vetoed == 20);
  CHECK(inserted == 20);
}
