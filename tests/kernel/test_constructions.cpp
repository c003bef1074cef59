// SPDX-License-Identifier: MIT
// Constructions vs exact rationals: errors in ulps on random, near-degenerate, huge and tiny
// simplices (constructions.h states the bound checked here).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "kernel/rational_reference.h"
#include "tessera/common/error.h"
#include "tessera/kernel/constructions.h"

using namespace tessera;
using namespace tessera::kernel;
using tessera::test::Q;
using tessera::test::QPoint;
using tessera::test::QVec;

namespace {

/// Proven bound of constructions.h, in ulps of max(|c_j|, R): 0.5 + 64.1, rounded up.
constexpr double kProvenUlps = 64.7;
/// Regression guard on the measured errors (deterministic seeds), far below the proven bound.
constexpr double kMeasuredUlps = 10;

int scale_env(int n) {
  const char* s = std::getenv("TESSERA_TEST_SCALE");
  const double f = s ? std::atof(s) : 1.0;
  return std::max(1, int(n * f));
}

/// Error statistics of one family of constructions.
struct ErrStats {
  double max_own = 0;    ///< max |c~_j - c_j| / ulp(c_j)
  double max_scale = 0;  ///< max |c~_j - c_j| / ulp(max(|c_j|, R))
  double max_radius = 0; ///< max |r~ - r| / ulp(r)
  long samples = 0;
  long flat = 0;  ///< exactly degenerate or overflowing inputs (InvalidInput expected, seen)
  long exact = 0; ///< cases that took the exact stage
  void report(const char* name) const {
    std::printf("  %-30s %6ld cases %4ld flat/ovf %5.1f%% exact  max err: %8.3g ulp(c_j) %6.3f "
                "ulp(scale) %6.3f ulp(r^2)\n",
                name, samples, flat, 100.0 * double(exact) / double(std::max(samples, 1L)),
                max_own, max_scale, max_radius);
  }
};

/// Compares a computed center/radius with the exact orthosphere of p (rational reference).
template <class PointT>
void check_sphere(const std::vector<QPoint>& p, const double* center, double r2, ErrStats& st,
                  const std::string& what) {
  QVec c;
  Q W;
  REQUIRE(test::ref_orthocenter(p, c, W));
  const QVec x = test::qsub(c, p[0].x);
  const double R = std::sqrt(test::qdot(x, x).to_double());
  for (std::size_t j = 0; j < c.size(); ++j) {
    const double cj = c[j].to_double();
    const double own = test::error_in_ulps(center[j], c[j], cj);
    const double sc = test::error_in_ulps(center[j], c[j], std::max(std::fabs(cj), R));
    st.max_own = std::max(st.max_own, own);
    st.max_scale = std::max(st.max_scale, sc);
    if (!(sc <= kProvenUlps)) {
      FAIL_CHECK(what << " coordinate " << j << ": " << sc << " ulps of scale (computed "
                      << center[j] << ", exact " << cj << ")");
    }
  }
  const double wr = W.to_double();
  const double er = test::error_in_ulps(r2, W, wr);
  st.max_radius = std::max(st.max_radius, er);
  // Radius: 2 * 64 + 8 ulps of the radius' own magnitude (plus the final rounding).
  if (!(er <= 2 * 64 + 9)) FAIL_CHECK(what << " squared radius: " << er << " ulps");
  ++st.samples;
}

Point3 rand_point3(std::mt19937_64& g, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return {u(g), u(g), u(g)};
}
Point4 rand_point4(std::mt19937_64& g, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return {{u(g), u(g), u(g), u(g)}};
}
Point3 scaled(const Point3& p, double s, const Point3& t) { return {p.x * s + t.x, p.y * s + t.y, p.z * s + t.z}; }

/// A random point on the plane through a, b, c (rounded), nudged by k ulps in coordinate `axis`.
Point3 near_plane(std::mt19937_64& g, const Point3& a, const Point3& b, const Point3& c, int k,
                  int axis) {
  std::uniform_real_distribution<double> u(-1, 2);
  const double s = u(g), t = u(g);
  Point3 d = a + s * (b - a) + t * (c - a);
  for (int i = 0; i < std::abs(k); ++i) d[axis] = std::nextafter(d[axis], k > 0 ? INFINITY : -INFINITY);
  return d;
}

/// True if the exact center or squared radius of the orthosphere of p overflows a double.
bool out_of_range(const std::vector<QPoint>& p) {
  QVec c;
  Q W;
  if (!test::ref_orthocenter(p, c, W)) return false;
  const Q big(1.7976931348623157e308);
  bool out = big < W || W < -big;
  for (const Q& x : c) out = out || big < x || x < -big;
  return out;
}

void tet_case(const Point3& a, const Point3& b, const Point3& c, const Point3& d, ErrStats& st,
              const char* what) {
  const std::vector<QPoint> qp{test::qpoint(a), test::qpoint(b), test::qpoint(c), test::qpoint(d)};
  if (test::ref_orient(qp) == Sign::ZERO) {
    CHECK_THROWS_AS(circumsphere(a, b, c, d), InvalidInput);
    ++st.flat;
    return;
  }
  if (out_of_range(qp)) {
    CHECK_THROWS_AS(circumsphere(a, b, c, d), InvalidInput);
    ++st.flat;
    return;
  }
  const auto before = construction_stats().exact;
  const Sphere3 s = circumsphere(a, b, c, d);
  st.exact += long(construction_stats().exact - before);
  const double cc[3] = {s.center.x, s.center.y, s.center.z};
  check_sphere<Point3>(qp, cc, s.squared_radius, st, what);
}

void tri_case(const Point3& a, const Point3& b, const Point3& c, ErrStats& st, const char* what) {
  const std::vector<QPoint> qp{test::qpoint(a), test::qpoint(b), test::qpoint(c)};
  QVec cc;
  Q W;
  if (!test::ref_orthocenter(qp, cc, W)) {
    CHECK_THROWS_AS(circumsphere(a, b, c), InvalidInput);
    ++st.flat;
    return;
  }
  const auto before = construction_stats().exact;
  const Sphere3 s = circumsphere(a, b, c);
  st.exact += long(construction_stats().exact - before);
  const double ce[3] = {s.center.x, s.center.y, s.center.z};
  check_sphere<Point3>(qp, ce, s.squared_radius, st, what);
}

}  // namespace

