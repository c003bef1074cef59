// SPDX-License-Identifier: MIT
// Public predicates: the out-of-line ones, and the cold paths of the inline ones (predicates.h).
#include "tessera/kernel/predicates.h"

#include <cmath>
#include <string>
#include <utility>

#include "tessera/common/error.h"
#include "exact_coplanar.h"

namespace tessera::kernel {
namespace {

using detail::count;
using detail::CounterKind;

/// Bookkeeping of a call that reached the exact stage.
inline void count_exact(PredicateId id) {
  count(id, CounterKind::filter_failures);
  count(id, CounterKind::exact);
}

/// Runs an exact `_perturbed` function and counts the perturbation decision.
template <class F>
Sign exact_perturbed(PredicateId id, F&& f) {
  count_exact(id);
  bool used = false;
  const Sign s = f(&used);
  if (used) count(id, CounterKind::perturbed);
  return s;
}

[[noreturn, gnu::cold]] void throw_lex(const char* what) {
  throw InvalidInput(std::string("compare_lexicographic: ") + what + " coordinate");
}

template <class P>
Sign lex(const P& a, const P& b, std::size_t dim) {
  for (std::size_t k = 0; k < dim; ++k)
    if (!std::isfinite(a[k]) || !std::isfinite(b[k]))
      throw_lex(std::isnan(a[k]) || std::isnan(b[k]) ? "NaN" : "infinite");
  for (std::size_t k = 0; k < dim; ++k) {
    if (a[k] < b[k]) return Sign::NEGATIVE;
    if (a[k] > b[k]) return Sign::POSITIVE;
  }
  return Sign::ZERO;
}

/// Coplanar orientation in projection (i, j): filter, then exact.
Sign orient2d_proj(const Point3& p, const Point3& q, const Point3& r, int i, int j) {
  const int s = filter::orient2d(p, q, r, i, j);
  if (s != 0) return static_cast<Sign>(s);
  count_exact(PredicateId::coplanar_orient);
  return exact::orient2d_projected(p, q, r, i, j);
}

Point3 drop_coordinate(const Point4& p, int drop) {
  Point3 r;
  int c = 0;
  for (int k = 0; k < 4; ++k)
    if (k != drop) r[std::size_t(c++)] = p[std::size_t(k)];
  return r;
}

Sign orient3d_proj(const Point4& p, const Point4& q, const Point4& r, const Point4& s, int drop) {
  const Point3 a = drop_coordinate(p, drop), b = drop_coordinate(q, drop),
               c = drop_coordinate(r, drop), d = drop_coordinate(s, drop);
  const int f = filter::orient3d(a, b, c, d);
  if (f != 0) return static_cast<Sign>(f);
  count_exact(PredicateId::cohyperplanar_orient);
  return exact::orient3d_projected(p, q, r, s, drop);
}

// ---- double apex for the coplanar / cohyperplanar filters (predicates_filter.h) -----------------
// a' = p + s n', n' the normal of the flat computed in double, s > 0 scaling n' to the size of the
// edges (so that p + s n' does not round back onto p). Any apex strictly on the positive side of
// the flat gives the exact answer for a query in the flat; orient(..., a') certifies that side.

double max_abs(const double* v, int n) {
  double m = 0;
  for (int i = 0; i < n; ++i) m = std::fmax(m, std::fabs(v[i]));
  return m;
}

bool apex3(const Point3& p, const Point3& q, const Point3& r, Point3& a) {
  const Point3 u = q - p, v = r - p, n = cross(u, v);
  const double mn = max_abs(&n.x, 3), me = std::fmax(max_abs(&u.x, 3), max_abs(&v.x, 3));
  if (!(mn > 0 && me > 0 && mn < INFINITY && me < INFINITY)) return false;
  a = p + (me / mn) * n;
  return is_finite(a);
}

bool apex4(const Point4& p, const Point4& q, const Point4& r, const Point4& s, Point4& a) {
  double e[3][4];
  const Point4* x[3] = {&q, &r, &s};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k) e[i][k] = (*x[i])[std::size_t(k)] - p[std::size_t(k)];
  double n[4];
  for (int j = 0; j < 4; ++j) {
    double m[3][3];
    for (int i = 0; i < 3; ++i) {
      int c = 0;
      for (int k = 0; k < 4; ++k)
        if (k != j) m[i][c++] = e[i][k];
    }
    const double d = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    n[j] = (j % 2 == 0) ? -d : d;  // cofactor sign (-1)^(3 + j)
  }
  const double mn = max_abs(n, 4);
  double me = 0;
  for (auto& row : e) me = std::fmax(me, max_abs(row, 4));
  if (!(mn > 0 && me > 0 && mn < INFINITY && me < INFINITY)) return false;
  const double sc = me / mn;
  for (std::size_t k = 0; k < 4; ++k) a[k] = p[k] + sc * n[k];
  return is_finite(a);
}

/// Filtered bounded-side test in the flat: sign(orient(flat, apex)) * sign(sphere(flat, apex, q)),
/// 0 if either filter is undecided.
int flat3_filter(const Point3& p, const Point3& q, const Point3& r, const Point3& s) {
  Point3 a;
  if (!apex3(p, q, r, a)) return 0;
  const int o = filter::orient3d(p, q, r, a);
  return o * filter::insphere(p, q, r, a, s);
}
int flat3_power_filter(const WeightedPoint3& p, const WeightedPoint3& q, const WeightedPoint3& r,
                       const WeightedPoint3& s) {
  Point3 a;
  if (!apex3(p.p, q.p, r.p, a)) return 0;
  const int o = filter::orient3d(p.p, q.p, r.p, a);
  return o * filter::power_test3(p, q, r, {a, 0.0}, s);
}
int flat4_filter(const Point4& p, const Point4& q, const Point4& r, const Point4& s,
                 const Point4& t) {
  Point4 a;
  if (!apex4(p, q, r, s, a)) return 0;
  const int o = filter::orient4d(p, q, r, s, a);
  return o * filter::insphere4(p, q, r, s, a, t);
}
int flat4_power_filter(const WeightedPoint4& p, const WeightedPoint4& q, const WeightedPoint4& r,
                       const WeightedPoint4& s, const WeightedPoint4& t) {
  Point4 a;
  if (!apex4(p.p, q.p, r.p, s.p, a)) return 0;
  const int o = filter::orient4d(p.p, q.p, r.p, s.p, a);
  return o * filter::power_test4(p, q, r, s, {a, 0.0}, t);
}

// Projection orders, see exact.cpp (kProj2, kDrop3): must be the same as the exact stage's.
constexpr int kProj2[3][2] = {{0, 1}, {1, 2}, {0, 2}};
constexpr int kDrop3[4] = {3, 2, 1, 0};

// ---- stage 1b: small integer coordinates are evaluated exactly in double --------------------------
// Integer grids are the common degenerate input and make the filter fail on every exact zero.
// When every input coordinate is an integer and every translated coordinate is at most B in
// absolute value, every intermediate value of the filter's evaluation is an integer bounded by the
// V(det) of predicates_filter.h (orient3d: 6B^3, insphere: 72B^5, orient4d: 24B^4,
// insphere4: 480B^6), all below 2^53 for the B below, so the double determinant is exact, ZERO
// included (the translated differences of integers below 2^52 whose difference is at most B are
// exact too). Costs tens of ns instead of the microseconds of the GMP stage. The perturbation of
// such input is decided in double as well (its coefficients are orientations of the same points).

/// True when every value is an integer of magnitude <= 2^52.
bool all_integers(const double* v, int n) {
  for (int i = 0; i < n; ++i) {
    const double a = std::fabs(v[i]);
    if (!(a <= 0x1p52) || (a + 0x1p52) - 0x1p52 != a) return false;
  }
  return true;
}
const double* coord_ptr(const Point3& p) { return &p.x; }
const double* coord_ptr(const Point4& p) { return p.c.data(); }

/// All coordinates integers and |p_i - o| <= B coordinate-wise (o is one of the p_i).
template <class P, int N>
bool small_integers(const P* const (&p)[N], const P& o, double B) {
  constexpr std::size_t d = sizeof(P) / sizeof(double);
  for (const P* q : p) {
    if (!all_integers(coord_ptr(*q), int(d))) return false;
    for (std::size_t k = 0; k < d; ++k)
      if (!(std::fabs((*q)[k] - o[k]) <= B)) return false;
  }
  return true;
}
constexpr double kIntOrient3d = 0x1p16, kIntSphere3 = 0x1p9, kIntOrient4d = 0x1p12,
                 kIntSphere4 = 0x1p7;

int exact_sign(double det) { return (det > 0) - (det < 0); }

/// Weighted version: small-integer points (bound B) and integer weights with |w_i - w_q| <= B^2,
/// so that the lift is at most 4B^2 (3D: V(det) <= 96B^5 < 2^53 for B = 2^9; 4D: V(det) <= 600B^6
/// < 2^53 for B = 2^7).
template <class W, int N>
bool small_integers_weighted(const W* const (&p)[N], const W& o, double B) {
  using P = decltype(o.p);
  const P* q[N];
  for (int i = 0; i < N; ++i) {
    q[i] = &p[i]->p;
    if (!all_integers(&p[i]->w, 1) || !(std::fabs(p[i]->w - o.w) <= B * B)) return false;
  }
  return small_integers(q, o.p, B);
}

/// The perturbation of exact.cpp (perturbed_result) for small-integer input, with the
/// coefficient orientations evaluated exactly in double (their magnitudes are below those of the
/// in-sphere determinant). N = d + 2 points, the query last.
template <class P, int N, class Orient>
Sign perturbed_small_integers(const P* const (&p)[N], Orient&& orient) {
  int idx[N];
  for (int i = 0; i < N; ++i) idx[i] = i;
  // insertion sort, lexicographically decreasing (N <= 6)
  for (int i = 1; i < N; ++i)
    for (int j = i; j > 0 && compare_lexicographic(*p[idx[j]], *p[idx[j - 1]]) == Sign::POSITIVE;
         --j)
      std::swap(idx[j], idx[j - 1]);
  for (int t = 0; t < N; ++t) {
    const int k = idx[t];
    const P* rest[N - 1];
    int m = 0;
    for (int i = 0; i < N; ++i)
      if (i != k) rest[m++] = p[i];
    const int o = orient(rest);
    if (o != 0) return static_cast<Sign>(((k + N) % 2 == 0) ? o : -o);
  }
  return Sign::ZERO;  // preconditions violated (duplicates or a flat simplex)
}

}  // namespace

