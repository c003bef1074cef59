// SPDX-License-Identifier: MIT
// Triangulation4: validate() on random, clustered, grid and cospherical inputs; uniqueness of the
// perturbed triangulation (batch vs one-by-one insertion); brute-force empty-sphere checks;
// degenerate inputs; duplicates; location and the Voronoi dual.
// Sizes scale with the environment variable TESSERA_TEST_SCALE (default 1).

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <span>
#include <vector>

#include "tessera/common/error.h"
#include "tessera/delaunay/point_sets.h"
#include "tessera/delaunay/triangulation4.h"
#include "tessera/kernel/predicates.h"

using namespace tessera;
using namespace tessera::delaunay;

namespace {

double test_scale() {
  const char* s = std::getenv("TESSERA_TEST_SCALE");
  const double v = s ? std::atof(s) : 1.0;
  // Below 1 is treated as 1: the sanitizer stage's 0.1 left too few points for hidden weighted
  // points to occur and for the tests that address point 30 (both failed under ASan). Scale 1
  // takes about 7 s CPU under ASan+UBSan.
  return v >= 1 ? v : 1.0;
}

std::size_t scaled(std::size_t n) { return std::max<std::size_t>(8, std::size_t(double(n) * test_scale())); }

/// Finite cells as sorted 5-tuples, sorted: a canonical form to compare triangulations.
std::vector<std::array<Index, 5>> canonical_cells(const Triangulation4& t) {
  auto cells = t.finite_cells();
  for (auto& c : cells) std::sort(c.begin(), c.end());
  std::sort(cells.begin(), cells.end());
  return cells;
}

void check_valid(const Triangulation4& t) {
  const Validation4 v = t.validate();
  INFO(v.message);
  CHECK(v.valid);
  CHECK(v.euler == 2);
}

std::vector<Point4> grid4(int m) {
  std::vector<Point4> p;
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b)
      for (int c = 0; c < m; ++c)
        for (int d = 0; d < m; ++d) p.push_back(Point4{{double(a), double(b), double(c), double(d)}});
  return p;
}

/// det[p1-p0; ...; p4-p0] of a cell in double (exact for small integer coordinates).
double det4(const Triangulation4& t, Index c) {
  double r[4][4];
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) r[i][k] = t.point(t.vertex(c, i + 1))[k] - t.point(t.vertex(c, 0))[k];
  double d = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int e = 0; e < 4; ++e)
        for (int g = 0; g < 4; ++g) {
          if (a == b || a == e || a == g || b == e || b == g || e == g) continue;
          int inv = (a > b) + (a > e) + (a > g) + (b > e) + (b > g) + (e > g);
          d += (inv % 2 ? -1.0 : 1.0) * r[0][a] * r[1][b] * r[2][e] * r[3][g];
        }
  return d;
}

}  // namespace

TEST_CASE("triangulation4: one simplex closes S^4 with five infinite cells") {
  Triangulation4 t;
  const std::vector<Point4> p = {Point4{{0, 0, 0, 0}}, Point4{{1, 0, 0, 0}}, Point4{{0, 1, 0, 0}},
                                 Point4{{0, 0, 1, 0}}, Point4{{0, 0, 0, 1}}};
  t.insert(p);
  const auto s = t.stats();
  CHECK(s.vertices == 5);
  CHECK(s.finite_cells == 1);
  CHECK(s.cells == 6);
  const Validation4 v = t.validate();
  CHECK(v.valid);
  CHECK(v.V == 6);
  CHECK(v.E == 15);
  CHECK(v.F == 20);
  CHECK(v.T == 15);
  CHECK(v.C == 6);
}

TEST_CASE("triangulation4: random uniform points validate and match one-by-one insertion") {
  const auto pts = random_points4(scaled(400), Distribution::uniform, 7);
  Triangulation4 batch;
  batch.insert(pts);
  check_valid(batch);
  const auto s = batch.stats();
  CHECK(s.vertices == pts.size());
  CHECK(s.duplicates == 0);
  CHECK(s.hidden_points == 0);
  // ~31.8 cells per point asymptotically; far fewer for small sets (boundary effects).
  CHECK(s.finite_cells > 5 * pts.size());
  CHECK(s.finite_cells < 40 * pts.size());

  Triangulation4 single;
  Index hint = NONE;
  for (const auto& p : pts) {
    const Index v = single.insert(p, 0.0, hint);
    hint = single.vertex_cell(v);
  }
  check_valid(single);
  CHECK(canonical_cells(single) == canonical_cells(batch));
}

