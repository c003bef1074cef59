// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include "tessera/common/error.h"
#include "tessera/io/obj.h"
#include "tessera/oracles/surface_oracle.h"
#include "tessera/oracles/triangle_tests.h"

using namespace tessera;
using namespace tessera::oracles;

namespace {

/// Axis-aligned cube [c - h, c + h]^3, 12 triangles oriented outward (or inward).
void add_cube(TriangleSurface& s, Point3 c, double h, bool outward = true) {
  const Index base = Index(s.vertices.size());
  for (int k = 0; k < 8; ++k)
    s.vertices.push_back(
        {c.x + ((k & 1) ? h : -h), c.y + ((k & 2) ? h : -h), c.z + ((k & 4) ? h : -h)});
  // Quads (counter-clockwise seen from outside).
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    std::array<Index, 3> t1{base + Index(q[0]), base + Index(q[1]), base + Index(q[2])};
    std::array<Index, 3> t2{base + Index(q[0]), base + Index(q[2]), base + Index(q[3])};
    if (!outward) {
      std::swap(t1[1], t1[2]);
      std::swap(t2[1], t2[2]);
    }
    s.triangles.push_back(t1);
    s.triangles.push_back(t2);
  }
}

TriangleSurface octahedron() {
  TriangleSurface s;
  s.vertices = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int sx = 0; sx < 2; ++sx)
    for (int sy = 0; sy < 2; ++sy)
      for (int sz = 0; sz < 2; ++sz) {
        std::array<Index, 3> t{Index(sx), Index(2 + sy), Index(4 + sz)};
        // Outward iff the permutation parity matches the octant's sign parity.
        if ((sx + sy + sz) % 2 == 0) std::swap(t[1], t[2]);
        s.triangles.push_back(t);
      }
  return s;
}

std::string edge_str(Index a, Index b) {
  std::ostringstream os;
  os << "(" << std::min(a, b) << ", " << std::max(a, b) << ")";
  return os.str();
}

