// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Independent brute-force exact reference for every predicate of predicates.h (and the exact
/// solutions the construction tests compare against), with GMP rationals (mpq_t).
///
/// Written from the *documentation* of predicates.h, not from its implementation: each
/// predicate is the sign of a determinant built straight from its definition (e.g. insphere is
/// the 5x5 lifted determinant with rows (p, |p|^2, 1), the power tests lift |p|^2 - w), evaluated
/// by exact Gaussian elimination over the rationals. Doubles are dyadic rationals, so mpq_set_d
/// is exact and so is everything after it. Slow (microseconds to a millisecond per call) and
/// simple on purpose.
///
/// Perturbation (predicates.h: Devillers-Teillaud, CGAL's scheme, lexicographic order): the
/// lifted coordinate of the i-th point in increasing lexicographic order is raised by
/// eps^(n - i) (the lexicographically largest point gets the dominant eps^1). The perturbed
/// determinant is linear in the lifted column, det(eps) = det + sum_i eps^(n-i) C_i with C_i
/// the cofactor of the lifted entry of point i; its sign for infinitesimal eps is the sign of
/// the first non-zero of det, C_(largest), C_(second largest), ... . The lower-dimensional
/// (coplanar / cohyperplanar) tests are the full-dimensional ones with an auxiliary point
/// t = c + n off the flat (c the orthocenter of the flat simplex, n a normal), weighted so that
/// the orthosphere of simplex + t meets the flat in the simplex's orthocircle; t is never
/// perturbed (its cofactor is never reached since the flat simplex is not degenerate).

#include <gmp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>
#include <cstdint>
#include <utility>
#include <vector>

#include "tessera/kernel/point.h"
#include "tessera/kernel/sign.h"

namespace tessera::test {

/// A GMP rational with value semantics.
class Q {
 public:
  Q() { mpq_init(q_); }
  Q(double d) {  // NOLINT: implicit on purpose, exact for every finite double
    mpq_init(q_);
    mpq_set_d(q_, d);
  }
  Q(const Q& o) {
    mpq_init(q_);
    mpq_set(q_, o.q_);
  }
  Q(Q&& o) noexcept {
    mpq_init(q_);
    mpq_swap(q_, o.q_);
  }
  Q& operator=(const Q& o) {
    mpq_set(q_, o.q_);
    return *this;
  }
  Q& operator=(Q&& o) noexcept {
    mpq_swap(q_, o.q_);
    return *this;
  }
  ~Q() { mpq_clear(q_); }
  mpq_srcptr get() const { return q_; }
  mpq_ptr get() { return q_; }
  int sgn() const { return mpq_sgn(q_); }
  bool is_zero() const { return mpq_sgn(q_) == 0; }
  /// Nearest-ish double (mpq_get_d truncates; fine for measuring errors).
  double to_double() const { return mpq_get_d(q_); }
  friend Q operator+(const Q& a, const Q& b) { Q r; mpq_add(r.q_, a.q_, b.q_); return r; }
  friend Q operator-(const Q& a, const Q& b) { Q r; mpq_sub(r.q_, a.q_, b.q_); return r; }
  friend Q operator*(const Q& a, const Q& b) { Q r; mpq_mul(r.q_, a.q_, b.q_); return r; }
  friend Q operator/(const Q& a, const Q& b) { Q r; mpq_div(r.q_, a.q_, b.q_); return r; }
  friend Q operator-(const Q& a) { Q r; mpq_neg(r.q_, a.q_); return r; }
  friend bool operator==(const Q& a, const Q& b) { return mpq_equal(a.q_, b.q_) != 0; }
  friend bool operator<(const Q& a, const Q& b) { return mpq_cmp(a.q_, b.q_) < 0; }

