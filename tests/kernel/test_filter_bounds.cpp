// SPDX-License-Identifier: MIT
// The semi-static filters (predicates_filter.h) against the exact stage (exact.h) on adversarial
// near-degenerate input: points snapped to a plane / sphere in double and nudged by a few ulps.
// A filter may defer (return 0) but must never return a sign different from the exact one.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

#include "tessera/kernel/exact.h"
#include "tessera/kernel/predicates.h"
#include "tessera/kernel/predicates_filter.h"

using namespace tessera;
using namespace tessera::kernel;

namespace {

int scale() {
  const char* s = std::getenv("TESSERA_TEST_SCALE");
  return s ? std::max(1, std::atoi(s)) : 4;
}

struct Gen {
  std::mt19937_64 rng;
  explicit Gen(unsigned seed) : rng(seed) {}
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  int ulps() { return int(rng() % 7) - 3; }
  double nudge(double v) {
    int k = ulps();
    while (k > 0) v = std::nextafter(v, INFINITY), --k;
    while (k < 0) v = std::nextafter(v, -INFINITY), ++k;
    return v;
  }
  Point3 p3(double s) { return {uni(-s, s), uni(-s, s), uni(-s, s)}; }
  Point4 p4(double s) { return Point4{{uni(-s, s), uni(-s, s), uni(-s, s), uni(-s, s)}}; }
  Point3 nudge(Point3 p) { return {nudge(p.x), nudge(p.y), nudge(p.z)}; }
  Point4 nudge(Point4 p) {
    for (auto& c : p.c) c = nudge(c);
    return p;
  }
  // a random unit vector
  Point3 dir3() {
    std::normal_distribution<double> n(0, 1);
    Point3 d{n(rng), n(rng), n(rng)};
    return (1 / norm(d)) * d;
  }
  Point4 dir4() {
    std::normal_distribution<double> n(0, 1);
    Point4 d{{n(rng), n(rng), n(rng), n(rng)}};
    double l = 0;
    for (double c : d.c) l += c * c;
    for (double& c : d.c) c /= std::sqrt(l);
    return d;
  }
};

struct Tally {
  long decided = 0, deferred = 0;
  void add(int f, Sign exact) {
    if (f == 0) {
      ++deferred;
      return;
    }
    ++decided;
    CHECK(f == int(exact));
  }
};

// scales from tiny to huge, inside and at the edges of the filters' ranges
const double kScales[] = {1e-40, 1e-3, 1.0, 7.5, 1e4, 1e30, 1e45};

}  // namespace

TEST_CASE("filter: orient2d and orient3d on points snapped to a plane") {
  Gen g(11);
  Tally t2, t3;
  for (double s : kScales)
    for (int i = 0; i < 500 * scale(); ++i) {
      const Point3 a = g.p3(s), b = g.p3(s), c = g.p3(s);
      const double u = g.uni(-2, 2), v = g.uni(-2, 2);
      Point3 d = a + u * (b - a) + v * (c - a);  // on the plane up to rounding
      d = g.nudge(d);
      const Point3 a2 = g.nudge(a);
      t3.add(filter::orient3d(a2, b, c, d), exact::orient3d(a2, b, c, d));
      t3.add(filter::orient3d(d, c, a2, b), exact::orient3d(d, c, a2, b));
      // collinear in projection (x, y)
      const Point3 e = g.nudge(a + u * (b - a));
      t2.add(filter::orient2d(a, b, e, 0, 1), exact::orient2d_projected(a, b, e, 0, 1));
      t2.add(filter::orient2d(e, a, b, 1, 2), exact::orient2d_projected(e, a, b, 1, 2));
    }
  MESSAGE("orient3d decided ", t3.decided, " deferred ", t3.deferred);
  CHECK(t3.deferred > 0);
  CHECK(t3.decided > 0);
  CHECK(t2.deferred > 0);
}

