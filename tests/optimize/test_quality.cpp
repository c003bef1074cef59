// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>

#include "tessera/common/error.h"
#include "tessera/optimize/quality.h"

using namespace tessera;
using namespace tessera::optimize;

TEST_CASE("quality: regular tetrahedron has the textbook values") {
  const Point3 a{1, 1, 1}, b{1, -1, -1}, c{-1, 1, -1}, d{-1, -1, 1};
  const TetQuality q = tet_quality(a, b, c, d);
  const double dihedral = std::acos(1.0 / 3.0) * 180.0 / M_PI;  // 70.5288 degrees
  CHECK(std::abs(q.volume) == doctest::Approx(8.0 / 3.0));
  CHECK(q.min_dihedral_deg == doctest::Approx(dihedral));
  CHECK(q.max_dihedral_deg == doctest::Approx(dihedral));
  CHECK(q.radius_ratio == doctest::Approx(1.0));
  CHECK(q.radius_edge_ratio == doctest::Approx(std::sqrt(6.0) / 4.0));
}

TEST_CASE("quality: orientation sign and the corner tetrahedron") {
  const Point3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  CHECK(tet_quality(o, x, y, z).volume == doctest::Approx(1.0 / 6.0));
  CHECK(tet_quality(o, y, x, z).volume == doctest::Approx(-1.0 / 6.0));
  const auto ang = dihedral_angles_deg(o, x, y, z);
  // Edges at the corner o are right angles; the edges of the slanted face are 54.7356 degrees.
  CHECK(ang[0] == doctest::Approx(90));
  CHECK(ang[1] == doctest::Approx(90));
  CHECK(ang[2] == doctest::Approx(90));
  CHECK(ang[3] == doctest::Approx(std::acos(1 / std::sqrt(3.0)) * 180 / M_PI));
}

TEST_CASE("quality: a sliver has tiny and huge dihedral angles and a small radius ratio") {
  // Four nearly cocircular points on a square with one lifted a little: the classic sliver.
  const Point3 a{0, 0, 0}, b{1, 0, 0}, c{1, 1, 1e-3}, d{0, 1, 0};
  const TetQuality q = tet_quality(a, b, c, d);
  CHECK(q.min_dihedral_deg < 1);
  CHECK(q.max_dihedral_deg > 179);
  CHECK(q.radius_ratio < 0.01);
  CHECK(q.radius_edge_ratio < 1);  // radius-edge ratio is blind to slivers
}

TEST_CASE("quality: flat tetrahedron and triangle angles") {
  const TetQuality q = tet_quality({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0});
  CHECK(q.volume == 0);
  CHECK(q.radius_ratio == 0);
  CHECK(std::isinf(q.radius_edge_ratio));
  CHECK(min_triangle_angle_deg({0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0}) == doctest::Approx(60));
  CHECK(min_triangle_angle_deg({0, 0, 0}, {1, 0, 0}, {2, 0, 0}) == 0);
}

TEST_CASE("quality: mesh report counts labels, volume and histogram") {
  TetMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  m.tets = {{0, 1, 2, 3}, {1, 2, 3, 4}};
  m.tet_labels = {1, 2};
  // Orientation of the second: (b-a)x(c-a).(d-a) with a=(1,0,0): (-1,1,0)x(-1,0,1)=(1,1,1), .(0,1,1)=2 > 0.
  const QualityReport r = mesh_quality(m);
  CHECK(r.cells == 2);
  CHECK(r.inverted_cells == 0);
  CHECK(r.labels.at(1).cells == 1);
  CHECK(r.labels.at(2).volume == doctest::Approx(2.0 / 6.0));
  CHECK(r.volume == doctest::Approx(0.5));
  std::size_t total = 0;
  for (auto h : r.dihedral_histogram) total += h;
  CHECK(total == 12);
}

TEST_CASE("quality: meshes beyond the double range are refused, not measured wrong") {
  // Caught bug: tessera-quality reported a tetrahedron at 1e308 with volume inf and a minimum
  // dihedral of 180 above a maximum of 0 (exit 0), and one at 1e-320 as inverted.
  for (const double s : {1e308, 1e-320, 0x1p101, 0x1p-101}) {
    TetMesh m;
    m.vertices = {{0, 0, 0}, {s, 0, 0}, {0, s, 0}, {0, 0, s}};
    m.tets = {{0, 1, 2, 3}};
    m.tet_labels = {1};
    INFO("scale " << s);
    CHECK_THROWS_WITH_AS(mesh_quality(m), doctest::Contains("outside the supported scale"), InvalidInput);
  }
  // Inside the range a power-of-two scale changes the angles not at all.
  TetMesh m;
  m.vertices = {{0, 0, 0}, {0x1p99, 0, 0}, {0, 0x1p99, 0}, {0, 0, 0x1p99}};
  m.tets = {{0, 1, 2, 3}};
  m.tet_labels = {1};
  const QualityReport r = mesh_quality(m);
  CHECK(r.inverted_cells == 0);
  CHECK(r.min_dihedral_deg == doctest::Approx(54.7356).epsilon(1e-4));
}