// ---- cold paths of the inline predicates -------------------------------------------------------

namespace detail {

Sign orient3d_slow(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  count_call(PredicateId::orient3d);
  count_exact(PredicateId::orient3d);
  const Point3* p[] = {&a, &b, &c, &d};
  if (small_integers(p, a, kIntOrient3d))
    return static_cast<Sign>(exact_sign(filter::orient3d_value(a, b, c, d).det));
  return exact::orient3d(a, b, c, d);
}

Sign insphere_slow(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                   const Point3& e, bool perturb) {
  const Point3* p[] = {&a, &b, &c, &d, &e};
  if (small_integers(p, e, kIntSphere3)) {
    const int s = -exact_sign(filter::insphere_value(a, b, c, d, e).det);
    count_exact(PredicateId::insphere);
    if (s != 0 || !perturb) return static_cast<Sign>(s);
    count(PredicateId::insphere, CounterKind::perturbed);
    return perturbed_small_integers(p, [](const Point3* const (&q)[4]) {
      return exact_sign(filter::orient3d_value(*q[0], *q[1], *q[2], *q[3]).det);
    });
  }
  if (!perturb) {
    count_exact(PredicateId::insphere);
    return exact::insphere(a, b, c, d, e);
  }
  return exact_perturbed(PredicateId::insphere,
                         [&](bool* u) { return exact::insphere_perturbed(a, b, c, d, e, u); });
}

Sign power_test3_slow(const WeightedPoint3& a, const WeightedPoint3& b, const WeightedPoint3& c,
                      const WeightedPoint3& d, const WeightedPoint3& e, bool perturb) {
  const WeightedPoint3* p[] = {&a, &b, &c, &d, &e};
  if (small_integers_weighted(p, e, kIntSphere3)) {
    const int s = -exact_sign(filter::power_test3_value(a, b, c, d, e).det);
    count_exact(PredicateId::power_test3);
    if (s != 0 || !perturb) return static_cast<Sign>(s);
    count(PredicateId::power_test3, CounterKind::perturbed);
    const Point3* q[] = {&a.p, &b.p, &c.p, &d.p, &e.p};  // weights do not enter the coefficients
    return perturbed_small_integers(q, [](const Point3* const (&r)[4]) {
      return exact_sign(filter::orient3d_value(*r[0], *r[1], *r[2], *r[3]).det);
    });
  }
  if (!perturb) {
    count_exact(PredicateId::power_test3);
    return exact::power_test3(a, b, c, d, e);
  }
  return exact_perturbed(PredicateId::power_test3,
                         [&](bool* u) { return exact::power_test3_perturbed(a, b, c, d, e, u); });
}

Sign orient4d_slow(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                   const Point4& e) {
  count_exact(PredicateId::orient4d);
  const Point4* p[] = {&a, &b, &c, &d, &e};
  if (small_integers(p, a, kIntOrient4d))
    return static_cast<Sign>(exact_sign(filter::orient4d_value(a, b, c, d, e).det));
  return exact::orient4d(a, b, c, d, e);
}

Sign insphere4_slow(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                    const Point4& e, const Point4& f, bool perturb) {
  const Point4* p[] = {&a, &b, &c, &d, &e, &f};
  if (small_integers(p, f, kIntSphere4)) {
    const int s = exact_sign(filter::insphere4_value(a, b, c, d, e, f).det);
    count_exact(PredicateId::insphere4);
    if (s != 0 || !perturb) return static_cast<Sign>(s);
    count(PredicateId::insphere4, CounterKind::perturbed);
    return perturbed_small_integers(p, [](const Point4* const (&q)[5]) {
      return exact_sign(filter::orient4d_value(*q[0], *q[1], *q[2], *q[3], *q[4]).det);
    });
  }
  if (!perturb) {
    count_exact(PredicateId::insphere4);
    return exact::insphere4(a, b, c, d, e, f);
  }
  return exact_perturbed(PredicateId::insphere4,
                         [&](bool* u) { return exact::insphere4_perturbed(a, b, c, d, e, f, u); });
}

Sign power_test4_slow(const WeightedPoint4& a, const WeightedPoint4& b, const WeightedPoint4& c,
                      const WeightedPoint4& d, const WeightedPoint4& e, const WeightedPoint4& f,
                      bool perturb) {
  const WeightedPoint4* p[] = {&a, &b, &c, &d, &e, &f};
  if (small_integers_weighted(p, f, kIntSphere4)) {
    const int s = exact_sign(filter::power_test4_value(a, b, c, d, e, f).det);
    count_exact(PredicateId::power_test4);
    if (s != 0 || !perturb) return static_cast<Sign>(s);
    count(PredicateId::power_test4, CounterKind::perturbed);
    const Point4* q[] = {&a.p, &b.p, &c.p, &d.p, &e.p, &f.p};
    return perturbed_small_integers(q, [](const Point4* const (&r)[5]) {
      return exact_sign(filter::orient4d_value(*r[0], *r[1], *r[2], *r[3], *r[4]).det);
    });
  }
  if (!perturb) {
    count_exact(PredicateId::power_test4);
    return exact::power_test4(a, b, c, d, e, f);
  }
  return exact_perturbed(PredicateId::power_test4, [&](bool* u) {
    return exact::power_test4_perturbed(a, b, c, d, e, f, u);
  });
}

}  // namespace detail

