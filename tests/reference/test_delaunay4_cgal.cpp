// SPDX-License-Identifier: MIT
// Differential test of Triangulation4 against CGAL's d-dimensional triangulations
// (CGAL::Delaunay_triangulation and CGAL::Regular_triangulation on Epick_d<Dimension_tag<4>>):
// on points in general position the sets of finite cells must be equal, and so must the number
// of hidden weighted points. Sizes scale with TESSERA_TEST_SCALE.

#include <doctest/doctest.h>

// CGAL's d-dimensional kernel needs Eigen (its include path comes with tessera's Eigen users).
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED 1
#endif
#include <CGAL/Delaunay_triangulation.h>
#include <CGAL/Epick_d.h>
#include <CGAL/Regular_triangulation.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <map>
#include <vector>

#include "tessera/delaunay/point_sets.h"
#include "tessera/delaunay/triangulation4.h"

using namespace tessera;
using namespace tessera::delaunay;

namespace {

using K = CGAL::Epick_d<CGAL::Dimension_tag<4>>;
using DT = CGAL::Delaunay_triangulation<K>;
using RT = CGAL::Regular_triangulation<K>;
using Cell = std::array<Index, 5>;
using Key = std::array<double, 4>;

double test_scale() {
  const char* s = std::getenv("TESSERA_TEST_SCALE");
  const double v = s ? std::atof(s) : 1.0;
  return v > 0 ? v : 1.0;
}

K::Point_d to_cgal(const Point4& p) { return K::Point_d(p.c.begin(), p.c.end()); }
Key key_of(const K::Point_d& p) { return {p[0], p[1], p[2], p[3]}; }

std::vector<Cell> ours(const Triangulation4& t) {
  auto cells = t.finite_cells();
  for (auto& c : cells) std::sort(c.begin(), c.end());
  std::sort(cells.begin(), cells.end());
  return cells;
}

template <class Tri, class PointOf>
std::vector<Cell> theirs(const Tri& tri, const std::map<Key, Index>& id, PointOf point_of) {
  std::vector<Cell> cells;
  for (auto it = tri.finite_full_cells_begin(); it != tri.finite_full_cells_end(); ++it) {
    Cell c{};
    for (int k = 0; k < 5; ++k) {
      const auto f = id.find(key_of(point_of(it->vertex(k)->point())));
      REQUIRE(f != id.end());
      c[k] = f->second;
    }
    std::sort(c.begin(), c.end());
    cells.push_back(c);
  }
  std::sort(cells.begin(), cells.end());
  return cells;
}

void compare_delaunay(const std::vector<Point4>& pts) {
  Triangulation4 t;
  t.insert(pts);
  const Validation4 v = t.validate();
  INFO(v.message);
  REQUIRE(v.valid);

  std::vector<K::Point_d> cp;
  std::map<Key, Index> id;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    cp.push_back(to_cgal(pts[i]));
    id.emplace(key_of(cp.back()), Index(i));
  }
  DT dt(4);
  dt.insert(cp.begin(), cp.end());
  REQUIRE(dt.is_valid());
  CHECK(dt.number_of_vertices() == t.stats().vertices);
  const auto a = ours(t);
  const auto b = theirs(dt, id, [](const K::Point_d& p) { return p; });
  CHECK(a.size() == b.size());
  CHECK(a == b);
}

}  // namespace

TEST_CASE("delaunay4_cgal: uniform points give CGAL's Delaunay cells") {
  compare_delaunay(random_points4(std::size_t(2000 * test_scale()), Distribution::uniform, 1));
}

TEST_CASE("delaunay4_cgal: clustered points give CGAL's Delaunay cells") {
  compare_delaunay(random_points4(std::size_t(1500 * test_scale()), Distribution::gaussian, 2));
}

TEST_CASE("delaunay4_cgal: weighted points give CGAL's regular cells and hidden count") {
  for (const double max_w : {0.0005, 0.05}) {
    const auto pts = random_points4(std::size_t(1500 * test_scale()), Distribution::uniform, 3);
    const auto w = random_weights(pts.size(), max_w, 4);
    Triangulation4Options o;
    o.weighted = true;
    Triangulation4 t(o);
    t.insert(pts, w);
    const Validation4 v = t.validate();
    INFO(v.message);
    REQUIRE(v.valid);

    std::vector<RT::Weighted_point> cp;
    std::map<Key, Index> id;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      cp.emplace_back(to_cgal(pts[i]), w[i]);
      id.emplace(key_of(cp.back().point()), Index(i));
    }
    RT rt(4);
    rt.insert(cp.begin(), cp.end());
    REQUIRE(rt.is_valid());
    CHECK(rt.number_of_vertices() == t.stats().vertices);
    CHECK(rt.number_of_hidden_vertices() == t.stats().hidden_points);
    const auto a = ours(t);
    const auto b = theirs(rt, id, [](const RT::Weighted_point& p) { return p.point(); });
    CHECK(a.size() == b.size());
    CHECK(a == b);
    if (max_w > 0.001) CHECK(t.stats().hidden_points > 0);
  }
}
