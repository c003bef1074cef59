// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cstring>
#include <limits>

#include "io_test_helpers.h"
#include "tessera/io/stl.h"

using namespace tessera;
using namespace tessera::io;
using io_test::fixture;
using io_test::temp_path;

namespace {
/// A closed surface with float-representable coordinates (binary STL stores float32).
TriangleSurface float_cube() {
  TriangleSurface s = io_test::cube_surface(false);
  for (Point3& p : s.vertices)
    p = {static_cast<double>(static_cast<float>(p.x)), static_cast<double>(static_cast<float>(p.y)),
         static_cast<double>(static_cast<float>(p.z))};
  return s;
}
}  // namespace

TEST_CASE("stl: binary round trip is exact for float data and welds vertices") {
  TriangleSurface s = float_cube();
  write_stl(temp_path("cube.stl"), s, true);
  CHECK(tessera::io::detail::read_file(temp_path("cube.stl")).size() == 84 + 50 * 12);
  TriangleSurface r = read_stl(temp_path("cube.stl"));
  // Welded vertices come in first-appearance order; the cube's triangles visit 0, 2, 3, 1, ...
  REQUIRE(r.vertices.size() == 8);
  REQUIRE(r.triangles.size() == 12);
  for (std::size_t t = 0; t < 12; ++t)
    for (int c = 0; c < 3; ++c) CHECK(r.vertices[r.triangles[t][c]] == s.vertices[s.triangles[t][c]]);
}

TEST_CASE("stl: ASCII round trip is exact for doubles") {
  TriangleSurface s = io_test::cube_surface(false);
  write_stl(temp_path("cube_ascii.stl"), s, false);
  TriangleSurface r = read_stl(temp_path("cube_ascii.stl"));
  REQUIRE(r.vertices.size() == 8);
  for (std::size_t t = 0; t < 12; ++t)
    for (int c = 0; c < 3; ++c) CHECK(r.vertices[r.triangles[t][c]] == s.vertices[s.triangles[t][c]]);
}

TEST_CASE("stl: ASCII fixture welds exactly (-0 and 0 are one vertex)") {
  TriangleSurface r = read_stl(fixture("two.stl"));
  CHECK(r.vertices.size() == 4);
  using T = std::array<Index, 3>;
  std::vector<T> expect = {{0, 1, 2}, {0, 2, 3}};
  CHECK(r.triangles == expect);
}

TEST_CASE("stl: binary file whose header starts with 'solid'") {
  TriangleSurface r = read_stl(fixture("tet_solid_header.stl"));
  CHECK(r.vertices.size() == 4);
  CHECK(r.triangles.size() == 4);
}

TEST_CASE("stl: errors") {
  IO_CHECK_INVALID(parse_stl("", "e.stl"), "e.stl: empty file");
  std::string bin = tessera::io::detail::read_file(fixture("tet_solid_header.stl"));
  IO_CHECK_INVALID(parse_stl(std::string_view(bin).substr(0, bin.size() - 7), "t.stl"),
                   "truncated binary STL: header says 4 triangles");
  IO_CHECK_INVALID(parse_stl(std::string_view(bin).substr(0, 50), "t.stl"), "t.stl");  // ambiguous: no NUL yet
  write_stl(temp_path("short.stl"), float_cube(), true);
  std::string own = tessera::io::detail::read_file(temp_path("short.stl"));
  IO_CHECK_INVALID(parse_stl(std::string_view(own).substr(0, 50), "t.stl"), "truncated binary STL: 50 bytes");
  IO_CHECK_INVALID(parse_stl(std::string_view(own).substr(0, 84 + 50 * 11), "t.stl"),
                   "truncated binary STL: header says 12 triangles (684 bytes), file has 634 bytes");
  std::string nan_bin = bin;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan_bin.data() + 84 + 50 + 16, &nan, 4);
  IO_CHECK_INVALID(parse_stl(nan_bin, "n.stl"), "triangle 1: NaN or infinite");
  IO_CHECK_INVALID(parse_stl("solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n vertx 0 1 0\n", "a.stl"),
                   "a.stl:6: expected 'vertex', got 'vertx'");
  IO_CHECK_INVALID(parse_stl("solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0\n", "a.stl"),
                   "a.stl:6: truncated file: expected a number");
  IO_CHECK_INVALID(parse_stl("solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 nan\n", "a.stl"),
                   "a.stl:5: NaN or infinite");
  IO_CHECK_INVALID(parse_stl("solid x\nendsolid x\n", "a.stl"), "no triangles");
  IO_CHECK_INVALID(parse_stl("solid x\n facet normal 0 0 1\n", "a.stl"), "truncated file");
  IO_CHECK_INVALID(read_stl(temp_path("missing.stl")), "cannot open file");
}

TEST_CASE("stl: random and truncated input only ever throws InvalidInput") {
  io_test::fuzz_bytes(tessera::io::detail::read_file(fixture("two.stl")), [](std::string_view d) { parse_stl(d, "fuzz.stl"); });
  io_test::fuzz_bytes(tessera::io::detail::read_file(fixture("tet_solid_header.stl")),
                      [](std::string_view d) { parse_stl(d, "fuzz.stl"); }, 2);
}