TEST_CASE("constructions: tetrahedron circumsphere within the proven ulp bound") {
  std::mt19937_64 g(12345);
  const int n = scale_env(1200);
  ErrStats random, offset, huge, tiny, mixed, nearflat, flat1ulp;
  reset_construction_stats();
  for (int i = 0; i < n; ++i) {
    const Point3 a = rand_point3(g, -1, 1), b = rand_point3(g, -1, 1), c = rand_point3(g, -1, 1),
                 d = rand_point3(g, -1, 1);
    tet_case(a, b, c, d, random, "random");
    const Point3 t{1000.5, -20.25, 3.0};
    tet_case(scaled(a, 1, t), scaled(b, 1, t), scaled(c, 1, t), scaled(d, 1, t), offset, "offset");
    tet_case(scaled(a, 1e150, {}), scaled(b, 1e150, {}), scaled(c, 1e150, {}), scaled(d, 1e150, {}),
             huge, "huge");
    tet_case(scaled(a, 1e-150, {}), scaled(b, 1e-150, {}), scaled(c, 1e-150, {}),
             scaled(d, 1e-150, {}), tiny, "tiny");
    const Point3 t2{1e10, -3e9, 7e8};
    tet_case(scaled(a, 1e-5, t2), scaled(b, 1e-5, t2), scaled(c, 1e-5, t2), scaled(d, 1e-5, t2),
             mixed, "small tet far away");
  }
  ErrStats shaped;
  const Point3 reg[4] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  for (int i = 0; i < n; ++i) {
    // Regular tetrahedron, vertices jittered by up to 25% of the edge, random size and place:
    // the shapes of a refined Delaunay mesh.
    std::uniform_real_distribution<double> uj(-0.35, 0.35), us(0.001, 0.1);
    const double size = us(g);
    const Point3 t = rand_point3(g, -1, 1);
    Point3 v[4];
    for (int k = 0; k < 4; ++k)
      v[k] = scaled(reg[k] + Point3{uj(g), uj(g), uj(g)}, size, t);
    tet_case(v[0], v[1], v[2], v[3], shaped, "well-shaped");
  }
  const ConstructionCounters random_stats = construction_stats();
  for (int i = 0; i < n; ++i) {
    const Point3 a = rand_point3(g, -1, 1), b = rand_point3(g, -1, 1), c = rand_point3(g, -1, 1);
    tet_case(a, b, c, near_plane(g, a, b, c, int(g() % 5) - 2, int(g() % 3)), nearflat,
             "nearly flat");
    // Exactly flat integer tetrahedron (plane x + 2y - z = 0), then one ulp off.
    std::uniform_int_distribution<int> ui(-50, 50);
    auto onplane = [&]() {
      const double x = ui(g), y = ui(g);
      return Point3{x, y, x + 2 * y};
    };
    const Point3 p0 = onplane(), p1 = onplane(), p2 = onplane();
    Point3 p3 = onplane();
    tet_case(p0, p1, p2, p3, flat1ulp, "flat");
    p3.z = std::nextafter(p3.z, INFINITY);
    tet_case(p0, p1, p2, p3, flat1ulp, "1 ulp from flat");
  }
  std::printf("circumsphere(tetrahedron), %d cases each (exact fallbacks on the 5 random families: "
              "%llu of %llu):\n",
              n, (unsigned long long)random_stats.exact, (unsigned long long)random_stats.calls);
  random.report("random in [-1,1]^3");
  shaped.report("well-shaped, size .001-.1");
  offset.report("random + (1000.5,-20.25,3)");
  huge.report("random * 1e150");
  tiny.report("random * 1e-150");
  mixed.report("size 1e-5 at 1e10");
  nearflat.report("nearly flat (0..2 ulp nudge)");
  flat1ulp.report("integer flat / 1 ulp from flat");
  CHECK(flat1ulp.flat > 0);
  // The typical error is far below the proven bound.
  CHECK(random.max_scale <= kMeasuredUlps);
  CHECK(offset.max_scale <= kMeasuredUlps);
  CHECK(shaped.max_scale <= 6);
  // Performance guard: well-shaped cells stay on the double stage.
  CHECK(shaped.exact * 100 <= shaped.samples);
}

