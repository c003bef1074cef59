// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include "io_test_helpers.h"
#include "tessera/io/surface.h"

using namespace tessera;
using namespace tessera::io;
using io_test::temp_path;

TEST_CASE("surface: write_surface / read_surface round trip through every extension") {
  TriangleSurface s = io_test::cube_surface(true);
  for (const char* name : {"s.off", "s.OBJ", "s.Ply", "s.stl", "s.vtu", "s.mesh", "s.msh"}) {
    INFO(name);
    SurfaceWriteOptions o;
    o.stl_binary = false;  // exact doubles
    write_surface(temp_path(name), s, o);
    TriangleSurface r = read_surface(temp_path(name));
    REQUIRE(r.triangles.size() == s.triangles.size());
    for (std::size_t t = 0; t < s.triangles.size(); ++t)
      for (int c = 0; c < 3; ++c) CHECK(r.vertices[r.triangles[t][c]] == s.vertices[s.triangles[t][c]]);
    const std::string e = tessera::io::detail::lower_extension(name);
    if (e == ".ply" || e == ".vtu" || e == ".mesh") CHECK(r.patches == s.patches);
  }
  CHECK(is_surface_file("a/b.STL"));
  CHECK(!is_surface_file("a/b.vtk"));
}

TEST_CASE("surface: unknown extensions and missing files") {
  TriangleSurface s = io_test::cube_surface(false);
  IO_CHECK_INVALID(write_surface(temp_path("s.dxf"), s), "unknown surface file extension '.dxf'");
  IO_CHECK_INVALID(read_surface(temp_path("s")), "unknown surface file extension");
  IO_CHECK_INVALID(read_surface(temp_path("nothing.obj")), "cannot open file");
}

TEST_CASE("surface: writers reject inconsistent surfaces") {
  TriangleSurface s = io_test::cube_surface(true);
  s.triangles[3][1] = 99;
  IO_CHECK_INVALID(write_surface(temp_path("bad.off"), s), "triangle 3 has vertex index 99 >= 8 vertices");
  TriangleSurface p = io_test::cube_surface(true);
  p.patches.pop_back();
  IO_CHECK_INVALID(write_surface(temp_path("bad.ply"), p), "patches has 11 entries for 12 triangles");
  TriangleSurface n = io_test::cube_surface(false);
  n.vertices[2].y = std::nan("");
  IO_CHECK_INVALID(write_surface(temp_path("bad.obj"), n), "vertex 2 has a NaN");
}
