// SPDX-License-Identifier: MIT
// Triangulation3 (regular): random weights, hidden points, weights that hide existing vertices,
// equal points with different weights; validate() after each; and the in-line filters agree
// with the kernel's exact predicates.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <set>

#include "../delaunay/src/triangulation3_filters.h"
#include "tessera/common/error.h"
#include "tessera/delaunay/point_sets.h"
#include "tessera/delaunay/triangulation3.h"
#include "tessera/kernel/predicates.h"

using namespace tessera;
using namespace tessera::delaunay;

namespace {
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

std::vector<WeightedPoint3> weighted(const std::vector<Point3>& p, double max_w, std::uint64_t seed) {
  const auto w = random_weights(p.size(), max_w, seed);
  std::vector<WeightedPoint3> out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) out[i] = {p[i], w[i]};
  return out;
}

/// The filters' perturbation (with the kernel's orient3d) equals the kernel's perturbed insphere.
void require_perturbation_matches(const Point3 (&p)[5]) {
  const Sign y = tessera::delaunay::detail::insphere_perturbation(
      p[0], p[1], p[2], p[3], p[4],
      [](const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
        return kernel::orient3d(a, b, c, d);
      });
  REQUIRE(y == kernel::insphere_perturbed(p[0], p[1], p[2], p[3], p[4]));
}
}  // namespace

TEST_CASE("triangulation3 regular: random weights with hidden points") {
  const std::size_t n = scaled(10000);
  const auto pts = weighted(random_points3(n, Distribution::uniform, 1), 2e-3, 2);
  Triangulation3 t(Triangulation3::Kind::regular);
  const auto ids = t.insert(pts);
  CHECK(ids.size() == n);
  CHECK(t.number_of_hidden_points() > 0);
  CHECK(t.number_of_vertices() + t.number_of_hidden_points() == n);
  Triangulation3Report r;
  CHECK(t.validate(&r));
  INFO(r.message);
  CHECK(r.hidden_checked == t.number_of_hidden_points());
  MESSAGE("hidden " << t.number_of_hidden_points() << " of " << n);
}

TEST_CASE("triangulation3 regular: zero weights give the Delaunay triangulation") {
  const auto p = random_points3(scaled(3000), Distribution::uniform, 3);
  Triangulation3 d;
  d.insert(p);
  Triangulation3 r(Triangulation3::Kind::regular);
  r.insert(weighted(p, 0.0, 1));
  auto cells = [](const Triangulation3& t) {
    std::set<std::array<Index, 4>> s;
    t.for_each_finite_cell([&](Index c) {
      std::array<Index, 4> q = {t.vertex(c, 0), t.vertex(c, 1), t.vertex(c, 2), t.vertex(c, 3)};
      std::sort(q.begin(), q.end());
      s.insert(q);
    });
    return s;
  };
  CHECK(cells(d) == cells(r));
  check_valid(r);
}

TEST_CASE("triangulation3 regular: a heavy point hides existing vertices") {
  const auto grid = random_points3(scaled(1000) >= 1000 ? 1000 : 216, Distribution::grid, 0);
  Triangulation3 t(Triangulation3::Kind::regular);
  t.insert(weighted(grid, 0.0, 1));
  const std::size_t before = t.number_of_vertices();
  struct Rec : Triangulation3Observer {
    std::vector<Index> hidden;
    void vertex_hidden(Index v) override { hidden.push_back(v); }
  } rec;
  t.set_observer(&rec);
  InsertOutcome o;
  // Centre of the grid with weight 2.5: points within distance sqrt(2.5) lose their cells.
  const Point3 c{2.5, 2.5, 2.5};
  t.insert(WeightedPoint3{c, 2.5}, NONE, &o);
  CHECK(o == InsertOutcome::inserted);
  CHECK(t.number_of_hidden_points() > 0);
  CHECK(t.number_of_vertices() == before + 1 - t.number_of_hidden_points());
  CHECK(rec.hidden.size() == t.number_of_hidden_points());
  for (const Index v : rec.hidden) CHECK(t.is_hidden(v));
  check_valid(t);
  // A light point next to the heavy one is hidden itself.
  t.insert(WeightedPoint3{{2.6, 2.5, 2.5}, 0.0}, NONE, &o);
  CHECK(o == InsertOutcome::hidden);
  check_valid(t);
  // Hidden points survive later insertions that destroy their cells.
  const auto more = weighted(random_points3(scaled(2000), Distribution::uniform, 9), 1e-3, 4);
  for (auto p : more) {
    p.p = 5.0 * p.p;
    t.insert(p);
  }
  check_valid(t);
}

