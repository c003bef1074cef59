// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include "io_test_helpers.h"
#include "tessera/io/medit.h"

using namespace tessera;
using namespace tessera::io;
using io_test::fixture;
using io_test::temp_path;

namespace {
void check_same(const TetMesh& a, const TetMesh& b) {
  CHECK(a.vertices == b.vertices);
  CHECK(a.tets == b.tets);
  CHECK(a.tet_labels == b.tet_labels);
  CHECK(a.triangles == b.triangles);
  CHECK(a.triangle_patches == b.triangle_patches);
}
}  // namespace

TEST_CASE("medit: round trip is exact (vertices, tets with labels, triangles with patches)") {
  TetMesh m = io_test::kuhn_cube();
  write_medit(temp_path("kuhn.mesh"), m);
  check_same(read_medit(temp_path("kuhn.mesh")), m);
}

TEST_CASE("medit: tets only and triangles only") {
  TetMesh m = io_test::kuhn_cube();
  TetMesh t = m;
  t.triangles.clear(), t.triangle_patches.clear();
  write_medit(temp_path("t.mesh"), t);
  check_same(read_medit(temp_path("t.mesh")), t);
  TetMesh f = m;
  f.tets.clear(), f.tet_labels.clear();
  write_medit(temp_path("f.mesh"), f);
  check_same(read_medit(temp_path("f.mesh")), f);
}

TEST_CASE("medit: fixture with comments, split keywords and skipped sections") {
  TetMesh m = read_medit(fixture("skip_sections.mesh"));
  CHECK(m.vertices.size() == 4);
  CHECK(m.vertices[3] == Point3{0, 0, 1});
  REQUIRE(m.triangles.size() == 1);
  CHECK(m.triangles[0] == std::array<Index, 3>{0, 2, 1});
  CHECK(m.triangle_patches == std::vector<int>{5});
  REQUIRE(m.tets.size() == 1);
  CHECK(m.tets[0] == std::array<Index, 4>{0, 1, 2, 3});
  CHECK(m.tet_labels == std::vector<int>{9});
}

TEST_CASE("medit: errors") {
  const std::string head = "MeshVersionFormatted 2\nDimension 3\nVertices\n3\n0 0 0 0\n1 0 0 0\n0 1 0 0\n";
  IO_CHECK_INVALID(parse_medit("", "e.mesh"), "e.mesh: empty file");
  IO_CHECK_INVALID(parse_medit(head + "Triangles\n1\n1 2 4 1\nEnd\n", "r.mesh"), "triangle 1: vertex index 4 out of range");
  IO_CHECK_INVALID(parse_medit(head + "Triangles\n1\n1 2 0 1\nEnd\n", "r.mesh"), "r.mesh:10: vertex index 0 out of range");
  IO_CHECK_INVALID(parse_medit(head + "Tetrahedra\n1\n1 2 3 9 1\nEnd\n", "r.mesh"), "tetrahedron 1: vertex index 9");
  IO_CHECK_INVALID(parse_medit(head + "Tetrahedra\n2\n1 2 3 3 1\n", "t.mesh"), "truncated file");
  IO_CHECK_INVALID(parse_medit(head + "Tetrahedra\n200000\n1 2 3 3 1\n", "t.mesh"), "truncated file");
  IO_CHECK_INVALID(parse_medit("MeshVersionFormatted 2\nDimension 2\n", "d.mesh"), "d.mesh:2: only Dimension 3");
  IO_CHECK_INVALID(parse_medit("MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 nan 0 0\n", "n.mesh"), "n.mesh:5: NaN");
  IO_CHECK_INVALID(parse_medit("MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 x 0 0\n", "n.mesh"), "not a number: 'x'");
  IO_CHECK_INVALID(parse_medit(head + "Pyramids\n0\n", "k.mesh"), "k.mesh:8: unknown or unsupported keyword 'Pyramids'");
  IO_CHECK_INVALID(parse_medit("Dimension 3\nVertices\n0\n", "v.mesh"), "no MeshVersionFormatted");
  IO_CHECK_INVALID(read_medit(temp_path("missing.mesh")), "cannot open file");
  // Caught bug: a binary .meshb given as .mesh printed "unknown or unsupported keyword '" and
  // nothing more (the quoted token began with a NUL byte).
  IO_CHECK_INVALID(parse_medit(std::string("\x01\0\0\0\x02\0\0\0", 8), "b.mesh"),
                   "b.mesh:1: unknown or unsupported keyword '\\x01\\x00\\x00\\x00\\x02\\x00\\x00\\x00'");
}

TEST_CASE("medit: random and truncated input only ever throws InvalidInput") {
  write_medit(temp_path("fuzz.mesh"), io_test::kuhn_cube());
  io_test::fuzz_bytes(tessera::io::detail::read_file(temp_path("fuzz.mesh")),
                      [](std::string_view d) { parse_medit(d, "fuzz.mesh"); });
}