TEST_CASE("filter: insphere and power_test3 on points snapped to a sphere") {
  Gen g(12);
  Tally ti, tp;
  for (double s : kScales)
    for (int i = 0; i < 300 * scale(); ++i) {
      const Point3 c = g.p3(s);
      const double r = s * g.uni(0.1, 1);
      Point3 p[5];
      for (auto& q : p) q = g.nudge(c + r * g.dir3());
      ti.add(filter::insphere(p[0], p[1], p[2], p[3], p[4]),
             exact::insphere(p[0], p[1], p[2], p[3], p[4]));
      // weighted: equal weights keep the configuration degenerate; weight nudged by ulps
      const double w = g.uni(-1, 1) * s * s;
      WeightedPoint3 q[5];
      for (int k = 0; k < 5; ++k) q[k] = {p[k], g.nudge(w)};
      tp.add(filter::power_test3(q[0], q[1], q[2], q[3], q[4]),
             exact::power_test3(q[0], q[1], q[2], q[3], q[4]));
      // weighted, non-trivial: query weight chosen so that its power to the sphere is ~0
      WeightedPoint3 z[5];
      for (int k = 0; k < 4; ++k) z[k] = {p[k], g.uni(0, 0.1) * r * r};
      const Point3 e = g.nudge(c + (1.3 * r) * g.dir3());
      z[4] = {e, g.nudge(squared_distance(e, c) - r * r)};
      tp.add(filter::power_test3(z[0], z[1], z[2], z[3], z[4]),
             exact::power_test3(z[0], z[1], z[2], z[3], z[4]));
    }
  MESSAGE("insphere decided ", ti.decided, " deferred ", ti.deferred);
  CHECK(ti.deferred > 0);
  CHECK(tp.deferred > 0);
}

TEST_CASE("filter: orient4d, insphere4 and power_test4 on snapped points") {
  Gen g(13);
  Tally to, ti, tp;
  for (double s : kScales)
    for (int i = 0; i < 150 * scale(); ++i) {
      const Point4 a = g.p4(s), b = g.p4(s), c = g.p4(s), d = g.p4(s);
      const double u = g.uni(-2, 2), v = g.uni(-2, 2), w = g.uni(-2, 2);
      Point4 e;
      for (int k = 0; k < 4; ++k)
        e[k] = a[k] + u * (b[k] - a[k]) + v * (c[k] - a[k]) + w * (d[k] - a[k]);
      e = g.nudge(e);
      to.add(filter::orient4d(a, b, c, d, e), exact::orient4d(a, b, c, d, e));
      const Point4 ctr = g.p4(s);
      const double r = s * g.uni(0.1, 1);
      Point4 p[6];
      for (auto& q : p) {
        const Point4 dir = g.dir4();
        for (int k = 0; k < 4; ++k) q[k] = ctr[k] + r * dir[k];
        q = g.nudge(q);
      }
      ti.add(filter::insphere4(p[0], p[1], p[2], p[3], p[4], p[5]),
             exact::insphere4(p[0], p[1], p[2], p[3], p[4], p[5]));
      const double wt = g.uni(-1, 1) * s * s;
      WeightedPoint4 q[6];
      for (int k = 0; k < 6; ++k) q[k] = {p[k], g.nudge(wt)};
      tp.add(filter::power_test4(q[0], q[1], q[2], q[3], q[4], q[5]),
             exact::power_test4(q[0], q[1], q[2], q[3], q[4], q[5]));
    }
  MESSAGE("orient4d decided ", to.decided, " deferred ", to.deferred, "; insphere4 decided ",
          ti.decided, " deferred ", ti.deferred);
  CHECK(to.deferred > 0);
  CHECK(ti.deferred > 0);
  CHECK(tp.deferred > 0);
}

