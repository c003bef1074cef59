// SPDX-License-Identifier: MIT
// Every predicate of predicates.h against the independent mpq reference (rational_reference.h)
// on random, integer-grid, exactly degenerate, one-ulp-off, duplicate, tiny and huge inputs.
// Sizes scale with TESSERA_TEST_SCALE (default 1: a few seconds in Release).
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <sstream>
#include <string>

#include "kernel/rational_reference.h"
#include "tessera/kernel/predicates.h"

using namespace tessera;
using namespace tessera::kernel;
using namespace tessera::test;

namespace {

int scaled_count(int n) {
  const char* s = std::getenv("TESSERA_TEST_SCALE");
  const double f = s ? std::atof(s) : 1.0;
  return std::max(1, int(n * f));
}

const char* sign_name(Sign s) { return s == Sign::POSITIVE ? "+" : (s == Sign::NEGATIVE ? "-" : "0"); }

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
std::string str(const WeightedPoint3& p) {
  std::ostringstream o;
  o.precision(17);
  o << str(p.p) << "w" << p.w;
  return o.str();
}
std::string str(const WeightedPoint4& p) {
  std::ostringstream o;
  o.precision(17);
  o << str(p.p) << "w" << p.w;
  return o.str();
}
template <class... P>
std::string args(const P&... p) {
  std::string s;
  ((s += str(p) + " "), ...);
  return s;
}

/// Cases and disagreements of one predicate.
struct Tally {
  long cases = 0, disagreements = 0, zeros = 0;
};
std::map<std::string, Tally>& table() {
  static std::map<std::string, Tally> t;
  return t;
}

template <class Describe>
void record(const char* name, Sign ours, Sign ref, const Describe& input) {
  Tally& t = table()[name];
  ++t.cases;
  if (ref == Sign::ZERO) ++t.zeros;
  if (ours != ref) {
    ++t.disagreements;
    if (t.disagreements <= 3)
      FAIL_CHECK(name << ": ours " << sign_name(ours) << " reference " << sign_name(ref)
                      << " on " << input());
  }
}

// The input is formatted only when reporting a disagreement.
#define CMP(name, ours, ref, ...) record(name, ours, ref, [&] { return args(__VA_ARGS__); })

void print_table(const char* title) {
  std::printf("%s\n  %-48s %8s %8s %12s\n", title, "predicate", "cases", "ref==0", "disagreements");
  long bad = 0;
  for (const auto& [k, t] : table()) {
    std::printf("  %-48s %8ld %8ld %12ld\n", k.c_str(), t.cases, t.zeros, t.disagreements);
    bad += t.disagreements;
  }
  std::fflush(stdout);
  CHECK(bad == 0);
  table().clear();
}

/// Exact affine image x * 2^s + o (o a small integer times 2^s): keeps every degeneracy.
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
  double weight(double w) const { return std::ldexp(w, 2 * s); }
};

/// Random inputs in a random magnitude regime (non-exact scaling: 1e150, 1e-150, cluster).
Point3 rnd3(Gen& g, int regime, const Point3& off) {
  const Point3 p = g.random3();
  return {g.in_regime(p.x, regime, off.x), g.in_regime(p.y, regime, off.y), g.in_regime(p.z, regime, off.z)};
}
Point4 rnd4(Gen& g, int regime, const Point4& off) {
  const Point4 p = g.random4();
  Point4 r;
  for (int i = 0; i < 4; ++i) r[i] = g.in_regime(p[i], regime, off[i]);
  return r;
}

bool distinct(const std::vector<Point3>& v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t j = i + 1; j < v.size(); ++j)
      if (v[i] == v[j]) return false;
  return true;
}
bool distinct(const std::vector<Point4>& v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t j = i + 1; j < v.size(); ++j)
      if (v[i] == v[j]) return false;
  return true;
}

