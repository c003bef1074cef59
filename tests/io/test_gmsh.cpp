// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <algorithm>

#include "io_test_helpers.h"
#include "tessera/io/gmsh.h"

using namespace tessera;
using namespace tessera::io;
using io_test::temp_path;

namespace {
/// Gmsh groups elements by entity: compare as multisets of (element, value).
template <class E>
std::vector<std::pair<E, int>> sorted(const std::vector<E>& e, const std::vector<int>& v) {
  std::vector<std::pair<E, int>> r;
  for (std::size_t i = 0; i < e.size(); ++i) r.push_back({e[i], v[i]});
  std::sort(r.begin(), r.end());
  return r;
}
}  // namespace

TEST_CASE("gmsh: round trip keeps vertices exactly and every element with its value") {
  TetMesh m = io_test::kuhn_cube();
  write_gmsh(temp_path("kuhn.msh"), m);
  TetMesh r = read_gmsh(temp_path("kuhn.msh"));
  CHECK(r.vertices == m.vertices);
  CHECK(sorted(r.tets, r.tet_labels) == sorted(m.tets, m.tet_labels));
  CHECK(sorted(r.triangles, r.triangle_patches) == sorted(m.triangles, m.triangle_patches));
}

TEST_CASE("gmsh: non-positive values survive through the physical names") {
  TetMesh m = io_test::kuhn_cube();
  m.triangle_patches = {0, -3, 0, 5, 0};
  m.tet_labels = {1, 1, 2, 2, 3, 3};
  write_gmsh(temp_path("shift.msh"), m);
  TetMesh r = read_gmsh(temp_path("shift.msh"));
  CHECK(sorted(r.triangles, r.triangle_patches) == sorted(m.triangles, m.triangle_patches));
  CHECK(sorted(r.tets, r.tet_labels) == sorted(m.tets, m.tet_labels));
  const std::string text = tessera::io::detail::read_file(temp_path("shift.msh"));
  CHECK(text.find("\"patch=-3\"") != std::string::npos);
}

TEST_CASE("gmsh: a hand-written file without physical groups uses entity tags") {
  const std::string text =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
      "$Nodes\n2 4 1 40\n3 5 0 3\n10\n20\n30\n0 0 0\n1 0 0\n0 1 0\n3 5 1 1\n40\n0 0 1 0.1 0.2 0.3\n$EndNodes\n"
      "$Elements\n3 3 1 3\n1 1 1 1\n1 10 20\n3 5 4 1\n2 10 20 30 40\n2 9 2 1\n3 10 30 20\n$EndElements\n"
      "$NodeData\n1\n\"x\"\n$EndNodeData\n";
  TetMesh r = parse_gmsh(text, "h.msh");
  REQUIRE(r.vertices.size() == 4);
  CHECK(r.vertices[3] == Point3{0, 0, 1});
  REQUIRE(r.tets.size() == 1);
  CHECK(r.tets[0] == std::array<Index, 4>{0, 1, 2, 3});
  CHECK(r.tet_labels == std::vector<int>{5});
  REQUIRE(r.triangles.size() == 1);
  CHECK(r.triangles[0] == std::array<Index, 3>{0, 2, 1});
  CHECK(r.triangle_patches == std::vector<int>{9});
}

TEST_CASE("gmsh: errors") {
  IO_CHECK_INVALID(parse_gmsh("", "e.msh"), "e.msh: empty file");
  IO_CHECK_INVALID(parse_gmsh("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n", "v.msh"), "v.msh:1: unsupported MSH version 2.2");
  IO_CHECK_INVALID(parse_gmsh("$MeshFormat\n4.1 1 8\n$EndMeshFormat\n", "v.msh"), "binary MSH is not supported");
  IO_CHECK_INVALID(parse_gmsh("$Nodes\n", "v.msh"), "$MeshFormat must come first");
  const std::string head = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n";
  IO_CHECK_INVALID(parse_gmsh(head + "$Elements\n1 1 1 1\n2 1 2 1\n1 1 2 4\n$EndElements\n", "n.msh"), "unknown node tag 4");
  IO_CHECK_INVALID(parse_gmsh(head + "$Elements\n1 1 1 1\n2 1 99 1\n1 1 2 3\n$EndElements\n", "n.msh"), "unsupported element type 99");
  IO_CHECK_INVALID(parse_gmsh(head + "$Elements\n1 1 1 1\n2 1 2 1\n1 1 2\n", "t.msh"), "truncated file");
  IO_CHECK_INVALID(parse_gmsh("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 1 1 1\n2 1 0 1\n1\n0 inf 0\n$EndNodes\n", "f.msh"),
                   "f.msh:8: NaN or infinite");
  TetMesh empty;
  IO_CHECK_INVALID(write_gmsh(temp_path("empty.msh"), empty), "no element");
  IO_CHECK_INVALID(read_gmsh(temp_path("missing.msh")), "cannot open file");
}

TEST_CASE("gmsh: random and truncated input only ever throws InvalidInput") {
  write_gmsh(temp_path("fuzz.msh"), io_test::kuhn_cube());
  io_test::fuzz_bytes(tessera::io::detail::read_file(temp_path("fuzz.msh")),
                      [](std::string_view d) { parse_gmsh(d, "fuzz.msh"); });
}