// ---- lower-dimensional 3D tests ----------------------------------------------------------------

Sign compare_lexicographic(const Point3& a, const Point3& b) { return lex(a, b, 3); }
Sign compare_lexicographic(const Point4& a, const Point4& b) { return lex(a, b, 4); }

Sign coplanar_orient(const Point3& p, const Point3& q, const Point3& r) {
  detail::count_call(PredicateId::coplanar_orient);
  for (const auto& pr : kProj2) {
    const Sign o = orient2d_proj(p, q, r, pr[0], pr[1]);
    if (o != Sign::ZERO) return o;
  }
  return Sign::ZERO;
}

Sign coplanar_orient(const Point3& p, const Point3& q, const Point3& r, const Point3& s) {
  detail::count_call(PredicateId::coplanar_orient);
  for (const auto& pr : kProj2) {
    const Sign o = orient2d_proj(p, q, r, pr[0], pr[1]);
    if (o != Sign::ZERO) return o * orient2d_proj(p, q, s, pr[0], pr[1]);
  }
  return Sign::ZERO;
}

// The exact stage of the coplanar tests: small integers first (exact_coplanar.h: closed forms in
// 64/128-bit integers, perturbation included; grids' hull facets), then GMP. Both count as exact.

Sign coplanar_side_of_bounded_circle(const Point3& p, const Point3& q, const Point3& r,
                                     const Point3& s) {
  detail::count_call(PredicateId::coplanar_circle);
  if (const int f = flat3_filter(p, q, r, s); f != 0) return static_cast<Sign>(f);
  count_exact(PredicateId::coplanar_circle);
  Sign out = Sign::ZERO;
  if (bool u = false; exact::small::coplanar_circle(p, q, r, s, nullptr, false, out, u)) return out;
  return exact::coplanar_side_of_bounded_circle(p, q, r, s);
}

