// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <set>

#include "tessera/delaunay/spatial_sort.h"

using namespace tessera;
using namespace tessera::delaunay;

TEST_CASE("spatial_sort: hilbert_key visits every cell of a 3D grid once, by unit steps") {
  // Order 1..5 curves on 2^b x 2^b x 2^b grids: the keys are a bijection onto 0..8^b - 1 and
  // consecutive keys are face-adjacent cells (the defining property of a Hilbert curve).
  for (int bits = 1; bits <= 5; ++bits) {
    CAPTURE(bits);
    const int side = 1 << bits;
    std::vector<std::array<int, 3>> by_key(side * side * side, {-1, -1, -1});
    for (int i = 0; i < side; ++i)
      for (int j = 0; j < side; ++j)
        for (int k = 0; k < side; ++k) {
          const std::uint32_t q[3] = {std::uint32_t(i), std::uint32_t(j), std::uint32_t(k)};
          const auto key = hilbert_key<3>(q, bits);
          REQUIRE(key < by_key.size());
          CHECK(by_key[key][0] == -1);
          by_key[key] = {i, j, k};
        }
    for (std::size_t t = 1; t < by_key.size(); ++t) {
      int d = 0;
      for (int c = 0; c < 3; ++c) d += std::abs(by_key[t][c] - by_key[t - 1][c]);
      CHECK(d == 1);
    }
  }
}

TEST_CASE("spatial_sort: hilbert_key is a unit-step bijection in 2D and 4D") {
  for (int dim : {2, 4})
    for (int bits = 1; bits <= 3; ++bits) {
      CAPTURE(dim);
      CAPTURE(bits);
      const int side = 1 << bits;
      const int cells = dim == 2 ? side * side : side * side * side * side;
      std::vector<std::array<int, 4>> by_key(cells, {-1, -1, -1, -1});
      for (int c = 0; c < cells; ++c) {
        int v[4] = {c % side, (c / side) % side, (c / side / side) % side, c / side / side / side};
        std::uint64_t key;
        if (dim == 2) {
          const std::uint32_t q[2] = {std::uint32_t(v[0]), std::uint32_t(v[1])};
          key = hilbert_key<2>(q, bits);
        } else {
          const std::uint32_t q[4] = {std::uint32_t(v[0]), std::uint32_t(v[1]), std::uint32_t(v[2]),
                                      std::uint32_t(v[3])};
          key = hilbert_key<4>(q, bits);
        }
        REQUIRE(key < std::uint64_t(cells));
        CHECK(by_key[key][0] == -1);
        by_key[key] = {v[0], v[1], v[2], v[3]};
      }
      for (int t = 1; t < cells; ++t) {
        int d = 0;
        for (int c = 0; c < 4; ++c) d += std::abs(by_key[t][c] - by_key[t - 1][c]);
        CHECK(d == 1);
      }
    }
}

TEST_CASE("spatial_sort: returns a permutation and keeps consecutive points close") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const std::size_t n = 20000;
  std::vector<Point3> pts(n);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  for (bool brio : {false, true}) {
    SpatialSortOptions o;
    o.brio = brio;
    const auto order = spatial_sort(std::span<const Point3>(pts), o);
    REQUIRE(order.size() == n);
    std::vector<Index> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < n; ++i) REQUIRE(sorted[i] == i);
    // Mean step between consecutive points: random order gives ~0.66; a Hilbert order of 20000
    // points gives ~ n^(-1/3) ~ 0.04. BRIO adds one long jump per round.
    double total = 0;
    for (std::size_t i = 1; i < n; ++i) total += distance(pts[order[i]], pts[order[i - 1]]);
    CHECK(total / double(n - 1) < 0.1);
  }
}

TEST_CASE("spatial_sort: BRIO is deterministic for a seed and handles degenerate input") {
  std::vector<Point3> pts(1000, Point3{1, 2, 3});  // all equal: zero extent on every axis
  pts.push_back({NAN, 0, 0});                      // must not crash
  pts.push_back({1e308, -1e308, 0});
  const auto a = spatial_sort(std::span<const Point3>(pts));
  const auto b = spatial_sort(std::span<const Point3>(pts));
  CHECK(a == b);
  CHECK(a.size() == pts.size());
  CHECK(spatial_sort(std::span<const Point3>()).empty());
}

TEST_CASE("spatial_sort: BRIO rounds start with a random sample of the whole box") {
  // The first round is a random sample: its points fill all eight octants of the unit cube,
  // where a plain Hilbert order's first points all lie in one octant. A different seed draws
  // other rounds.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  const std::size_t n = 100000;
  std::vector<Point3> pts(n);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  for (bool brio : {true, false}) {
    SpatialSortOptions o;
    o.brio = brio;
    const auto order = spatial_sort(std::span<const Point3>(pts), o);
    std::set<int> octants;
    for (std::size_t i = 0; i < 100; ++i) {
      const Point3& p = pts[order[i]];
      octants.insert(int(p.x > 0.5) + 2 * int(p.y > 0.5) + 4 * int(p.z > 0.5));
    }
    if (brio)
      CHECK(octants.size() == 8);
    else
      CHECK(octants.size() == 1);
  }
  SpatialSortOptions other;
  other.seed = 5;
  CHECK(spatial_sort(std::span<const Point3>(pts)) !=
        spatial_sort(std::span<const Point3>(pts), other));
}

TEST_CASE("spatial_sort: caller's scratch memory gives the same order, too small is ignored") {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0, 1);
  for (const std::size_t n : {std::size_t(3000), std::size_t(50000)}) {  // std::sort / radix
    CAPTURE(n);
    std::vector<Point3> pts(n);
    for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
    const auto plain = spatial_sort(std::span<const Point3>(pts));
    std::vector<unsigned char> mem(spatial_sort_scratch_bytes(n) + 7, 0xAB);
    SpatialSortOptions o;
    o.scratch = mem.data() + 7;  // unaligned on purpose
    o.scratch_bytes = mem.size() - 7;
    CHECK(spatial_sort(std::span<const Point3>(pts), o) == plain);
    // used: at least the keys (8 bytes per point, hardly any byte of them 0xAB) were written
    CHECK(mem.size() - std::size_t(std::count(mem.begin(), mem.end(), 0xAB)) > 7 * n);
    std::vector<unsigned char> small(spatial_sort_scratch_bytes(n) / 2, 0xCD);
    o.scratch = small.data();
    o.scratch_bytes = small.size();
    CHECK(spatial_sort(std::span<const Point3>(pts), o) == plain);
    CHECK(std::all_of(small.begin(), small.end(), [](unsigned char c) { return c == 0xCD; }));
  }
}

TEST_CASE("spatial_sort: ranks are the inverse of the order") {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0, 1);
  for (const std::size_t n : {std::size_t(1), std::size_t(3000), std::size_t(50000)}) {
    CAPTURE(n);
    std::vector<Point3> pts(n);
    for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
    const auto order = spatial_sort(std::span<const Point3>(pts));
    SpatialSortOptions o;
    o.ranks = true;
    const auto rank = spatial_sort(std::span<const Point3>(pts), o);
    REQUIRE(rank.size() == n);
    bool inverse = true;
    for (std::size_t r = 0; r < n; ++r) inverse = inverse && rank[order[r]] == Index(r);
    CHECK(inverse);
  }
}