 private:
  mpq_t q_;
};

using QMatrix = std::vector<std::vector<Q>>;
using QVec = std::vector<Q>;

inline Sign sign_of_int(int s) { return s > 0 ? Sign::POSITIVE : (s < 0 ? Sign::NEGATIVE : Sign::ZERO); }

/// Exact determinant by Gaussian elimination (any non-zero pivot; swaps flip the sign).
inline Q det(QMatrix m) {
  const std::size_t n = m.size();
  Q d(1.0);
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t piv = k;
    while (piv < n && m[piv][k].is_zero()) ++piv;
    if (piv == n) return Q(0.0);
    if (piv != k) {
      std::swap(m[piv], m[k]);
      d = -d;
    }
    d = d * m[k][k];
    for (std::size_t i = k + 1; i < n; ++i) {
      if (m[i][k].is_zero()) continue;
      const Q f = m[i][k] / m[k][k];
      for (std::size_t j = k; j < n; ++j) m[i][j] = m[i][j] - f * m[k][j];
    }
  }
  return d;
}

/// Solves A x = b exactly (A square); returns false if A is singular.
inline bool solve(QMatrix a, QVec b, QVec& x) {
  const std::size_t n = a.size();
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t piv = k;
    while (piv < n && a[piv][k].is_zero()) ++piv;
    if (piv == n) return false;
    std::swap(a[piv], a[k]);
    std::swap(b[piv], b[k]);
    for (std::size_t i = 0; i < n; ++i) {
      if (i == k || a[i][k].is_zero()) continue;
      const Q f = a[i][k] / a[k][k];
      for (std::size_t j = k; j < n; ++j) a[i][j] = a[i][j] - f * a[k][j];
      b[i] = b[i] - f * b[k];
    }
  }
  x.assign(n, Q());
  for (std::size_t k = 0; k < n; ++k) x[k] = b[k] / a[k][k];
  return true;
}

/// A point of R^n with rational coordinates and a rational weight.
struct QPoint {
  QVec x;
  Q w;
};
inline QPoint qpoint(const Point3& p, double w = 0) { return {{Q(p.x), Q(p.y), Q(p.z)}, Q(w)}; }
inline QPoint qpoint(const Point4& p, double w = 0) { return {{Q(p[0]), Q(p[1]), Q(p[2]), Q(p[3])}, Q(w)}; }
inline QPoint qpoint(const WeightedPoint3& p) { return qpoint(p.p, p.w); }
inline QPoint qpoint(const WeightedPoint4& p) { return qpoint(p.p, p.w); }

inline Q qdot(const QVec& a, const QVec& b) {
  Q s;
  for (std::size_t i = 0; i < a.size(); ++i) s = s + a[i] * b[i];
  return s;
}
inline QVec qsub(const QVec& a, const QVec& b) {
  QVec r(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) r[i] = a[i] - b[i];
  return r;
}
/// Lifted coordinate |x|^2 - w.
inline Q lift(const QPoint& p) { return qdot(p.x, p.x) - p.w; }

/// sign det[p1 - p0; ...; pn - p0] (n = dimension, n + 1 points).
inline Sign ref_orient(const std::vector<QPoint>& p) {
  QMatrix m;
  for (std::size_t i = 1; i < p.size(); ++i) m.push_back(qsub(p[i].x, p[0].x));
  return sign_of_int(det(m).sgn());
}

/// Full lifted matrix, rows (x_i, |x_i|^2 - w_i, 1), n + 2 points of R^n.
inline QMatrix lifted_matrix(const std::vector<QPoint>& p) {
  QMatrix m;
  for (const QPoint& q : p) {
    QVec row = q.x;
    row.push_back(lift(q));
    row.push_back(Q(1.0));
    m.push_back(std::move(row));
  }
  return m;
}

/// (-1)^n: insphere / power test = (-1)^n sign det(lifted_matrix) in R^n (derivation: subtract
/// row 0 and expand along the last column: det = (-1)^(n+1) det[(p_i - p_0, L_i - L_0)], and
/// the translated determinant is negative for a point inside a positively oriented sphere).
inline int lifted_sign_factor(std::size_t n) { return (n % 2 == 0) ? 1 : -1; }