std::string error_of(const TriangleSurface& s) {
  try {
    SurfaceOracle o(s);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("triangle_tests: exact segment-triangle classification") {
  const Point3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  CHECK(segment_triangle({0.2, 0.2, -1}, {0.2, 0.2, 1}, a, b, c) == SegmentTriangle::Proper);
  CHECK(segment_triangle({0.5, 0.5, -1}, {0.5, 0.5, 1}, a, b, c) ==
        SegmentTriangle::Touch);                                                      // edge
  CHECK(segment_triangle({0, 0, -1}, {0, 0, 1}, a, b, c) == SegmentTriangle::Touch);  // vertex
  CHECK(segment_triangle({0.6, 0.6, -1}, {0.6, 0.6, 1}, a, b, c) == SegmentTriangle::Disjoint);
  CHECK(segment_triangle({0.2, 0.2, 0}, {0.2, 0.2, 1}, a, b, c) ==
        SegmentTriangle::Touch);  // end on it
  CHECK(segment_triangle({-1, 0.2, 0}, {1, 0.2, 0}, a, b, c) == SegmentTriangle::Coplanar);
  CHECK(segment_triangle({-1, 2, 0}, {1, 2, 0}, a, b, c) == SegmentTriangle::Disjoint);
  CHECK(triangles_meet(a, b, c, {0.1, 0.1, -1}, {0.1, 0.1, 1}, {5, 5, 0}));
  CHECK_FALSE(triangles_meet(a, b, c, {0.1, 0.1, 0.1}, {1, 0.1, 1}, {0.1, 1, 1}));
}

TEST_CASE("surface_oracle: inside test is exact on a cube, also on the planes of its faces") {
  TriangleSurface s;
  add_cube(s, {0, 0, 0}, 1.0);
  const SurfaceOracle o(s);
  CHECK(o.components() == 1);
  int checked = 0;
  for (int i = -6; i <= 6; ++i)
    for (int j = -6; j <= 6; ++j)
      for (int k = -6; k <= 6; ++k) {
        const Point3 p{0.25 * i, 0.25 * j, 0.25 * k};
        const double m = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
        if (m == 1.0) continue;  // on the surface
        CHECK(o.label(p) == (m < 1.0 ? 1 : 0));
        ++checked;
      }
  CHECK(checked > 1500);
}

// A point on the surface gets the closed inside: also on the edges and at the vertices of a cube
// (the inward re-shot ray must not leave through a neighbouring face), for either orientation.
TEST_CASE("surface_oracle: points on the faces, edges and vertices of a cube are inside") {
  for (bool outward : {true, false}) {
    TriangleSurface s;
    add_cube(s, {0, 0, 0}, 1.0, outward);
    const SurfaceOracle o(s);
    int faces = 0, edges = 0, corners = 0;
    for (int i = -4; i <= 4; ++i)
      for (int j = -4; j <= 4; ++j)
        for (int k = -4; k <= 4; ++k) {
          const Point3 p{0.25 * i, 0.25 * j, 0.25 * k};
          const int on = (std::abs(i) == 4) + (std::abs(j) == 4) + (std::abs(k) == 4);
          if (on == 0) continue;
          CAPTURE(p);
          CHECK(o.label(p) == 1);
          (on == 1 ? faces : on == 2 ? edges : corners) += 1;
        }
    CHECK(faces == 294);
    CHECK(edges == 84);
    CHECK(corners == 8);
  }
}

TEST_CASE("surface_oracle: a label ray through an edge or a vertex is detected and re-shot") {
  TriangleSurface s;
  add_cube(s, {0, 0, 0}, 1.0);
  for (const Point3 dir : {Point3{1, 0, 0}, Point3{0, 0, -1}, Point3{1, 1, 1}, Point3{1, 1, 0}}) {
    CAPTURE(dir.x);
    CAPTURE(dir.y);
    CAPTURE(dir.z);
    SurfaceOptions opt;
    opt.first_ray_direction = dir;  // from the centre: through a face diagonal, a corner, an edge
    const SurfaceOracle o(s, opt);
    CHECK(o.label({0, 0, 0}) == 1);
    CHECK(o.label({-0.5, -0.5, -0.5}) == 1);  // also through a corner along (1, 1, 1)
    CHECK(o.label({-2, 0, 0}) == 0);
    CHECK(o.label({0, -1.5, -1.5}) == 0);  // outside the box: no ray needed
    CHECK(o.label({0.5, 0, 0}) == 1);
    CHECK(o.label({0.999, 0.999, 0}) == 1);
  }
  // Outside points inside the box of a non-convex solid, with rays through vertices.
  TriangleSurface two;
  add_cube(two, {0, 0, 0}, 1.0);
  add_cube(two, {3, 0, 0}, 1.0);
  SurfaceOptions opt;
  opt.first_ray_direction = Point3{1, 0, 0};
  const SurfaceOracle o2(two, opt);
  CHECK(o2.label({1.5, 0, 0}) == 0);  // between the cubes; the ray hits the second at a diagonal
  CHECK(o2.label({0, 0, 0}) == 1);
  CHECK(o2.label({3, 0, 0}) == 1);
}

TEST_CASE("surface_oracle: inside test is exact on an octahedron grid") {
  const SurfaceOracle o(octahedron());
  for (int i = -8; i <= 8; ++i)
    for (int j = -8; j <= 8; ++j)
      for (int k = -8; k <= 8; ++k) {
        const Point3 p{0.125 * i, 0.125 * j, 0.125 * k};
        const double l1 = std::abs(p.x) + std::abs(p.y) + std::abs(p.z);
        if (l1 == 1.0) continue;
        CHECK(o.label(p) == (l1 < 1.0 ? 1 : 0));
      }
}

TEST_CASE("surface_oracle: nested surfaces count the enclosing components") {
  TriangleSurface s;
  add_cube(s, {0, 0, 0}, 2.0);
  add_cube(s, {0.2, 0.1, 0}, 0.5, /*outward=*/false);  // inner one given inward: still counted
  const SurfaceOracle o(s);
  CHECK(o.components() == 2);
  CHECK(o.label({0.2, 0.1, 0}) == 2);
  CHECK(o.label({1.5, 0, 0}) == 1);
  CHECK(o.label({3, 0, 0}) == 0);
  CHECK(o.label({1e6, -1e6, 0}) == 0);
  const auto pts = o.initial_points(2);
  std::map<int, int> comps;
  for (const auto& p : pts) ++comps[p.component];
  CHECK(comps.size() == 2);
  CHECK(comps[0] == 4);  // min_points_per_component on each, well spread
  CHECK(comps[1] == 4);
  for (const auto& p : pts) {
    const double m = std::max({std::abs(p.point.x), std::abs(p.point.y), std::abs(p.point.z)});
    CHECK((m == 2.0 || std::abs(p.point.x - 0.2) == 0.5 || std::abs(p.point.y - 0.1) == 0.5));
  }
  // A segment from outside to the inner cube: first hit on the outer cube, labels 0 -> 1.
  const auto x = o.intersect({-3, 0.1, 0.05}, {0.2, 0.1, 0.05});
  REQUIRE(x.has_value());
  CHECK(x->point.x == doctest::Approx(-2.0));
  CHECK(x->label_before == 0);
  CHECK(x->label_after == 1);
  CHECK(x->patch == 0);
  const auto y = o.intersect({1.5, 0.1, 0.05}, {0.2, 0.1, 0.05});
  REQUIRE(y.has_value());
  CHECK(y->point.x == doctest::Approx(0.7));
  CHECK(y->label_before == 1);
  CHECK(y->label_after == 2);
  CHECK(y->patch == 1);
}

TEST_CASE("surface_oracle: first hits against a cube, through edges and along faces") {
  TriangleSurface s;
  add_cube(s, {0, 0, 0}, 1.0);
  const SurfaceOracle o(s);
  // Through the edge x = y = -1.
  auto e = o.intersect({-2, -2, 0.3}, {0, 0, 0.3});
  REQUIRE(e.has_value());
  CHECK(e->point.x == doctest::Approx(-1.0));
  CHECK(e->point.y == doctest::Approx(-1.0));
  CHECK(e->label_before == 0);
  CHECK(e->label_after == 1);
  // Along the plane of the top face: the top triangles (coplanar) are not reported, the first
  // contact is the top edge of the face x = -1; just past it the segment runs on the surface,
  // where the label is one of the two adjacent ones.
  auto f = o.intersect({-2, 0.25, 1}, {2, 0.25, 1});
  REQUIRE(f.has_value());
  CHECK(f->point.x == doctest::Approx(-1.0));
  CHECK(f->label_before == 0);
  CHECK((f->label_after == 0 || f->label_after == 1));
  // A tangential touch at the edge x = -1, z = 1 from outside to outside: equal labels.
  auto g = o.intersect({-2, 0.25, 0}, {0, 0.25, 2});
  REQUIRE(g.has_value());
  CHECK(g->point.x == doctest::Approx(-1.0));
  CHECK(g->point.z == doctest::Approx(1.0));
  CHECK(g->label_before == 0);
  CHECK(g->label_after == 0);
  CHECK_FALSE(o.intersect({-2, 0.25, 1.5}, {2, 0.25, 1.5}).has_value());
  // Random segments against the analytic slab answer.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2, 2);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const Point3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
    const bool a_in = std::max({std::abs(a.x), std::abs(a.y), std::abs(a.z)}) < 1;
    const auto slab = clip_to_box(a, b, {{-1, -1, -1}, {1, 1, 1}}, 0.0, 1.0);
    const auto x = o.intersect(a, b);
    std::optional<double> expect;
    if (slab) {
      if (a_in) {
        if (slab->second < 1.0) expect = slab->second;
      } else {
        expect = slab->first;
      }
    }
    REQUIRE(x.has_value() == expect.has_value());
    if (x) {
      ++hits;
      CHECK(std::abs(x->t - *expect) < 1e-12);
      CHECK(x->label_before == (a_in ? 1 : 0));
      CHECK(o.intersect_ray(a, b - a).has_value());
    }
  }
  CHECK(hits > 500);
}

TEST_CASE("surface_oracle: invalid input names the edge or triangle") {
  TriangleSurface cube;
  add_cube(cube, {0, 0, 0}, 1.0);
  CHECK(error_of(cube).empty());

  TriangleSurface open = cube;
  const auto removed = open.triangles.back();
  open.triangles.pop_back();
  const std::string eo = error_of(open);
  CHECK(eo.find("open boundary edge (") != std::string::npos);
  const std::string e01 = edge_str(removed[0], removed[1]);
  const std::string e12 = edge_str(removed[1], removed[2]);
  const std::string e20 = edge_str(removed[2], removed[0]);
  CHECK((eo.find(e01) != std::string::npos || eo.find(e12) != std::string::npos ||
         eo.find(e20) != std::string::npos));

  TriangleSurface fin = cube;  // a third triangle on the edge (0, 2)
  fin.vertices.push_back({-3, -3, -3});
  fin.triangles.push_back({0, 2, Index(fin.vertices.size() - 1)});
  CHECK(error_of(fin).find("non-manifold edge (0, 2) shared by 3 triangles") != std::string::npos);

  TriangleSurface flipped = cube;
  std::swap(flipped.triangles[3][1], flipped.triangles[3][2]);
  const std::string ef = error_of(flipped);
  CHECK(ef.find("inconsistent orientation at edge") != std::string::npos);
  CHECK(ef.find("3") != std::string::npos);

  TriangleSurface degenerate = cube;
  degenerate.vertices.push_back({0.5, 0.5, 0.5});
  degenerate.vertices.push_back({0.75, 0.75, 0.75});
  degenerate.vertices.push_back({1.5, 1.5, 1.5});
  const Index n = Index(degenerate.vertices.size());
  degenerate.triangles.push_back({n - 3, n - 2, n - 1});
  CHECK(error_of(degenerate).find("triangle 12 is degenerate (collinear vertices") !=
        std::string::npos);

  TriangleSurface bad_index = cube;
  bad_index.triangles[5][1] = 99;
  CHECK(error_of(bad_index).find("triangle 5 has vertex index 99 out of range") !=
        std::string::npos);

  TriangleSurface overlap;
  add_cube(overlap, {0, 0, 0}, 1.0);
  add_cube(overlap, {0.5, 0.3, 0.2}, 1.0);
  const std::string es = error_of(overlap);
  CHECK(es.find("self-intersection between triangles") != std::string::npos);
  // The two named triangles really meet (one from each cube).
  const auto pos = es.find("triangles ");
  int i = -1, j = -1;
  REQUIRE(std::sscanf(es.c_str() + pos, "triangles %d and %d", &i, &j) == 2);
  CHECK(i < 12);
  CHECK(j >= 12);
  const auto& V = overlap.vertices;
  const auto& ti = overlap.triangles[std::size_t(i)];
  const auto& tj = overlap.triangles[std::size_t(j)];
  CHECK(triangles_meet(V[ti[0]], V[ti[1]], V[ti[2]], V[tj[0]], V[tj[1]], V[tj[2]]));

  // Two cubes touching along a face region also self-intersect; disjoint cubes do not.
  TriangleSurface touching;
  add_cube(touching, {0, 0, 0}, 1.0);
  add_cube(touching, {2, 0.5, 0}, 1.0);
  CHECK(error_of(touching).find("self-intersection") != std::string::npos);
  TriangleSurface apart;
  add_cube(apart, {0, 0, 0}, 1.0);
  add_cube(apart, {2.001, 0.5, 0}, 1.0);
  CHECK(error_of(apart).empty());

  // Two cubes sharing one corner vertex (same index): a pinched, non-manifold vertex.
  TriangleSurface pinched;
  add_cube(pinched, {0, 0, 0}, 1.0);
  add_cube(pinched, {2, 2, 2}, 1.0);
  for (auto& t : pinched.triangles)
    for (auto& v : t)
      if (v == 8) v = 7;  // corner (-1,-1,-1) of the second cube is corner (1,1,1) of the first
  CHECK(error_of(pinched).find("non-manifold vertex 7") != std::string::npos);
  // The same with two vertices at one position: a self-intersection (they touch).
  TriangleSurface touching_corner;
  add_cube(touching_corner, {0, 0, 0}, 1.0);
  add_cube(touching_corner, {2, 2, 2}, 1.0);
  CHECK(error_of(touching_corner).find("self-intersection") != std::string::npos);

  // A fold: a face pushed through the opposite face (a tetrahedron-like spike through the
  // cube) - make one vertex of the cube cross the far face.
  TriangleSurface dent = cube;
  dent.vertices[7] = {-1.5, -0.2, -0.3};  // corner (1,1,1) pulled through to the other side
  CHECK(error_of(dent).find("self-intersection") != std::string::npos);
}

TEST_CASE("surface_oracle: shared meshes validate, label and intersect consistently") {
  for (const std::string name : {"spot.obj", "fandisk.obj", "rocker-arm.obj"}) {
    CAPTURE(name);
    TriangleSurface s = io::read_obj(TESSERA_SHARED_DATA_DIR "/meshes/" + name);
    const auto t0 = std::chrono::steady_clock::now();
    const SurfaceOracle o(s);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    MESSAGE(name << ": " << s.triangles.size() << " triangles, build + validation " << secs
                 << " s");
    CHECK(o.components() == 1);
    const auto pts = o.initial_points(16);
    CHECK(pts.size() == 16);
    // Monte-Carlo volume from label() against the exact signed volume of the mesh.
    double vol = 0;
    for (const auto& t : s.triangles)
      vol += dot(s.vertices[t[0]], cross(s.vertices[t[1]], s.vertices[t[2]])) / 6.0;
    vol = std::abs(vol);
    const Box3 b = o.bbox();
    const Point3 ext = b.hi - b.lo;
    const double box_vol = ext.x * ext.y * ext.z;
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(0, 1);
    const int n = 20000;
    int inside = 0;
    std::vector<Point3> samples;
    for (int i = 0; i < n; ++i) {
      const Point3 p{b.lo.x + u(rng) * ext.x, b.lo.y + u(rng) * ext.y, b.lo.z + u(rng) * ext.z};
      const int l = o.label(p);
      CHECK((l == 0 || l == 1));
      inside += l;
      if (i < 400) samples.push_back(p);
    }
    const double frac = vol / box_vol;
    const double sigma = std::sqrt(frac * (1 - frac) / n);
    CHECK(std::abs(double(inside) / n - frac) < 4 * sigma);
    // Bipolar segments always give a hit with consistent labels.
    for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
      const Point3 &a = samples[i], &c = samples[i + 1];
      if (!o.bipolar(a, c)) continue;
      const auto x = o.intersect(a, c);
      REQUIRE(x.has_value());
      CHECK(x->label_before == o.label(a));
      CHECK(x->label_before != x->label_after);
      CHECK(x->primitive < s.triangles.size());
    }
  }
}

