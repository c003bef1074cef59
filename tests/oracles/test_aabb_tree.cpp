// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "tessera/oracles/aabb_tree.h"
#include "tessera/oracles/triangle_tests.h"

using namespace tessera;
using namespace tessera::oracles;

namespace {

struct Soup {
  std::vector<std::array<Point3, 3>> tris;
  std::vector<Box3> boxes;
};

Soup random_soup(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), s(-0.05, 0.05);
  Soup soup;
  for (int i = 0; i < n; ++i) {
    const Point3 c{u(rng), u(rng), u(rng)};
    std::array<Point3, 3> t{c + Point3{s(rng), s(rng), s(rng)}, c + Point3{s(rng), s(rng), s(rng)},
                            c + Point3{s(rng), s(rng), s(rng)}};
    Box3 b{t[0], t[0]};
    for (const auto& p : t)
      for (std::size_t k = 0; k < 3; ++k) {
        b.lo[k] = std::min(b.lo[k], p[k]);
        b.hi[k] = std::max(b.hi[k], p[k]);
      }
    soup.tris.push_back(t);
    soup.boxes.push_back(b);
  }
  return soup;
}

int depth(const AabbTree& t, Index node) {
  const auto& n = t.nodes()[node];
  int d = 0;
  for (int j = 0; j < 4; ++j)
    if (n.count[j] == 0 && n.lo[0][j] <= n.hi[0][j]) d = std::max(d, depth(t, n.first[j]));
  return 1 + d;
}

}  // namespace

TEST_CASE("aabb_tree: structure holds every primitive once with a logarithmic depth") {
  const Soup soup = random_soup(5000, 1);
  AabbTree tree;
  tree.build(soup.boxes, 1e-9);
  std::set<Index> prims(tree.primitives().begin(), tree.primitives().end());
  CHECK(prims.size() == 5000);
  // A four-wide node replaces up to two binary levels.
  CHECK(depth(tree, 0) <= int(std::ceil(std::log2(5000.0 / 4))) + 2);
  CHECK(depth(tree, 0) >= int(std::ceil(std::log2(5000.0 / 4) / 2)));
  // Every child box contains the boxes of its primitives and of its subtree; every primitive
  // slot is in exactly one leaf.
  std::vector<int> slot_seen(5000, 0);
  std::function<void(Index, const Point3&, const Point3&)> walk = [&](Index node, const Point3& lo,
                                                                       const Point3& hi) {
    const auto& n = tree.nodes()[node];
    for (int j = 0; j < 4; ++j) {
      if (!(n.lo[0][j] <= n.hi[0][j])) {
        CHECK(n.count[j] == 0);  // unused child
        continue;
      }
      for (std::size_t i = 0; i < 3; ++i) {
        CHECK(n.lo[i][j] >= lo[i]);
        CHECK(n.hi[i][j] <= hi[i]);
      }
      const Point3 clo{n.lo[0][j], n.lo[1][j], n.lo[2][j]}, chi{n.hi[0][j], n.hi[1][j], n.hi[2][j]};
      if (n.count[j] == 0) {
        walk(n.first[j], clo, chi);
        continue;
      }
      for (Index k = n.first[j]; k < n.first[j] + n.count[j]; ++k) {
        ++slot_seen[k];
        const Box3& b = soup.boxes[tree.primitives()[k]];
        for (std::size_t i = 0; i < 3; ++i) {
          CHECK(clo[i] <= b.lo[i]);
          CHECK(chi[i] >= b.hi[i]);
        }
      }
    }
  };
  const double inf = std::numeric_limits<double>::infinity();
  walk(0, {-inf, -inf, -inf}, {inf, inf, inf});
  CHECK(std::count(slot_seen.begin(), slot_seen.end(), 1) == 5000);
}