TEST_CASE("triangulation4: cells equal the brute-force empty-sphere 5-subsets") {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Point4> p(13);
  for (auto& q : p)
    for (int k = 0; k < 4; ++k) q[k] = u(rng);
  std::vector<std::array<Index, 5>> brute;
  const int n = int(p.size());
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      for (int c = b + 1; c < n; ++c)
        for (int d = c + 1; d < n; ++d)
          for (int e = d + 1; e < n; ++e) {
            const Sign o = kernel::orient4d(p[a], p[b], p[c], p[d], p[e]);
            REQUIRE(o != Sign::ZERO);
            bool empty = true;
            for (int x = 0; x < n && empty; ++x) {
              if (x == a || x == b || x == c || x == d || x == e) continue;
              empty = o * kernel::insphere4(p[a], p[b], p[c], p[d], p[e], p[x]) == Sign::NEGATIVE;
            }
            if (empty) brute.push_back({Index(a), Index(b), Index(c), Index(d), Index(e)});
          }
  Triangulation4 t;
  t.insert(p);
  check_valid(t);
  CHECK(canonical_cells(t) == brute);
}

TEST_CASE("triangulation4: clustered points validate") {
  const auto pts = random_points4(scaled(600), Distribution::gaussian, 3);
  Triangulation4 t;
  t.insert(pts);
  check_valid(t);
  CHECK(t.stats().vertices + t.stats().duplicates == pts.size());
}