TEST_CASE("filter: distance comparisons on near-equidistant points") {
  Gen g(14);
  Tally t, tw;
  for (double s : kScales)
    for (int i = 0; i < 500 * scale(); ++i) {
      const Point3 p = g.p3(s);
      const double r = s * g.uni(0.1, 1);
      const Point3 q = g.nudge(p + r * g.dir3()), rr = g.nudge(p + r * g.dir3());
      t.add(filter::compare_squared_distance(p, q, rr), exact::compare_squared_distance(p, q, rr));
      const double w = g.uni(-1, 1) * s * s;
      const WeightedPoint3 wq{q, g.nudge(w)}, wr{rr, g.nudge(w)};
      tw.add(filter::compare_power_distance(p, wq, wr), exact::compare_power_distance(p, wq, wr));
    }
  CHECK(t.deferred > 0);
  CHECK(tw.deferred > 0);
}

TEST_CASE("filter: random input is decided by the filter") {
  Gen g(15);
  long deferred = 0, n = 20000;
  for (long i = 0; i < n; ++i) {
    const Point3 a = g.p3(1), b = g.p3(1), c = g.p3(1), d = g.p3(1), e = g.p3(1);
    const int f = filter::insphere(a, b, c, d, e);
    if (f == 0)
      ++deferred;
    else
      CHECK(f == int(exact::insphere(a, b, c, d, e)));
    const int o = filter::orient3d(a, b, c, d);
    if (o == 0)
      ++deferred;
    else
      CHECK(o == int(exact::orient3d(a, b, c, d)));
  }
  CHECK(deferred < 5);
}

// ---- the error bound itself: |det_double - det_exact| <= eps, measured with GMP rationals
// --------

#include <gmp.h>

#include <vector>

namespace {

struct Q {
  mpq_t v;
  Q() { mpq_init(v); }
  explicit Q(double d) {
    mpq_init(v);
    mpq_set_d(v, d);
  }
  Q(const Q& o) {
    mpq_init(v);
    mpq_set(v, o.v);
  }
  Q& operator=(const Q& o) {
    mpq_set(v, o.v);
    return *this;
  }
  ~Q() { mpq_clear(v); }
};
Q operator-(const Q& a, const Q& b) {
  Q r;
  mpq_sub(r.v, a.v, b.v);
  return r;
}
Q operator+(const Q& a, const Q& b) {
  Q r;
  mpq_add(r.v, a.v, b.v);
  return r;
}
Q operator*(const Q& a, const Q& b) {
  Q r;
  mpq_mul(r.v, a.v, b.v);
  return r;
}

Q det(const std::vector<std::vector<Q>>& m) {
  const std::size_t n = m.size();
  if (n == 1) return m[0][0];
  Q acc;
  for (std::size_t j = 0; j < n; ++j) {
    std::vector<std::vector<Q>> sub;
    for (std::size_t i = 1; i < n; ++i) {
      std::vector<Q> row;
      for (std::size_t k = 0; k < n; ++k)
        if (k != j) row.push_back(m[i][k]);
      sub.push_back(row);
    }
    const Q t = m[0][j] * det(sub);
    acc = (j % 2 == 0) ? acc + t : acc - t;
  }
  return acc;
}

/// Rows (x_i - q, [|x_i - q|^2 - (w_i - w_q)]) of exact differences.
template <class P>
std::vector<std::vector<Q>> rows(const P* const* x, const double* w, int n, const P& q, double wq,
                                 int dim, bool lift) {
  std::vector<std::vector<Q>> m;
  for (int i = 0; i < n; ++i) {
    std::vector<Q> row;
    Q l;
    for (int k = 0; k < dim; ++k) {
      const Q d = Q((*x[i])[std::size_t(k)]) - Q(q[std::size_t(k)]);
      row.push_back(d);
      l = l + d * d;
    }
    if (w) l = l - (Q(w[i]) - Q(wq));
    if (lift) row.push_back(l);
    m.push_back(row);
  }
  return m;
}

struct BoundCheck {
  double worst = 0;  // max |det - exact| / eps over accepted-range evaluations
  long n = 0;
  void add(const filter::FilterValue& v, const Q& exact) {
    if (!v.ok || !std::isfinite(v.eps)) return;  // +inf: orient3d's overflow sentinel, deferred
    ++n;
    Q err = Q(v.det) - exact;
    mpq_abs(err.v, err.v);
    const Q eps(v.eps);
    CHECK(mpq_cmp(err.v, eps.v) <= 0);
    if (v.eps > 0) worst = std::max(worst, mpq_get_d(err.v) / v.eps);
  }
};

/// A random relative nudge 2^-k, k in [0, 60]: from far from degenerate to a few ulps.
double jitter(Gen& g, double v, double s) {
  const int k = int(g.rng() % 61);
  return v + std::ldexp(g.uni(-1, 1) * s, -k);
}

}  // namespace