TEST_CASE("surface_oracle: intersect_all counts each contact once, also at edges and vertices") {
  TriangleSurface s;
  add_cube(s, {0, 0, 0}, 1.0);
  const SurfaceOracle o(s);
  Intersection x[8];
  // Proper crossings.
  REQUIRE(o.intersect_all({-2, 0.3, 0.2}, {2, 0.3, 0.2}, x, 8) == 2);
  CHECK(x[0].point.x == doctest::Approx(-1.0));
  CHECK(x[1].point.x == doctest::Approx(1.0));
  CHECK(x[0].label_before == 0);
  CHECK(x[0].label_after == 1);
  CHECK(x[1].label_before == 1);
  CHECK(x[1].label_after == 0);
  // Through two opposite cube edges (each shared by two triangles).
  REQUIRE(o.intersect_all({-2, -2, 0.3}, {2, 2, 0.3}, x, 8) == 2);
  CHECK(x[0].label_after == 1);
  CHECK(x[1].label_after == 0);
  // Through two opposite corners (each shared by several triangles).
  REQUIRE(o.intersect_all({-2, -2, -2}, {2, 2, 2}, x, 8) == 2);
  CHECK(x[0].point.x == doctest::Approx(-1.0));
  CHECK(x[1].point.z == doctest::Approx(1.0));
  // Nested cubes: four crossings with labels 0 1 2 1 0.
  TriangleSurface nested;
  add_cube(nested, {0, 0, 0}, 2.0);
  add_cube(nested, {0, 0, 0}, 0.5);
  const SurfaceOracle on(nested);
  REQUIRE(on.intersect_all({-3, 0.1, 0.2}, {3, 0.1, 0.2}, x, 8) == 4);
  const int labels[5] = {0, 1, 2, 1, 0};
  for (int i = 0; i < 4; ++i) {
    CHECK(x[i].label_before == labels[i]);
    CHECK(x[i].label_after == labels[i + 1]);
  }
  CHECK(on.intersect_all({-3, 0.1, 0.2}, {3, 0.1, 0.2}, x, 1) == 4);
  CHECK(x[0].point.x == doctest::Approx(-2.0));
}

