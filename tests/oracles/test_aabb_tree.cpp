// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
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
  if (n.count > 0) return 1;
  return 1 + std::max(depth(t, node + 1), depth(t, n.first));
}

}  // namespace

TEST_CASE("aabb_tree: structure holds every primitive once with a logarithmic depth") {
  const Soup soup = random_soup(5000, 1);
  AabbTree tree;
  tree.build(soup.boxes, 1e-9);
  std::set<Index> prims(tree.primitives().begin(), tree.primitives().end());
  CHECK(prims.size() == 5000);
  CHECK(depth(tree, 0) <= int(std::ceil(std::log2(5000.0 / 4))) + 2);
  // Every node box contains the boxes of its primitives.
  for (const auto& n : tree.nodes()) {
    if (n.count == 0) continue;
    for (Index k = n.first; k < n.first + n.count; ++k) {
      const Box3& b = soup.boxes[tree.primitives()[k]];
      for (std::size_t i = 0; i < 3; ++i) {
        CHECK(n.lo[i] <= b.lo[i]);
        CHECK(n.hi[i] >= b.hi[i]);
      }
    }
  }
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