TEST_CASE("constructions: triangle circumcircle in 3D, random and nearly collinear") {
  std::mt19937_64 g(777);
  const int n = scale_env(1000);
  ErrStats random, nearcol, huge;
  for (int i = 0; i < n; ++i) {
    const Point3 a = rand_point3(g, -1, 1), b = rand_point3(g, -1, 1), c = rand_point3(g, -1, 1);
    tri_case(a, b, c, random, "random");
    tri_case(scaled(a, 1e150, {}), scaled(b, 1e150, {}), scaled(c, 1e150, {}), huge, "huge");
    std::uniform_real_distribution<double> u(-1, 2);
    Point3 d = a + u(g) * (b - a);
    const int axis = int(g() % 3);
    const int k = int(g() % 3);
    for (int s = 0; s < k; ++s) d[axis] = std::nextafter(d[axis], INFINITY);
    tri_case(a, b, d, nearcol, "nearly collinear");
  }
  // Exactly collinear.
  CHECK_THROWS_AS(circumsphere(Point3{0, 0, 0}, Point3{1, 1, 1}, Point3{2, 2, 2}), InvalidInput);
  std::printf("circumsphere(triangle), %d cases each:\n", n);
  random.report("random in [-1,1]^3");
  huge.report("random * 1e150");
  nearcol.report("nearly collinear");
  CHECK(random.max_scale <= kMeasuredUlps);
}