// Caught on an axis-aligned cube: a + t (b - a) put refinement points one ulp inside its faces
// and beside its edges, and the restricted Delaunay triangulation collapsed into ever smaller
// facets. Coordinates that the face, the edge or the segment fix must come out exactly.
TEST_CASE("surface_oracle: crossings keep the coordinates an axis-aligned face or edge fixes") {
  TriangleSurface s;
  add_cube(s, {0, 0, 0}, 0.5);  // the faces x, y, z = +-0.5: 0.5 is a double
  const SurfaceOracle o(s);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.45, 0.45), w(0.6, 1.7);
  int faces = 0, edges = 0;
  for (int n = 0; n < 3000; ++n) {
    // From inside to a random point outside across face k (slanted: no coordinate constant).
    const int k = n % 3;
    const double sgn = (n / 3) % 2 ? 1.0 : -1.0;
    Point3 a{u(rng), u(rng), u(rng)}, b{u(rng) * 2, u(rng) * 2, u(rng) * 2};
    b[std::size_t(k)] = sgn * w(rng);
    const auto x = o.intersect(a, b);
    REQUIRE(x.has_value());
    std::vector<Intersection> all(8);
    const std::size_t m = o.intersect_all(a, b, all.data(), all.size());
    REQUIRE(m >= 1);
    for (const Point3& p : {x->point, all[0].point}) {
      int on = 0;
      for (std::size_t i = 0; i < 3; ++i) on += std::abs(p[i]) == 0.5;
      CHECK(on >= 1);  // exactly on a face plane
      CHECK(std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) == 0.5);
    }
    ++faces;
  }
  // Through the edge y = z = 0.5 (the segment crosses the edge line: dyadic endpoints chosen so
  // that the crossing is on it), from inside: the crossing is exactly on the edge.
  for (int n = 0; n < 200; ++n) {
    const double x0 = std::ldexp(double(int(rng() % 512)) - 256, -10);
    const double t = std::ldexp(double(1 + rng() % 15), -4);  // the edge at parameter t
    const Point3 e{x0, 0.5, 0.5}, dir{std::ldexp(double(int(rng() % 64)) - 32, -8), 0.25, 0.25};
    const Point3 a = e - t * dir, b = e + (1 - t) * dir;
    if (std::max({std::abs(a.x), std::abs(a.y), std::abs(a.z)}) >= 0.5) continue;
    const auto x = o.intersect(a, b);
    REQUIRE(x.has_value());
    CHECK(x->point.y == 0.5);
    CHECK(x->point.z == 0.5);
    ++edges;
  }
  CHECK(faces == 3000);
  CHECK(edges > 100);
}

