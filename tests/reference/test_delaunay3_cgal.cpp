// SPDX-License-Identifier: MIT
// Differential test: Triangulation3 against CGAL's Delaunay_triangulation_3 and
// Regular_triangulation_3 (Exact_predicates_inexact_constructions_kernel). Cells are compared as
// sets of sorted vertex-index quadruples; hidden points as sets of indices.
#include <doctest/doctest.h>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <set>

#include "tessera/delaunay/point_sets.h"
#include "tessera/delaunay/triangulation3.h"

using namespace tessera;
using namespace tessera::delaunay;

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using DVb = CGAL::Triangulation_vertex_base_with_info_3<unsigned, K>;
using DTds = CGAL::Triangulation_data_structure_3<DVb>;
using DT = CGAL::Delaunay_triangulation_3<K, DTds>;

using RVb = CGAL::Triangulation_vertex_base_with_info_3<unsigned, K,
                                                        CGAL::Regular_triangulation_vertex_base_3<K>>;
using RCb = CGAL::Regular_triangulation_cell_base_3<K>;
using RTds = CGAL::Triangulation_data_structure_3<RVb, RCb>;
using RT = CGAL::Regular_triangulation_3<K, RTds>;

using Quad = std::array<Index, 4>;

double scale() {
  const char* s = std::getenv("TESSERA_TEST_SCALE");
  return s ? std::max(0.01, std::atof(s)) : 1.0;
}

/// Cells of `t` as sorted quadruples of input indices (`ids` maps input index -> vertex).
std::set<Quad> our_cells(const Triangulation3& t, const std::vector<Index>& ids) {
  std::vector<Index> input(t.vertex_capacity(), NONE);
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (t.is_vertex(ids[i])) input[ids[i]] = Index(i);
  std::set<Quad> s;
  t.for_each_finite_cell([&](Index c) {
    Quad q;
    for (int k = 0; k < 4; ++k) q[k] = input[t.vertex(c, k)];
    std::sort(q.begin(), q.end());
    s.insert(q);
  });
  return s;
}

template <class T>
std::set<Quad> cgal_cells(const T& t) {
  std::set<Quad> s;
  for (auto c = t.finite_cells_begin(); c != t.finite_cells_end(); ++c) {
    Quad q;
    for (int k = 0; k < 4; ++k) q[k] = c->vertex(k)->info();
    std::sort(q.begin(), q.end());
    s.insert(q);
  }
  return s;
}

void compare_delaunay(const std::vector<Point3>& pts) {
  Triangulation3 ours;
  const auto ids = ours.insert(pts);
  Triangulation3Report r;
  CHECK(ours.validate(&r));
  std::vector<std::pair<K::Point_3, unsigned>> in;
  for (std::size_t i = 0; i < pts.size(); ++i)
    in.push_back({K::Point_3(pts[i].x, pts[i].y, pts[i].z), unsigned(i)});
  DT cg(in.begin(), in.end());
  REQUIRE(cg.is_valid());
  CHECK(ours.number_of_vertices() == cg.number_of_vertices());
  const auto a = our_cells(ours, ids), b = cgal_cells(cg);
  CHECK(a.size() == b.size());
  CHECK(a == b);
}
}  // namespace

TEST_CASE("delaunay3 vs CGAL: uniform random points") {
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
    compare_delaunay(random_points3(std::size_t(20000 * scale()) + 10, Distribution::uniform, seed));
}

TEST_CASE("delaunay3 vs CGAL: gaussian clusters") {
  compare_delaunay(random_points3(std::size_t(20000 * scale()) + 10, Distribution::gaussian, 4));
}

TEST_CASE("delaunay3 vs CGAL: degenerate grid and sphere (same symbolic perturbation)") {
  compare_delaunay(random_points3(std::size_t(4096 * scale()) + 64, Distribution::grid, 0));
  compare_delaunay(random_points3(std::size_t(5000 * scale()) + 64, Distribution::sphere, 5));
}

TEST_CASE("regular3 vs CGAL: random weights with hidden points") {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const std::size_t n = std::size_t(20000 * scale()) + 10;
    const auto p = random_points3(n, Distribution::uniform, seed);
    const auto w = random_weights(n, seed == 3 ? 0.0 : 1e-3 * double(seed), seed + 10);
    std::vector<WeightedPoint3> wp(n);
    std::vector<std::pair<K::Weighted_point_3, unsigned>> in;
    for (std::size_t i = 0; i < n; ++i) {
      wp[i] = {p[i], w[i]};
      in.push_back({K::Weighted_point_3(K::Point_3(p[i].x, p[i].y, p[i].z), w[i]), unsigned(i)});
    }
    Triangulation3 ours(Triangulation3::Kind::regular);
    const auto ids = ours.insert(wp);
    Triangulation3Report r;
    CHECK(ours.validate(&r));
    RT cg(in.begin(), in.end());
    REQUIRE(cg.is_valid());
    CHECK(ours.number_of_vertices() == cg.number_of_vertices());
    std::set<Index> cg_vertices, our_hidden, cg_hidden;
    for (auto v = cg.finite_vertices_begin(); v != cg.finite_vertices_end(); ++v)
      cg_vertices.insert(v->info());
    for (Index i = 0; i < n; ++i) {
      if (!cg_vertices.count(i)) cg_hidden.insert(i);
      if (ours.is_hidden(ids[i])) our_hidden.insert(i);
    }
    if (seed < 3) CHECK(!our_hidden.empty());
    CHECK(our_hidden == cg_hidden);
    CHECK(our_cells(ours, ids) == cgal_cells(cg));
  }
}

TEST_CASE("regular3 vs CGAL: weighted grid (degenerate, perturbed)") {
  const auto p = random_points3(512, Distribution::grid, 0);
  const auto w = random_weights(p.size(), 0.2, 77);
  std::vector<WeightedPoint3> wp;
  std::vector<std::pair<K::Weighted_point_3, unsigned>> in;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Quantised weights: many equal weights, so power-degenerate configurations occur.
    const double q = std::round(w[i] * 20) / 20;
    wp.push_back({p[i], q});
    in.push_back({K::Weighted_point_3(K::Point_3(p[i].x, p[i].y, p[i].z), q), unsigned(i)});
  }
  Triangulation3 ours(Triangulation3::Kind::regular);
  const auto ids = ours.insert(wp);
  CHECK(ours.validate());
  RT cg(in.begin(), in.end());
  CHECK(ours.number_of_vertices() == cg.number_of_vertices());
  CHECK(our_cells(ours, ids) == cgal_cells(cg));
}