/// Unperturbed power test (all weights zero: insphere) of p.back() against p[0..n].
inline Sign ref_power_test(const std::vector<QPoint>& p) {
  const std::size_t n = p[0].x.size();
  return sign_of_int(lifted_sign_factor(n) * det(lifted_matrix(p)).sgn());
}

/// Lexicographic comparison of coordinates (sign of a - b).
inline int lex_compare(const QPoint& a, const QPoint& b) {
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    if (a.x[i] < b.x[i]) return -1;
    if (b.x[i] < a.x[i]) return 1;
  }
  return 0;
}

/// Perturbed power test by the eps-expansion described at the top. `perturbable[i]` false for
/// auxiliary points (never perturbed). Precondition: perturbed points pairwise distinct.
inline Sign ref_power_test_perturbed(const std::vector<QPoint>& p,
                                     std::vector<bool> perturbable = {}) {
  const std::size_t n = p[0].x.size();
  if (perturbable.empty()) perturbable.assign(p.size(), true);
  const QMatrix m = lifted_matrix(p);
  const int f = lifted_sign_factor(n);
  const int s0 = det(m).sgn();
  if (s0 != 0) return sign_of_int(f * s0);
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (perturbable[i]) order.push_back(i);
  // Decreasing lexicographic order: the largest point's eps has the lowest exponent.
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return lex_compare(p[a], p[b]) > 0; });
  for (std::size_t i : order) {
    // Cofactor of entry (i, n) (the lifted column).
    QMatrix minor;
    for (std::size_t r = 0; r < p.size(); ++r) {
      if (r == i) continue;
      QVec row;
      for (std::size_t c = 0; c < n + 2; ++c)
        if (c != n) row.push_back(m[r][c]);
      minor.push_back(std::move(row));
    }
    const int cs = ((i + n) % 2 == 0 ? 1 : -1) * det(minor).sgn();
    if (cs != 0) return sign_of_int(f * cs);
  }
  return Sign::ZERO;  // only for coincident points (precondition violated)
}

/// Orthocenter c and weight W (|c - p0|^2 - w0) of the k-simplex p[0..k] of R^n, k <= n:
/// c = p0 + x with 2 (pi - p0) . x = |pi - p0|^2 - (wi - w0) and x in span(pi - p0); solved
/// in the basis x = sum_j l_j (pj - p0) (Gram system). Returns false if degenerate.
inline bool ref_orthocenter(const std::vector<QPoint>& p, QVec& c, Q& W) {
  const std::size_t k = p.size() - 1;
  std::vector<QVec> d;
  for (std::size_t i = 1; i <= k; ++i) d.push_back(qsub(p[i].x, p[0].x));
  QMatrix g(k, QVec(k));
  QVec rhs(k);
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = 0; j < k; ++j) g[i][j] = Q(2.0) * qdot(d[i], d[j]);
    rhs[i] = qdot(d[i], d[i]) - (p[i + 1].w - p[0].w);
  }
  QVec l;
  if (!solve(g, rhs, l)) return false;
  QVec x(p[0].x.size());
  for (std::size_t j = 0; j < k; ++j)
    for (std::size_t t = 0; t < x.size(); ++t) x[t] = x[t] + l[j] * d[j][t];
  c.assign(x.size(), Q());
  for (std::size_t t = 0; t < x.size(); ++t) c[t] = p[0].x[t] + x[t];
  W = qdot(x, x) - p[0].w;
  return true;
}

/// A normal of the affine hull of the (n-1)-simplex p[0..n-1] in R^n: the vector of signed
/// cofactors (generalised cross product of p_i - p_0).
inline QVec ref_normal(const std::vector<QPoint>& p) {
  const std::size_t n = p[0].x.size();
  std::vector<QVec> d;
  for (std::size_t i = 1; i < p.size(); ++i) d.push_back(qsub(p[i].x, p[0].x));
  QVec nrm(n);
  for (std::size_t j = 0; j < n; ++j) {
    QMatrix m;
    for (const QVec& r : d) {
      QVec row;
      for (std::size_t c = 0; c < n; ++c)
        if (c != j) row.push_back(r[c]);
      m.push_back(std::move(row));
    }
    nrm[j] = (j % 2 == 0 ? Q(1.0) : Q(-1.0)) * det(m);
  }
  return nrm;
}