TEST_CASE("filter: measured rounding error never exceeds the derived bound") {
  Gen g(21);
  BoundCheck b2, b3, bs, bp, b4, bs4, bp4, bd, bpd;
  const int n = 60 * scale();
  for (double s : {1e-30, 1.0, 3e20}) {
    for (int i = 0; i < n; ++i) {
      // orient2d / orient3d: nearly coplanar
      const Point3 a = g.p3(s), b = g.p3(s), c = g.p3(s);
      const double u = g.uni(-2, 2), v = g.uni(-2, 2);
      Point3 d = a + u * (b - a) + v * (c - a);
      d = {jitter(g, d.x, s), jitter(g, d.y, s), jitter(g, d.z, s)};
      {
        const Point3* x[] = {&b, &c, &d};
        b3.add(filter::orient3d_value(a, b, c, d), det(rows(x, nullptr, 3, a, 0, 3, false)));
        const Point3 p2[] = {{b.x, b.y, 0}, {d.x, d.y, 0}};
        const Point3* y[] = {&p2[0], &p2[1]};
        b2.add(filter::orient2d_value(a, b, d, 0, 1),
               det(rows(y, nullptr, 2, Point3{a.x, a.y, 0}, 0, 2, false)));
      }
      // insphere / power_test3: nearly cospherical
      const Point3 ctr = g.p3(s);
      const double r = s * g.uni(0.1, 1);
      Point3 p[5];
      for (auto& q : p) {
        q = ctr + r * g.dir3();
        q = {jitter(g, q.x, s), jitter(g, q.y, s), jitter(g, q.z, s)};
      }
      const Point3* x[] = {&p[0], &p[1], &p[2], &p[3]};
      bs.add(filter::insphere_value(p[0], p[1], p[2], p[3], p[4]),
             det(rows(x, nullptr, 4, p[4], 0, 3, true)));
      double w[5];
      WeightedPoint3 wp[5];
      for (int k = 0; k < 5; ++k) {
        w[k] = jitter(g, 0.3 * s * s, s * s);
        wp[k] = {p[k], w[k]};
      }
      bp.add(filter::power_test3_value(wp[0], wp[1], wp[2], wp[3], wp[4]),
             det(rows(x, w, 4, p[4], w[4], 3, true)));
      // distances: exact |p0 - c|^2 - |p1 - c|^2 (and with weights)
      {
        const Point3* y[] = {&p[0], &p[1]};
        const auto m = rows(y, nullptr, 2, ctr, 0, 3, true);
        bd.add(filter::compare_squared_distance_value(ctr, p[0], p[1]), m[0][3] - m[1][3]);
        const auto mw = rows(y, w, 2, ctr, 0, 3, true);
        bpd.add(filter::compare_power_distance_value(ctr, wp[0], wp[1]), mw[0][3] - mw[1][3]);
      }
    }
    for (int i = 0; i < n / 2; ++i) {
      const Point4 a = g.p4(s), b = g.p4(s), c = g.p4(s), d = g.p4(s);
      Point4 e;
      const double u = g.uni(-2, 2), v = g.uni(-2, 2), t = g.uni(-2, 2);
      for (std::size_t k = 0; k < 4; ++k)
        e[k] = jitter(g, a[k] + u * (b[k] - a[k]) + v * (c[k] - a[k]) + t * (d[k] - a[k]), s);
      const Point4* x[] = {&b, &c, &d, &e};
      b4.add(filter::orient4d_value(a, b, c, d, e), det(rows(x, nullptr, 4, a, 0, 4, false)));
      const Point4 ctr = g.p4(s);
      const double r = s * g.uni(0.1, 1);
      Point4 p[6];
      for (auto& q : p) {
        const Point4 dir = g.dir4();
        for (std::size_t k = 0; k < 4; ++k) q[k] = jitter(g, ctr[k] + r * dir[k], s);
      }
      const Point4* y[] = {&p[0], &p[1], &p[2], &p[3], &p[4]};
      bs4.add(filter::insphere4_value(p[0], p[1], p[2], p[3], p[4], p[5]),
              det(rows(y, nullptr, 5, p[5], 0, 4, true)));
      double w[6];
      WeightedPoint4 wp[6];
      for (int k = 0; k < 6; ++k) {
        w[k] = jitter(g, 0.3 * s * s, s * s);
        wp[k] = {p[k], w[k]};
      }
      bp4.add(filter::power_test4_value(wp[0], wp[1], wp[2], wp[3], wp[4], wp[5]),
              det(rows(y, w, 5, p[5], w[5], 4, true)));
    }
  }
  MESSAGE("worst |err|/eps: orient2d ", b2.worst, " orient3d ", b3.worst, " insphere ", bs.worst,
          " power3 ", bp.worst, " orient4d ", b4.worst, " insphere4 ", bs4.worst, " power4 ",
          bp4.worst, " distance ", bd.worst, " power distance ", bpd.worst);
  CHECK(b3.n > 0);
  CHECK(bs4.n > 0);
}

