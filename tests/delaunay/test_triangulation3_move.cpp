// SPDX-License-Identifier: MIT
// Triangulation3::move() and set_weight(): small (in-place) and large moves, moves onto existing
// vertices, hull vertices, degenerate remainders; weight increases and decreases that hide and
// reveal points; random mixed sequences with validate() after each batch; the observer. Final
// triangulations are compared cell by cell with the one built from scratch.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "tessera/common/error.h"
#include "tessera/delaunay/point_sets.h"
#include "triangulation3_remove_support.h"

using namespace remove_test;

namespace {
double uniform(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1p-53; }

std::vector<WeightedPoint3> weighted(const std::vector<Point3>& p, double max_w, std::uint64_t seed) {
  const auto w = random_weights(p.size(), max_w, seed);
  std::vector<WeightedPoint3> out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) out[i] = {p[i], w[i]};
  return out;
}

/// Moves random alive vertices by up to `step`; returns how many moves kept their index.
std::size_t random_moves(Triangulation3& t, std::size_t count, double step, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const Index v = Index(rng() % t.vertex_capacity());
    if (!t.is_vertex(v)) continue;
    const Point3 q = t.point(v);
    const Point3 p{q.x + step * (2 * uniform(rng) - 1), q.y + step * (2 * uniform(rng) - 1),
                   q.z + step * (2 * uniform(rng) - 1)};
    const Index r = t.move(v, p);
    if (r == v) {
      ++kept;
      if (t.is_vertex(v)) CHECK(t.point(v) == p);
    }
    if (i % 100 == 99) check_valid(t);
  }
  check_valid(t);
  return kept;
}
}  // namespace

TEST_CASE("triangulation3_move: small moves (in place) and large moves (remove + insert)") {
  Triangulation3 t;
  const std::size_t n = scaled(2000);
  t.insert(random_points3(n, Distribution::uniform, 51));
  CHECK(random_moves(t, n / 2, 1e-4, 52) > 0);
  check_same_as_rebuilt(t);
  random_moves(t, n / 4, 0.5, 53);  // many leave the star invalid; some leave the hull
  CHECK(t.number_of_vertices() == n);
  check_same_as_rebuilt(t);
}

TEST_CASE("triangulation3_move: grid vertices moved onto grid positions (degenerate)") {
  const auto grid = random_points3(216, Distribution::grid, 0);
  Triangulation3 t;
  t.insert(grid);
  std::mt19937_64 rng(54);
  for (int i = 0; i < 150; ++i) {
    const Index v = Index(rng() % t.vertex_capacity());
    if (!t.is_vertex(v)) continue;
    const Point3 q = t.point(v);
    // half-integer moves: new cospherical and coplanar configurations
    const Point3 p{q.x + 0.5 * double(int(rng() % 3) - 1), q.y + 0.5 * double(int(rng() % 3) - 1),
                   q.z + 0.5 * double(int(rng() % 3) - 1)};
    t.move(v, p);
    if (i % 25 == 0) check_valid(t);
  }
  check_valid(t);
  check_same_as_rebuilt(t);
}

TEST_CASE("triangulation3_move: onto an existing vertex removes the moved one") {
  Triangulation3 t;
  const auto pts = random_points3(200, Distribution::uniform, 55);
  const auto ids = t.insert(pts);
  const Index a = ids[3], b = ids[7];
  const std::size_t dup0 = t.number_of_duplicates();
  const Index r = t.move(a, pts[7]);
  CHECK(r == b);
  CHECK_FALSE(t.is_vertex(a));
  CHECK(t.is_vertex(b));
  CHECK(t.number_of_vertices() == 199);
  CHECK(t.number_of_duplicates() == dup0 + 1);
  check_valid(t);
  check_same_as_rebuilt(t);
  CHECK(t.move(b, pts[7]) == b);  // no-op
  CHECK_THROWS_AS(t.move(a, pts[0]), tessera::InvalidInput);  // dead vertex
  CHECK_THROWS_AS(t.move(b, Point3{NAN, 0, 0}), tessera::InvalidInput);
}

TEST_CASE("triangulation3_move: the last tetrahedron can be turned inside out") {
  Triangulation3 t;
  const Index v = t.insert(std::vector<Point3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}})[3];
  CHECK(t.move(v, {0.1, 0.2, 2.0}) == v);  // in place
  check_valid(t);
  CHECK(t.move(v, {0.2, 0.1, -1.0}) == v);  // through the opposite facet: rebuild
  check_valid(t);
  CHECK(t.number_of_finite_cells() == 1);
  CHECK_THROWS_AS(t.move(v, {0.3, 0.3, 0.0}), tessera::InvalidInput);  // flat
  check_valid(t);
  CHECK(t.point(v) == Point3{0.2, 0.1, -1.0});
}