TEST_CASE("aabb_tree: segment and box queries never miss an exact hit") {
  const Soup soup = random_soup(3000, 2);
  AabbTree tree;
  tree.build(soup.boxes, 1e-9);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  int exact_hits = 0;
  for (int q = 0; q < 300; ++q) {
    const Point3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
    std::set<Index> reported;
    double tmax = 1.0;
    tree.query_segment(a, b, tmax, [&](Index p) {
      reported.insert(p);
      return true;
    });
    for (Index p = 0; p < soup.tris.size(); ++p) {
      const auto& t = soup.tris[p];
      if (segment_triangle(a, b, t[0], t[1], t[2]) != SegmentTriangle::Disjoint) {
        ++exact_hits;
        CHECK(reported.count(p) == 1);
      }
    }
    const Box3 box{{std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)},
                   {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}};
    std::set<Index> in_box;
    tree.query_box(box, [&](Index p) {
      in_box.insert(p);
      return true;
    });
    for (Index p = 0; p < soup.boxes.size(); ++p) {
      const Box3& c = soup.boxes[p];
      const bool meet = c.lo.x <= box.hi.x && box.lo.x <= c.hi.x && c.lo.y <= box.hi.y &&
                        box.lo.y <= c.hi.y && c.lo.z <= box.hi.z && box.lo.z <= c.hi.z;
      if (meet) CHECK(in_box.count(p) == 1);
    }
  }
  CHECK(exact_hits > 100);
  // Axis-parallel segments (zero direction components) too.
  for (Index p = 0; p < 200; ++p) {
    const auto& t = soup.tris[p];
    const Point3 c = (1.0 / 3.0) * (t[0] + t[1] + t[2]);
    const Point3 a{c.x, c.y, -2}, b{c.x, c.y, 2};
    bool found = false;
    double tmax = 1.0;
    tree.query_segment(a, b, tmax, [&](Index q) {
      if (q == p) found = true;
      return true;
    });
    if (segment_triangle(a, b, t[0], t[1], t[2]) != SegmentTriangle::Disjoint) CHECK(found);
  }
}

TEST_CASE("aabb_tree: short segments near primitives (the empty-space grid) never miss a hit") {
  const Soup soup = random_soup(4000, 4);
  AabbTree tree;
  tree.build(soup.boxes, 1e-9);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.1, 1.1), s(-0.04, 0.04);
  int exact_hits = 0, skipped = 0;
  for (int q = 0; q < 3000; ++q) {
    // Half the segments pass through a primitive's centroid, half are anywhere.
    const auto& t = soup.tris[std::size_t(q) % soup.tris.size()];
    const Point3 c = (1.0 / 3.0) * (t[0] + t[1] + t[2]), e{s(rng), s(rng), s(rng)};
    Point3 a{u(rng), u(rng), u(rng)}, b = a + e;
    if (q % 2 == 0) a = c + e, b = c - e;
    if (q % 5 == 0) b.y = a.y, b.z = a.z;  // axis-parallel
    std::set<Index> reported;
    double tmax = 1.0;
    tree.query_segment(a, b, tmax, [&](Index p) {
      reported.insert(p);
      return true;
    });
    if (reported.empty()) ++skipped;
    for (Index p = 0; p < soup.tris.size(); ++p) {
      const auto& t = soup.tris[p];
      if (segment_triangle(a, b, t[0], t[1], t[2]) != SegmentTriangle::Disjoint) {
        ++exact_hits;
        CHECK(reported.count(p) == 1);
      }
    }
  }
  CHECK(exact_hits > 1000);
  CHECK(skipped > 100);  // the grid and the tree reject most short segments in empty space
  // The grid: a box far from every primitive is rejected, one around a primitive is not.
  const Box3 far{{5, 5, 5}, {5.01, 5.01, 5.01}};
  CHECK_FALSE(tree.may_meet(far));
  CHECK(tree.may_meet(soup.boxes[17]));
}

