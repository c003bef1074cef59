// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>
#include <set>

#include "tessera/common/error.h"
#include "tessera/delaunay/point_sets.h"

using namespace tessera;
using namespace tessera::delaunay;

TEST_CASE("point_sets: reproducible for a seed, different across seeds") {
  CHECK(random_points3(100, Distribution::uniform, 5) == random_points3(100, Distribution::uniform, 5));
  CHECK(random_points3(100, Distribution::uniform, 5) != random_points3(100, Distribution::uniform, 6));
  CHECK(random_points4(50, Distribution::gaussian, 1) == random_points4(50, Distribution::gaussian, 1));
}

TEST_CASE("point_sets: distributions have their defining property") {
  for (const auto& p : random_points3(1000, Distribution::uniform, 1))
    for (int k = 0; k < 3; ++k) CHECK((p[k] >= 0 && p[k] < 1));
  for (const auto& p : random_points3(1000, Distribution::sphere, 2))
    CHECK(std::abs(squared_norm(p) - 1) < 1e-15);
  for (const auto& p : random_points4(1000, Distribution::sphere, 2)) {
    double r2 = 0;
    for (int k = 0; k < 4; ++k) r2 += p[k] * p[k];
    CHECK(std::abs(r2 - 1) < 1e-15);
  }
  // Grid: 27 points of 3^3 are distinct integers in 0..2.
  const auto g = random_points3(27, Distribution::grid, 0);
  std::set<std::array<double, 3>> distinct;
  for (const auto& p : g) {
    for (int k = 0; k < 3; ++k) CHECK((p[k] == std::floor(p[k]) && p[k] >= 0 && p[k] <= 2));
    distinct.insert({p.x, p.y, p.z});
  }
  CHECK(distinct.size() == 27);
  for (double w : random_weights(100, 0.5, 3)) CHECK((w >= 0 && w < 0.5));
}

TEST_CASE("point_sets: unknown distribution is bad input naming the value") {
  CHECK_THROWS_WITH_AS(parse_distribution("cubic"), doctest::Contains("cubic"), InvalidInput);
  CHECK(parse_distribution("grid") == Distribution::grid);
}