// label_near (the complex labels a new cell from its neighbour's dual vertex) must equal the
// ray-based label everywhere: random pairs on the shared meshes and on nested cubes (winding
// numbers 0, 1, 2), and degenerate pairs on a cube (ends on faces, segments through edges and
// vertices, along faces).
TEST_CASE("surface_oracle: label_near agrees with label, also through edges and on faces") {
  std::mt19937 rng(21);
  auto check_pairs = [&](const SurfaceOracle& o, double lo, double hi, double reach, int n) {
    CHECK(o.label_near_uses_hint());  // the restricted complex then passes its hint
    std::uniform_real_distribution<double> u(lo, hi), v(-reach, reach);
    int differ = 0;
    for (int i = 0; i < n; ++i) {
      const Point3 q{u(rng), u(rng), u(rng)};
      const Point3 p = q + Point3{v(rng), v(rng), v(rng)};
      const int lq = o.label(q), lp = o.label(p);
      REQUIRE(o.label_near(p, q, lq) == lp);
      differ += lp != lq;
    }
    return differ;
  };
  for (const std::string name : {"spot.obj", "rocker-arm.obj"}) {
    CAPTURE(name);
    const SurfaceOracle o(io::read_obj(TESSERA_SHARED_DATA_DIR "/meshes/" + name));
    const Box3 b = o.bbox();
    CHECK(check_pairs(o, b.lo.x, b.hi.x, 0.1 * (b.hi.x - b.lo.x), 3000) > 50);
    // Short pairs (within a cell or two of the tree's empty-space grid) near the surface: q
    // next to a vertex.
    const auto& V = o.surface().vertices;
    const double r = 0.004 * (b.hi.x - b.lo.x);
    std::uniform_int_distribution<std::size_t> pick(0, V.size() - 1);
    std::uniform_real_distribution<double> w(-r, r);
    int differ = 0, agree_far = 0;
    for (int i = 0; i < 4000; ++i) {
      const Point3 q = V[pick(rng)] + Point3{w(rng), w(rng), w(rng)};
      const Point3 p = q + Point3{w(rng), w(rng), w(rng)};
      const int lq = o.label(q), lp = o.label(p);
      REQUIRE(o.label_near(p, q, lq) == lp);
      differ += lp != lq;
      // The same offset at a point mapped towards the box corner (mostly off the surface).
      const Point3 q2 = b.lo + 0.5 * (q - b.lo), p2 = q2 + (p - q);
      const int lq2 = o.label(q2);
      REQUIRE(o.label_near(p2, q2, lq2) == o.label(p2));
      agree_far += o.label(p2) == lq2;
    }
    CHECK(differ > 100);
    CHECK(agree_far > 3000);
  }
  TriangleSurface nested;
  add_cube(nested, {0, 0, 0}, 1.0);
  add_cube(nested, {0, 0, 0}, 0.5);  // same orientation: winding 2 inside the inner cube
  const SurfaceOracle on(nested);
  CHECK(on.label({0, 0, 0}) == 2);
  CHECK(check_pairs(on, -1.2, 1.2, 0.6, 5000) > 500);
  // Degenerate: dyadic points on the faces, edges and vertices of a cube, and pairs along them.
  TriangleSurface cube;
  add_cube(cube, {0, 0, 0}, 1.0);
  const SurfaceOracle oc(cube);
  std::uniform_int_distribution<int> g(-6, 6);
  int tested = 0;
  for (int i = 0; i < 20000; ++i) {
    const Point3 q{g(rng) / 4.0, g(rng) / 4.0, g(rng) / 4.0}, p{g(rng) / 4.0, g(rng) / 4.0, g(rng) / 4.0};
    REQUIRE(oc.label_near(p, q, oc.label(q)) == oc.label(p));
    ++tested;
  }
  CHECK(tested == 20000);
}