TEST_CASE("aabb_tree: segments on a box face are reported without enlargement (zero directions)") {
  // Two unit boxes side by side, enlarged by nothing: a segment running in the plane x = 1 (the
  // shared face), along y or z or both, or through the corner, must report both.
  std::vector<Box3> boxes = {
      {{0, 0, 0}, {1, 1, 1}}, {{1, 0, 0}, {2, 1, 1}}, {{7, 7, 7}, {8, 8, 8}}};
  AabbTree tree;
  tree.build(boxes, 0.0, 1);
  const Point3 ends[][2] = {{{1, -1, 0.5}, {1, 2, 0.5}}, {{1, 0.5, -1}, {1, 0.5, 2}},
                            {{1, -1, -1}, {1, 2, 2}},    {{1, 1, 1}, {1, 1, 1.5}},
                            {{1, 1, 2}, {1, 1, 1}},      {{1, 0, 0}, {1, 0, 0}}};
  for (const auto& e : ends) {
    std::set<Index> reported;
    double tmax = 1.0;
    tree.query_segment(e[0], e[1], tmax, [&](Index p) {
      reported.insert(p);
      return true;
    });
    CHECK(reported.count(0) == 1);
    CHECK(reported.count(1) == 1);
    CHECK(reported.count(2) == 0);
  }
  // Just outside the face plane x = 2: nothing.
  std::set<Index> reported;
  double tmax = 1.0;
  tree.query_segment({2.5, -1, 0.5}, {2.5, 2, 0.5}, tmax, [&](Index p) {
    reported.insert(p);
    return true;
  });
  CHECK(reported.empty());
}

TEST_CASE("aabb_tree: query_pairs visits each pair of meeting boxes once, and no other pair") {
  const Soup soup = random_soup(1500, 6);
  for (int leaf : {1, 4}) {
    AabbTree tree;
    tree.build(soup.boxes, 1e-9, leaf);
    std::set<std::pair<Index, Index>> seen;
    int repeats = 0, wrong = 0;
    tree.query_pairs([&](Index p, Index q) {
      if (!seen.insert({std::min(p, q), std::max(p, q)}).second) ++repeats;
      const Box3 &a = soup.boxes[p], &b = soup.boxes[q];
      const bool meet = a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y &&
                        b.lo.y <= a.hi.y && a.lo.z <= b.hi.z && b.lo.z <= a.hi.z;
      if (!meet || p == q) ++wrong;
      return true;
    });
    CHECK(repeats == 0);
    CHECK(wrong == 0);
    std::size_t expected = 0;
    for (Index p = 0; p < soup.boxes.size(); ++p)
      for (Index q = p + 1; q < soup.boxes.size(); ++q) {
        const Box3 &a = soup.boxes[p], &b = soup.boxes[q];
        if (a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y &&
            a.lo.z <= b.hi.z && b.lo.z <= a.hi.z)
          ++expected;
      }
    CHECK(expected > 100);
    CHECK(seen.size() == expected);
  }
  // Boxes that touch at a face count (closed boxes); stopping early is reported.
  AabbTree touching;
  touching.build({{{0, 0, 0}, {1, 1, 1}}, {{1, 0, 0}, {2, 1, 1}}, {{3, 0, 0}, {4, 1, 1}}}, 0.0, 1);
  int pairs = 0;
  CHECK(touching.query_pairs([&](Index, Index) { return ++pairs, true; }));
  CHECK(pairs == 1);
  CHECK_FALSE(touching.query_pairs([&](Index, Index) { return false; }));
}

TEST_CASE("aabb_tree: subnormal and overflowing extents build and answer queries") {
  // Caught bug: an octahedron with coordinates 1e-310 crashed tessera-mesh --surface: the SAH
  // bin scale kBins / extent was infinite, its bin index int(NaN) (UBSan: index -2147483648).
  // Centroid sums beyond DBL_MAX overflow to infinity the same way; the grid's 1 / cell too.
  for (const double scale : {1e-310, 4e-320, 1.5e308}) {
    Soup soup = random_soup(300, 7);
    for (auto& b : soup.boxes) b = {scale * b.lo, scale * b.hi};
    AabbTree tree;
    tree.build(soup.boxes, 0.0);
    const double r = std::min(2 * scale, std::numeric_limits<double>::max());  // a finite box
    const Box3 all{{-r, -r, -r}, {r, r, r}};
    std::set<Index> seen;
    tree.query_box(all, [&](Index p) {
      seen.insert(p);
      return true;
    });
    CHECK(seen.size() == soup.boxes.size());
  }
}