TEST_CASE(
    "filter: diametric sphere bound and the filtered coplanar tests against the exact stage") {
  Gen g(31);
  BoundCheck bd;
  const int n = 200 * scale();
  auto cross_q = [](const Q* a, const Q* b, Q* out) {
    for (int k = 0; k < 3; ++k) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      out[k] = a[i] * b[j] - a[j] * b[i];
    }
  };
  long decided = 0;
  for (double s : {1e-20, 1.0, 1e30}) {
    for (int i = 0; i < n; ++i) {
      // diametric sphere: t nudged around the circumscribed (diametric) sphere of p, q, r
      const Point3 p = g.p3(s), q = g.p3(s), r = g.p3(s);
      const Point3 c = p + 0.5 * (q - p);  // not the circumcentre: t is then near-degenerate for
      Point3 t = c + (0.5 * norm(q - p)) * g.dir3();  // the diametric sphere of pq only
      if (i % 2) t = {jitter(g, t.x, s), jitter(g, t.y, s), jitter(g, t.z, s)};
      Q u[3], v[3], tp[3], w[3], vw[3], wu[3];
      for (std::size_t k = 0; k < 3; ++k) {
        u[k] = Q(q[k]) - Q(p[k]);
        v[k] = Q(r[k]) - Q(p[k]);
        tp[k] = Q(t[k]) - Q(p[k]);
      }
      cross_q(u, v, w);
      cross_q(v, w, vw);
      cross_q(w, u, wu);
      Q uu, vv, tt, ww, tn;
      for (int k = 0; k < 3; ++k) {
        uu = uu + u[k] * u[k];
        vv = vv + v[k] * v[k];
        tt = tt + tp[k] * tp[k];
        ww = ww + w[k] * w[k];
      }
      for (int k = 0; k < 3; ++k) tn = tn + tp[k] * (uu * vw[k] + vv * wu[k]);
      const auto fv = filter::side_of_diametric_sphere_value(p, q, r, t);
      bd.add(fv, tn - tt * ww);
      const Sign e = exact::side_of_diametric_sphere(p, q, r, t);
      CHECK(side_of_diametric_sphere(p, q, r, t) == e);
      // exact circumcircle case: right angle at p, t on the sphere with diameter qr is exact when
      // built on a grid
      // coplanar tests in the plane x = y, near-cocircular points
      const double cx = g.uni(-s, s), cz = g.uni(-s, s), rad = s * g.uni(0.1, 1);
      Point3 z[4];
      for (auto& pt : z) {
        const double th = g.uni(0, 6.283185307179586);
        double a = cx + rad * std::cos(th);
        if (i % 3 == 0) a = g.nudge(a);
        pt = {a, a, cz + rad * std::sin(th)};
      }
      if (exact::coplanar_orient(z[0], z[1], z[2]) == Sign::ZERO) continue;
      const Sign ec = exact::coplanar_side_of_bounded_circle(z[0], z[1], z[2], z[3]);
      CHECK(coplanar_side_of_bounded_circle(z[0], z[1], z[2], z[3]) == ec);
      if (ec != Sign::ZERO)
        CHECK(coplanar_side_of_bounded_circle_perturbed(z[0], z[1], z[2], z[3]) == ec);
      const WeightedPoint3 wz[4] = {{z[0], 0.1 * s * s},
                                    {z[1], 0.1 * s * s},
                                    {z[2], 0.1 * s * s},
                                    {z[3], g.nudge(0.1 * s * s)}};
      CHECK(coplanar_power_test(wz[0], wz[1], wz[2], wz[3]) ==
            exact::coplanar_power_test(wz[0], wz[1], wz[2], wz[3]));
      // the same in the 3-flat t = x of R^4
      Point4 f[5];
      for (auto& pt : f) {
        const Point3 d = g.dir3();
        double a = cx + rad * d.x;
        if (i % 3 == 0) a = g.nudge(a);
        pt = Point4{{a, cz + rad * d.y, cz + rad * d.z, a}};
      }
      if (exact::cohyperplanar_orient(f[0], f[1], f[2], f[3]) == Sign::ZERO) continue;
      const Sign e4 = exact::cohyperplanar_side_of_bounded_sphere(f[0], f[1], f[2], f[3], f[4]);
      CHECK(cohyperplanar_side_of_bounded_sphere(f[0], f[1], f[2], f[3], f[4]) == e4);
      const WeightedPoint4 wf[5] = {
          {f[0], 0.5}, {f[1], 0.25}, {f[2], 0.5}, {f[3], 0}, {f[4], 0.125}};
      CHECK(cohyperplanar_power_test(wf[0], wf[1], wf[2], wf[3], wf[4]) ==
            exact::cohyperplanar_power_test(wf[0], wf[1], wf[2], wf[3], wf[4]));
      ++decided;
    }
  }
  MESSAGE("diametric worst |err|/eps ", bd.worst, " over ", bd.n);
  CHECK(bd.n > 0);
  CHECK(decided > 0);
}