TEST_CASE("triangulation3 regular: equal points with different weights") {
  const auto base = random_points3(scaled(800), Distribution::uniform, 12);
  Triangulation3 t(Triangulation3::Kind::regular);
  const auto ids = t.insert(weighted(base, 1e-4, 5));
  InsertOutcome o;
  // Pick three points that are vertices.
  std::vector<Index> vs;
  for (const Index v : ids)
    if (t.is_vertex(v) && vs.size() < 3) vs.push_back(v);
  REQUIRE(vs.size() == 3);
  const Index v = t.insert(WeightedPoint3{t.point(vs[0]), t.weight(vs[0])}, NONE, &o);
  CHECK(o == InsertOutcome::duplicate);
  CHECK(v == vs[0]);
  t.insert(WeightedPoint3{t.point(vs[1]), t.weight(vs[1]) - 1.0}, NONE, &o);
  CHECK(o == InsertOutcome::hidden);
  const Index heavy = t.insert(WeightedPoint3{t.point(vs[2]), t.weight(vs[2]) + 1e-3}, NONE, &o);
  CHECK(o == InsertOutcome::inserted);
  CHECK(t.is_vertex(heavy));
  CHECK(t.is_hidden(vs[2]));
  check_valid(t);
  // Batch of repeated points with random weights.
  std::vector<WeightedPoint3> rep;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0, 1e-3);
  for (int r = 0; r < 3; ++r)
    for (std::size_t i = 0; i < base.size(); i += 3) rep.push_back({base[i], u(rng)});
  Triangulation3 t2(Triangulation3::Kind::regular);
  t2.insert(rep);
  check_valid(t2);
}

TEST_CASE("triangulation3 regular: gaussian clusters and grids with weights") {
  for (const Distribution d : {Distribution::gaussian, Distribution::grid}) {
    auto p = random_points3(scaled(4000), d, 13);
    Triangulation3 t(Triangulation3::Kind::regular);
    t.insert(weighted(p, d == Distribution::grid ? 0.3 : 1e-4, 6));
    check_valid(t);
  }
  // Grid with all-equal weights: cospherical everywhere, decided by the perturbation.
  auto g = random_points3(343, Distribution::grid, 0);
  std::vector<WeightedPoint3> w;
  for (const auto& p : g) w.push_back({p, 0.25});
  Triangulation3 t(Triangulation3::Kind::regular);
  t.insert(w);
  CHECK(t.number_of_hidden_points() == 0);
  check_valid(t);
}

TEST_CASE("triangulation3 regular: weighted points in a Delaunay triangulation are rejected") {
  Triangulation3 t;
  std::vector<WeightedPoint3> w = {{{0, 0, 0}, 1}, {{1, 0, 0}, 1}, {{0, 1, 0}, 1}, {{0, 0, 1}, 1}};
  CHECK_THROWS_AS(t.insert(w), InvalidInput);
  Triangulation3 r(Triangulation3::Kind::regular);
  w[2].w = std::nan("");
  CHECK_THROWS_AS(r.insert(w), InvalidInput);
}

TEST_CASE("triangulation3 filters: certified signs equal the exact predicates") {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> gi(0, 3);
  int decided = 0, total = 0;
  for (int it = 0; it < 200000; ++it) {
    Point3 p[5];
    const int mode = it % 4;
    for (auto& q : p) {
      if (mode == 0) q = {u(rng), u(rng), u(rng)};
      else if (mode == 1) q = {double(gi(rng)), double(gi(rng)), double(gi(rng))};  // degenerate
      else if (mode == 2) q = {1e-3 * u(rng) + 1, 1e-3 * u(rng) + 1, 1e-12 * u(rng)};  // flat
      else q = {std::ldexp(u(rng), 90), std::ldexp(u(rng), 90), std::ldexp(u(rng), 90)};
    }
    ++total;
    const Sign fo = tessera::delaunay::detail::orient3d_filter(p[0], p[1], p[2], p[3]);
    const Sign eo = kernel::orient3d(p[0], p[1], p[2], p[3]);
    if (fo != Sign::ZERO) {
      REQUIRE(fo == eo);
      ++decided;
    }
    const Sign fi = tessera::delaunay::detail::insphere_filter(p[0], p[1], p[2], p[3], p[4]);
    if (fi != Sign::ZERO) REQUIRE(fi == kernel::insphere(p[0], p[1], p[2], p[3], p[4]));
  }
  CHECK(decided > total / 2);
}

