// SPDX-License-Identifier: MIT
// Triangulation3::remove(): random removals (Delaunay and regular) with validate() after each
// batch, hull vertices, degenerate inputs (grid, cospherical, planar link), removal down to the
// last tetrahedron, hidden points, the observer. Every final triangulation is compared, cell by
// cell, with the one built from scratch from the remaining points (the perturbed triangulation is
// unique).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "tessera/common/error.h"
#include "tessera/delaunay/point_sets.h"
#include "triangulation3_remove_support.h"

using namespace remove_test;

namespace {
std::vector<Index> shuffled(std::size_t n, std::uint64_t seed) {
  std::vector<Index> ids(n);
  std::iota(ids.begin(), ids.end(), Index(0));
  std::mt19937_64 rng(seed);
  std::shuffle(ids.begin(), ids.end(), rng);
  return ids;
}

/// Removes `count` vertices in random order, validating every `batch` removals.
void remove_random(Triangulation3& t, std::size_t count, std::size_t batch, std::uint64_t seed) {
  const auto order = shuffled(t.vertex_capacity(), seed);
  std::size_t done = 0;
  for (const Index v : order) {
    if (done == count) break;
    if (!t.is_vertex(v) && !t.is_hidden(v)) continue;
    t.remove(v);
    CHECK_FALSE(t.is_vertex(v));
    CHECK_FALSE(t.is_hidden(v));
    if (++done % batch == 0) check_valid(t);
  }
  check_valid(t);
}

std::vector<WeightedPoint3> weighted(const std::vector<Point3>& p, double max_w, std::uint64_t seed) {
  const auto w = random_weights(p.size(), max_w, seed);
  std::vector<WeightedPoint3> out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) out[i] = {p[i], w[i]};
  return out;
}
}  // namespace

TEST_CASE("triangulation3_remove: random Delaunay removals equal building without the points") {
  const std::size_t n = scaled(3000);
  Triangulation3 t;
  t.insert(random_points3(n, Distribution::uniform, 11));
  remove_random(t, n / 2, 100, 5);
  CHECK(t.number_of_vertices() == n - n / 2);
  check_same_as_rebuilt(t);
}

TEST_CASE("triangulation3_remove: gaussian clusters") {
  const std::size_t n = scaled(2000);
  Triangulation3 t;
  t.insert(random_points3(n, Distribution::gaussian, 3));
  remove_random(t, n / 3, 100, 6);
  check_same_as_rebuilt(t);
}

TEST_CASE("triangulation3_remove: grid (degenerate, cospherical cells)") {
  const std::size_t n = scale() < 0.5 ? 216 : 512;  // 6^3 or 8^3
  const auto grid = random_points3(n, Distribution::grid, 0);
  Triangulation3 t;
  t.insert(grid);
  remove_random(t, n / 2, 32, 7);
  check_same_as_rebuilt(t);
}

TEST_CASE("triangulation3_remove: points on a sphere (all hull vertices, cospherical)") {
  const std::size_t n = scaled(1000);
  Triangulation3 t;
  t.insert(random_points3(n, Distribution::sphere, 4));
  remove_random(t, n - 40, 50, 8);
  check_same_as_rebuilt(t);
}

TEST_CASE("triangulation3_remove: hull vertices of a cube") {
  // Cube corners (all cospherical) plus interior points; remove the corners one by one.
  std::vector<Point3> p;
  for (int i = 0; i < 8; ++i) p.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  const auto in = random_points3(scaled(200), Distribution::uniform, 9);
  for (const auto& q : in) p.push_back({0.1 + 0.8 * q.x, 0.1 + 0.8 * q.y, 0.1 + 0.8 * q.z});
  Triangulation3 t;
  const auto ids = t.insert(p);
  for (Index v = 0; v < 8; ++v) {
    t.remove(ids[v]);
    check_valid(t);
  }
  check_same_as_rebuilt(t);
}

TEST_CASE("triangulation3_remove: down to the last tetrahedron, then refuse") {
  Triangulation3 t;
  const std::size_t n = 60;
  t.insert(random_points3(n, Distribution::uniform, 12));
  const auto order = shuffled(n, 13);
  std::size_t i = 0;
  for (; t.number_of_vertices() > 4; ++i) {
    t.remove(order[i]);
    check_valid(t);
  }
  CHECK(t.number_of_finite_cells() == 1);
  check_same_as_rebuilt(t);
  // Fewer than 4 vertices would remain: InvalidInput, triangulation unchanged.
  const auto before = cell_set(t);
  CHECK_THROWS_AS(t.remove(order[i]), tessera::InvalidInput);
  CHECK(t.number_of_vertices() == 4);
  CHECK(cell_set(t) == before);
  check_valid(t);
  CHECK_THROWS_AS(t.remove(order[0]), tessera::InvalidInput);       // already removed
  CHECK_THROWS_AS(t.remove(Index(n + 5)), tessera::InvalidInput);   // never existed
  CHECK_THROWS_AS(t.remove(INFINITE_VERTEX), tessera::InvalidInput);
}

TEST_CASE("triangulation3_remove: hull vertex with a planar link") {
  // A planar grid, one apex above and one point below: the apex's link is planar (plus the
  // infinite vertex), so the auxiliary triangulation needs a vertex from outside the link.
  std::vector<Point3> p;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) p.push_back({double(i), double(j), 0.0});
  p.push_back({2.0, 2.0, 3.0});   // apex, vertex 25
  p.push_back({2.1, 1.9, -4.0});  // below, vertex 26
  Triangulation3 t;
  const auto ids = t.insert(p);
  t.remove(ids[25]);
  check_valid(t);
  check_same_as_rebuilt(t);
  // Now every other vertex is coplanar: removing the last point off the plane is refused.
  const auto before = cell_set(t);
  CHECK_THROWS_AS(t.remove(ids[26]), tessera::InvalidInput);
  CHECK(cell_set(t) == before);
  check_valid(t);
}