TEST_CASE("constructions: weighted orthospheres (triangle, tetrahedron, 4-simplex)") {
  std::mt19937_64 g(99);
  const int n = scale_env(700);
  std::uniform_real_distribution<double> uw(0, 0.3);
  ErrStats tet, tri, s4, tetcancel;
  for (int i = 0; i < n; ++i) {
    WeightedPoint3 p[4];
    for (auto& q : p) q = {rand_point3(g, -1, 1), uw(g)};
    std::vector<QPoint> qp;
    for (auto& q : p) qp.push_back(test::qpoint(q));
    if (test::ref_orient(qp) != Sign::ZERO) {
      auto before = construction_stats().exact;
      const Sphere3 s = orthosphere(p[0], p[1], p[2], p[3]);
      tet.exact += long(construction_stats().exact - before);
      const double c[3] = {s.center.x, s.center.y, s.center.z};
      check_sphere<Point3>(qp, c, s.squared_radius, tet, "weighted tet");
      CHECK(orthocenter(p[0], p[1], p[2], p[3]) == s.center);
      CHECK(squared_orthoradius(p[0], p[1], p[2], p[3]) == s.squared_radius);
      // Orthosphere weight near zero: give p0 the weight that makes it (almost) vanish.
      WeightedPoint3 p2[4] = {p[0], p[1], p[2], p[3]};
      const double shift = s.squared_radius;
      for (auto& q : p2) q.w += shift;
      std::vector<QPoint> qp2;
      for (auto& q : p2) qp2.push_back(test::qpoint(q));
      before = construction_stats().exact;
      const Sphere3 s2 = orthosphere(p2[0], p2[1], p2[2], p2[3]);
      tetcancel.exact += long(construction_stats().exact - before);
      const double c2[3] = {s2.center.x, s2.center.y, s2.center.z};
      check_sphere<Point3>(qp2, c2, s2.squared_radius, tetcancel, "weight ~ 0");
    }
    qp.pop_back();
    auto before_t = construction_stats().exact;
    const Sphere3 t = orthosphere(p[0], p[1], p[2]);
    tri.exact += long(construction_stats().exact - before_t);
    const double ct[3] = {t.center.x, t.center.y, t.center.z};
    check_sphere<Point3>(qp, ct, t.squared_radius, tri, "weighted triangle");

    WeightedPoint4 w4[5];
    for (auto& q : w4) q = {rand_point4(g, -1, 1), uw(g)};
    std::vector<QPoint> q4;
    for (auto& q : w4) q4.push_back(test::qpoint(q));
    if (test::ref_orient(q4) != Sign::ZERO) {
      const auto before4 = construction_stats().exact;
      const Sphere4 s = orthosphere(w4[0], w4[1], w4[2], w4[3], w4[4]);
      s4.exact += long(construction_stats().exact - before4);
      check_sphere<Point4>(q4, s.center.c.data(), s.squared_radius, s4, "weighted 4-simplex");
    }
  }
  std::printf("orthospheres, %d cases each:\n", n);
  tri.report("weighted triangle");
  tet.report("weighted tetrahedron");
  tetcancel.report("weighted tet, orthoweight ~ 0");
  s4.report("weighted 4-simplex");
  CHECK(tet.max_scale <= kMeasuredUlps);
}

TEST_CASE("constructions: 4-simplex circumsphere, random and nearly flat") {
  std::mt19937_64 g(4242);
  const int n = scale_env(700);
  ErrStats random, nearflat, tiny, shaped;
  for (int i = 0; i < n; ++i) {
    Point4 p[5];
    for (auto& q : p) q = rand_point4(g, -1, 1);
    auto run = [&](const Point4* v, ErrStats& st, const char* what) {
      std::vector<QPoint> qp;
      for (int k = 0; k < 5; ++k) qp.push_back(test::qpoint(v[k]));
      if (test::ref_orient(qp) == Sign::ZERO) {
        CHECK_THROWS_AS(circumsphere(v[0], v[1], v[2], v[3], v[4]), InvalidInput);
        ++st.flat;
        return;
      }
      const auto before = construction_stats().exact;
      const Sphere4 s = circumsphere(v[0], v[1], v[2], v[3], v[4]);
      st.exact += long(construction_stats().exact - before);
      check_sphere<Point4>(qp, s.center.c.data(), s.squared_radius, st, what);
    };
    run(p, random, "random 4D");
    {
      // Regular 4-simplex (e1..e4 and (f,f,f,f), f = (1 - sqrt 5) / 4), jittered, random place.
      const double f = (1 - std::sqrt(5.0)) / 4;
      std::uniform_real_distribution<double> uj(-0.25, 0.25), us(0.001, 0.1);
      const double size = us(g);
      const Point4 t = rand_point4(g, -1, 1);
      Point4 w[5];
      for (int k = 0; k < 5; ++k)
        for (int j = 0; j < 4; ++j)
          w[k][j] = t[j] + size * ((k < 4 ? (j == k ? 1.0 : 0.0) : f) + uj(g));
      run(w, shaped, "well-shaped 4D");
    }
    Point4 t[5];
    for (int k = 0; k < 5; ++k)
      for (int j = 0; j < 4; ++j) t[k][j] = p[k][j] * 1e-150;
    run(t, tiny, "tiny 4D");
    // e near the hyperplane of a..d: affine combination, nudged.
    std::uniform_real_distribution<double> u(-0.5, 1);
    const double l1 = u(g), l2 = u(g), l3 = u(g);
    for (int j = 0; j < 4; ++j)
      p[4][j] = p[0][j] + l1 * (p[1][j] - p[0][j]) + l2 * (p[2][j] - p[0][j]) + l3 * (p[3][j] - p[0][j]);
    const int axis = int(g() % 4);
    if (g() % 2) p[4][axis] = std::nextafter(p[4][axis], INFINITY);
    run(p, nearflat, "nearly flat 4D");
  }
  std::printf("circumsphere(4-simplex), %d cases each:\n", n);
  random.report("random in [-1,1]^4");
  shaped.report("well-shaped, size .001-.1");
  tiny.report("random * 1e-150");
  nearflat.report("nearly flat");
  CHECK(random.max_scale <= kMeasuredUlps);
}