TEST_CASE("triangulation3_move: regular triangulation moves") {
  Triangulation3 t(Triangulation3::Kind::regular);
  const std::size_t n = scaled(2000);
  t.insert(weighted(random_points3(n, Distribution::uniform, 56), 4e-3, 57));
  random_moves(t, n / 2, 2e-3, 58);
  check_same_as_rebuilt(t);
  random_moves(t, n / 4, 0.3, 59);
  check_same_as_rebuilt(t);
  // Move hidden points too.
  std::mt19937_64 rng(60);
  for (Index v = 0; v < t.vertex_capacity(); ++v)
    if (t.is_hidden(v)) t.move(v, {uniform(rng), uniform(rng), uniform(rng)});
  check_valid(t);
  check_same_as_rebuilt(t);
}

TEST_CASE("triangulation3_move: set_weight up and down, hiding and revealing") {
  Triangulation3 t(Triangulation3::Kind::regular);
  const std::size_t n = scaled(2000);
  t.insert(weighted(random_points3(n, Distribution::uniform, 61), 1e-3, 62));
  std::mt19937_64 rng(63);
  std::size_t hid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Index v = Index(rng() % t.vertex_capacity());
    if (!t.is_vertex(v) && !t.is_hidden(v)) continue;
    // Mostly small changes, sometimes a heavy point that hides its neighbours.
    const double w = (i % 50 == 0) ? 0.02 : 3e-3 * (2 * uniform(rng) - 0.5);
    t.set_weight(v, w);
    CHECK(t.weight(v) == w);
    hid += t.is_hidden(v);
    if (i % 100 == 99) check_valid(t);
  }
  check_valid(t);
  MESSAGE("hidden points at the end: " << t.number_of_hidden_points());
  CHECK(t.number_of_vertices() + t.number_of_hidden_points() == n);
  check_same_as_rebuilt(t);
  Triangulation3 d;
  d.insert(random_points3(50, Distribution::uniform, 64));
  CHECK_THROWS_AS(d.set_weight(0, 1.0), tessera::InvalidInput);
}

TEST_CASE("triangulation3_move: random mixed sequences with the observer") {
  for (const auto kind : {Triangulation3::Kind::delaunay, Triangulation3::Kind::regular}) {
    Triangulation3 t(kind);
    const auto pts = random_points3(scaled(1500), Distribution::uniform, 65);
    const auto w = random_weights(pts.size(), 3e-3, 66);
    std::size_t next = pts.size() / 2;
    std::vector<WeightedPoint3> first;
    for (std::size_t i = 0; i < next; ++i) first.push_back({pts[i], w[i]});
    if (kind == Triangulation3::Kind::regular) t.insert(first);
    else t.insert(std::span<const Point3>(pts.data(), next));
    MirrorObserver obs(t);
    t.set_observer(&obs);
    std::mt19937_64 rng(67);
    for (int op = 0; op < 1200; ++op) {
      const int what = int(rng() % 4);
      const Index v = Index(rng() % t.vertex_capacity());
      const bool live = t.is_vertex(v) || t.is_hidden(v);
      if (what == 0 && next < pts.size()) {
        if (kind == Triangulation3::Kind::regular) t.insert(WeightedPoint3{pts[next], w[next]});
        else t.insert(pts[next]);
        ++next;
      } else if (what == 1 && live && t.number_of_vertices() > 50) {
        t.remove(v);
      } else if (what == 2 && live) {
        const Point3 q = t.point(v);
        const double s = (rng() % 2) ? 1e-3 : 0.2;
        t.move(v, {q.x + s * (2 * uniform(rng) - 1), q.y + s * (2 * uniform(rng) - 1),
                   q.z + s * (2 * uniform(rng) - 1)});
      } else if (what == 3 && live && kind == Triangulation3::Kind::regular) {
        t.set_weight(v, 4e-3 * (2 * uniform(rng) - 0.5));
      }
      if (op % 200 == 199) check_valid(t);
    }
    t.set_observer(nullptr);
    CHECK(obs.errors_ == 0);
    CHECK(obs.agrees());
    check_valid(t);
    check_same_as_rebuilt(t);
  }
}
