// SPDX-License-Identifier: MIT
// Differential fuzzing of predicates.h against CGAL's exact predicates
// (Exact_predicates_inexact_constructions_kernel; Epick_d<Dimension_tag<4>> in 4D; the perturbed
// tests against Delaunay_triangulation_3 / Regular_triangulation_3's own symbolic perturbation,
// and, where CGAL has no counterpart, against the mpq reference of tests/kernel).
//
// Per predicate: 10^6 random cases and >= 10^5 near-degenerate ones by default: 1.5 10^5
// degenerate configurations are drawn (exactly degenerate lattice configurations, the same
// nudged by one ulp, rounding-degenerate ones, tiny and huge magnitudes) so that predicates
// with a precondition (non-collinear, distinct points) still see >= 10^5.
// TESSERA_FUZZ_SCALE=0.01 runs 1% of that. Prints a table of cases and disagreements and fails
// on any disagreement.
#include <doctest/doctest.h>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Epick_d.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>

#include "kernel/rational_reference.h"
#include "tessera/kernel/predicates.h"

using namespace tessera;
using namespace tessera::kernel;
using tessera::test::Gen;

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CP = K::Point_3;
using CWP = K::Weighted_point_3;
using K4 = CGAL::Epick_d<CGAL::Dimension_tag<4>>;
using CP4 = K4::Point_d;
using CWP4 = K4::Weighted_point_d;

/// Exposes the perturbed predicates CGAL keeps protected in its triangulations.
struct ExposedDT : CGAL::Delaunay_triangulation_3<K> {
  using CGAL::Delaunay_triangulation_3<K>::side_of_oriented_sphere;
  using CGAL::Delaunay_triangulation_3<K>::coplanar_side_of_bounded_circle;
};
struct ExposedRT : CGAL::Regular_triangulation_3<K> {
  using CGAL::Regular_triangulation_3<K>::side_of_oriented_power_sphere;
  using CGAL::Regular_triangulation_3<K>::side_of_bounded_power_circle;
};

double fuzz_scale() {
  const char* s = std::getenv("TESSERA_FUZZ_SCALE");
  return s ? std::atof(s) : 1.0;
}
long count_of(long n) { return std::max(1L, long(double(n) * fuzz_scale())); }

Sign sg(int s) { return s > 0 ? Sign::POSITIVE : (s < 0 ? Sign::NEGATIVE : Sign::ZERO); }

CP cp(const Point3& p) { return CP(p.x, p.y, p.z); }
CWP cwp(const WeightedPoint3& p) { return CWP(cp(p.p), p.w); }
CP4 cp4(const Point4& p) { return CP4(p[0], p[1], p[2], p[3]); }
CWP4 cwp4(const WeightedPoint4& p) { return K4().construct_weighted_point_d_object()(cp4(p.p), p.w); }

std::string str(const Point3& p) {
  std::ostringstream o;
  o.precision(17);
  o << "(" << p.x << "," << p.y << "," << p.z << ")";
  return o.str();
}
std::string str(const Point4& p) {
  std::ostringstream o;
  o.precision(17);
  o << "(" << p[0] << "," << p[1] << "," << p[2] << "," << p[3] << ")";
  return o.str();
}
std::string str(const WeightedPoint3& p) { return str(p.p) + "w" + std::to_string(p.w); }
std::string str(const WeightedPoint4& p) { return str(p.p) + "w" + std::to_string(p.w); }
template <class... P>
std::string args(const P&... p) {
  std::string s;
  ((s += str(p) + " "), ...);
  return s;
}

struct Row {
  long random = 0, random_bad = 0, degenerate = 0, degenerate_bad = 0, zeros = 0;
};
std::map<std::string, Row>& rows() {
  static std::map<std::string, Row> r;
  return r;
}

template <class Describe>
void record(const char* name, bool degenerate, Sign ours, Sign ref, const Describe& input) {
  Row& r = rows()[name];
  (degenerate ? r.degenerate : r.random) += 1;
  if (ref == Sign::ZERO) ++r.zeros;
  if (ours != ref) {
    (degenerate ? r.degenerate_bad : r.random_bad) += 1;
    if (r.degenerate_bad + r.random_bad <= 3)
      FAIL_CHECK(name << ": ours " << int(ours) << " reference " << int(ref) << " on " << input());
  }
}
// The input is formatted only when reporting a disagreement.
#define CMP(name, deg, ours, ref, ...) record(name, deg, ours, ref, [&] { return args(__VA_ARGS__); })