TEST_CASE("constructions: line_bisector_point and equidistant_point_on_line") {
  std::mt19937_64 g(31337);
  const int n = scale_env(1000);
  double max_scale = 0;
  long exact_equidistant = 0;
  for (int i = 0; i < n; ++i) {
    const Point3 o = rand_point3(g, -1, 1), d = rand_point3(g, -1, 1), p = rand_point3(g, -1, 1),
                 q = rand_point3(g, -1, 1);
    // Exact: t = (|q - o|^2 - |p - o|^2) / (2 (q - p) . d), x = o + t d.
    const QPoint O = test::qpoint(o), D = test::qpoint(d), P = test::qpoint(p), Qq = test::qpoint(q);
    const QVec g1 = test::qsub(Qq.x, O.x), f1 = test::qsub(P.x, O.x), e1 = test::qsub(Qq.x, P.x);
    const Q den = Q(2.0) * test::qdot(e1, D.x);
    if (den.is_zero()) continue;
    const Q t = (test::qdot(g1, g1) - test::qdot(f1, f1)) / den;
    const Point3 x = line_bisector_point(o, d, p, q);
    QVec ex(3);
    double off = 0;
    for (int j = 0; j < 3; ++j) {
      ex[j] = O.x[j] + t * D.x[j];
      off = std::max(off, std::fabs((t * D.x[j]).to_double()));
    }
    for (int j = 0; j < 3; ++j) {
      const double sc = test::error_in_ulps(x[j], ex[j], std::max(std::fabs(ex[j].to_double()), off));
      max_scale = std::max(max_scale, sc);
      if (!(sc <= kProvenUlps)) FAIL_CHECK("line_bisector_point coordinate " << j << ": " << sc);
    }
    // Triangle helper: the line through a point of the exact Voronoi line of a, b, c is hit
    // at a point equidistant from a, b, c when the line crosses the Voronoi line.
    const Point3 a = p, b = q, c = rand_point3(g, -1, 1);
    const Sphere3 cs = circumsphere(a, b, c);
    // Line from a far point o2 through (approximately) the circumcenter.
    const Point3 o2 = rand_point3(g, -3, 3);
    const Point3 dir = cs.center - o2;
    const Point3 y = equidistant_point_on_line(a, b, c, o2, dir);
    const double da = distance(y, a), db = distance(y, b), dc = distance(y, c);
    const double spread = std::max({da, db, dc}) - std::min({da, db, dc});
    if (spread > 1e-12 * std::max({da, db, dc})) ++exact_equidistant;
    CHECK(spread <= 1e-9 * std::max({da, db, dc}));
  }
  std::printf("line_bisector_point: %d cases, max err %.3f ulp(scale); equidistant_point_on_line "
              "spread > 1e-12 relative in %ld cases\n",
              n, max_scale, exact_equidistant);
  // Random lines are often nearly parallel to the bisector (ill-conditioned t): looser guard.
  CHECK(max_scale <= 2 * kMeasuredUlps);
  // Exactly parallel to all three bisectors: the Voronoi line itself (z axis for a triangle in
  // the plane z = 0 with circumcenter 0).
  CHECK_THROWS_AS(equidistant_point_on_line(Point3{1, 0, 0}, Point3{0, 1, 0}, Point3{-1, 0, 0},
                                            Point3{0, 0, 5}, Point3{0, 0, 1}),
                  InvalidInput);
  CHECK_THROWS_AS(line_bisector_point(Point3{0, 0, 0}, Point3{1, 0, 0}, Point3{1, 1, 1},
                                      Point3{1, 1, 1}),
                  InvalidInput);
}