TEST_CASE("triangulation3 filters: small-integer exact path and perturbation match the kernel") {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> gi(-2, 2);
  int perturbed = 0;
  for (int it = 0; it < 100000; ++it) {
    Point3 p[5];
    for (auto& q : p) q = {double(gi(rng)), double(gi(rng)), double(gi(rng))};
    bool ok = false;
    const Sign o = tessera::delaunay::detail::orient3d_small_integer(p[0], p[1], p[2], p[3], ok);
    REQUIRE(ok);
    REQUIRE(o == kernel::orient3d(p[0], p[1], p[2], p[3]));
    if (o == Sign::NEGATIVE) std::swap(p[0], p[1]);
    if (o == Sign::ZERO) continue;
    bool distinct = true;
    for (int i = 0; i < 4; ++i) distinct &= !(p[i] == p[4]);
    if (!distinct) continue;
    const Sign s = tessera::delaunay::detail::insphere_small_integer(p[0], p[1], p[2], p[3], p[4], ok);
    REQUIRE(s == kernel::insphere(p[0], p[1], p[2], p[3], p[4]));
    if (s != Sign::ZERO) continue;
    ++perturbed;
    require_perturbation_matches(p);
  }
  CHECK(perturbed > 100);
}

TEST_CASE("triangulation3 filters: rounded integer differences are not taken for exact ones") {
  // 1.1 - 0.1 and 2.1 - 0.1 round to 1 and 2: the rounded differences of a, b, c, d are those
  // of a flat configuration, the exact ones are not (the old check of the differences alone
  // answered ZERO here). The in-sphere test must refuse such input as well.
  REQUIRE(1.1 - 0.1 == 1.0);
  REQUIRE(2.1 - 0.1 == 2.0);
  const Point3 a{0.1, 0, 0}, b{1.1, 0, 1}, c{0.1, 1, 0}, d{2.1, 0, 2};
  REQUIRE(kernel::orient3d(a, b, c, d) != Sign::ZERO);
  bool ok = true;
  const Sign o = tessera::delaunay::detail::orient3d_small_integer(a, b, c, d, ok);
  CHECK_FALSE(ok);
  CHECK((!ok || o == kernel::orient3d(a, b, c, d)));
  const Point3 e{0.1, 0, 0}, x{1.1, 0, 0}, y{0.1, 1, 0}, z{0.1, 0, 1}, w{1.1, 1, 1};
  const Sign s = tessera::delaunay::detail::insphere_small_integer(x, y, z, w, e, ok);
  CHECK_FALSE(ok);
  CHECK((!ok || s == kernel::insphere(x, y, z, w, e)));
}

TEST_CASE("triangulation3 filters: small-integer paths on near-integer input match the kernel") {
  // Integer points in a small box, some coordinates replaced by near-integers (k + 0.1, whose
  // differences may round to integers, k + 2^-60, k - 2^-40) or large integers: the small-integer
  // paths must either refuse or give the exact answer, and the perturbation (its small-integer
  // branch and its generic one) must equal the kernel's.
  std::mt19937_64 rng(19);
  std::uniform_int_distribution<int> gi(-2, 2);
  auto coord = [&]() {
    const double k = double(gi(rng));
    switch (rng() % 16) {
      case 0: return k + 0.1;
      case 1: return k + 0x1p-60;
      case 2: return k - 0x1p-40;
      case 3: return k + 0x1p52;
      default: return k;
    }
  };
  const int n = int(std::max(20000.0, 150000.0 * scale()));
  int small_orient = 0, small_sphere = 0, perturbed = 0;
  for (int it = 0; it < n; ++it) {
    Point3 p[5];
    for (auto& q : p) q = {coord(), coord(), coord()};
    bool ok = false;
    const Sign o = tessera::delaunay::detail::orient3d_small_integer(p[0], p[1], p[2], p[3], ok);
    const Sign ko = kernel::orient3d(p[0], p[1], p[2], p[3]);
    if (ok) {
      ++small_orient;
      REQUIRE(o == ko);
    }
    if (ko == Sign::ZERO) continue;
    if (ko == Sign::NEGATIVE) std::swap(p[0], p[1]);
    bool distinct = true;
    for (int i = 0; i < 5; ++i)
      for (int j = i + 1; j < 5; ++j) distinct &= !(p[i] == p[j]);
    if (!distinct) continue;
    const Sign s = tessera::delaunay::detail::insphere_small_integer(p[0], p[1], p[2], p[3], p[4], ok);
    const Sign ks = kernel::insphere(p[0], p[1], p[2], p[3], p[4]);
    if (ok) {
      ++small_sphere;
      REQUIRE(s == ks);
    }
    if (ks != Sign::ZERO) continue;
    ++perturbed;
    require_perturbation_matches(p);
  }
  MESSAGE("small orient ", small_orient, ", small insphere ", small_sphere, ", perturbed ",
          perturbed, " of ", n);
  CHECK(small_orient > n / 20);
  CHECK(small_sphere > n / 100);
  CHECK(perturbed > n / 1000);
}