void print_rows(const char* title, double seconds) {
  std::printf("%s (%.1f s)\n  %-46s %9s %6s %9s %6s %9s\n", title, seconds, "predicate", "random",
              "bad", "degen.", "bad", "ref==0");
  long bad = 0;
  for (const auto& [k, r] : rows()) {
    std::printf("  %-46s %9ld %6ld %9ld %6ld %9ld\n", k.c_str(), r.random, r.random_bad,
                r.degenerate, r.degenerate_bad, r.zeros);
    bad += r.random_bad + r.degenerate_bad;
  }
  std::fflush(stdout);
  CHECK(bad == 0);
  CHECK(!rows().empty());
  rows().clear();
}

// ---- configurations --------------------------------------------------------------------------

/// Random 3D point in [-1,1]^3 scaled into magnitude regime r (0 unit, 1 huge, 2 tiny, 3 cluster).
Point3 rnd3(Gen& g, int r, const Point3& off) {
  const Point3 p = g.random3();
  return {g.in_regime(p.x, r, off.x), g.in_regime(p.y, r, off.y), g.in_regime(p.z, r, off.z)};
}

/// Exact affine map x 2^s + o (o multiple of 2^s): keeps lattice degeneracies exact.
struct Regime {
  int s = 0;
  double o[4] = {0, 0, 0, 0};
  static Regime random(Gen& g) {
    Regime r;
    const int kind = g.integer(0, 3);
    r.s = kind == 1 ? 480 : (kind == 2 ? -480 : 0);
    for (double& x : r.o) x = kind == 3 ? std::ldexp(double(g.integer(-1000000, 1000000)) * 1024.0, r.s) : 0.0;
    return r;
  }
  Point3 operator()(const Point3& p) const {
    return {std::ldexp(p.x, s) + o[0], std::ldexp(p.y, s) + o[1], std::ldexp(p.z, s) + o[2]};
  }
  Point4 operator()(const Point4& p) const {
    Point4 r;
    for (int i = 0; i < 4; ++i) r[i] = std::ldexp(p[i], s) + o[i];
    return r;
  }
};

/// n points, random (degenerate == false) or near-degenerate: exactly cospherical / coplanar
/// lattice points, the same nudged by one ulp, rounding-coplanar points, grid points.
std::vector<Point3> points3(Gen& g, int n, bool degenerate) {
  std::vector<Point3> v(static_cast<std::size_t>(n));
  if (!degenerate) {
    const int r = g.regime();
    const Point3 off{g.uniform(-1e6, 1e6), g.uniform(-1e6, 1e6), g.uniform(-1e6, 1e6)};
    for (auto& p : v) p = rnd3(g, r, off);
    return v;
  }
  const Regime R = Regime::random(g);
  switch (g.integer(0, 3)) {
    case 0: {
      const int ri = g.integer(0, g.sphere_count() - 1);
      const Point3 c = g.grid3(5);
      for (auto& p : v) p = R(g.pick(g.sphere3(ri)) + c);
      break;
    }
    case 1:
      for (auto& p : v) {
        const double x = g.integer(-20, 20), y = g.integer(-20, 20);
        p = R(Point3{x, y, x + 2 * y});
      }
      break;
    case 2:
      for (auto& p : v) p = R(g.grid3(2));
      break;
    default:
      for (int i = 0; i < 3; ++i) v[std::size_t(i)] = g.random3();
      for (int i = 3; i < n; ++i)
        v[std::size_t(i)] = v[0] + g.uniform(-1, 2) * (v[1] - v[0]) + g.uniform(-1, 2) * (v[2] - v[0]);
      for (auto& p : v) p = R(p);
      break;
  }
  if (g.coin()) g.nudge_one(v[std::size_t(g.integer(0, n - 1))], 3);
  return v;
}

