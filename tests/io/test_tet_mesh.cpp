// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <algorithm>

#include "io_test_helpers.h"
#include "tessera/io/tet_mesh.h"

using namespace tessera;
using namespace tessera::io;
using io_test::temp_path;

TEST_CASE("tet_mesh: write_tet_mesh / read_tet_mesh through .mesh, .vtu and .msh") {
  TetMesh m = io_test::kuhn_cube();
  for (const char* name : {"m.mesh", "m.VTU", "m.msh"}) {
    INFO(name);
    write_tet_mesh(temp_path(name), m);
    TetMesh r = read_tet_mesh(temp_path(name));
    CHECK(r.vertices == m.vertices);
    REQUIRE(r.tets.size() == m.tets.size());
    // Gmsh groups tets by label; compare (tet, label) multisets.
    std::vector<std::pair<std::array<Index, 4>, int>> a, b;
    for (std::size_t t = 0; t < m.tets.size(); ++t) a.push_back({m.tets[t], m.tet_labels[t]}), b.push_back({r.tets[t], r.tet_labels[t]});
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    CHECK(a == b);
    if (tessera::io::detail::lower_extension(name) != ".vtu") CHECK(r.triangles.size() == m.triangles.size());
  }
  CHECK(is_tet_mesh_file("x.MSH"));
  CHECK(!is_tet_mesh_file("x.off"));
}

TEST_CASE("tet_mesh: errors") {
  TetMesh m = io_test::kuhn_cube();
  IO_CHECK_INVALID(write_tet_mesh(temp_path("m.xyz"), m), "unknown volume mesh file extension '.xyz'");
  IO_CHECK_INVALID(read_tet_mesh(temp_path("m.off")), "unknown volume mesh file extension");
  TetMesh l = m;
  l.tet_labels.pop_back();
  IO_CHECK_INVALID(write_tet_mesh(temp_path("l.mesh"), l), "tet_labels has 5 entries for 6 tetrahedra");
  TetMesh i = m;
  i.tets[2][3] = 8;
  IO_CHECK_INVALID(write_tet_mesh(temp_path("i.vtu"), i), "tetrahedron 2 has vertex index 8 >= 8 vertices");
  IO_CHECK_INVALID(read_tet_mesh(temp_path("none.mesh")), "cannot open file");
}