TEST_CASE("triangulation3 filters: power filter agrees with kernel::power_test3") {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1), uw(0, 0.1);
  int decided = 0, near = 0;
  for (int it = 0; it < 100000; ++it) {
    WeightedPoint3 q[5];
    for (auto& x : q) x = {{u(rng), u(rng), u(rng)}, uw(rng)};
    if (it % 2 == 1) {
      // Put e (almost) on the orthosphere of a..d: power distance ~ 0.
      const double s0 = squared_norm(q[0].p) - q[0].w;
      // Solve 2 c.(p_i - p_0) = |p_i|^2 - w_i - s0 for the orthocenter c.
      Point3 r[3];
      double rhs[3];
      for (int i = 0; i < 3; ++i) {
        r[i] = 2.0 * (q[i + 1].p - q[0].p);
        rhs[i] = squared_norm(q[i + 1].p) - q[i + 1].w - s0;
      }
      const double det = dot(r[0], cross(r[1], r[2]));
      if (std::fabs(det) < 1e-6) continue;
      const Point3 c = (1.0 / det) * (rhs[0] * cross(r[1], r[2]) + rhs[1] * cross(r[2], r[0]) +
                                      rhs[2] * cross(r[0], r[1]));
      q[4].w = squared_distance(q[4].p, c) - (squared_distance(q[0].p, c) - q[0].w);
      ++near;
    }
    const Sign f = tessera::delaunay::detail::power_filter(q[0].p, q[0].w, q[1].p, q[1].w, q[2].p,
                                                           q[2].w, q[3].p, q[3].w, q[4].p, q[4].w);
    if (f == Sign::ZERO) continue;
    ++decided;
    REQUIRE(f == kernel::power_test3(q[0], q[1], q[2], q[3], q[4]));
  }
  CHECK(decided > 50000);
  CHECK(near > 1000);
}