Sign coplanar_side_of_bounded_circle_perturbed(const Point3& p, const Point3& q, const Point3& r,
                                               const Point3& s) {
  detail::count_call(PredicateId::coplanar_circle);
  if (const int f = flat3_filter(p, q, r, s); f != 0) return static_cast<Sign>(f);
  return exact_perturbed(PredicateId::coplanar_circle, [&](bool* u) {
    Sign out = Sign::ZERO;
    if (exact::small::coplanar_circle(p, q, r, s, nullptr, true, out, *u)) return out;
    return exact::coplanar_side_of_bounded_circle_perturbed(p, q, r, s, u);
  });
}

Sign coplanar_power_test(const WeightedPoint3& p, const WeightedPoint3& q, const WeightedPoint3& r,
                         const WeightedPoint3& s) {
  detail::count_call(PredicateId::coplanar_power);
  if (const int f = flat3_power_filter(p, q, r, s); f != 0) return static_cast<Sign>(f);
  count_exact(PredicateId::coplanar_power);
  const double w[4] = {p.w, q.w, r.w, s.w};
  Sign out = Sign::ZERO;
  if (bool u = false; exact::small::coplanar_circle(p.p, q.p, r.p, s.p, w, false, out, u))
    return out;
  return exact::coplanar_power_test(p, q, r, s);
}

