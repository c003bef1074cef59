// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "io_test_helpers.h"
#include "tessera/io/xyz.h"

using namespace tessera;
using namespace tessera::io;
using io_test::fixture;
using io_test::temp_path;

TEST_CASE("xyz: 3D round trip is exact") {
  std::vector<Point3> p = {{0.1, -1.0 / 3.0, 1e300}, {-0.0, 5e-324, 123456789.123456789}, {1, 2, 3}};
  write_xyz(temp_path("p3.xyz"), std::span<const Point3>(p));
  PointSet r = read_xyz(temp_path("p3.xyz"));
  CHECK(r.dim == 3);
  CHECK(!r.weighted);
  CHECK(r.points3 == p);
  CHECK(r.weights.empty());
}

TEST_CASE("xyz: weighted 3D and 4D round trips are exact") {
  std::vector<WeightedPoint3> w3 = {{{0.1, 0.2, 0.3}, 0.25}, {{-1, 2.5, 1.0 / 7}, 1e-9}};
  write_xyz(temp_path("w3.xyz"), std::span<const WeightedPoint3>(w3));
  CHECK(read_xyz(temp_path("w3.xyz"), 3, true).weighted_points3() == w3);

  std::vector<Point4> p4 = {{{1, 2, 3, 4}}, {{0.1, 0.2, 0.3, 1.0 / 3}}};
  write_xyz(temp_path("p4.xyz"), std::span<const Point4>(p4));
  CHECK(read_xyz(temp_path("p4.xyz"), 4).points4 == p4);

  std::vector<WeightedPoint4> w4 = {{{{1, 2, 3, 4}}, 5}, {{{-0.5, 0.25, 1e10, -7}}, 0}};
  write_xyz(temp_path("w4.xyz"), std::span<const WeightedPoint4>(w4));
  CHECK(read_xyz(temp_path("w4.xyz"), 4, true).weighted_points4() == w4);

  PointSet ps = read_xyz(temp_path("w4.xyz"), 4, true);
  write_xyz(temp_path("w4b.xyz"), ps);
  PointSet again = read_xyz(temp_path("w4b.xyz"), 4, true);
  CHECK(again.points4 == ps.points4);
  CHECK(again.weights == ps.weights);
}

TEST_CASE("xyz: comments, blank lines, '+' signs and exponents") {
  PointSet r = read_xyz(fixture("points4w.xyz"), 4, true);
  REQUIRE(r.size() == 3);
  CHECK(r.points4[1] == Point4{{1.5, -2, 300, 4}});
  CHECK(r.weights[1] == 0.25);
  CHECK(r.points4[2] == Point4{{-1e-3, 2, 3, 4}});
  CHECK(r.weights[2] == 5);
}

TEST_CASE("xyz: errors name the file and the line") {
  IO_CHECK_INVALID(parse_xyz("0 0 0\n1 2\n", 3, false, "a.xyz"), "a.xyz:2: expected 3 columns");
  IO_CHECK_INVALID(parse_xyz("0 0 0\n1 2 3\n", 3, true, "a.xyz"), "a.xyz:1: expected 4 columns");
  IO_CHECK_INVALID(parse_xyz("# c\n\n0 0 zero\n", 3, false, "b.xyz"), "b.xyz:3: not a number: 'zero'");
  IO_CHECK_INVALID(parse_xyz("0 0 0\n0 nan 0\n", 3, false, "c.xyz"), "c.xyz:2: NaN or infinite");
  IO_CHECK_INVALID(parse_xyz("0 0 inf 1\n", 4, false, "c.xyz"), "c.xyz:1: NaN or infinite");
  IO_CHECK_INVALID(parse_xyz("1 1 1e999\n", 3, false, "c.xyz"), "c.xyz:1: NaN or infinite");
  IO_CHECK_INVALID(parse_xyz("1 2 3x\n", 3, false, "d.xyz"), "d.xyz:1: not a number");
  IO_CHECK_INVALID(parse_xyz("", 3, false, "e.xyz"), "e.xyz: empty file");
  IO_CHECK_INVALID(parse_xyz("# only a comment\n\n", 3, false, "e.xyz"), "empty file");
  IO_CHECK_INVALID(parse_xyz("1 2 3\n", 5, false, "f.xyz"), "dimension must be 3 or 4");
  IO_CHECK_INVALID(read_xyz(temp_path("does-not-exist.xyz")), "cannot open file");
}

TEST_CASE("xyz: random and truncated input only ever throws InvalidInput") {
  std::string good = "0 0 0 1\n1.5 2.5 -3 0.5\n# c\n7 8 9 10\n";
  io_test::fuzz_bytes(good, [](std::string_view d) { parse_xyz(d, 3, true, "fuzz.xyz"); });
}