/// Power test of s against the orthocircle/orthosphere of the flat simplex p[0..n-1] (in R^n,
/// s in the same flat): POSITIVE = s in conflict. `perturbed` uses the eps-expansion.
inline Sign ref_flat_power_test(const std::vector<QPoint>& p, const QPoint& s, bool perturbed) {
  QVec c;
  Q W;
  if (!ref_orthocenter(p, c, W)) return Sign::ZERO;
  const QVec nrm = ref_normal(p);
  QPoint t;
  t.x = c;
  for (std::size_t i = 0; i < c.size(); ++i) t.x[i] = c[i] + nrm[i];
  t.w = qdot(nrm, nrm) - W;  // |t - c|^2 - w_t = W: t orthogonal to the orthosphere
  std::vector<QPoint> simplex = p;
  simplex.push_back(t);
  const Sign o = ref_orient(simplex);
  simplex.push_back(s);
  std::vector<bool> pert(simplex.size(), true);
  pert[p.size()] = false;
  const Sign r = perturbed ? ref_power_test_perturbed(simplex, pert) : ref_power_test(simplex);
  return r * o;
}

// ---- the predicates of predicates.h, by name ------------------------------------------------

inline Sign ref_orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  return ref_orient({qpoint(a), qpoint(b), qpoint(c), qpoint(d)});
}
inline Sign ref_insphere(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                         const Point3& e) {
  return ref_power_test({qpoint(a), qpoint(b), qpoint(c), qpoint(d), qpoint(e)});
}
inline Sign ref_insphere_perturbed(const Point3& a, const Point3& b, const Point3& c,
                                   const Point3& d, const Point3& e) {
  return ref_power_test_perturbed({qpoint(a), qpoint(b), qpoint(c), qpoint(d), qpoint(e)});
}
inline Sign ref_power_test3(const WeightedPoint3& a, const WeightedPoint3& b,
                            const WeightedPoint3& c, const WeightedPoint3& d,
                            const WeightedPoint3& e) {
  return ref_power_test({qpoint(a), qpoint(b), qpoint(c), qpoint(d), qpoint(e)});
}
inline Sign ref_power_test3_perturbed(const WeightedPoint3& a, const WeightedPoint3& b,
                                      const WeightedPoint3& c, const WeightedPoint3& d,
                                      const WeightedPoint3& e) {
  return ref_power_test_perturbed({qpoint(a), qpoint(b), qpoint(c), qpoint(d), qpoint(e)});
}
inline Sign ref_compare_lexicographic(const Point3& a, const Point3& b) {
  return sign_of_int(lex_compare(qpoint(a), qpoint(b)));
}
inline Sign ref_compare_lexicographic(const Point4& a, const Point4& b) {
  return sign_of_int(lex_compare(qpoint(a), qpoint(b)));
}
/// CGAL's coplanar_orientation(p, q, r): the first non-zero 2D orientation of the projections
/// on the (x, y), (y, z), (x, z) planes. (predicates.h only promises coherence within a plane;
/// the tests check that property separately.)
inline Sign ref_coplanar_orient_cgal(const Point3& p, const Point3& q, const Point3& r) {
  const int planes[3][2] = {{0, 1}, {1, 2}, {0, 2}};
  for (const auto& pl : planes) {
    QMatrix m(2, QVec(2));
    m[0][0] = Q(q[pl[0]]) - Q(p[pl[0]]);
    m[0][1] = Q(q[pl[1]]) - Q(p[pl[1]]);
    m[1][0] = Q(r[pl[0]]) - Q(p[pl[0]]);
    m[1][1] = Q(r[pl[1]]) - Q(p[pl[1]]);
    const int s = det(m).sgn();
    if (s != 0) return sign_of_int(s);
  }
  return Sign::ZERO;
}
/// Orientation of p, q, r as seen from the normal `n` (sign of n . (q - p) x (r - p)).
inline Sign ref_orient_in_plane(const Point3& p, const Point3& q, const Point3& r,
                                const QVec& n) {
  const QPoint P = qpoint(p), Qp = qpoint(q), R = qpoint(r);
  QMatrix m{qsub(Qp.x, P.x), qsub(R.x, P.x), n};
  return sign_of_int(det(m).sgn());
}
inline Sign ref_coplanar_orient(const Point3& p, const Point3& q, const Point3& r,
                                const Point3& s) {
  const QPoint P = qpoint(p);
  const QVec u = qsub(qpoint(q).x, P.x), v = qsub(qpoint(r).x, P.x), w = qsub(qpoint(s).x, P.x);
  auto cr = [](const QVec& a, const QVec& b) {
    return QVec{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  return sign_of_int(qdot(cr(u, v), cr(u, w)).sgn());
}
inline Sign ref_coplanar_side_of_bounded_circle(const Point3& p, const Point3& q,
                                                const Point3& r, const Point3& s) {
  return ref_flat_power_test({qpoint(p), qpoint(q), qpoint(r)}, qpoint(s), false);
}
inline Sign ref_coplanar_side_of_bounded_circle_perturbed(const Point3& p, const Point3& q,
                                                          const Point3& r, const Point3& s) {
  return ref_flat_power_test({qpoint(p), qpoint(q), qpoint(r)}, qpoint(s), true);
}
inline Sign ref_coplanar_power_test(const WeightedPoint3& p, const WeightedPoint3& q,
                                    const WeightedPoint3& r, const WeightedPoint3& s) {
  return ref_flat_power_test({qpoint(p), qpoint(q), qpoint(r)}, qpoint(s), false);
}
inline Sign ref_coplanar_power_test_perturbed(const WeightedPoint3& p, const WeightedPoint3& q,
                                              const WeightedPoint3& r, const WeightedPoint3& s) {
  return ref_flat_power_test({qpoint(p), qpoint(q), qpoint(r)}, qpoint(s), true);
}
inline Sign ref_compare_squared_distance(const Point3& p, const Point3& q, const Point3& r) {
  const QPoint P = qpoint(p);
  const QVec u = qsub(qpoint(q).x, P.x), v = qsub(qpoint(r).x, P.x);
  return sign_of_int((qdot(u, u) - qdot(v, v)).sgn());
}
inline Sign ref_compare_power_distance(const Point3& p, const WeightedPoint3& q,
                                       const WeightedPoint3& r) {
  const QPoint P = qpoint(p), Qq = qpoint(q), R = qpoint(r);
  const QVec u = qsub(Qq.x, P.x), v = qsub(R.x, P.x);
  return sign_of_int(((qdot(u, u) - Qq.w) - (qdot(v, v) - R.w)).sgn());
}
/// POSITIVE if |t - c| < |p - c| with c the circumcenter of p, q, r (smallest sphere through
/// them); ZERO if p, q, r are collinear (precondition violated).
inline Sign ref_side_of_diametric_sphere(const Point3& p, const Point3& q, const Point3& r,
                                         const Point3& t) {
  QVec c;
  Q W;
  if (!ref_orthocenter({qpoint(p), qpoint(q), qpoint(r)}, c, W)) return Sign::ZERO;
  const QVec dt = qsub(qpoint(t).x, c);
  return sign_of_int((W - qdot(dt, dt)).sgn());
}

inline Sign ref_orient4d(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                         const Point4& e) {
  return ref_orient({qpoint(a), qpoint(b), qpoint(c), qpoint(d), qpoint(e)});
}
inline Sign ref_insphere4(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                          const Point4& e, const Point4& f) {
  return ref_power_test({qpoint(a), qpoint(b), qpoint(c), qpoint(d), qpoint(e), qpoint(f)});
}
inline Sign ref_insphere4_perturbed(const Point4& a, const Point4& b, const Point4& c,
                                    const Point4& d, const Point4& e, const Point4& f) {
  return ref_power_test_perturbed(
      {qpoint(a), qpoint(b), qpoint(c), qpoint(d), qpoint(e), qpoint(f)});
}
inline Sign ref_power_test4(const WeightedPoint4& a, const WeightedPoint4& b,
                            const WeightedPoint4& c, const WeightedPoint4& d,
                            const WeightedPoint4& e, const WeightedPoint4& f) {
  return ref_power_test({qpoint(a), qpoint(b), qpoint(c), qpoint(d), qpoint(e), qpoint(f)});
}
inline Sign ref_power_test4_perturbed(const WeightedPoint4& a, const WeightedPoint4& b,
                                      const WeightedPoint4& c, const WeightedPoint4& d,
                                      const WeightedPoint4& e, const WeightedPoint4& f) {
  return ref_power_test_perturbed(
      {qpoint(a), qpoint(b), qpoint(c), qpoint(d), qpoint(e), qpoint(f)});
}
/// Orientation of p, q, r, s in their 3-flat as seen from the normal `n` (sign det[q-p; r-p;
/// s-p; n]); ZERO iff coplanar (for n not in the flat).
inline Sign ref_orient_in_flat(const Point4& p, const Point4& q, const Point4& r,
                               const Point4& s, const QVec& n) {
  const QPoint P = qpoint(p);
  QMatrix m{qsub(qpoint(q).x, P.x), qsub(qpoint(r).x, P.x), qsub(qpoint(s).x, P.x), n};
  return sign_of_int(det(m).sgn());
}
inline Sign ref_cohyperplanar_side_of_bounded_sphere(const Point4& p, const Point4& q,
                                                     const Point4& r, const Point4& s,
                                                     const Point4& t) {
  return ref_flat_power_test({qpoint(p), qpoint(q), qpoint(r), qpoint(s)}, qpoint(t), false);
}
inline Sign ref_cohyperplanar_side_of_bounded_sphere_perturbed(const Point4& p, const Point4& q,
                                                               const Point4& r, const Point4& s,
                                                               const Point4& t) {
  return ref_flat_power_test({qpoint(p), qpoint(q), qpoint(r), qpoint(s)}, qpoint(t), true);
}
inline Sign ref_cohyperplanar_power_test(const WeightedPoint4& p, const WeightedPoint4& q,
                                         const WeightedPoint4& r, const WeightedPoint4& s,
                                         const WeightedPoint4& t) {
  return ref_flat_power_test({qpoint(p), qpoint(q), qpoint(r), qpoint(s)}, qpoint(t), false);
}
inline Sign ref_cohyperplanar_power_test_perturbed(const WeightedPoint4& p,
                                                   const WeightedPoint4& q,
                                                   const WeightedPoint4& r,
                                                   const WeightedPoint4& s,
                                                   const WeightedPoint4& t) {
  return ref_flat_power_test({qpoint(p), qpoint(q), qpoint(r), qpoint(s)}, qpoint(t), true);
}

// ---- helpers for error measurement ----------------------------------------------------------

/// ulp of the double nearest to |x| (x finite); ulp(0) = smallest subnormal.
inline double ulp_of(double x) {
  x = std::fabs(x);
  if (x == 0 || !std::isfinite(x)) return std::nextafter(0.0, 1.0);
  return std::nextafter(x, INFINITY) - x;
}

/// |computed - exact| measured in ulps of `scale` (a double, typically the rounded exact value).
inline double error_in_ulps(double computed, const Q& exact, double scale) {
  const Q diff = Q(computed) - exact;
  return std::fabs(diff.to_double()) / ulp_of(scale);
}

// ---- input generators (shared with tests/reference/test_predicates_cgal.cpp) --------------
//
// Random, integer grid, exactly degenerate (lattice points on planes, circles and spheres) and
// those nudged by one ulp, tiny and huge magnitudes.


/// Deterministic generator of test configurations.
class Gen {
 public:
  explicit Gen(std::uint64_t seed) : g_(seed) { build_lattices(); }

  std::mt19937_64& rng() { return g_; }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(g_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(g_); }
  bool coin() { return (g_() & 1) != 0; }

  /// A magnitude regime: 0 unit, 1 huge (1e150), 2 tiny (1e-150), 3 small cluster far away.
  int regime() { return integer(0, 3); }
  /// Maps a unit-scale coordinate to the regime chosen for a whole configuration.
  double in_regime(double x, int r, double offset) const {
    switch (r) {
      case 1: return x * 1e150;
      case 2: return x * 1e-150;
      case 3: return offset + x * 1e-6;
      default: return x;
    }
  }

  Point3 random3() { return {uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)}; }
  Point4 random4() { return {{uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)}}; }
  Point3 grid3(int k = 2) { return {double(integer(-k, k)), double(integer(-k, k)), double(integer(-k, k))}; }
  Point4 grid4(int k = 2) {
    return {{double(integer(-k, k)), double(integer(-k, k)), double(integer(-k, k)), double(integer(-k, k))}};
  }

  /// Moves x by k ulps (k may be negative).
  static double nudge(double x, int k) {
    for (int i = 0; i < std::abs(k); ++i) x = std::nextafter(x, k > 0 ? INFINITY : -INFINITY);
    return x;
  }
  /// Nudges one random coordinate of p by -1, 0 or +1 ulp.
  template <class P>
  void nudge_one(P& p, int dims) {
    const int j = integer(0, dims - 1);
    p[std::size_t(j)] = nudge(p[std::size_t(j)], integer(-1, 1));
  }

  /// A lattice point on the sphere |x|^2 = r2 (3D) from a precomputed list, in a random one of
  /// a few radii; all points of one call share radius index `ri`.
  const std::vector<Point3>& sphere3(int ri) const { return sph3_[std::size_t(ri)]; }
  const std::vector<Point4>& sphere4(int ri) const { return sph4_[std::size_t(ri)]; }
  /// Lattice points on the circle {x + y + z = 0, |x|^2 = r2}.
  const std::vector<Point3>& circle3(int ri) const { return circ3_[std::size_t(ri)]; }
  /// Lattice points on the 2-sphere {x + y + z + t = 0, |x|^2 = r2} of R^4.
  const std::vector<Point4>& flat_sphere4(int ri) const { return fsph4_[std::size_t(ri)]; }
  int sphere_count() const { return int(sph3_.size()); }

  template <class P>
  P pick(const std::vector<P>& v) {
    return v[std::size_t(integer(0, int(v.size()) - 1))];
  }

 private:
  void build_lattices() {
    const int r2s[] = {50, 98, 182, 194};
    for (int r2 : r2s) {
      std::vector<Point3> s3, c3;
      std::vector<Point4> s4, f4;
      const int m = int(std::sqrt(double(r2))) + 1;
      for (int x = -m; x <= m; ++x)
        for (int y = -m; y <= m; ++y)
          for (int z = -m; z <= m; ++z) {
            if (x * x + y * y + z * z == r2) {
              s3.push_back({double(x), double(y), double(z)});
              if (x + y + z == 0) c3.push_back({double(x), double(y), double(z)});
            }
            for (int t = -m; t <= m; ++t)
              if (x * x + y * y + z * z + t * t == r2) {
                s4.push_back({{double(x), double(y), double(z), double(t)}});
                if (x + y + z + t == 0) f4.push_back({{double(x), double(y), double(z), double(t)}});
              }
          }
      sph3_.push_back(s3);
      circ3_.push_back(c3);
      sph4_.push_back(s4);
      fsph4_.push_back(f4);
    }
  }

  std::mt19937_64 g_;
  std::vector<std::vector<Point3>> sph3_, circ3_;
  std::vector<std::vector<Point4>> sph4_, fsph4_;
};

}  // namespace tessera::test