/// Five 3D points of one of the families; `kind` 0 random, 1 grid (many degeneracies and
/// duplicates), 2 coplanar lattice (+ ulp nudge), 3 cospherical lattice (+ ulp nudge),
/// 4 nearly coplanar by rounding, 5 nearly cospherical by rounding.
std::vector<Point3> five3(Gen& g, int kind) {
  std::vector<Point3> v(5);
  const Regime R = Regime::random(g);
  switch (kind) {
    case 0: {
      const int reg = g.regime();
      const Point3 off{g.uniform(-1e6, 1e6), g.uniform(-1e6, 1e6), g.uniform(-1e6, 1e6)};
      for (auto& p : v) p = rnd3(g, reg, off);
      break;
    }
    case 1:
      for (auto& p : v) p = R(g.grid3());
      break;
    case 2:
      for (auto& p : v) {
        const double x = g.integer(-20, 20), y = g.integer(-20, 20);
        p = R(Point3{x, y, x + 2 * y});
      }
      if (g.coin()) g.nudge_one(v[std::size_t(g.integer(0, 4))], 3);
      break;
    case 3: {
      const int ri = g.integer(0, g.sphere_count() - 1);
      const Point3 c = g.grid3(5);
      for (auto& p : v) p = R(g.pick(g.sphere3(ri)) + c);
      if (g.coin()) g.nudge_one(v[std::size_t(g.integer(0, 4))], 3);
      break;
    }
    case 4: {
      for (int i = 0; i < 3; ++i) v[std::size_t(i)] = g.random3();
      for (int i = 3; i < 5; ++i) {
        const double s = g.uniform(-1, 2), t = g.uniform(-1, 2);
        v[std::size_t(i)] = v[0] + s * (v[1] - v[0]) + t * (v[2] - v[0]);
      }
      for (auto& p : v) p = R(p);
      break;
    }
    default: {
      const Point3 c = g.random3();
      const double r = g.uniform(0.1, 2);
      for (auto& p : v) {
        Point3 d = g.random3();
        d = (r / norm(d)) * d;
        p = R(c + d);
      }
      break;
    }
  }
  return v;
}

std::vector<Point4> six4(Gen& g, int kind) {
  std::vector<Point4> v(6);
  const Regime R = Regime::random(g);
  switch (kind) {
    case 0: {
      const int reg = g.regime();
      const Point4 off{{g.uniform(-1e6, 1e6), g.uniform(-1e6, 1e6), g.uniform(-1e6, 1e6), g.uniform(-1e6, 1e6)}};
      for (auto& p : v) p = rnd4(g, reg, off);
      break;
    }
    case 1:
      for (auto& p : v) p = R(g.grid4());
      break;
    case 2:
      for (auto& p : v) {
        const double x = g.integer(-20, 20), y = g.integer(-20, 20), z = g.integer(-20, 20);
        p = R(Point4{{x, y, z, x + 2 * y - z}});
      }
      if (g.coin()) g.nudge_one(v[std::size_t(g.integer(0, 5))], 4);
      break;
    default: {
      const int ri = g.integer(0, g.sphere_count() - 1);
      const Point4 c = g.grid4(5);
      for (auto& p : v) {
        Point4 q = g.pick(g.sphere4(ri));
        for (int i = 0; i < 4; ++i) q[i] += c[i];
        p = R(q);
      }
      if (g.coin()) g.nudge_one(v[std::size_t(g.integer(0, 5))], 4);
      break;
    }
  }
  return v;
}

/// Weights for 3D/4D points: zero, random, or "co-orthogonal" (w = |p - c|^2 - W, all points
/// exactly orthogonal to one sphere), optionally one nudged by an ulp.
template <class P>
std::vector<double> weights(Gen& g, const std::vector<P>& pts, int kind, int dims) {
  std::vector<double> w(pts.size(), 0.0);
  if (kind == 1) {
    for (double& x : w) x = g.uniform(0, 0.5);
  } else if (kind == 2) {
    // Center = first point + integer offset: exact for grid/lattice inputs only when small.
    const double W = g.integer(-3, 3);
    P c = pts[0];
    for (int i = 0; i < dims; ++i) c[std::size_t(i)] = c[std::size_t(i)] + 1;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      double s = 0;
      for (int i = 0; i < dims; ++i) s += (pts[k][std::size_t(i)] - c[std::size_t(i)]) * (pts[k][std::size_t(i)] - c[std::size_t(i)]);
      w[k] = s - W;
    }
    if (g.coin()) {
      double& x = w[std::size_t(g.integer(0, int(w.size()) - 1))];
      x = Gen::nudge(x, g.coin() ? 1 : -1);
    }
  }
  return w;
}

}  // namespace

