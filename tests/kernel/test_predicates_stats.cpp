// SPDX-License-Identifier: MIT
// Predicate statistics: counts per family, filter failures, exact and perturbed counts, sums over
// live and exited threads.
#include <doctest/doctest.h>

#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include "tessera/kernel/predicate_stats.h"
#include "tessera/kernel/predicates.h"

using namespace tessera;
using namespace tessera::kernel;

TEST_CASE("predicate stats: names are stable") {
  CHECK(std::strcmp(predicate_name(PredicateId::orient3d), "orient3d") == 0);
  CHECK(std::strcmp(predicate_name(PredicateId::insphere), "insphere") == 0);
  CHECK(std::strcmp(predicate_name(PredicateId::cohyperplanar_power), "cohyperplanar_power") == 0);
  for (int i = 0; i < int(PredicateId::count); ++i)
    CHECK(std::strcmp(predicate_name(PredicateId(i)), "unknown") != 0);
}

TEST_CASE("predicate stats: calls, filter failures, exact and perturbed are counted") {
  reset_predicate_stats();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    const Point3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)},
        d{u(rng), u(rng), u(rng)};
    (void)orient3d(a, b, c, d);
  }
  auto s = predicate_stats(PredicateId::orient3d);
  CHECK(s.calls == n);
  CHECK(s.filter_failures <= 1);
  // a degenerate call needs the exact stage
  const Point3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  CHECK(orient3d(o, x, y, Point3{1, 1, 0}) == Sign::ZERO);
  s = predicate_stats(PredicateId::orient3d);
  CHECK(s.calls == n + 1);
  CHECK(s.exact >= 1);
  CHECK(s.filter_failures >= 1);
  // cospherical: exact then perturbation
  CHECK(insphere_perturbed(o, x, y, z, Point3{1, 1, 0}) != Sign::ZERO);
  const auto si = predicate_stats(PredicateId::insphere);
  CHECK(si.calls == 1);
  CHECK(si.exact == 1);
  CHECK(si.perturbed == 1);
  CHECK(predicate_stats(PredicateId::insphere4).calls == 0);
  // the lower-dimensional tests have filters too: a clear case needs no exact evaluation
  CHECK(coplanar_side_of_bounded_circle(o, x, y, Point3{0.25, 0.25, 0}) == Sign::POSITIVE);
  CHECK(side_of_diametric_sphere(x, y, z, Point3{0.3, 0.3, 0.3}) == Sign::POSITIVE);
  CHECK(coplanar_orient(o, x, y) != Sign::ZERO);
  CHECK(predicate_stats(PredicateId::coplanar_circle).calls == 1);
  CHECK(predicate_stats(PredicateId::coplanar_circle).exact == 0);
  CHECK(predicate_stats(PredicateId::diametric_sphere).exact == 0);
  CHECK(predicate_stats(PredicateId::coplanar_orient).exact == 0);
  reset_predicate_stats();
  CHECK(predicate_stats(PredicateId::orient3d).calls == 0);
}

TEST_CASE("predicate stats: threads, live and exited, are summed") {
  reset_predicate_stats();
  const int threads = 4, per = 5000;
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([t] {
      std::mt19937_64 rng{std::uint64_t(t)};
      std::uniform_real_distribution<double> u(-1, 1);
      for (int i = 0; i < per; ++i) {
        const Point4 a{{u(rng), u(rng), u(rng), u(rng)}}, b{{u(rng), u(rng), u(rng), u(rng)}},
            c{{u(rng), u(rng), u(rng), u(rng)}}, d{{u(rng), u(rng), u(rng), u(rng)}},
            e{{u(rng), u(rng), u(rng), u(rng)}};
        (void)orient4d(a, b, c, d, e);
      }
    });
  for (auto& th : pool) th.join();
  CHECK(predicate_stats(PredicateId::orient4d).calls == std::uint64_t(threads) * per);
  // a new thread recycles an exited thread's block: counts survive
  std::thread([] {
    const Point4 o{{0, 0, 0, 0}}, e1{{1, 0, 0, 0}}, e2{{0, 1, 0, 0}}, e3{{0, 0, 1, 0}},
        e4{{0, 0, 0, 1}};
    (void)orient4d(o, e1, e2, e3, e4);
  }).join();
  CHECK(predicate_stats(PredicateId::orient4d).calls == std::uint64_t(threads) * per + 1);
}