Sign coplanar_power_test_perturbed(const WeightedPoint3& p, const WeightedPoint3& q,
                                   const WeightedPoint3& r, const WeightedPoint3& s) {
  detail::count_call(PredicateId::coplanar_power);
  if (const int f = flat3_power_filter(p, q, r, s); f != 0) return static_cast<Sign>(f);
  return exact_perturbed(PredicateId::coplanar_power, [&](bool* u) {
    const double w[4] = {p.w, q.w, r.w, s.w};
    Sign out = Sign::ZERO;
    if (exact::small::coplanar_circle(p.p, q.p, r.p, s.p, w, true, out, *u)) return out;
    return exact::coplanar_power_test_perturbed(p, q, r, s, u);
  });
}

// ---- comparisons -------------------------------------------------------------------------------

Sign compare_squared_distance(const Point3& p, const Point3& q, const Point3& r) {
  detail::count_call(PredicateId::compare_distance);
  const int s = filter::compare_squared_distance(p, q, r);
  if (s != 0) return static_cast<Sign>(s);
  count_exact(PredicateId::compare_distance);
  return exact::compare_squared_distance(p, q, r);
}

Sign compare_power_distance(const Point3& p, const WeightedPoint3& q, const WeightedPoint3& r) {
  detail::count_call(PredicateId::compare_distance);
  const int s = filter::compare_power_distance(p, q, r);
  if (s != 0) return static_cast<Sign>(s);
  count_exact(PredicateId::compare_distance);
  return exact::compare_power_distance(p, q, r);
}

