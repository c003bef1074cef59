// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <algorithm>

#include "io_test_helpers.h"
#include "tessera/io/off.h"

using namespace tessera;
using namespace tessera::io;
using io_test::fixture;
using io_test::temp_path;

TEST_CASE("off: round trip is exact") {
  TriangleSurface s = io_test::cube_surface(false);
  write_off(temp_path("cube.off"), s);
  TriangleSurface r = read_off(temp_path("cube.off"));
  CHECK(r.vertices == s.vertices);
  CHECK(r.triangles == s.triangles);
  CHECK(r.patches.empty());
}

TEST_CASE("off: COFF colours, comments and polygon fans") {
  TriangleSurface r = read_off(fixture("colors.off"));
  REQUIRE(r.vertices.size() == 6);
  CHECK(r.vertices[2] == Point3{1.5, 1, 0});
  CHECK(r.vertices[5] == Point3{0.5, 0.8, 2});
  using T = std::array<Index, 3>;
  std::vector<T> expect = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 1, 5}};
  CHECK(r.triangles == expect);
}

TEST_CASE("off: CR-only and mixed line endings read like LF (COFF colours too)") {
  // Caught bug: skip_line skipped to the next LF, i.e. the rest of a CR-only file.
  const std::string lf = tessera::io::detail::read_file(fixture("colors.off"));
  const TriangleSurface want = parse_off(lf, "lf.off");
  std::string cr = lf, mixed;
  std::replace(cr.begin(), cr.end(), '\n', '\r');
  int k = 0;
  for (char c : lf) mixed += c == '\n' ? (++k % 3 == 0 ? "\r" : (k % 3 == 1 ? "\r\n" : "\n")) : std::string(1, c);
  for (const std::string& text : {cr, mixed}) {
    const TriangleSurface r = parse_off(text, "eol.off");
    CHECK(r.vertices == want.vertices);
    CHECK(r.triangles == want.triangles);
  }
}

TEST_CASE("off: counts on the header line") {
  TriangleSurface r = parse_off("OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "h.off");
  CHECK(r.triangles.size() == 1);
}

TEST_CASE("off: errors") {
  IO_CHECK_INVALID(parse_off("", "e.off"), "e.off: empty file");
  IO_CHECK_INVALID(parse_off("PLY\n", "e.off"), "e.off:1: bad header");
  IO_CHECK_INVALID(parse_off("OFF BINARY\n", "e.off"), "binary OFF");
  IO_CHECK_INVALID(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n", "t.off"), "t.off:5: truncated file: 2 of 3 vertices");
  IO_CHECK_INVALID(parse_off("OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n", "n.off"), "n.off:4: NaN or infinite");
  IO_CHECK_INVALID(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "r.off"), "r.off:6: vertex index 3 out of range");
  IO_CHECK_INVALID(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "r.off"), "out of range");
  IO_CHECK_INVALID(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "f.off"), "f.off:6: bad face vertex count");
  IO_CHECK_INVALID(parse_off("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "f.off"), "no faces");
  IO_CHECK_INVALID(parse_off("OFF\n3 x 0\n", "f.off"), "f.off:2: bad face count");
  IO_CHECK_INVALID(read_off(temp_path("missing.off")), "cannot open file");
}

TEST_CASE("off: random and truncated input only ever throws InvalidInput") {
  write_off(temp_path("fuzz.off"), io_test::cube_surface(false));
  io_test::fuzz_bytes(tessera::io::detail::read_file(temp_path("fuzz.off")), [](std::string_view d) { parse_off(d, "fuzz.off"); });
}
