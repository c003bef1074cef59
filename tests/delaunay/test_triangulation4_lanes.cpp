// SPDX-License-Identifier: MIT
// Triangulation4's batched conflict determinants (delaunay/src/triangulation4_lanes.h) against the
// kernel's filters: the static stage's error bound holds only for the kernel's exact sequence of
// IEEE operations, so every evaluator must reproduce the kernel's double bit for bit.

#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "../../delaunay/src/triangulation4_lanes.h"
#include "tessera/delaunay/anatomy4.h"
#include "tessera/kernel/predicates_filter.h"

using namespace tessera;
using delaunay::INFINITE_VERTEX4;

namespace {

// Points and weights start with the two NaN entries the evaluators read for the infinite vertex
// (vertex numbers are read as signed: INFINITE_VERTEX4 is -2); vertex v is at v + 2.
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Case {
  std::vector<Point4> pts{2, Point4{{kNaN, kNaN, kNaN, kNaN}}};
  std::vector<double> wts{kNaN, kNaN};
  std::vector<Index> cells;  // 10 per cell
  std::vector<Index> ns;
};

// Random cells on random, clustered and nearly cospherical points, some with the infinite vertex.
Case make_case(std::uint64_t seed, std::size_t n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Case c;
  for (std::size_t i = 0; i < 64; ++i) {
    Point4 p;
    for (int k = 0; k < 4; ++k) p.c[k] = u(rng);
    if (i % 3 == 1) {  // on the unit sphere, rounded: near-degenerate in-sphere tests
      double r = 0;
      for (int k = 0; k < 4; ++k) r += p.c[k] * p.c[k];
      for (int k = 0; k < 4; ++k) p.c[k] /= std::sqrt(r);
    }
    if (i % 3 == 2) for (int k = 0; k < 4; ++k) p.c[k] = 1e-9 * p.c[k] + 0.5;  // tiny cluster
    c.pts.push_back(p);
    c.wts.push_back(i % 2 ? 1e-3 * (u(rng) + 1) : 0.0);
  }
  std::uniform_int_distribution<Index> pick(0, 63);
  for (std::size_t j = 0; j < n; ++j) {
    for (int k = 0; k < 5; ++k) c.cells.push_back(pick(rng));
    if (j % 7 == 3) c.cells[10 * j + j % 5] = INFINITE_VERTEX4;
    for (int k = 0; k < 5; ++k) c.cells.push_back(0);
    c.ns.push_back(Index(j));
  }
  return c;
}

bool same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

}  // namespace

TEST_CASE("triangulation4 lanes: batched determinants equal the kernel's bit for bit") {
  const auto sphere = delaunay::detail::pick_sphere_dets4();
  const auto power = delaunay::detail::pick_power_dets4();
  std::vector<delaunay::detail::SphereDets4> sphere_all{delaunay::detail::sphere4_dets_sse2,
                                                        sphere};
  std::vector<delaunay::detail::PowerDets4> power_all{delaunay::detail::power4_dets_sse2, power};
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    for (std::size_t n : {1u, 2u, 3u, 7u, 8u, 13u, 33u, 36u}) {
      const Case c = make_case(seed * 31 + n, n);
      const Point4* p = c.pts.data() + 2;
      const double* wts = c.wts.data() + 2;
      const Point4 q = p[seed % 64];
      const double wq = wts[seed % 64];
      const auto* pts4 = reinterpret_cast<const double*>(p);
      for (std::size_t e = 0; e < sphere_all.size(); ++e) {
        std::vector<double> d(n), w(n);
        sphere_all[e](c.cells.data(), pts4, c.ns.data(), n, q.c.data(), d.data());
        power_all[e](c.cells.data(), pts4, wts, c.ns.data(), n, q.c.data(), wq, w.data());
        for (std::size_t j = 0; j < n; ++j) {
          const Index* cv = &c.cells[10 * j];
          bool inf = false;
          for (int k = 0; k < 5; ++k) inf |= cv[k] == INFINITE_VERTEX4;
          if (inf) {
            CHECK(std::isnan(d[j]));
            CHECK(std::isnan(w[j]));
            continue;
          }
          const double ds = kernel::filter::insphere4_value(p[cv[0]], p[cv[1]], p[cv[2]], p[cv[3]],
                                                            p[cv[4]], q).det;
          auto wp = [&](Index v) { return WeightedPoint4{p[v], wts[v]}; };
          const double dw = kernel::filter::power_test4_value(wp(cv[0]), wp(cv[1]), wp(cv[2]),
                                                              wp(cv[3]), wp(cv[4]),
                                                              WeightedPoint4{q, wq}).det;
          CHECK(same(d[j], ds));
          CHECK(same(w[j], dw));
        }
      }
    }
  }
}

TEST_CASE("triangulation4 lanes: the batch split keeps the order of the one-at-a-time answers") {
  const auto split = delaunay::detail::pick_split_batch4();
  if (split == nullptr) return;  // no AVX-512 on this CPU (or disabled): the search's own loop
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t k : {1u, 4u, 5u, 15u, 16u, 17u, 31u, 36u, 47u, 52u, 64u}) {
    for (int round = 0; round < 50; ++round) {
      std::vector<double> det(k);
      std::vector<Index> pn(k);
      const double eps = round % 2 ? 0.05 : 0.0;
      bool sure = true;
      std::vector<Index> expect;
      for (std::size_t t = 0; t < k; ++t) {
        det[t] = u(rng);
        if (round % 7 == 3 && t == k / 2) det[t] = kNaN;
        sure = sure && std::fabs(det[t]) > eps;
        pn[t] = Index(1000 + t);
        if (det[t] > 0) expect.push_back(pn[t]);
      }
      std::vector<Index> cq(8 + k, 7);
      std::size_t nq = 3;
      const bool ok = split(det.data(), k, eps, pn.data(), cq.data(), nq);
      CHECK(ok == sure);
      if (!ok) {
        CHECK(nq == 3);
        continue;
      }
      REQUIRE(nq == 3 + expect.size());
      for (std::size_t t = 0; t < expect.size(); ++t) CHECK(cq[3 + t] == expect[t]);
      CHECK(cq[2] == 7);
    }
  }
}