TEST_CASE("filter: orient3d has no range test: every column scale, underflow and overflow") {
  // Each column gets its own binary scale 2^e, e in [-1074, 1023], so that products underflow
  // (y z ~ 1e-320 next to x ~ 1e200) or the determinant overflows while eps alone would stay
  // finite; d is near the plane of a, b, c half of the time. The filter may defer but must be
  // right, and whenever eps is finite |det - exact| <= eps must hold.
  Gen g(41);
  BoundCheck b;
  Tally t;
  long finite_eps = 0;
  const int n = 4000 * scale();
  for (int i = 0; i < n; ++i) {
    int e[3];
    for (int& k : e) k = int(g.rng() % 2098) - 1074;
    if (i % 4 == 0) e[0] = 1000 - int(g.rng() % 40);  // one huge column, tiny others
    auto pt = [&] {
      return Point3{std::ldexp(g.uni(-1, 1), e[0]), std::ldexp(g.uni(-1, 1), e[1]),
                    std::ldexp(g.uni(-1, 1), e[2])};
    };
    const Point3 a = pt(), bb = pt(), c = pt();
    Point3 d = pt();
    if (i % 2) {
      const double u = g.uni(-2, 2), v = g.uni(-2, 2);
      for (std::size_t k = 0; k < 3; ++k) {
        const double dk = a[k] + u * (bb[k] - a[k]) + v * (c[k] - a[k]);
        if (std::isfinite(dk)) d[k] = jitter(g, dk, std::ldexp(1.0, e[k]));
      }
    }
    if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z)) continue;
    const Point3* x[] = {&bb, &c, &d};
    const Q exact = det(rows(x, nullptr, 3, a, 0, 3, false));
    const filter::FilterValue v = filter::orient3d_value(a, bb, c, d);
    if (std::isfinite(v.eps)) ++finite_eps;
    b.add(v, exact);
    t.add(filter::orient3d(a, bb, c, d), Sign(mpq_sgn(exact.v)));
  }
  // the overflow sentinel: det = t1 - t2 + t3 with t1 = 1.8e308 (+inf in double: its minor is
  // 2YZ), t2 = 1e308, t3 = -1e308 evaluates to +inf while the exact determinant is about -2e307;
  // X*Y*Z = 1e308 is finite, so eps = C*X*Y*Z alone would be 5e293 and accept the wrong sign
  const Point3 o{0, 0, 0}, ob{0.9e102, 1e103, 0}, oc{1e102, 1e103, 1e103},
      od{-1e102, -1e103, 1e103};
  CHECK(std::isinf(filter::orient3d_value(o, ob, oc, od).det));
  CHECK(filter::orient3d(o, ob, oc, od) == 0);
  CHECK(orient3d(o, ob, oc, od) == Sign::NEGATIVE);
  // differences of +-1e308 overflow, the exact stage decides
  const Point3 h0{-1e308, 0, 0}, h1{1e308, 0, 0}, h2{0, 1e308, 0}, h3{0, 0, 1e308};
  CHECK(filter::orient3d(h0, h1, h2, h3) == 0);
  CHECK(orient3d(h0, h1, h2, h3) == Sign::POSITIVE);
  MESSAGE("orient3d mixed scales: decided ", t.decided, " deferred ", t.deferred,
          " finite eps ", finite_eps, " worst |err|/eps ", b.worst);
  CHECK(t.decided > n / 10);
  CHECK(t.deferred > 0);
}

