// SPDX-License-Identifier: MIT
// Exact stage of the constructions (constructions_exact.h): GMP integers, one MPFR rounding.
#include "constructions_exact.h"

#include <mpfr.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <string>

#include "constructions_formulas.h"
#include "tessera/common/error.h"

namespace tessera::kernel::detail {
namespace {

/// Exponent of the last bit of the 53-bit significand of x != 0 (x is a multiple of 2^result).
int lsb_exponent(double x) {
  int ex = 0;
  std::frexp(x, &ex);
  return ex - 53;
}

/// Smallest exponent E such that all coordinates are multiples of 2^E and all weights of 2^(2E).
class ExponentFinder {
 public:
  void coord(double x) {
    if (x != 0) e_ = std::min(e_, lsb_exponent(x));
  }
  void weight(double w) {
    if (w == 0) return;
    const int l = lsb_exponent(w);
    // floor(l / 2) for negative l as well.
    e_ = std::min(e_, l >= 0 ? l / 2 : -((-l + 1) / 2));
  }
  int get() const { return e_ == INT_MAX ? 0 : e_; }

 private:
  int e_ = INT_MAX;
};

/// x * 2^-e as an integer (x must be a multiple of 2^e).
Int to_int(double x, int e) {
  Int r;
  if (x == 0) return r;
  int ex = 0;
  const double m = std::ldexp(std::frexp(x, &ex), 53);  // integer, |m| < 2^53, exact
  mpz_set_d(r.get(), m);
  mpz_mul_2exp(r.get(), r.get(), static_cast<mp_bitcnt_t>(ex - 53 - e));
  return r;
}

/// RAII mpfr_t.
struct Mpfr {
  explicit Mpfr(mpfr_prec_t p) { mpfr_init2(v, p); }
  ~Mpfr() { mpfr_clear(v); }
  Mpfr(const Mpfr&) = delete;
  Mpfr& operator=(const Mpfr&) = delete;
  mpfr_t v;
};

/// The double nearest to (n / d) * 2^e2 (one rounding; d != 0).
double round_ratio(const Int& n, const Int& d, long e2, const char* what) {
  if (n.sign() == 0) return 0.0;
  const auto nbits = static_cast<mpfr_prec_t>(mpz_sizeinbase(n.get(), 2));
  Mpfr t(std::max<mpfr_prec_t>(nbits, MPFR_PREC_MIN));
  mpfr_set_z(t.v, n.get(), MPFR_RNDN);  // exact
  Mpfr r(53);
  mpfr_div_z(r.v, t.v, d.get(), MPFR_RNDN);  // the one rounding
  mpfr_mul_2si(r.v, r.v, e2, MPFR_RNDN);     // exact (MPFR's exponent range is huge)
  const long ex = mpfr_get_exp(r.v);         // |value| in [2^(ex-1), 2^ex)
  if (ex > 1024) throw InvalidInput(std::string(what) + ": result overflows double");
  if (ex < -1021) {
    // Subnormal result: round directly to the bits a subnormal double holds.
    const long bits = ex + 1074;
    if (bits >= 2) {
      Mpfr s(static_cast<mpfr_prec_t>(bits));
      mpfr_div_z(s.v, t.v, d.get(), MPFR_RNDN);
      mpfr_mul_2si(s.v, s.v, e2, MPFR_RNDN);
      return mpfr_get_d(s.v, MPFR_RNDN);
    }
  }
  return mpfr_get_d(r.v, MPFR_RNDN);
}

V3<Int> to_int3(const Point3& p, int e) { return {to_int(p.x, e), to_int(p.y, e), to_int(p.z, e)}; }
V3<Int> sub3(const V3<Int>& a, const V3<Int>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Int& at(V3<Int>& v, int j) { return j == 0 ? v.x : (j == 1 ? v.y : v.z); }

/// c_j = (X0_j + num_j / (2 den)) 2^e and weight = (|num|^2 / (4 den^2) - W0) 2^(2e).
template <int N>
void finish(const Int* x0, const Int* num, const Int& den, const Int* w0, int e, double* center,
            double& squared_radius, const char* what) {
  const Int two_den = den + den;
  Int norm2;
  for (int j = 0; j < N; ++j) {
    center[j] = round_ratio(two_den * x0[j] + num[j], two_den, e, what);
    norm2 = norm2 + num[j] * num[j];
  }
  const Int four_den2 = two_den * two_den;
  squared_radius = round_ratio(w0 ? norm2 - four_den2 * *w0 : norm2, four_den2, 2L * e, what);
}

}  // namespace

Sphere3 triangle_exact(const WeightedPoint3 p[3], bool weighted, const char* what) {
  ExponentFinder ef;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) ef.coord(p[i].p[j]);
    if (weighted) ef.weight(p[i].w);
  }
  const int e = ef.get();
  const V3<Int> x0 = to_int3(p[0].p, e);
  const V3<Int> d1 = sub3(to_int3(p[1].p, e), x0), d2 = sub3(to_int3(p[2].p, e), x0);
  const Int w0 = to_int(weighted ? p[0].w : 0.0, 2 * e);
  const Int W1 = to_int(weighted ? p[1].w : 0.0, 2 * e) - w0;
  const Int W2 = to_int(weighted ? p[2].w : 0.0, 2 * e) - w0;
  V3<Int> num;
  Int den;
  triangle_formula(d1, d2, weighted ? &W1 : nullptr, weighted ? &W2 : nullptr, num, den);
  if (den.sign() == 0) throw InvalidInput(std::string(what) + ": collinear triangle");
  Sphere3 s;
  const Int xs[3] = {x0.x, x0.y, x0.z}, ns[3] = {num.x, num.y, num.z};
  double c[3];
  finish<3>(xs, ns, den, weighted ? &w0 : nullptr, e, c, s.squared_radius, what);
  s.center = {c[0], c[1], c[2]};
  return s;
}

