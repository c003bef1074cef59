// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <chrono>

#include "io_test_helpers.h"
#include "tessera/io/obj.h"

using namespace tessera;
using namespace tessera::io;
using io_test::fixture;
using io_test::temp_path;

TEST_CASE("obj: round trip is exact") {
  TriangleSurface s = io_test::cube_surface(false);
  write_obj(temp_path("cube.obj"), s);
  TriangleSurface r = read_obj(temp_path("cube.obj"));
  CHECK(r.vertices == s.vertices);
  CHECK(r.triangles == s.triangles);
}

TEST_CASE("obj: v/vt/vn corners, quads, negative indices, ignored statements") {
  TriangleSurface r = read_obj(fixture("mixed.obj"));
  REQUIRE(r.vertices.size() == 5);
  CHECK(r.vertices[3] == Point3{0, 1, 0});
  using T = std::array<Index, 3>;
  std::vector<T> expect = {{0, 1, 2}, {0, 2, 3}, {0, 1, 4}, {1, 2, 4}};
  CHECK(r.triangles == expect);
}

TEST_CASE("obj: CRLF line ends, tabs and trailing comments") {
  TriangleSurface r = parse_obj("v 0 0 0\r\nv\t1 0 0\r\nv 0 1 0 # c\r\nf 1 2 3 # face\r\n", "crlf.obj");
  CHECK(r.vertices.size() == 3);
  CHECK(r.vertices[1] == Point3{1, 0, 0});
  CHECK(r.triangles.size() == 1);
}

TEST_CASE("obj: errors") {
  IO_CHECK_INVALID(parse_obj("", "e.obj"), "e.obj: empty file");
  IO_CHECK_INVALID(parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "r.obj"), "r.obj:4: vertex index 4 out of range");
  IO_CHECK_INVALID(parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "r.obj"), "r.obj:4: vertex index 0");
  IO_CHECK_INVALID(parse_obj("v 0 0 0\nv 1 0 0\nf -1 -2 -3\n", "r.obj"), "r.obj:3: negative index -3");
  IO_CHECK_INVALID(parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "f.obj"), "f.obj:4: face with fewer than 3");
  IO_CHECK_INVALID(parse_obj("v 0 0 0\nv 1 zero 0\n", "n.obj"), "n.obj:2: not a number: 'zero'");
  IO_CHECK_INVALID(parse_obj("v 0 0 0\nv 1 inf 0\n", "n.obj"), "n.obj:2: NaN or infinite");
  IO_CHECK_INVALID(parse_obj("v 0 0\n", "n.obj"), "n.obj:1: vertex needs 3 coordinates");
  IO_CHECK_INVALID(parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x/1\n", "c.obj"), "c.obj:4: bad face corner 'x/1'");
  IO_CHECK_INVALID(parse_obj("v 0 0 0\n", "f.obj"), "no faces");
  IO_CHECK_INVALID(parse_obj("# nothing\nvt 0 0\n", "f.obj"), "no vertices");
  IO_CHECK_INVALID(read_obj(temp_path("missing.obj")), "cannot open file");
}

TEST_CASE("obj: the shared meshes read fast and whole") {
  struct Case {
    const char* file;
    std::size_t v, f;
  };
  for (Case c : {Case{"fandisk.obj", 6475, 12946}, Case{"spot.obj", 2930, 5856}, Case{"rocker-arm.obj", 10044, 20088}}) {
    const std::string path = std::string(TESSERA_SHARED_DATA_DIR) + "/meshes/" + c.file;
    auto t0 = std::chrono::steady_clock::now();
    TriangleSurface s = read_obj(path);
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    MESSAGE(std::string(c.file) << ": " << ms << " ms");
    CHECK(s.vertices.size() == c.v);
    CHECK(s.triangles.size() == c.f);
    // Loose bound (sanitizer builds are ~10x slower); Release takes a few ms.
    CHECK(ms < 2000);
  }
}

TEST_CASE("obj: random and truncated input only ever throws InvalidInput") {
  io_test::fuzz_bytes(tessera::io::detail::read_file(fixture("mixed.obj")), [](std::string_view d) { parse_obj(d, "fuzz.obj"); });
}