TEST_CASE("filter: orient3d_value's packed evaluation is the derivation's scalar order") {
  // orient3d_value evaluates two products or minors per operation; each lane must be the
  // rounding of the derivation's order, so det and eps are the scalar ones bit for bit.
  Gen g(43);
  for (int i = 0; i < 2000 * scale(); ++i) {
    const double s = std::ldexp(1.0, int(g.rng() % 400) - 200);
    const Point3 a = g.p3(s), b = g.p3(s), c = g.p3(s), d = g.p3(s);
    const double bax = b.x - a.x, bay = b.y - a.y, baz = b.z - a.z;
    const double cax = c.x - a.x, cay = c.y - a.y, caz = c.z - a.z;
    const double dax = d.x - a.x, day = d.y - a.y, daz = d.z - a.z;
    const double m1 = cay * daz - caz * day, m2 = bay * daz - baz * day;
    const double m3 = bay * caz - baz * cay;
    const double det = (bax * m1 - cax * m2) + dax * m3;
    const auto m = [](double u, double v, double w) {
      return std::max(std::max(std::max(std::fabs(u), std::fabs(v)), std::fabs(w)),
                      filter::kOrient3dFloor);
    };
    const double X = m(bax, cax, dax), Y = m(bay, cay, day), Z = m(baz, caz, daz);
    const filter::FilterValue v = filter::orient3d_value(a, b, c, d);
    CHECK(v.det == det);
    CHECK(v.eps == (filter::kOrient3dC / 8) * (X * (Y * (Z * 8))));
  }
}