Sphere3 tet_exact(const WeightedPoint3 p[4], bool weighted, const char* what) {
  ExponentFinder ef;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 3; ++j) ef.coord(p[i].p[j]);
    if (weighted) ef.weight(p[i].w);
  }
  const int e = ef.get();
  const V3<Int> x0 = to_int3(p[0].p, e);
  V3<Int> d[3];
  Int W[3];
  const Int w0 = to_int(weighted ? p[0].w : 0.0, 2 * e);
  for (int i = 0; i < 3; ++i) {
    d[i] = sub3(to_int3(p[i + 1].p, e), x0);
    W[i] = to_int(weighted ? p[i + 1].w : 0.0, 2 * e) - w0;
  }
  V3<Int> num;
  Int den;
  tet_formula(d[0], d[1], d[2], weighted ? &W[0] : nullptr, weighted ? &W[1] : nullptr,
              weighted ? &W[2] : nullptr, num, den);
  if (den.sign() == 0) throw InvalidInput(std::string(what) + ": coplanar tetrahedron");
  Sphere3 s;
  const Int xs[3] = {x0.x, x0.y, x0.z}, ns[3] = {num.x, num.y, num.z};
  double c[3];
  finish<3>(xs, ns, den, weighted ? &w0 : nullptr, e, c, s.squared_radius, what);
  s.center = {c[0], c[1], c[2]};
  return s;
}

Sphere4 simplex4_exact(const WeightedPoint4 p[5], bool weighted, const char* what) {
  ExponentFinder ef;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 4; ++j) ef.coord(p[i].p[j]);
    if (weighted) ef.weight(p[i].w);
  }
  const int e = ef.get();
  Int x0[4];
  for (int j = 0; j < 4; ++j) x0[j] = to_int(p[0].p[j], e);
  const Int w0 = to_int(weighted ? p[0].w : 0.0, 2 * e);
  Int d[4][4], W[4];
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) d[i][j] = to_int(p[i + 1].p[j], e) - x0[j];
    W[i] = to_int(weighted ? p[i + 1].w : 0.0, 2 * e) - w0;
  }
  Int num[4], den;
  simplex4_formula(d, weighted ? W : nullptr, num, den);
  if (den.sign() == 0) throw InvalidInput(std::string(what) + ": 4-simplex lies in a hyperplane");
  Sphere4 s;
  finish<4>(x0, num, den, weighted ? &w0 : nullptr, e, s.center.c.data(), s.squared_radius,
            what);
  return s;
}

Point3 bisector_exact(const Point3& o, const Point3& dir, const Point3& p, const Point3& q,
                      const char* what) {
  ExponentFinder ef, ed;
  for (int j = 0; j < 3; ++j) {
    ef.coord(o[j]);
    ef.coord(p[j]);
    ef.coord(q[j]);
    ed.coord(dir[j]);
  }
  const int e = ef.get();
  const V3<Int> O = to_int3(o, e), P = to_int3(p, e), Q = to_int3(q, e);
  const V3<Int> D = to_int3(dir, ed.get());
  Int num, den;
  bisector_formula(sub3(Q, P), sub3(Q, O), sub3(P, O), D, num, den);
  if (den.sign() == 0)
    throw InvalidInput(std::string(what) + ": line parallel to the bisector plane (or p == q)");
  // x_j 2^-e = O_j + D_j num / (2 den).
  const Int two_den = den + den;
  Point3 r;
  V3<Int> Oc = O, Dc = D;
  for (int j = 0; j < 3; ++j) r[j] = round_ratio(two_den * at(Oc, j) + at(Dc, j) * num, two_den, e, what);
  return r;
}

Point3 normal_exact(const Point3& a, const Point3& b, const Point3& c, const char* what) {
  ExponentFinder ef;
  for (int j = 0; j < 3; ++j) {
    ef.coord(a[j]);
    ef.coord(b[j]);
    ef.coord(c[j]);
  }
  const int e = ef.get();
  const V3<Int> A = to_int3(a, e);
  V3<Int> n = cross(sub3(to_int3(b, e), A), sub3(to_int3(c, e), A));
  std::size_t bits = 0;
  for (int j = 0; j < 3; ++j)
    if (at(n, j).sign() != 0) bits = std::max(bits, mpz_sizeinbase(at(n, j).get(), 2));
  if (bits == 0) throw InvalidInput(std::string(what) + ": collinear triangle");
  const Int one(1);
  Point3 r;
  // Largest |n_j| in [2^(bits-1), 2^bits): scale by 2^(1 - bits) so it lands in [1, 2).
  for (int j = 0; j < 3; ++j) r[j] = round_ratio(at(n, j), one, 1L - long(bits), what);
  return r;
}

}  // namespace tessera::kernel::detail