TEST_CASE("triangulation3 filters: the small-integer batch forms agree with the kernel") {
  // The forms used when a batch's coordinates are integers in a box at most 256 wide
  // (static_exact_insphere_): the orientation in plain double, the perturbation with one integer
  // key per point, the coplanar in-circle test in int64. Degenerate input on purpose: small
  // boxes (many exact zeros), boxes of width exactly 256, coplanar points on axis and diagonal
  // planes, offsets so that the coordinates are not near 0.
  namespace dd = tessera::delaunay::detail;
  std::mt19937_64 rng(7);
  const int iterations = int(scaled(300000));
  long coplanar = 0, cocircular = 0, zeros = 0, orients = 0;
  for (int it = 0; it < iterations; ++it) {
    const int R = it % 3 == 0 ? 3 : (it % 3 == 1 ? 8 : 256);
    const int off = int(rng() % 1000) - 500;
    std::uniform_int_distribution<int> u(0, R);
    auto pt = [&] { return Point3{double(u(rng) + off), double(u(rng) - off), double(u(rng) + 2 * off)}; };
    auto distinct = [](const Point3* p, int n) {
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < i; ++j)
          if (p[i] == p[j]) return false;
      return true;
    };
    Point3 p[4];
    const int mode = int(rng() % 3);
    for (auto& x : p) {
      x = pt();
      if (mode == 0) x.z = p[0].z;
      else if (mode == 1) x.y = p[0].y;
      else if (x.z = p[0].z + (x.x - p[0].x); std::fabs(x.z - p[0].z) > R) x.z = p[0].z;
    }
    if (distinct(p, 4) && kernel::orient3d(p[0], p[1], p[2], p[3]) == Sign::ZERO &&
        kernel::coplanar_orient(p[0], p[1], p[2]) != Sign::ZERO) {
      bool ok = false;
      const Sign a = dd::coplanar_circle_perturbed_small_batch(p[0], p[1], p[2], p[3], ok);
      REQUIRE(ok);
      REQUIRE(a == kernel::coplanar_side_of_bounded_circle_perturbed(p[0], p[1], p[2], p[3]));
      ++coplanar;
      cocircular += kernel::coplanar_side_of_bounded_circle(p[0], p[1], p[2], p[3]) == Sign::ZERO;
    }
    Point3 q[5];
    for (auto& x : q) x = pt();
    const Sign o = kernel::orient3d(q[0], q[1], q[2], q[3]);
    if (o == Sign::ZERO || !distinct(q, 5)) continue;
    if (o == Sign::NEGATIVE) std::swap(q[0], q[1]);
    REQUIRE(dd::orient3d_small_batch(q[0], q[1], q[4], q[3]) == kernel::orient3d(q[0], q[1], q[4], q[3]));
    ++orients;
    if (kernel::insphere(q[0], q[1], q[2], q[3], q[4]) != Sign::ZERO) continue;
    REQUIRE(dd::insphere_perturbation_small_batch(q[0], q[1], q[2], q[3], q[4]) ==
            kernel::insphere_perturbed(q[0], q[1], q[2], q[3], q[4]));
    ++zeros;
  }
  // Exact zeros across the whole 256-wide box, where the keys' digits are used in full: points
  // on the sphere (and on the circles) of radius 125 about an integer centre.
  std::vector<Point3> sphere, circle[3];  // circle k: in the plane of constant coordinate k
  for (int x = -125; x <= 125; ++x)
    for (int y = -125; y <= 125; ++y) {
      const int z2 = 125 * 125 - x * x - y * y;
      if (z2 < 0) continue;
      const int z = int(std::lround(std::sqrt(double(z2))));
      if (z * z != z2) continue;
      for (const int sz : {z, -z}) {
        sphere.push_back(Point3{double(x + 300), double(y - 700), double(sz + 41)});
        if (sz == 0) break;
      }
      if (z == 0) {
        circle[0].push_back(Point3{41.0, double(x + 300), double(y - 700)});
        circle[1].push_back(Point3{double(y - 700), 41.0, double(x + 300)});
        circle[2].push_back(Point3{double(x + 300), double(y - 700), 41.0});
      }
    }
  REQUIRE(sphere.size() > 100);
  REQUIRE(circle[0].size() >= 20);
  long wide_zeros = 0, wide_cocircular = 0;
  for (int it = 0; it < int(scaled(20000)); ++it) {
    Point3 q[5];
    for (auto& x : q) x = sphere[rng() % sphere.size()];
    const Sign o = kernel::orient3d(q[0], q[1], q[2], q[3]);
    bool ok5 = o != Sign::ZERO;
    for (int i = 0; i < 5 && ok5; ++i)
      for (int j = 0; j < i; ++j) ok5 = ok5 && !(q[i] == q[j]);
    if (ok5) {
      if (o == Sign::NEGATIVE) std::swap(q[0], q[1]);
      REQUIRE(kernel::insphere(q[0], q[1], q[2], q[3], q[4]) == Sign::ZERO);
      REQUIRE(dd::insphere_perturbation_small_batch(q[0], q[1], q[2], q[3], q[4]) ==
              kernel::insphere_perturbed(q[0], q[1], q[2], q[3], q[4]));
      ++wide_zeros;
    }
    Point3 c[4];
    const auto& plane = circle[it % 3];
    for (auto& x : c) x = plane[rng() % plane.size()];
    bool ok4 = kernel::coplanar_orient(c[0], c[1], c[2]) != Sign::ZERO;
    for (int i = 0; i < 4 && ok4; ++i)
      for (int j = 0; j < i; ++j) ok4 = ok4 && !(c[i] == c[j]);
    if (ok4) {
      bool ok = false;
      REQUIRE(dd::coplanar_circle_perturbed_small_batch(c[0], c[1], c[2], c[3], ok) ==
              kernel::coplanar_side_of_bounded_circle_perturbed(c[0], c[1], c[2], c[3]));
      REQUIRE(ok);
      ++wide_cocircular;
    }
  }
  CHECK(wide_zeros > 1000);
  CHECK(wide_cocircular > 1000);
  // Each form was exercised, its degenerate branch included.
  CHECK(coplanar > iterations / 20);
  CHECK(cocircular > 0);
  CHECK(orients > iterations / 4);
  CHECK(zeros > 0);
  MESSAGE("coplanar ", coplanar, " (cocircular ", cocircular, "), orientations ", orients, ", exact in-sphere zeros ", zeros);
}