/// n points exactly on one plane: random dyadic plane z = a x + b y + c (a, b multiples of
/// 2^-8, x, y multiples of 2^-30, so z is exact), or lattice points on a circle.
std::vector<Point3> coplanar3(Gen& g, int n, bool degenerate) {
  std::vector<Point3> v(static_cast<std::size_t>(n));
  if (!degenerate) {
    const double a = g.integer(-512, 512) / 256.0, b = g.integer(-512, 512) / 256.0,
                 c = g.integer(-512, 512) / 256.0;
    const int axis = g.integer(0, 2);  // which coordinate is the dependent one
    for (auto& p : v) {
      const double x = std::ldexp(double(g.integer(-(1 << 30), 1 << 30)), -30);
      const double y = std::ldexp(double(g.integer(-(1 << 30), 1 << 30)), -30);
      const double z = a * x + b * y + c;
      p = axis == 0 ? Point3{z, x, y} : (axis == 1 ? Point3{x, z, y} : Point3{x, y, z});
    }
    return v;
  }
  const Regime R = Regime::random(g);
  if (g.coin()) {
    const int ri = g.integer(0, g.sphere_count() - 1);
    for (auto& p : v) p = R(g.pick(g.circle3(ri)));
  } else {
    const int axis = g.integer(0, 2);
    const double h = g.integer(-3, 3);
    for (auto& p : v) {
      p = g.grid3(3);
      p[std::size_t(axis)] = h;
      p = R(p);
    }
  }
  return v;
}

std::vector<double> weights(Gen& g, std::size_t n, bool degenerate, const std::vector<Point3>* pts) {
  std::vector<double> w(n, 0.0);
  if (!degenerate || pts == nullptr) {
    if (g.coin())
      for (double& x : w) x = g.uniform(0, 0.3);
    return w;
  }
  // Co-orthogonal weights w = |p - c|^2 - W (exact on lattice inputs), maybe nudged.
  const Point3 c = (*pts)[0] + Point3{1, 0, 0};
  const double W = g.integer(-3, 3);
  for (std::size_t i = 0; i < n; ++i) w[i] = squared_distance((*pts)[i], c) - W;
  if (g.coin()) {
    double& x = w[std::size_t(g.integer(0, int(n) - 1))];
    x = Gen::nudge(x, g.coin() ? 1 : -1);
  }
  return w;
}

bool distinct3(const std::vector<Point3>& v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t j = i + 1; j < v.size(); ++j)
      if (v[i] == v[j]) return false;
  return true;
}
bool distinct4(const std::vector<Point4>& v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t j = i + 1; j < v.size(); ++j)
      if (v[i] == v[j]) return false;
  return true;
}

Point4 rnd4(Gen& g, int r, const Point4& off) {
  const Point4 p = g.random4();
  Point4 q;
  for (int i = 0; i < 4; ++i) q[i] = g.in_regime(p[i], r, off[i]);
  return q;
}

std::vector<Point4> points4(Gen& g, int n, bool degenerate) {
  std::vector<Point4> v(static_cast<std::size_t>(n));
  if (!degenerate) {
    const int r = g.regime();
    const Point4 off{{g.uniform(-1e6, 1e6), g.uniform(-1e6, 1e6), g.uniform(-1e6, 1e6), g.uniform(-1e6, 1e6)}};
    for (auto& p : v) p = rnd4(g, r, off);
    return v;
  }
  const Regime R = Regime::random(g);
  switch (g.integer(0, 2)) {
    case 0: {
      const int ri = g.integer(0, g.sphere_count() - 1);
      const Point4 c = g.grid4(5);
      for (auto& p : v) {
        Point4 q = g.pick(g.sphere4(ri));
        for (int i = 0; i < 4; ++i) q[i] += c[i];
        p = R(q);
      }
      break;
    }
    case 1:
      for (auto& p : v) {
        const double x = g.integer(-20, 20), y = g.integer(-20, 20), z = g.integer(-20, 20);
        p = R(Point4{{x, y, z, x + 2 * y - z}});
      }
      break;
    default:
      for (auto& p : v) p = R(g.grid4(2));
      break;
  }
  if (g.coin()) g.nudge_one(v[std::size_t(g.integer(0, n - 1))], 4);
  return v;
}

/// Points exactly in one 3-flat of R^4 with an exactly known normal: random dyadic
/// t = a x + b y + c z + e (normal (a, b, c, -1)), or lattice points on {sum = 0} ∩ 3-sphere.
std::vector<Point4> cohyperplanar4(Gen& g, int n, bool degenerate, Point4& normal) {
  std::vector<Point4> v(static_cast<std::size_t>(n));
  if (!degenerate) {
    const double a = g.integer(-512, 512) / 256.0, b = g.integer(-512, 512) / 256.0,
                 c = g.integer(-512, 512) / 256.0, e = g.integer(-512, 512) / 256.0;
    for (auto& p : v) {
      double x[3];
      for (double& xi : x) xi = std::ldexp(double(g.integer(-(1 << 30), 1 << 30)), -30);
      p = Point4{{x[0], x[1], x[2], a * x[0] + b * x[1] + c * x[2] + e}};
    }
    normal = Point4{{a, b, c, -1}};
    return v;
  }
  const int ri = g.integer(0, g.sphere_count() - 1);
  for (auto& p : v) p = g.pick(g.flat_sphere4(ri));
  normal = Point4{{1, 1, 1, 1}};
  return v;
}

}  // namespace

