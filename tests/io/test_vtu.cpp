// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include "io_test_helpers.h"
#include "tessera/io/vtu.h"

using namespace tessera;
using namespace tessera::io;
using io_test::temp_path;

TEST_CASE("vtu: tet round trip is exact (cell data label)") {
  TetMesh m = io_test::kuhn_cube();
  write_vtu(temp_path("kuhn.vtu"), m);
  TetMesh r = read_vtu(temp_path("kuhn.vtu"));
  CHECK(r.vertices == m.vertices);
  CHECK(r.tets == m.tets);
  CHECK(r.tet_labels == m.tet_labels);
  CHECK(r.triangles.empty());
  const std::string text = tessera::io::detail::read_file(temp_path("kuhn.vtu"));
  CHECK(text.find("Name=\"label\"") != std::string::npos);
}

TEST_CASE("vtu: both cell kinds, and a triangle surface") {
  TetMesh m = io_test::kuhn_cube();
  write_vtu(temp_path("both.vtu"), m, VtuCells::both);
  TetMesh r = read_vtu(temp_path("both.vtu"));
  CHECK(r.tets == m.tets);
  CHECK(r.tet_labels == m.tet_labels);
  CHECK(r.triangles == m.triangles);
  CHECK(r.triangle_patches == m.triangle_patches);

  TriangleSurface s = io_test::cube_surface(true);
  write_vtu(temp_path("surf.vtu"), s);
  TetMesh rs = read_vtu(temp_path("surf.vtu"));
  CHECK(rs.vertices == s.vertices);
  CHECK(rs.triangles == s.triangles);
  CHECK(rs.triangle_patches == s.patches);
  CHECK(rs.tets.empty());
}

TEST_CASE("vtu: errors") {
  TetMesh m = io_test::kuhn_cube();
  write_vtu(temp_path("e.vtu"), m);
  const std::string good = tessera::io::detail::read_file(temp_path("e.vtu"));
  IO_CHECK_INVALID(parse_vtu("", "e.vtu"), "e.vtu: empty file");
  IO_CHECK_INVALID(parse_vtu("<html></html>", "e.vtu"), "not a VTK UnstructuredGrid");
  std::string bin = good;
  bin.replace(bin.find("format=\"ascii\""), 14, "format=\"binary\"");
  IO_CHECK_INVALID(parse_vtu(bin, "b.vtu"), "only format=\"ascii\" is supported");
  std::string wrong = good;
  wrong.replace(wrong.find("NumberOfPoints=\"8\""), 18, "NumberOfPoints=\"9\"");
  IO_CHECK_INVALID(parse_vtu(wrong, "w.vtu"), "header/data size mismatch");
  // Caught bug: NumberOfPoints="8x" was read as 8 (the parse of a prefix) and accepted.
  std::string suffix = good;
  suffix.replace(suffix.find("NumberOfPoints=\"8\""), 18, "NumberOfPoints=\"8x\"");
  IO_CHECK_INVALID(parse_vtu(suffix, "x.vtu"), "x.vtu: <Piece> has a bad NumberOfPoints '8x'");
  std::string type = good;
  std::size_t t = type.find("Name=\"types\"");
  type.replace(type.find("10", t), 2, "12");
  IO_CHECK_INVALID(parse_vtu(type, "c.vtu"), "unsupported VTK cell type 12");
  IO_CHECK_INVALID(parse_vtu(good.substr(0, good.size() / 2), "t.vtu"), "t.vtu");
  IO_CHECK_INVALID(read_vtu(temp_path("missing.vtu")), "cannot open file");
}

TEST_CASE("vtu: random and truncated input only ever throws InvalidInput") {
  write_vtu(temp_path("fuzz.vtu"), io_test::kuhn_cube(), VtuCells::both);
  io_test::fuzz_bytes(tessera::io::detail::read_file(temp_path("fuzz.vtu")),
                      [](std::string_view d) { parse_vtu(d, "fuzz.vtu"); });
}
