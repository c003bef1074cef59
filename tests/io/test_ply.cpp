// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include "io_test_helpers.h"
#include "tessera/io/ply.h"

using namespace tessera;
using namespace tessera::io;
using io_test::fixture;
using io_test::temp_path;

namespace {
const std::vector<Point3> kTetV = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
using T = std::array<Index, 3>;
const std::vector<T> kTetF = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
}  // namespace

TEST_CASE("ply: round trips in the three formats are exact, with and without patches") {
  for (PlyFormat f : {PlyFormat::ascii, PlyFormat::binary_little_endian, PlyFormat::binary_big_endian})
    for (bool patches : {false, true}) {
      TriangleSurface s = io_test::cube_surface(patches);
      write_ply(temp_path("cube.ply"), s, f);
      TriangleSurface r = read_ply(temp_path("cube.ply"));
      CHECK(r.vertices == s.vertices);
      CHECK(r.triangles == s.triangles);
      CHECK(r.patches == s.patches);
    }
}

TEST_CASE("ply: ASCII fixture with extra properties, a patch property and an extra element") {
  TriangleSurface r = read_ply(fixture("tet_ascii.ply"));
  CHECK(r.vertices == kTetV);
  CHECK(r.triangles == kTetF);
  CHECK(r.patches == std::vector<int>{1, 2, 3, 4});
}

TEST_CASE("ply: big-endian fixture with double coordinates and uint8/uint16 lists") {
  TriangleSurface r = read_ply(fixture("tet_be.ply"));
  CHECK(r.vertices == kTetV);
  CHECK(r.triangles == kTetF);
  CHECK(r.patches.empty());
}

TEST_CASE("ply: little-endian fixture with CRLF header, int/uint lists and a quad") {
  TriangleSurface r = read_ply(fixture("quad_le.ply"));
  CHECK(r.vertices == kTetV);
  std::vector<T> expect = {{0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  CHECK(r.triangles == expect);
}

TEST_CASE("ply: errors") {
  IO_CHECK_INVALID(parse_ply("", "e.ply"), "e.ply: empty file");
  IO_CHECK_INVALID(read_ply(fixture("tet_le_truncated.ply")), "truncated binary PLY");
  IO_CHECK_INVALID(parse_ply("plyx\n", "h.ply"), "h.ply:1: bad header");
  IO_CHECK_INVALID(parse_ply("ply\nformat binary_middle_endian 1.0\nend_header\n", "h.ply"), "h.ply:2: bad header: unknown format");
  IO_CHECK_INVALID(parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "h.ply"), "no 'end_header'");
  IO_CHECK_INVALID(parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n", "h.ply"),
                   "h.ply:4: bad header: unknown type 'quad'");
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  IO_CHECK_INVALID(parse_ply(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "r.ply"), "vertex index 3 out of range");
  IO_CHECK_INVALID(parse_ply(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n", "r.ply"), "out of range");
  IO_CHECK_INVALID(parse_ply(head + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "n.ply"), "vertex 1: NaN or infinite");
  IO_CHECK_INVALID(parse_ply(head + "0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n", "n.ply"), "not a number: 'x'");
  IO_CHECK_INVALID(parse_ply(head + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "f.ply"), "fewer than 3 vertices");
  IO_CHECK_INVALID(parse_ply(head + "0 0 0\n1 0 0\n", "t.ply"), "truncated ASCII PLY");
  IO_CHECK_INVALID(read_ply(temp_path("missing.ply")), "cannot open file");
  // A header promising far more records than the body holds fails before allocating.
  std::string be = tessera::io::detail::read_file(fixture("tet_be.ply"));
  std::size_t at = be.find("element vertex 4");
  be.replace(at, 16, "element vertex 4000000000");
  IO_CHECK_INVALID(parse_ply(be, "big.ply"), "truncated binary PLY");
}

TEST_CASE("ply: an element without properties and a huge count is skipped at once (was a hang)") {
  // Caught bug: records of an element without properties take no bytes, so the size check
  // against the body let 10^12 of them through and the reader looped 10^12 times.
  const std::string tet = tessera::io::detail::read_file(fixture("tet_be.ply"));
  std::string junk = tet;
  junk.insert(junk.find("end_header"), "element junk 1000000000000\n");
  TriangleSurface s = parse_ply(junk, "junk.ply");
  CHECK(s.triangles == parse_ply(tet, "tet.ply").triangles);
  IO_CHECK_INVALID(parse_ply("ply\nformat ascii 1.0\nelement junk 1000000000000\nend_header\n", "j.ply"),
                   "j.ply: no vertex element");
}

TEST_CASE("ply: random and truncated input only ever throws InvalidInput") {
  for (const char* f : {"tet_ascii.ply", "tet_be.ply", "quad_le.ply"})
    io_test::fuzz_bytes(tessera::io::detail::read_file(fixture(f)), [](std::string_view d) { parse_ply(d, "fuzz.ply"); });
}