TEST_CASE("predicates vs CGAL: 3D full-dimensional predicates (Epick + triangulation perturbation)") {
  Gen g(20261214);
  const K k;
  ExposedDT dt;
  ExposedRT rt;
  const long nr = count_of(1000000), nd = count_of(150000);
  const auto t0 = std::chrono::steady_clock::now();
  for (long it = 0; it < nr + nd; ++it) {
    const bool deg = it >= nr;
    const auto v = points3(g, 5, deg);
    const Point3 &a = v[0], &b = v[1], &c = v[2], &d = v[3], &e = v[4];
    const CP A = cp(a), B = cp(b), C = cp(c), D = cp(d), E = cp(e);
    const Sign o = sg(k.orientation_3_object()(A, B, C, D));
    CMP("orient3d", deg, orient3d(a, b, c, d), o, a, b, c, d);
    CMP("insphere", deg, insphere(a, b, c, d, e), sg(k.side_of_oriented_sphere_3_object()(A, B, C, D, E)), a, b, c, d, e);
    const auto w = weights(g, 5, deg, &v);
    const WeightedPoint3 wa{a, w[0]}, wb{b, w[1]}, wc{c, w[2]}, wd{d, w[3]}, we{e, w[4]};
    const CWP WA = cwp(wa), WB = cwp(wb), WC = cwp(wc), WD = cwp(wd), WE = cwp(we);
    CMP("power_test3", deg, power_test3(wa, wb, wc, wd, we),
        sg(k.power_side_of_oriented_power_sphere_3_object()(WA, WB, WC, WD, WE)), wa, wb, wc, wd, we);
    if (o != Sign::ZERO && distinct3(v)) {
      // CGAL's perturbed tests want a positive cell: swap a, b if needed (odd permutation).
      const bool flip = o == Sign::NEGATIVE;
      const Sign ref = sg(flip ? dt.side_of_oriented_sphere(B, A, C, D, E, true)
                               : dt.side_of_oriented_sphere(A, B, C, D, E, true));
      CMP("insphere_perturbed", deg, insphere_perturbed(a, b, c, d, e), flip ? -ref : ref, a, b, c, d, e);
      const Sign refw = sg(flip ? rt.side_of_oriented_power_sphere(WB, WA, WC, WD, WE, true)
                                : rt.side_of_oriented_power_sphere(WA, WB, WC, WD, WE, true));
      CMP("power_test3_perturbed", deg, power_test3_perturbed(wa, wb, wc, wd, we), flip ? -refw : refw,
          wa, wb, wc, wd, we);
    }
    CMP("compare_squared_distance", deg, compare_squared_distance(a, b, c),
        sg(k.compare_distance_3_object()(A, B, C)), a, b, c);
    CMP("compare_power_distance", deg, compare_power_distance(a, wb, wc),
        sg(k.compare_power_distance_3_object()(A, WB, WC)), a, wb, wc);
    CMP("compare_lexicographic(3)", deg, compare_lexicographic(a, b),
        sg(k.compare_xyz_3_object()(A, B)), a, b);
    if (!k.collinear_3_object()(A, B, C))
      CMP("side_of_diametric_sphere", deg, side_of_diametric_sphere(a, b, c, d),
          sg(k.side_of_bounded_sphere_3_object()(A, B, C, D)), a, b, c, d);
  }
  print_rows("predicates vs CGAL, 3D",
             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

TEST_CASE("predicates vs CGAL: coplanar predicates") {
  Gen g(777);
  const K k;
  ExposedDT dt;
  ExposedRT rt;
  const long nr = count_of(1000000), nd = count_of(150000);
  const auto t0 = std::chrono::steady_clock::now();
  for (long it = 0; it < nr + nd; ++it) {
    const bool deg = it >= nr;
    const auto v = coplanar3(g, 4, deg);
    const Point3 &p = v[0], &q = v[1], &r = v[2], &s = v[3];
    const CP P = cp(p), Q = cp(q), R = cp(r), S = cp(s);
    CMP("coplanar_orient(p,q,r)", deg, coplanar_orient(p, q, r), sg(k.coplanar_orientation_3_object()(P, Q, R)), p, q, r);
    if (k.collinear_3_object()(P, Q, R)) continue;
    CMP("coplanar_orient(p,q,r,s)", deg, coplanar_orient(p, q, r, s),
        sg(k.coplanar_orientation_3_object()(P, Q, R, S)), p, q, r, s);
    CMP("coplanar_side_of_bounded_circle", deg, coplanar_side_of_bounded_circle(p, q, r, s),
        sg(k.coplanar_side_of_bounded_circle_3_object()(P, Q, R, S)), p, q, r, s);
    std::vector<double> w(4, 0.0);
    if (g.coin())
      for (double& x : w) x = deg ? double(g.integer(0, 3)) : g.uniform(0, 0.3);
    const WeightedPoint3 wp{p, w[0]}, wq{q, w[1]}, wr{r, w[2]}, ws{s, w[3]};
    const CWP WP = cwp(wp), WQ = cwp(wq), WR = cwp(wr), WS = cwp(ws);
    CMP("coplanar_power_test", deg, coplanar_power_test(wp, wq, wr, ws),
        sg(k.power_side_of_bounded_power_sphere_3_object()(WP, WQ, WR, WS)), wp, wq, wr, ws);
    if (distinct3(v)) {
      CMP("coplanar_side_of_bounded_circle_perturbed", deg,
          coplanar_side_of_bounded_circle_perturbed(p, q, r, s),
          sg(dt.coplanar_side_of_bounded_circle(P, Q, R, S, true)), p, q, r, s);
      CMP("coplanar_power_test_perturbed", deg, coplanar_power_test_perturbed(wp, wq, wr, ws),
          sg(rt.side_of_bounded_power_circle(WP, WQ, WR, WS, true)), wp, wq, wr, ws);
    }
  }
  print_rows("predicates vs CGAL, coplanar 3D",
             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

TEST_CASE("predicates vs CGAL: 4D predicates (Epick_d; perturbation and 3-flats vs mpq reference)") {
  Gen g(4444);
  const K4 k;
  const auto orient = k.orientation_d_object();
  const auto sos = k.side_of_oriented_sphere_d_object();
  const auto pow = k.power_side_of_power_sphere_d_object();
  const long nr = count_of(1000000), nd = count_of(150000);
  const auto t0 = std::chrono::steady_clock::now();
  long mpq_calls = 0;
  for (long it = 0; it < nr + nd; ++it) {
    const bool deg = it >= nr;
    const auto v = points4(g, 6, deg);
    CP4 P[6];
    for (int i = 0; i < 6; ++i) P[i] = cp4(v[std::size_t(i)]);
    const Point4 &a = v[0], &b = v[1], &c = v[2], &d = v[3], &e = v[4], &f = v[5];
    const Sign o = sg(orient(&P[0], &P[0] + 5));
    CMP("orient4d", deg, orient4d(a, b, c, d, e), o, a, b, c, d, e);
    const Sign s = sg(sos(&P[0], &P[0] + 5, P[5]));
    CMP("insphere4", deg, insphere4(a, b, c, d, e, f), s, a, b, c, d, e, f);
    std::vector<double> w(6, 0.0);
    if (g.coin())
      for (double& x : w) x = deg ? double(g.integer(0, 4)) : g.uniform(0, 0.3);
    const WeightedPoint4 wa{a, w[0]}, wb{b, w[1]}, wc{c, w[2]}, wd{d, w[3]}, we{e, w[4]}, wf{f, w[5]};
    CWP4 W[6];
    const WeightedPoint4* wv[6] = {&wa, &wb, &wc, &wd, &we, &wf};
    for (int i = 0; i < 6; ++i) W[i] = cwp4(*wv[i]);
    const Sign pw = sg(pow(&W[0], &W[0] + 5, W[5]));
    CMP("power_test4", deg, power_test4(wa, wb, wc, wd, we, wf), pw, wa, wb, wc, wd, we, wf);
    if (o != Sign::ZERO && distinct4(v)) {
      // Perturbation changes only exactly-zero answers; those go to the mpq reference.
      Sign ref = s;
      if (s == Sign::ZERO) ++mpq_calls, ref = test::ref_insphere4_perturbed(a, b, c, d, e, f);
      CMP("insphere4_perturbed", deg, insphere4_perturbed(a, b, c, d, e, f), ref, a, b, c, d, e, f);
      Sign refw = pw;
      if (pw == Sign::ZERO) ++mpq_calls, refw = test::ref_power_test4_perturbed(wa, wb, wc, wd, we, wf);
      CMP("power_test4_perturbed", deg, power_test4_perturbed(wa, wb, wc, wd, we, wf), refw, wa, wb, wc, wd, we, wf);
    }
    CMP("compare_lexicographic(4)", deg, compare_lexicographic(a, b),
        sg(k.compare_lexicographically_d_object()(P[0], P[1])), a, b);

    // 3-flats: CGAL's full-dimensional tests with the auxiliary point x = p + n off the flat
    // (any weight: the orthosphere of the flat simplex and x meets the flat in the flat
    // simplex' orthosphere), times orient4d(p, q, r, s, x).
    Point4 nrm;
    const auto u = cohyperplanar4(g, 5, deg, nrm);
    Point4 x = u[0];
    for (int i = 0; i < 4; ++i) x[i] = u[0][i] + nrm[i];
    CP4 F[6];
    for (int i = 0; i < 4; ++i) F[i] = cp4(u[std::size_t(i)]);
    F[4] = cp4(x);
    F[5] = cp4(u[4]);
    const Sign fo = sg(orient(&F[0], &F[0] + 5));
    const Point4 &p = u[0], &q = u[1], &r = u[2], &s4 = u[3], &t = u[4];
    // cohyperplanar_orient: only "ZERO iff coplanar" is specified; the sign is checked for
    // coherence against the orientation seen from the normal.
    const Sign co = cohyperplanar_orient(p, q, r, s4);
    CMP("cohyperplanar_orient is zero iff coplanar", deg, co == Sign::ZERO ? Sign::ZERO : Sign::POSITIVE,
        fo == Sign::ZERO ? Sign::ZERO : Sign::POSITIVE, p, q, r, s4);
    if (fo == Sign::ZERO) continue;
    {
      CP4 G[5] = {F[1], F[0], cp4(t), F[3], F[4]};
      const Sign fo2 = sg(orient(&G[0], &G[0] + 5));
      if (fo2 != Sign::ZERO)
        CMP("cohyperplanar_orient coherence", deg, co * cohyperplanar_orient(q, p, t, s4), fo * fo2, p, q, r, s4, t);
    }
    const Sign bs = sg(sos(&F[0], &F[0] + 5, F[5])) * fo;
    CMP("cohyperplanar_side_of_bounded_sphere", deg, cohyperplanar_side_of_bounded_sphere(p, q, r, s4, t), bs, p, q, r, s4, t);
    std::vector<double> fw(5, 0.0);
    if (g.coin())
      for (double& y : fw) y = deg ? double(g.integer(0, 3)) : g.uniform(0, 0.3);
    const WeightedPoint4 fp{p, fw[0]}, fq{q, fw[1]}, fr{r, fw[2]}, fs{s4, fw[3]}, ft{t, fw[4]};
    CWP4 FW[6] = {cwp4(fp), cwp4(fq), cwp4(fr), cwp4(fs), cwp4(WeightedPoint4{x, 0.0}), cwp4(ft)};
    const Sign ps = sg(pow(&FW[0], &FW[0] + 5, FW[5])) * fo;
    CMP("cohyperplanar_power_test", deg, cohyperplanar_power_test(fp, fq, fr, fs, ft), ps, fp, fq, fr, fs, ft);
    if (distinct4(u)) {
      Sign ref = bs;
      if (bs == Sign::ZERO) ++mpq_calls, ref = test::ref_cohyperplanar_side_of_bounded_sphere_perturbed(p, q, r, s4, t);
      CMP("cohyperplanar_side_of_bounded_sphere_perturbed", deg,
          cohyperplanar_side_of_bounded_sphere_perturbed(p, q, r, s4, t), ref, p, q, r, s4, t);
      Sign refw = ps;
      if (ps == Sign::ZERO) ++mpq_calls, refw = test::ref_cohyperplanar_power_test_perturbed(fp, fq, fr, fs, ft);
      CMP("cohyperplanar_power_test_perturbed", deg, cohyperplanar_power_test_perturbed(fp, fq, fr, fs, ft), refw,
          fp, fq, fr, fs, ft);
    }
  }
  std::printf("(4D: %ld perturbed cases decided by the mpq reference)\n", mpq_calls);
  print_rows("predicates vs CGAL, 4D",
             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}