TEST_CASE("rational reference: orient3d, insphere, power_test3 and their perturbed forms") {
  Gen g(1);
  const int n = scaled_count(800);
  for (int it = 0; it < n; ++it) {
    for (int kind = 0; kind < 6; ++kind) {
      const auto v = five3(g, kind);
      const Point3 &a = v[0], &b = v[1], &c = v[2], &d = v[3], &e = v[4];
      CMP("orient3d", orient3d(a, b, c, d), ref_orient3d(a, b, c, d), a, b, c, d);
      CMP("insphere", insphere(a, b, c, d, e), ref_insphere(a, b, c, d, e), a, b, c, d, e);
      const Sign o = ref_orient3d(a, b, c, d);
      if (o != Sign::ZERO && distinct(v)) {
        const Sign s = insphere_perturbed(a, b, c, d, e);
        CMP("insphere_perturbed", s, ref_insphere_perturbed(a, b, c, d, e), a, b, c, d, e);
        CHECK(s != Sign::ZERO);
        // Parity: an odd permutation of the first four flips the sign.
        CHECK(insphere_perturbed(b, a, c, d, e) == -s);
      }
      // Weighted: zero, random, co-orthogonal weights.
      const int wk = g.integer(0, 2);
      const auto w = weights(g, v, wk, 3);
      const WeightedPoint3 A{a, w[0]}, B{b, w[1]}, C{c, w[2]}, D{d, w[3]}, E{e, w[4]};
      CMP("power_test3", power_test3(A, B, C, D, E), ref_power_test3(A, B, C, D, E), A, B, C, D, E);
      if (o != Sign::ZERO && distinct(v)) {
        const Sign s = power_test3_perturbed(A, B, C, D, E);
        CMP("power_test3_perturbed", s, ref_power_test3_perturbed(A, B, C, D, E), A, B, C, D, E);
        CHECK(power_test3_perturbed(A, C, B, D, E) == -s);
      }
      CMP("compare_lexicographic(3)", compare_lexicographic(a, b), ref_compare_lexicographic(a, b), a, b);
    }
  }
  print_table("predicates vs mpq reference, 3D full-dimensional:");
}

