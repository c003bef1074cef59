// SPDX-License-Identifier: MIT
// Differential check of the symbolic perturbation: our perturbed predicates, called with the
// infinite-cell protocol documented in predicates.h, against CGAL's
// Delaunay_triangulation_3::side_of_sphere and Regular_triangulation_3::side_of_power_sphere with
// perturb = true, on degenerate sets (an integer grid, a cospherical set, a 2.5D set), for every
// (cell, vertex) pair, finite and infinite cells alike.
#include <doctest/doctest.h>

#include "tessera/kernel/predicates.h"
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Regular_triangulation_3.h>
#include <cstdio>
#include <random>
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using DT = CGAL::Delaunay_triangulation_3<K>;
using RT = CGAL::Regular_triangulation_3<K>;
using namespace tessera;
namespace tk = tessera::kernel;
Point3 P(const K::Point_3& p) { return {p.x(), p.y(), p.z()}; }
TEST_CASE("perturbation vs CGAL: side_of_sphere and side_of_power_sphere with perturb = true agree on degenerate sets") {
  long checked = 0, bad = 0, inf_checked = 0, cop = 0;
  std::mt19937_64 rng(3);
  for (int set = 0; set < 3; ++set) {
    std::vector<K::Point_3> pts;
    if (set == 0) { for (int x = 0; x < 4; ++x) for (int y = 0; y < 4; ++y) for (int z = 0; z < 3; ++z) pts.emplace_back(x, y, z); }
    if (set == 1) { for (int x = -2; x <= 2; ++x) for (int y = -2; y <= 2; ++y) for (int z = -2; z <= 2; ++z) if (x*x+y*y+z*z == 5 || x*x+y*y+z*z==4) pts.emplace_back(x, y, z); }
    if (set == 2) { for (int x = 0; x < 5; ++x) for (int y = 0; y < 5; ++y) pts.emplace_back(x, y, (x+y)%2); }
    DT dt(pts.begin(), pts.end());
    for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
      for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
        if (c->has_vertex(v)) continue;
        const auto cg = dt.side_of_sphere(c, v->point(), true);
        bool conflict;
        int k;
        if (!c->has_vertex(dt.infinite_vertex(), k)) {
          conflict = tk::insphere_perturbed(P(c->vertex(0)->point()), P(c->vertex(1)->point()), P(c->vertex(2)->point()), P(c->vertex(3)->point()), P(v->point())) == Sign::POSITIVE;
        } else {
          Point3 q[4]; Point3 f[3]; int m = 0;
          for (int j = 0; j < 4; ++j) { if (j == k) q[j] = P(v->point()); else { q[j] = P(c->vertex(j)->point()); f[m++] = q[j]; } }
          const Sign o = tk::orient3d(q[0], q[1], q[2], q[3]);
          if (o != Sign::ZERO) conflict = o == Sign::POSITIVE;
          else { conflict = tk::coplanar_side_of_bounded_circle_perturbed(f[0], f[1], f[2], P(v->point())) == Sign::POSITIVE; ++cop; }
          ++inf_checked;
        }
        ++checked;
        if (conflict != (cg == CGAL::ON_BOUNDED_SIDE)) ++bad;
        if (cg == CGAL::ON_BOUNDARY) ++bad;
      }
    }
    // regular triangulation with integer weights
    std::vector<RT::Weighted_point> wp;
    for (auto& p : pts) wp.emplace_back(p, double(rng() % 2) * 0.5);
    RT rt(wp.begin(), wp.end());
    for (auto c = rt.all_cells_begin(); c != rt.all_cells_end(); ++c) {
      for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
        if (c->has_vertex(v)) continue;
        const auto cg = rt.side_of_power_sphere(c, v->point(), true);
        auto W = [](const RT::Weighted_point& p) { return WeightedPoint3{P(p.point()), p.weight()}; };
        bool conflict; int k;
        if (!c->has_vertex(rt.infinite_vertex(), k)) {
          conflict = tk::power_test3_perturbed(W(c->vertex(0)->point()), W(c->vertex(1)->point()), W(c->vertex(2)->point()), W(c->vertex(3)->point()), W(v->point())) == Sign::POSITIVE;
        } else {
          WeightedPoint3 q[4], f[3]; int m = 0;
          for (int j = 0; j < 4; ++j) { if (j == k) q[j] = W(v->point()); else { q[j] = W(c->vertex(j)->point()); f[m++] = q[j]; } }
          const Sign o = tk::orient3d(q[0].p, q[1].p, q[2].p, q[3].p);
          if (o != Sign::ZERO) conflict = o == Sign::POSITIVE;
          else { conflict = tk::coplanar_power_test_perturbed(f[0], f[1], f[2], W(v->point())) == Sign::POSITIVE; ++cop; }
          ++inf_checked;
        }
        ++checked;
        if (conflict != (cg == CGAL::ON_BOUNDED_SIDE)) ++bad;
      }
    }
  }
  std::printf("checked %ld (infinite cells %ld, coplanar cases %ld): %ld disagreements with CGAL\n", checked, inf_checked, cop, bad);
  CHECK(checked > 20000);
  CHECK(cop > 1000);
  CHECK(bad == 0);
}
