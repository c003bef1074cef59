// SPDX-License-Identifier: MIT
// Public predicates: the out-of-line ones, and the cold paths of the inline ones (predicates.h).
#include "tessera/kernel/predicates.h"

#include "tessera/common/error.h"

#include <cmath>
#include <string>

namespace tessera::kernel {
namespace {

using detail::CounterKind;
using detail::count;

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
// edges (so that p + s n' does not round back onto p). Any apex strictly on the positive side of the
// flat gives the exact answer for a query in the flat; orient(..., a') certifies that side.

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

}  // namespace

// ---- cold paths of the inline predicates -------------------------------------------------------

namespace detail {

Sign orient3d_slow(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  count_exact(PredicateId::orient3d);
  return exact::orient3d(a, b, c, d);
}

Sign insphere_slow(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                   const Point3& e, bool perturb) {
  if (!perturb) {
    count_exact(PredicateId::insphere);
    return exact::insphere(a, b, c, d, e);
  }
  return exact_perturbed(PredicateId::insphere,
                         [&](bool* u) { return exact::insphere_perturbed(a, b, c, d, e, u); });
}

Sign power_test3_slow(const WeightedPoint3& a, const WeightedPoint3& b, const WeightedPoint3& c,
                      const WeightedPoint3& d, const WeightedPoint3& e, bool perturb) {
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
  return exact::orient4d(a, b, c, d, e);
}

Sign insphere4_slow(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                    const Point4& e, const Point4& f, bool perturb) {
  if (!perturb) {
    count_exact(PredicateId::insphere4);
    return exact::insphere4(a, b, c, d, e, f);
  }
  return exact_perturbed(PredicateId::insphere4, [&](bool* u) {
    return exact::insphere4_perturbed(a, b, c, d, e, f, u);
  });
}

Sign power_test4_slow(const WeightedPoint4& a, const WeightedPoint4& b, const WeightedPoint4& c,
                      const WeightedPoint4& d, const WeightedPoint4& e, const WeightedPoint4& f,
                      bool perturb) {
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

Sign coplanar_side_of_bounded_circle(const Point3& p, const Point3& q, const Point3& r,
                                     const Point3& s) {
  detail::count_call(PredicateId::coplanar_circle);
  if (const int f = flat3_filter(p, q, r, s); f != 0) return static_cast<Sign>(f);
  count_exact(PredicateId::coplanar_circle);
  return exact::coplanar_side_of_bounded_circle(p, q, r, s);
}

Sign coplanar_side_of_bounded_circle_perturbed(const Point3& p, const Point3& q, const Point3& r,
                                               const Point3& s) {
  detail::count_call(PredicateId::coplanar_circle);
  if (const int f = flat3_filter(p, q, r, s); f != 0) return static_cast<Sign>(f);
  return exact_perturbed(PredicateId::coplanar_circle, [&](bool* u) {
    return exact::coplanar_side_of_bounded_circle_perturbed(p, q, r, s, u);
  });
}

Sign coplanar_power_test(const WeightedPoint3& p, const WeightedPoint3& q,
                         const WeightedPoint3& r, const WeightedPoint3& s) {
  detail::count_call(PredicateId::coplanar_power);
  if (const int f = flat3_power_filter(p, q, r, s); f != 0) return static_cast<Sign>(f);
  count_exact(PredicateId::coplanar_power);
  return exact::coplanar_power_test(p, q, r, s);
}

Sign coplanar_power_test_perturbed(const WeightedPoint3& p, const WeightedPoint3& q,
                                   const WeightedPoint3& r, const WeightedPoint3& s) {
  detail::count_call(PredicateId::coplanar_power);
  if (const int f = flat3_power_filter(p, q, r, s); f != 0) return static_cast<Sign>(f);
  return exact_perturbed(PredicateId::coplanar_power, [&](bool* u) {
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

Sign side_of_diametric_sphere(const Point3& p, const Point3& q, const Point3& r,
                              const Point3& t) {
  detail::count_call(PredicateId::diametric_sphere);
  if (const int f = filter::side_of_diametric_sphere(p, q, r, t); f != 0) return static_cast<Sign>(f);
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