TEST_CASE("rational reference: coplanar predicates, comparisons, diametric sphere") {
  Gen g(2);
  const int n = scaled_count(900);
  for (int it = 0; it < n; ++it) {
    const Regime R = Regime::random(g);
    std::vector<Point3> v(4);
    const int kind = it % 4;
    if (kind == 0) {  // coplanar lattice points on the plane z = x + 2 y
      for (auto& p : v) {
        const double x = g.integer(-9, 9), y = g.integer(-9, 9);
        p = R(Point3{x, y, x + 2 * y});
      }
    } else if (kind == 1) {  // cocircular lattice points on {x + y + z = 0} ∩ sphere
      const int ri = g.integer(0, g.sphere_count() - 1);
      for (auto& p : v) p = R(g.pick(g.circle3(ri)));
    } else if (kind == 2) {  // axis-parallel planes exercise the projection fallbacks
      const int axis = g.integer(0, 2);
      const double h = g.integer(-3, 3);
      for (auto& p : v) {
        p = g.grid3(4);
        p[std::size_t(axis)] = h;
        p = R(p);
      }
    } else {  // plane through the origin with a random normal, points rounded onto it
      for (int i = 0; i < 2; ++i) v[std::size_t(i)] = g.random3();
      for (int i = 2; i < 4; ++i) {
        const double s = g.uniform(-2, 2), t = g.uniform(-2, 2);
        v[std::size_t(i)] = s * v[0] + t * v[1];
      }
    }
    const Point3 &p = v[0], &q = v[1], &r = v[2], &s = v[3];
    const bool pqr_ok = ref_coplanar_orient_cgal(p, q, r) != Sign::ZERO;
    const bool plane_exact = ref_orient3d(p, q, r, s) == Sign::ZERO;
    CMP("coplanar_orient(p,q,r)", coplanar_orient(p, q, r), ref_coplanar_orient_cgal(p, q, r), p, q, r);
    if (pqr_ok && plane_exact) {
      CMP("coplanar_orient(p,q,r,s)", coplanar_orient(p, q, r, s), ref_coplanar_orient(p, q, r, s), p, q, r, s);
      CMP("coplanar_side_of_bounded_circle", coplanar_side_of_bounded_circle(p, q, r, s),
          ref_coplanar_side_of_bounded_circle(p, q, r, s), p, q, r, s);
      if (distinct(v)) {
        const Sign c = coplanar_side_of_bounded_circle_perturbed(p, q, r, s);
        CMP("coplanar_side_of_bounded_circle_perturbed", c,
            ref_coplanar_side_of_bounded_circle_perturbed(p, q, r, s), p, q, r, s);
        CHECK(c != Sign::ZERO);
        CHECK(coplanar_side_of_bounded_circle_perturbed(q, r, p, s) == c);  // order-independent
        CHECK(coplanar_side_of_bounded_circle_perturbed(q, p, r, s) == c);
      }
      const auto w = weights(g, v, g.integer(0, 2), 3);
      const WeightedPoint3 P{p, w[0]}, Qw{q, w[1]}, Rw{r, w[2]}, S{s, w[3]};
      CMP("coplanar_power_test", coplanar_power_test(P, Qw, Rw, S), ref_coplanar_power_test(P, Qw, Rw, S), P, Qw, Rw, S);
      if (distinct(v)) {
        const Sign c = coplanar_power_test_perturbed(P, Qw, Rw, S);
        CMP("coplanar_power_test_perturbed", c, ref_coplanar_power_test_perturbed(P, Qw, Rw, S), P, Qw, Rw, S);
        CHECK(c != Sign::ZERO);
      }
    }
    // Coherence of coplanar_orient(p,q,r) within the plane z = x + 2 y, normal (1, 2, -1).
    if (kind == 0 && pqr_ok) {
      const QVec nrm{Q(1.0), Q(2.0), Q(-1.0)};
      const Sign a1 = coplanar_orient(p, q, r) * ref_orient_in_plane(p, q, r, nrm);
      const Sign a2 = coplanar_orient(q, s, p) * ref_orient_in_plane(q, s, p, nrm);
      if (ref_orient_in_plane(q, s, p, nrm) != Sign::ZERO) CHECK(a1 == a2);
    }
    // Comparisons and the diametric sphere on random, grid and duplicate inputs.
    std::vector<Point3> u(4);
    for (auto& x : u) x = (it % 3 == 0) ? R(g.grid3(2)) : rnd3(g, g.regime(), {1e5, -2e5, 3e5});
    if (it % 7 == 0) u[2] = u[1];  // duplicates
    CMP("compare_squared_distance", compare_squared_distance(u[0], u[1], u[2]),
        ref_compare_squared_distance(u[0], u[1], u[2]), u[0], u[1], u[2]);
    const WeightedPoint3 q1{u[1], g.coin() ? 0.0 : std::fabs(u[1].x)}, q2{u[2], std::fabs(u[2].y)};
    CMP("compare_power_distance", compare_power_distance(u[0], q1, q2),
        ref_compare_power_distance(u[0], q1, q2), u[0], q1, q2);
    if (ref_coplanar_orient_cgal(u[0], u[1], u[2]) != Sign::ZERO)
      CMP("side_of_diametric_sphere", side_of_diametric_sphere(u[0], u[1], u[2], u[3]),
          ref_side_of_diametric_sphere(u[0], u[1], u[2], u[3]), u[0], u[1], u[2], u[3]);
    // On the sphere exactly: t = a vertex reflected through the center (grid triangle).
    if (kind == 0 && pqr_ok)
      CMP("side_of_diametric_sphere", side_of_diametric_sphere(p, q, r, p),
          ref_side_of_diametric_sphere(p, q, r, p), p, q, r, p);
  }
  print_table("predicates vs mpq reference, lower-dimensional 3D and comparisons:");
}