Sign side_of_diametric_sphere(const Point3& p, const Point3& q, const Point3& r, const Point3& t) {
  detail::count_call(PredicateId::diametric_sphere);
  if (const int f = filter::side_of_diametric_sphere(p, q, r, t); f != 0)
    return static_cast<Sign>(f);
  count_exact(PredicateId::diametric_sphere);
  return exact::side_of_diametric_sphere(p, q, r, t);
}

// ---- 4D lower-dimensional tests ----------------------------------------------------------------

Sign cohyperplanar_orient(const Point4& p, const Point4& q, const Point4& r, const Point4& s) {
  detail::count_call(PredicateId::cohyperplanar_orient);
  for (int drop : kDrop3) {
    const Sign o = orient3d_proj(p, q, r, s, drop);
    if (o != Sign::ZERO) return o;
  }
  return Sign::ZERO;
}

Sign cohyperplanar_side_of_bounded_sphere(const Point4& p, const Point4& q, const Point4& r,
                                          const Point4& s, const Point4& t) {
  detail::count_call(PredicateId::cohyperplanar_sphere);
  if (const int f = flat4_filter(p, q, r, s, t); f != 0) return static_cast<Sign>(f);
  count_exact(PredicateId::cohyperplanar_sphere);
  return exact::cohyperplanar_side_of_bounded_sphere(p, q, r, s, t);
}

Sign cohyperplanar_side_of_bounded_sphere_perturbed(const Point4& p, const Point4& q,
                                                    const Point4& r, const Point4& s,
                                                    const Point4& t) {
  detail::count_call(PredicateId::cohyperplanar_sphere);
  if (const int f = flat4_filter(p, q, r, s, t); f != 0) return static_cast<Sign>(f);
  return exact_perturbed(PredicateId::cohyperplanar_sphere, [&](bool* u) {
    return exact::cohyperplanar_side_of_bounded_sphere_perturbed(p, q, r, s, t, u);
  });
}

Sign cohyperplanar_power_test(const WeightedPoint4& p, const WeightedPoint4& q,
                              const WeightedPoint4& r, const WeightedPoint4& s,
                              const WeightedPoint4& t) {
  detail::count_call(PredicateId::cohyperplanar_power);
  if (const int f = flat4_power_filter(p, q, r, s, t); f != 0) return static_cast<Sign>(f);
  count_exact(PredicateId::cohyperplanar_power);
  return exact::cohyperplanar_power_test(p, q, r, s, t);
}

Sign cohyperplanar_power_test_perturbed(const WeightedPoint4& p, const WeightedPoint4& q,
                                        const WeightedPoint4& r, const WeightedPoint4& s,
                                        const WeightedPoint4& t) {
  detail::count_call(PredicateId::cohyperplanar_power);
  if (const int f = flat4_power_filter(p, q, r, s, t); f != 0) return static_cast<Sign>(f);
  return exact_perturbed(PredicateId::cohyperplanar_power, [&](bool* u) {
    return exact::cohyperplanar_power_test_perturbed(p, q, r, s, t, u);
  });
}

}  // namespace tessera::kernel