TEST_CASE("surface_oracle: intersect_from gives intersect's answer, labels included") {
  TriangleSurface nested;
  add_cube(nested, {0, 0, 0}, 1.0);
  add_cube(nested, {0, 0, 0}, 0.5);
  const SurfaceOracle o(nested);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.3, 1.3), v(-0.05, 0.05);
  std::uniform_int_distribution<int> g(-5, 5);
  int hits = 0;
  for (int i = 0; i < 6000; ++i) {
    Point3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
    if (i % 3 == 0) a = {g(rng) / 4.0, g(rng) / 4.0, g(rng) / 4.0};  // on faces and edges
    const Point3 q = a + Point3{v(rng), v(rng), v(rng)};
    const auto x = o.intersect(a, b), y = o.intersect_from(a, q, o.label(q), b);
    REQUIRE(x.has_value() == y.has_value());
    if (!x) continue;
    ++hits;
    CHECK(x->t == y->t);
    CHECK(x->point == y->point);
    CHECK(x->patch == y->patch);
    CHECK(x->label_before == y->label_before);
    CHECK(x->label_after == y->label_after);
    // Just past the hit (the two cubes are 0.5 apart: no second contact within 1e-9).
    if (i % 3 != 0) {
      CHECK(x->label_before == o.label(a));
      CHECK(x->label_after == o.label(a + (x->t + 1e-9 / norm(b - a)) * (b - a)));
    }
  }
  CHECK(hits > 2000);
}