TEST_CASE("triangulation4: grid points validate and the result does not depend on order") {
  const int m = test_scale() >= 8 ? 12 : (test_scale() >= 2 ? 6 : 4);
  const auto pts = grid4(m);
  Triangulation4 t;
  t.insert(pts);
  check_valid(t);
  CHECK(t.stats().vertices == pts.size());
  // The cells tile the hull exactly: 24 * volume = sum of determinants (exact in doubles for
  // small integers) equals 24 (m-1)^4.
  double vol24 = 0;
  t.for_each_finite_cell([&](Index c) { vol24 += det4(t, c); });
  CHECK(vol24 == 24.0 * std::pow(m - 1, 4));

  std::vector<Point4> shuffled = pts;
  std::vector<Index> perm(pts.size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = Index(i);
  std::shuffle(perm.begin(), perm.end(), std::mt19937_64(99));
  for (std::size_t i = 0; i < perm.size(); ++i) shuffled[i] = pts[perm[i]];
  Triangulation4Options opt;
  opt.spatial_sort = false;
  Triangulation4 u(opt);
  u.insert(shuffled);
  check_valid(u);
  // Map u's vertex ids back to t's and compare the cell sets: symbolic perturbation makes the
  // triangulation unique.
  auto cu = u.finite_cells();
  for (auto& c : cu) {
    for (auto& v : c) v = perm[v];
    std::sort(c.begin(), c.end());
  }
  std::sort(cu.begin(), cu.end());
  CHECK(cu == canonical_cells(t));
}

TEST_CASE("triangulation4: cospherical points validate") {
  const auto pts = random_points4(scaled(300), Distribution::sphere, 5);
  Triangulation4 t;
  t.insert(pts);
  check_valid(t);
  CHECK(t.stats().vertices == pts.size());  // every point is on the hull

  // Exactly cospherical points: the 24 vertices of the 24-cell, (+-1, +-1, 0, 0) permuted.
  std::vector<Point4> cs;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      for (int si = -1; si <= 1; si += 2)
        for (int sj = -1; sj <= 1; sj += 2) {
          Point4 q{{0, 0, 0, 0}};
          q[i] = si;
          q[j] = sj;
          cs.push_back(q);
        }
  Triangulation4 c;
  c.insert(cs);
  check_valid(c);
  CHECK(c.stats().vertices == 24);
  c.insert(Point4{{0, 0, 0, 0}});  // the centre: inside every cell's circumsphere
  check_valid(c);
}

TEST_CASE("triangulation4: a cavity with more than 255 boundary vertices (ridge-walk gluing)") {
  // The centre of 600 points on a sphere is inside every finite cell's circumsphere: its cavity
  // is the whole interior and every point is a boundary vertex, beyond the dense gluing tables'
  // 255 local ids, so the new cells are glued by walks around their ridges. The result must be
  // the triangulation of the same set with the centre inserted first (a different gluing path).
  for (const bool weighted : {false, true}) {
    CAPTURE(weighted);
    const auto pts = random_points4(600, Distribution::sphere, 7);
    Triangulation4Options o;
    o.weighted = weighted;
    Triangulation4 a(o);
    a.insert(pts);
    const Point4 centre{{0, 0, 0, 0}};
    a.insert(centre);
    check_valid(a);
    std::vector<Point4> all{centre};
    all.insert(all.end(), pts.begin(), pts.end());
    o.spatial_sort = false;
    Triangulation4 b(o);
    b.insert(all);
    check_valid(b);
    auto cb = b.finite_cells();  // b's ids: centre 0, pts 1..600; a's: pts 0..599, centre 600
    for (auto& c : cb) {
      for (auto& u : c) u = u == 0 ? 600 : u - 1;
      std::sort(c.begin(), c.end());
    }
    std::sort(cb.begin(), cb.end());
    CHECK(canonical_cells(a) == cb);
  }
}

TEST_CASE("triangulation4: duplicates are merged and counted") {
  auto pts = random_points4(scaled(200), Distribution::uniform, 11);
  const std::size_t n = pts.size();
  for (std::size_t i = 0; i < n; i += 3) pts.push_back(pts[i]);
  Triangulation4 t;
  t.insert(pts);
  check_valid(t);
  CHECK(t.stats().vertices == n);
  CHECK(t.stats().duplicates == pts.size() - n);
  const Index v = t.insert(pts[5]);
  CHECK(t.status(v) == VertexStatus4::Duplicate);
  CHECK(t.vertex_cell(v) == 5);
}

TEST_CASE("triangulation4: degenerate starts and degenerate inputs") {
  SUBCASE("first points in a 3-flat, then off it") {
    auto flat = random_points4(scaled(150), Distribution::uniform, 21);
    for (auto& p : flat) p[3] = 0.25;
    flat.insert(flat.begin(), flat[0]);  // a duplicate before the simplex exists
    flat.push_back(Point4{{0.5, 0.5, 0.5, 1.0}});
    flat.push_back(Point4{{0.5, 0.5, 0.5, -1.0}});
    Triangulation4 t;
    t.insert(flat);
    check_valid(t);
    CHECK(t.stats().vertices == flat.size() - 1);
    CHECK(t.stats().duplicates == 1);
  }
  SUBCASE("one point at a time through a 3-flat") {
    Triangulation4 t;
    const std::vector<Point4> p = {Point4{{0, 0, 0, 0}}, Point4{{0, 0, 0, 0}}, Point4{{2, 0, 0, 0}},
                                   Point4{{1, 0, 0, 0}}, Point4{{0, 1, 0, 0}}, Point4{{1, 1, 0, 0}},
                                   Point4{{0, 0, 1, 0}}, Point4{{0.3, 0.2, 0.1, 0}},
                                   Point4{{0.1, 0.1, 0.1, 1}}};
    for (std::size_t i = 0; i + 1 < p.size(); ++i) {
      t.insert(p[i]);
      CHECK(t.dimension() == -1);
      CHECK(t.status(Index(i)) == VertexStatus4::Pending);
    }
    t.insert(p.back());
    CHECK(t.dimension() == 4);
    check_valid(t);
    CHECK(t.stats().vertices == p.size() - 1);
    CHECK(t.stats().duplicates == 1);
  }
  SUBCASE("all points in one 3-flat -> InvalidInput, nothing changed") {
    auto flat = random_points4(100, Distribution::uniform, 4);
    // An exact 3-flat: x = y.
    for (auto& p : flat) p[0] = p[1];
    Triangulation4 t;
    CHECK_THROWS_AS(t.insert(flat), InvalidInput);
    CHECK(t.number_of_input_points() == 0);
    CHECK(t.dimension() == -1);
  }
  SUBCASE("collinear, coplanar, identical") {
    std::vector<Point4> line, plane, same(20, Point4{{1, 2, 3, 4}});
    for (int i = 0; i < 20; ++i) line.push_back(Point4{{double(i), 2.0 * i, -1.0 * i, 0.5 * i}});
    for (int i = 0; i < 20; ++i) plane.push_back(Point4{{double(i % 5), double(i / 5), double(i % 5), 3.0}});
    Triangulation4 a, b, c;
    CHECK_THROWS_AS(a.insert(line), InvalidInput);
    CHECK_THROWS_AS(b.insert(plane), InvalidInput);
    CHECK_THROWS_AS(c.insert(same), InvalidInput);
  }
  SUBCASE("more than kMaxPoints points -> InvalidInput, nothing changed") {
    // Cell numbers must stay below 2^31 / 5 (5 * cell + facet references): the batch is refused
    // before anything changes, counting the points already in. (A 4-simplex and duplicates of
    // its vertices: without the bound the batch would be accepted, as duplicates.)
    std::vector<Point4> many(Triangulation4::kMaxPoints + 1);
    const Point4 simplex[5] = {Point4{{0, 0, 0, 0}}, Point4{{1, 0, 0, 0}}, Point4{{0, 1, 0, 0}},
                               Point4{{0, 0, 1, 0}}, Point4{{0, 0, 0, 1}}};
    for (std::size_t i = 0; i < many.size(); ++i) many[i] = simplex[i % 5];
    Triangulation4 t;
    CHECK_THROWS_AS(t.insert(many), InvalidInput);
    CHECK(t.number_of_input_points() == 0);
    const auto first = random_points4(100, Distribution::uniform, 7);
    t.insert(first);
    const std::span<const Point4> rest(many.data(), Triangulation4::kMaxPoints - 99);
    CHECK_THROWS_AS(t.insert(rest), InvalidInput);
    CHECK(t.number_of_input_points() == 100);
    check_valid(t);
  }
  SUBCASE("NaN and infinity -> InvalidInput") {
    auto pts = random_points4(10, Distribution::uniform, 1);
    pts[4][2] = std::numeric_limits<double>::quiet_NaN();
    Triangulation4 t;
    CHECK_THROWS_AS(t.insert(pts), InvalidInput);
    pts[4][2] = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(t.insert(pts), InvalidInput);
    CHECK_THROWS_AS(t.insert(Point4{{0, std::numeric_limits<double>::infinity(), 0, 0}}), InvalidInput);
    Triangulation4Options o;
    o.weighted = true;
    Triangulation4 w(o);
    auto good = random_points4(10, Distribution::uniform, 1);
    std::vector<double> wt(10, 0.0);
    wt[3] = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(w.insert(good, wt), InvalidInput);
    CHECK_THROWS_AS(w.insert(good, std::vector<double>(3, 0.0)), InvalidInput);
    CHECK_THROWS_AS(t.insert(good, std::vector<double>(10, 0.0)), InvalidInput);  // unweighted
  }
}

TEST_CASE("triangulation4: weighted points with hidden points validate") {
  const auto pts = random_points4(scaled(300), Distribution::uniform, 17);
  const auto w = random_weights(pts.size(), 0.05, 18);
  Triangulation4Options o;
  o.weighted = true;
  Triangulation4 t(o);
  t.insert(pts, w);
  check_valid(t);
  const auto s = t.stats();
  CHECK(s.hidden_points > 0);
  CHECK(s.vertices + s.hidden_points == pts.size());

  // Brute force: no point, hidden or not, is in conflict with the orthosphere of a cell.
  if (pts.size() <= 400) {
    std::size_t bad = 0;
    t.for_each_finite_cell([&](Index c) {
      WeightedPoint4 q[5];
      for (int k = 0; k < 5; ++k) q[k] = WeightedPoint4{t.point(t.vertex(c, k)), t.weight(t.vertex(c, k))};
      for (std::size_t x = 0; x < pts.size(); ++x) {
        bool in = false;
        for (int k = 0; k < 5; ++k) in = in || t.vertex(c, k) == x;
        if (in) continue;
        bad += kernel::power_test4(q[0], q[1], q[2], q[3], q[4], WeightedPoint4{pts[x], w[x]}) ==
               Sign::POSITIVE;
      }
    });
    CHECK(bad == 0);
  }

  // Orthocenters: equal power distance to the five weighted vertices.
  std::size_t checked = 0;
  t.for_each_finite_cell([&](Index c) {
    if (checked++ > 200) return;
    const Point4 x = t.circumcenter(c);
    double lo = 1e300, hi = -1e300;
    for (int k = 0; k < 5; ++k) {
      const double pw = squared_distance(x, t.point(t.vertex(c, k))) - t.weight(t.vertex(c, k));
      lo = std::min(lo, pw);
      hi = std::max(hi, pw);
    }
    CHECK(hi - lo < 1e-9);
  });

  // Same result one point at a time.
  Triangulation4 u(o);
  for (std::size_t i = 0; i < pts.size(); ++i) u.insert(pts[i], w[i]);
  check_valid(u);
  CHECK(canonical_cells(u) == canonical_cells(t));
  CHECK(u.stats().hidden_points == s.hidden_points);
}

TEST_CASE("triangulation4: zero weights give the Delaunay triangulation") {
  const auto pts = random_points4(scaled(300), Distribution::uniform, 23);
  Triangulation4Options o;
  o.weighted = true;
  Triangulation4 t(o), d;
  t.insert(pts, std::vector<double>(pts.size(), 0.0));
  d.insert(pts);
  check_valid(t);
  CHECK(canonical_cells(t) == canonical_cells(d));
}

TEST_CASE("triangulation4: a heavier point at a vertex's place hides it") {
  Triangulation4Options o;
  o.weighted = true;
  Triangulation4 t(o);
  // At least 64 points whatever the scale: the test addresses points 10, 20 and 30 (fixture that
  // caught it: TESSERA_TEST_SCALE=0.1 under ASan made 10 points and read past the end).
  auto pts = random_points4(std::max<std::size_t>(scaled(100), 64), Distribution::uniform, 31);
  t.insert(pts, std::vector<double>(pts.size(), 0.001));
  const Index heavy = t.insert(pts[10], 0.01);
  CHECK(t.status(heavy) == VertexStatus4::Live);
  CHECK(t.status(10) == VertexStatus4::Hidden);
  const Index light = t.insert(pts[20], 0.0001);
  CHECK(t.status(light) == VertexStatus4::Hidden);
  const Index same = t.insert(pts[30], 0.001);
  CHECK(t.status(same) == VertexStatus4::Duplicate);
  check_valid(t);
  // A very heavy point in the middle hides vertices that were live.
  const std::size_t before = t.stats().hidden_points;
  const Index big = t.insert(Point4{{0.5, 0.5, 0.5, 0.5}}, 0.2);
  CHECK(t.status(big) == VertexStatus4::Live);
  check_valid(t);
  CHECK(t.stats().hidden_points > before);
  CHECK(t.stats().vertices + t.stats().hidden_points + t.stats().duplicates ==
        t.number_of_input_points());
}

TEST_CASE("triangulation4: locate, circumcenters and dual edges") {
  const auto pts = random_points4(scaled(300), Distribution::uniform, 41);
  Triangulation4 t;
  t.insert(pts);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  for (int i = 0; i < 50; ++i) {
    const Point4 q{{u(rng), u(rng), u(rng), u(rng)}};
    const Index c = t.locate(q);
    if (t.is_infinite(c)) {
      int inf = 0;
      while (t.vertex(c, inf) != INFINITE_VERTEX4) ++inf;
      Point4 p[5];
      for (int k = 0; k < 5; ++k) p[k] = k == inf ? q : t.point(t.vertex(c, k));
      CHECK(kernel::orient4d(p[0], p[1], p[2], p[3], p[4]) == Sign::POSITIVE);
    } else {
      for (int f = 0; f < 5; ++f) {
        Point4 p[5];
        for (int k = 0; k < 5; ++k) p[k] = k == f ? q : t.point(t.vertex(c, k));
        CHECK(kernel::orient4d(p[0], p[1], p[2], p[3], p[4]) != Sign::NEGATIVE);
      }
    }
  }
  std::size_t segments = 0, rays = 0;
  t.for_each_finite_facet([&](const Facet4& f) {
    const DualEdge4 e = t.dual(f);
    const Index c = f.cell;
    CHECK(!t.is_infinite(c));
    // Both ends are equidistant from the facet's vertices (up to rounding).
    std::vector<Point4> fv;
    for (int k = 0; k < 5; ++k)
      if (k != f.index) fv.push_back(t.point(t.vertex(c, k)));
    auto spread = [&](const Point4& x) {
      double lo = 1e300, hi = 0;
      for (const auto& p : fv) {
        lo = std::min(lo, squared_distance(x, p));
        hi = std::max(hi, squared_distance(x, p));
      }
      return (hi - lo) / std::max(1.0, hi);
    };
    CHECK(spread(e.source) < 1e-6);
    if (e.is_ray) {
      ++rays;
      double dn = 0;
      for (int k = 0; k < 4; ++k) dn += e.target[k] * e.target[k];
      CHECK(std::fabs(dn - 1) < 1e-12);
      for (std::size_t i = 1; i < fv.size(); ++i) {
        double d = 0;
        for (int k = 0; k < 4; ++k) d += e.target[k] * (fv[i][k] - fv[0][k]);
        CHECK(std::fabs(d) < 1e-9);
      }
      const Point4 apex = t.point(t.vertex(c, f.index));
      double side = 0;
      for (int k = 0; k < 4; ++k) side += e.target[k] * (apex[k] - fv[0][k]);
      CHECK(side < 0);
    } else {
      ++segments;
      CHECK(spread(e.target) < 1e-6);
    }
  });
  CHECK(rays > 0);
  CHECK(segments > rays);
  // Facets: each finite cell has 5, interior ones are shared: 5 C_f = 2 interior + hull.
  CHECK(5 * t.stats().finite_cells == 2 * segments + rays);
}