TEST_CASE("rational reference: 4D predicates") {
  Gen g(3);
  const int n = scaled_count(250);
  for (int it = 0; it < n; ++it) {
    for (int kind = 0; kind < 4; ++kind) {
      const auto v = six4(g, kind);
      const Point4 &a = v[0], &b = v[1], &c = v[2], &d = v[3], &e = v[4], &f = v[5];
      CMP("orient4d", orient4d(a, b, c, d, e), ref_orient4d(a, b, c, d, e), a, b, c, d, e);
      CMP("insphere4", insphere4(a, b, c, d, e, f), ref_insphere4(a, b, c, d, e, f), a, b, c, d, e, f);
      const Sign o = ref_orient4d(a, b, c, d, e);
      if (o != Sign::ZERO && distinct(v)) {
        const Sign s = insphere4_perturbed(a, b, c, d, e, f);
        CMP("insphere4_perturbed", s, ref_insphere4_perturbed(a, b, c, d, e, f), a, b, c, d, e, f);
        CHECK(s != Sign::ZERO);
        CHECK(insphere4_perturbed(a, c, b, d, e, f) == -s);
      }
      const auto w = weights(g, v, g.integer(0, 2), 4);
      const WeightedPoint4 A{a, w[0]}, B{b, w[1]}, C{c, w[2]}, D{d, w[3]}, E{e, w[4]}, F{f, w[5]};
      CMP("power_test4", power_test4(A, B, C, D, E, F), ref_power_test4(A, B, C, D, E, F), A, B, C, D, E, F);
      if (o != Sign::ZERO && distinct(v)) {
        const Sign s = power_test4_perturbed(A, B, C, D, E, F);
        CMP("power_test4_perturbed", s, ref_power_test4_perturbed(A, B, C, D, E, F), A, B, C, D, E, F);
        CHECK(s != Sign::ZERO);
      }
      CMP("compare_lexicographic(4)", compare_lexicographic(a, b), ref_compare_lexicographic(a, b), a, b);
    }
    // Cohyperplanar: lattice points on {t = x + 2y - z} and on {x+y+z+t = 0} ∩ 3-sphere.
    const Regime R = Regime::random(g);
    std::vector<Point4> v(5);
    if (it % 2 == 0) {
      for (auto& p : v) {
        const double x = g.integer(-6, 6), y = g.integer(-6, 6), z = g.integer(-6, 6);
        p = R(Point4{{x, y, z, x + 2 * y - z}});
      }
    } else {
      const int ri = g.integer(0, g.sphere_count() - 1);
      for (auto& p : v) p = R(g.pick(g.flat_sphere4(ri)));
    }
    const Point4 &p = v[0], &q = v[1], &r = v[2], &s = v[3], &t = v[4];
    const QVec nrm = it % 2 == 0 ? QVec{Q(1.0), Q(2.0), Q(-1.0), Q(-1.0)} : QVec{Q(1.0), Q(1.0), Q(1.0), Q(1.0)};
    const Sign in_flat = ref_orient_in_flat(p, q, r, s, nrm);
    const Sign co = cohyperplanar_orient(p, q, r, s);
    CMP("cohyperplanar_orient is zero iff coplanar", co == Sign::ZERO ? Sign::ZERO : Sign::POSITIVE,
        in_flat == Sign::ZERO ? Sign::ZERO : Sign::POSITIVE, p, q, r, s);
    if (in_flat != Sign::ZERO) {
      // Coherence within the flat: the ratio to the orientation seen from the normal is constant.
      const Sign co2 = cohyperplanar_orient(q, p, t, s), ref2 = ref_orient_in_flat(q, p, t, s, nrm);
      if (ref2 != Sign::ZERO) CHECK(co * in_flat == co2 * ref2);
      CMP("cohyperplanar_side_of_bounded_sphere", cohyperplanar_side_of_bounded_sphere(p, q, r, s, t),
          ref_cohyperplanar_side_of_bounded_sphere(p, q, r, s, t), p, q, r, s, t);
      if (distinct(v)) {
        const Sign c = cohyperplanar_side_of_bounded_sphere_perturbed(p, q, r, s, t);
        CMP("cohyperplanar_side_of_bounded_sphere_perturbed", c,
            ref_cohyperplanar_side_of_bounded_sphere_perturbed(p, q, r, s, t), p, q, r, s, t);
        CHECK(c != Sign::ZERO);
      }
      const auto w = weights(g, v, g.integer(0, 2), 4);
      const WeightedPoint4 P{p, w[0]}, Qw{q, w[1]}, Rw{r, w[2]}, S{s, w[3]}, T{t, w[4]};
      CMP("cohyperplanar_power_test", cohyperplanar_power_test(P, Qw, Rw, S, T),
          ref_cohyperplanar_power_test(P, Qw, Rw, S, T), P, Qw, Rw, S, T);
      if (distinct(v)) {
        const Sign c = cohyperplanar_power_test_perturbed(P, Qw, Rw, S, T);
        CMP("cohyperplanar_power_test_perturbed", c,
            ref_cohyperplanar_power_test_perturbed(P, Qw, Rw, S, T), P, Qw, Rw, S, T);
        CHECK(c != Sign::ZERO);
      }
    }
  }
  print_table("predicates vs mpq reference, 4D:");
}