TEST_CASE("constructions: dual_line direction is the exact normal, rounded") {
  std::mt19937_64 g(2024);
  const int n = scale_env(1000);
  for (int i = 0; i < n; ++i) {
    const Point3 a = rand_point3(g, -1, 1), b = rand_point3(g, -1, 1);
    Point3 c = rand_point3(g, -1, 1);
    if (i % 2) c = a + 0.37 * (b - a), c.y = std::nextafter(c.y, INFINITY);  // nearly collinear
    const QPoint A = test::qpoint(a), B = test::qpoint(b), C = test::qpoint(c);
    const QVec u = test::qsub(B.x, A.x), v = test::qsub(C.x, A.x);
    const QVec nrm{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    if (nrm[0].is_zero() && nrm[1].is_zero() && nrm[2].is_zero()) {
      CHECK_THROWS_AS(dual_line(a, b, c), InvalidInput);
      continue;
    }
    const Line3 l = dual_line(a, b, c);
    CHECK(l.origin == circumcenter(a, b, c));
    // direction = 2^k n: find 2^k from the largest component, then compare per component.
    int jmax = 0;
    for (int j = 1; j < 3; ++j)
      if (std::fabs(nrm[j].to_double()) > std::fabs(nrm[jmax].to_double())) jmax = j;
    const double ratio = l.direction[jmax] / nrm[jmax].to_double();
    const double k = std::round(std::log2(ratio));
    REQUIRE(std::fabs(ratio / std::exp2(k) - 1) < 1e-6);  // a positive power of two multiple
    const double dmax = std::fabs(l.direction[jmax]);
    for (int j = 0; j < 3; ++j) {
      const Q exact = nrm[j] * Q(std::exp2(k));
      CHECK(test::error_in_ulps(l.direction[j], exact, dmax) <= kProvenUlps);
    }
  }
}

TEST_CASE("constructions: bad input throws InvalidInput") {
  const double nan = std::nan(""), inf = INFINITY;
  const Point3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  CHECK_THROWS_AS(circumsphere(Point3{nan, 0, 0}, x, y, z), InvalidInput);
  CHECK_THROWS_AS(circumsphere(o, x, y, Point3{0, inf, 0}), InvalidInput);
  CHECK_THROWS_AS(circumsphere(o, x, Point3{2, 0, 0}, z), InvalidInput);  // flat (collinear 3)
  CHECK_THROWS_AS(circumsphere(o, x, y, Point3{1, 1, 0}), InvalidInput);  // coplanar
  CHECK_THROWS_AS(circumsphere(o, o, y), InvalidInput);
  CHECK_THROWS_AS(orthosphere(WeightedPoint3{o, nan}, {x, 0}, {y, 0}, {z, 0}), InvalidInput);
  CHECK_THROWS_AS(dual_line(o, x, Point3{nan, 1, 1}), InvalidInput);
  CHECK_THROWS_AS(line_bisector_point(o, Point3{0, 0, 0}, x, y), InvalidInput);  // d == 0
  const Point4 a4{{0, 0, 0, 0}}, b4{{1, 0, 0, 0}}, c4{{0, 1, 0, 0}}, d4{{0, 0, 1, 0}};
  CHECK_THROWS_AS(circumsphere(a4, b4, c4, d4, Point4{{1, 1, 1, 0}}), InvalidInput);
  CHECK_THROWS_AS(circumsphere(a4, b4, c4, d4, Point4{{0, 0, 0, nan}}), InvalidInput);
  // Overflowing result: a nearly flat huge tetrahedron whose circumcenter exceeds DBL_MAX.
  CHECK_THROWS_AS(circumsphere(Point3{-1e300, 0, 0}, Point3{1e300, 0, 0}, Point3{0, 1e300, 0},
                               Point3{0, 0x1p-900, 1e300 * 0x1p-60}),
                  InvalidInput);
  // Known values.
  const Sphere3 s = circumsphere(o, x, y, z);
  CHECK(s.center == Point3{0.5, 0.5, 0.5});
  CHECK(s.squared_radius == 0.75);
  const Sphere3 w = orthosphere(WeightedPoint3{o, 1}, {x, 1}, {y, 1}, {z, 1});
  CHECK(w.center == Point3{0.5, 0.5, 0.5});
  CHECK(w.squared_radius == -0.25);
}