TEST_CASE("triangulation3_remove: regular triangulation, hidden points reappear") {
  const std::size_t n = scaled(3000);
  // Weights of the order of the squared spacing, so that some points are hidden at any scale.
  const double max_w = 4e-3 * std::pow(3000.0 / double(n), 2.0 / 3.0);
  const auto pts = weighted(random_points3(n, Distribution::uniform, 21), max_w, 22);
  Triangulation3 t(Triangulation3::Kind::regular);
  t.insert(pts);
  const std::size_t hidden0 = t.number_of_hidden_points();
  CHECK(hidden0 > 0);
  // Remove only alive vertices first: hidden points under them must come back.
  const auto order = shuffled(n, 23);
  std::size_t done = 0;
  for (const Index v : order) {
    if (done == n / 3) break;
    if (!t.is_vertex(v)) continue;
    t.remove(v);
    if (++done % 100 == 0) check_valid(t);
  }
  check_valid(t);
  MESSAGE("hidden before " << hidden0 << ", after " << t.number_of_hidden_points());
  CHECK(t.number_of_hidden_points() < hidden0);
  check_same_as_rebuilt(t);
  // Then anything, hidden points included.
  remove_random(t, n / 4, 100, 24);
  check_same_as_rebuilt(t);
}

TEST_CASE("triangulation3_remove: regular grid with equal and different weights") {
  const auto grid = random_points3(216, Distribution::grid, 0);
  std::vector<WeightedPoint3> p;
  for (std::size_t i = 0; i < grid.size(); ++i) p.push_back({grid[i], (i % 3 == 0) ? 0.3 : 0.0});
  // Lighter points at the places of some vertices (hidden on insertion).
  for (std::size_t i = 0; i < grid.size(); i += 7) p.push_back({grid[i], -0.2});
  Triangulation3 t(Triangulation3::Kind::regular);
  t.insert(p);
  CHECK(t.number_of_hidden_points() > 0);
  remove_random(t, 120, 20, 25);
  check_same_as_rebuilt(t);
}

TEST_CASE("triangulation3_remove: the observer sees destroyed cells first, then created ones") {
  Triangulation3 t(Triangulation3::Kind::regular);
  t.insert(weighted(random_points3(scaled(800), Distribution::uniform, 31), 3e-3, 32));
  MirrorObserver obs(t);
  t.set_observer(&obs);
  remove_random(t, t.vertex_capacity() / 2, 50, 33);
  t.set_observer(nullptr);
  CHECK(obs.errors_ == 0);
  CHECK(obs.destroyed_calls_ > 0);
  CHECK(obs.agrees());
}

TEST_CASE("triangulation3_remove: interleaved insertions and removals") {
  Triangulation3 t;
  const auto pts = random_points3(scaled(4000), Distribution::uniform, 41);
  const std::size_t half = pts.size() / 2;
  t.insert(std::span<const Point3>(pts.data(), half));
  std::mt19937_64 rng(42);
  std::size_t next = half;
  for (int round = 0; round < 20; ++round) {
    for (int i = 0; i < 50 && next < pts.size(); ++i) t.insert(pts[next++]);
    for (int i = 0; i < 50; ++i) {
      const Index v = Index(rng() % t.vertex_capacity());
      if (t.is_vertex(v)) t.remove(v);
    }
    check_valid(t);
  }
  check_same_as_rebuilt(t);
}

TEST_CASE("triangulation3_remove: a vertex of huge degree (centre of a sphere)") {
  // The centre is adjacent to every point of the sphere: its star has ~2n cells and its link is
  // cospherical, the worst case of the auxiliary triangulation.
  const std::size_t m = scaled(600);
  auto p = random_points3(m, Distribution::sphere, 14);
  p.push_back({0.0, 0.0, 0.0});
  Triangulation3 t;
  const auto ids = t.insert(p);
  std::vector<Index> star;
  t.incident_cells(ids.back(), star);
  CHECK(star.size() > m);  // ~2m cells (huge stars take the hash-set growth path)
  t.remove(ids.back());
  check_valid(t);
  check_same_as_rebuilt(t);
}

namespace {
/// Removes one vertex of another triangulation from inside a callback (nested removal).
class NestedRemover : public Triangulation3Observer {
 public:
  explicit NestedRemover(Triangulation3& other) : other_(other) {}
  void cells_destroyed(std::span<const Index>) override {
    while (next_ < other_.vertex_capacity() && !other_.is_vertex(next_)) ++next_;
    if (next_ < other_.vertex_capacity() && other_.number_of_vertices() > 20) other_.remove(next_);
  }
  Triangulation3& other_;
  Index next_ = 0;
};
}  // namespace

TEST_CASE("triangulation3_remove: an observer may remove vertices of another triangulation") {
  Triangulation3 a, b(Triangulation3::Kind::regular);
  a.insert(random_points3(300, Distribution::uniform, 15));
  b.insert(weighted(random_points3(300, Distribution::uniform, 16), 2e-3, 17));
  NestedRemover obs(b);
  a.set_observer(&obs);
  remove_random(a, 100, 25, 18);
  a.set_observer(nullptr);
  check_valid(b);
  CHECK(b.number_of_vertices() + b.number_of_hidden_points() < 300);
  check_same_as_rebuilt(a);
  check_same_as_rebuilt(b);
}