TEST_CASE("rational reference: the reference itself on hand-checked configurations") {
  // Guards the reference's sign conventions against predicates.h's documentation.
  const Point3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  CHECK(ref_orient3d(o, x, y, z) == Sign::POSITIVE);  // z on the side of x cross y
  CHECK(ref_insphere(o, x, y, z, Point3{0.25, 0.25, 0.25}) == Sign::POSITIVE);
  CHECK(ref_insphere(o, x, y, z, Point3{2, 2, 2}) == Sign::NEGATIVE);
  CHECK(ref_insphere(x, o, y, z, Point3{0.25, 0.25, 0.25}) == Sign::NEGATIVE);
  CHECK(ref_insphere(o, x, y, z, Point3{1, 1, 1}) == Sign::ZERO);
  // The lexicographically largest point is perturbed the most: e = (1,1,1) largest -> outside.
  CHECK(ref_insphere_perturbed(o, x, y, z, Point3{1, 1, 1}) == Sign::NEGATIVE);
  const WeightedPoint3 O{o, 0}, X{x, 0}, Y{y, 0}, Z{z, 0};
  CHECK(ref_power_test3(O, X, Y, Z, WeightedPoint3{{1, 1, 1}, 0.5}) == Sign::POSITIVE);
  CHECK(ref_power_test3(O, X, Y, Z, WeightedPoint3{{1, 1, 1}, -0.5}) == Sign::NEGATIVE);
  CHECK(ref_coplanar_side_of_bounded_circle(o, x, y, Point3{0.5, 0.5, 0}) == Sign::POSITIVE);
  CHECK(ref_coplanar_side_of_bounded_circle(o, y, x, Point3{0.5, 0.5, 0}) == Sign::POSITIVE);
  CHECK(ref_coplanar_side_of_bounded_circle(o, x, y, Point3{2, 2, 0}) == Sign::NEGATIVE);
  CHECK(ref_coplanar_side_of_bounded_circle(o, x, y, Point3{1, 1, 0}) == Sign::ZERO);
  CHECK(ref_coplanar_orient(o, x, y, Point3{3, 5, 0}) == Sign::POSITIVE);
  CHECK(ref_coplanar_orient(o, x, y, Point3{3, -5, 0}) == Sign::NEGATIVE);
  CHECK(ref_side_of_diametric_sphere(o, x, y, Point3{0.5, 0.5, 0.7}) == Sign::POSITIVE);
  CHECK(ref_side_of_diametric_sphere(o, x, y, Point3{0.5, 0.5, 0.71}) == Sign::NEGATIVE);
  const Point4 a{{0, 0, 0, 0}}, b{{1, 0, 0, 0}}, c{{0, 1, 0, 0}}, d{{0, 0, 1, 0}}, e{{0, 0, 0, 1}};
  CHECK(ref_orient4d(a, b, c, d, e) == Sign::POSITIVE);
  CHECK(ref_insphere4(a, b, c, d, e, Point4{{0.2, 0.2, 0.2, 0.2}}) == Sign::POSITIVE);
  CHECK(ref_insphere4(b, a, c, d, e, Point4{{0.2, 0.2, 0.2, 0.2}}) == Sign::NEGATIVE);
  CHECK(ref_insphere4(a, b, c, d, e, Point4{{1, 1, 1, 1}}) == Sign::ZERO);
  CHECK(ref_insphere4(a, b, c, d, e, Point4{{2, 2, 2, 2}}) == Sign::NEGATIVE);
  CHECK(ref_insphere4_perturbed(a, b, c, d, e, Point4{{1, 1, 0, 0}}) == Sign::NEGATIVE);
  CHECK(ref_cohyperplanar_side_of_bounded_sphere(a, b, c, d, Point4{{0.3, 0.3, 0.3, 0}}) == Sign::POSITIVE);
  CHECK(ref_cohyperplanar_side_of_bounded_sphere(a, b, c, d, Point4{{1, 1, 1, 0}}) == Sign::ZERO);
}
