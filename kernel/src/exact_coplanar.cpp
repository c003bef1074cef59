// SPDX-License-Identifier: MIT
// Exact stage 1b of the coplanar bounded-circle / power tests on small integers. Contract:
// exact_coplanar.h.
//
// What exact.cpp's flat_predicate computes (3D, rows 0..4 = p, q, r, a, s, a = p + n the
// unperturbed auxiliary apex, n = e1 x e2 with e1 = q - p, e2 = r - p, t = s - p):
//   o   = det[1 x_i]_{i=0..3} = det[e1; e2; n] = |n|^2            (> 0 unless p, q, r collinear)
//   Det = det[1 x_i l_i]_{i=0..4},  l_i = |x_i|^2 - w_i  (a: weight 0),
//   answer = -sign(Det) * o, or, when Det == 0 and perturbing, perturbed_result * o, where
//   perturbed_result walks the rows 0, 1, 2, 4 in decreasing lexicographic order of the points and
//   returns, for the first row i whose orientation o_i = det[1 x_j]_{j != i} is non-zero,
//   o_i if i is odd and -o_i if i is even (n = 5 rows).
//
// Closed forms, exact for s exactly coplanar with p, q, r (checked first: n . t == 0):
// * Det is unchanged by translating every point by -p (the lift column changes by a combination
//   of the 1 and x columns) and by subtracting w_p from every lift (a multiple of the 1 column).
//   Then row 0 is (1, 0, 0) and Det = det of the 4x4 rows (e1, l1), (e2, l2), (n, l_a), (t, l_t)
//   with l_1 = |e1|^2 - (w_q - w_p), l_2 = |e2|^2 - (w_r - w_p), l_t = |t|^2 - (w_s - w_p).
//   t = alpha e1 + beta e2 with alpha = n.(t x e2) / |n|^2, beta = n.(e1 x t) / |n|^2 (cross t
//   and e1 with e2 resp. e1 x t = beta n); the row operation row_t -= alpha row_1 + beta row_2
//   leaves (0, 0, 0, l_t - alpha l_1 - beta l_2), whose cofactor is det[e1; e2; n] = |n|^2, so
//       Det = l_t |n|^2 - l_1 n.(t x e2) - l_2 n.(e1 x t)        (l_a drops out).
// * o_4 = o = |n|^2 > 0: the query row, even, gives NEGATIVE.
//   o_1 = det over p, r, a, s = det[e2; n; t];    o_2 = det over p, q, a, s = det[e1; n; t];
//   o_0 = det over q, r, a, s = det[e2 - e1; n - e1; t - e1] = det[e2 - e1; n; t - e1]
//   (the part det[e2 - e1; e1; t - e1] vanishes: three vectors of the plane of e1, e2).
// Common scales (exact.cpp scales the coordinates by 2^-emin, weights by 2^-2emin) multiply
// every one of these homogeneous quantities by a positive power of two: the signs are the same.
//
// Widths, with B = kFlatBound = 2^19 and |e1|, |e2|, |t| <= B, |dw| <= B^2 component-wise:
//   n_k <= 2B^2 = 2^39, n.t <= 3 * 2^58, every cross component of t, e1, e2 <= 2^39 (int64);
//   |n|^2, n.(t x e2), n.(e1 x t) <= 3 * 2^78 (int128); l <= 3B^2 + B^2 = 2^40 (int64);
//   each product in Det <= 3 * 2^118, Det and its partial sums <= 9 * 2^118 < 2^122 (int128);
//   o_0: e2 - e1, t - e1 <= 2^20, (n x w)_k <= 2 * 2^59, the triple product < 3 * 2^80 (int128).
// No intermediate overflows, so every value is exact.
#include "exact_coplanar.h"

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>

namespace tessera::kernel::exact::small {
namespace {

__extension__ typedef __int128 i128;

/// An integer of magnitude <= 2^52 (NaN and infinities fail).
inline bool is_int(double v) {
  const double a = std::fabs(v);
  return a <= 0x1p52 && (a + 0x1p52) - 0x1p52 == a;
}

/// v - o as an int64 when both are integers (<= 2^52, so v - o is exact) and |v - o| <= bound.
inline bool diff(double v, double o, double bound, std::int64_t& out) {
  if (!is_int(v)) return false;
  const double d = v - o;
  if (!(std::fabs(d) <= bound)) return false;
  out = std::int64_t(d);
  return true;
}

struct V3 {
  std::int64_t x, y, z;
};
inline V3 sub(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
/// Components <= 2^39 for inputs <= 2^19 (and <= 2^60 for 2^39 x 2^20).
inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline i128 dot(const V3& a, const V3& b) {
  return i128(a.x) * b.x + i128(a.y) * b.y + i128(a.z) * b.z;
}
inline int sign_of(i128 v) { return (v > 0) - (v < 0); }

/// a lexicographically greater than b.
inline bool lex_greater(const Point3& a, const Point3& b) {
  if (a.x != b.x) return a.x > b.x;
  if (a.y != b.y) return a.y > b.y;
  return a.z > b.z;
}

/// Exponent of the lowest set bit of a finite non-zero double (|d| = odd * 2^e), from its bits.
inline int low_exponent(double d) {
  const auto bits = std::bit_cast<std::uint64_t>(d);
  const int be = int((bits >> 52) & 0x7ff);
  std::uint64_t m = bits & ((std::uint64_t(1) << 52) - 1);
  if (be != 0) m |= std::uint64_t(1) << 52;
  return (be == 0 ? -1074 : be - 1075) + std::countr_zero(m);
}

bool integer_stage(const Point3& p, const Point3& q, const Point3& r, const Point3& s,
                   const double* w, bool perturb, Sign& out, bool& perturbed);

}  // namespace

bool coplanar_circle(const Point3& p, const Point3& q, const Point3& r, const Point3& s,
                     const double* w, bool perturb, Sign& out, bool& perturbed) {
  if (integer_stage(p, q, r, s, w, perturb, out, perturbed)) return true;
  // Dyadic input (e.g. a grid of spacing 2^-k): scale every coordinate by 2^-emin and every
  // weight by 2^-2emin, emin the lowest exponent of exact.cpp's Scale, so that all become
  // integers (exactly: scaling by a power of two is exact while the result is a finite integer,
  // which the integer stage checks). Every quantity of the stage is homogeneous (coordinates of
  // degree 1, weights of degree 2) and the lexicographic order is kept, so the signs are equal.
  const Point3* pts[4] = {&p, &q, &r, &s};
  int emin = INT_MAX;
  for (const Point3* x : pts)
    for (int k = 0; k < 3; ++k) {
      const double v = (*x)[std::size_t(k)];
      if (!std::isfinite(v)) return false;
      if (v != 0) emin = std::min(emin, low_exponent(v));
    }
  if (w != nullptr)
    for (int i = 0; i < 4; ++i) {
      if (!std::isfinite(w[i])) return false;
      if (w[i] != 0) {
        const int e = low_exponent(w[i]);
        emin = std::min(emin, e >= 0 ? e / 2 : -((1 - e) / 2));  // floor(e / 2)
      }
    }
  if (emin == INT_MAX || emin == 0) return false;  // all zero, or already integers (refused)
  Point3 sc[4];
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) sc[i][std::size_t(k)] = std::ldexp((*pts[i])[std::size_t(k)], -emin);
  double sw[4];
  if (w != nullptr)
    for (int i = 0; i < 4; ++i) sw[i] = std::ldexp(w[i], -2 * emin);
  return integer_stage(sc[0], sc[1], sc[2], sc[3], w != nullptr ? sw : nullptr, perturb, out,
                       perturbed);
}

namespace {

bool integer_stage(const Point3& p, const Point3& q, const Point3& r, const Point3& s,
                     const double* w, bool perturb, Sign& out, bool& perturbed) {
  for (int k = 0; k < 3; ++k)
    if (!is_int(p[std::size_t(k)])) return false;
  const Point3* pts[3] = {&q, &r, &s};
  V3 e[3];
  for (int i = 0; i < 3; ++i) {
    std::int64_t c[3];
    for (int k = 0; k < 3; ++k)
      if (!diff((*pts[i])[std::size_t(k)], p[std::size_t(k)], kFlatBound, c[k])) return false;
    e[i] = {c[0], c[1], c[2]};
  }
  std::int64_t dw[3] = {0, 0, 0};
  if (w != nullptr) {
    if (!is_int(w[0])) return false;
    for (int i = 0; i < 3; ++i)
      if (!diff(w[i + 1], w[0], kFlatBound * kFlatBound, dw[i])) return false;
  }
  const V3 &e1 = e[0], &e2 = e[1], &t = e[2];
  const V3 n = cross(e1, e2);
  perturbed = false;
  if (n.x == 0 && n.y == 0 && n.z == 0) {  // collinear p, q, r: exact.cpp's o == 0
    out = Sign::ZERO;
    return true;
  }
  if (dot(n, t) != 0) return false;  // s off the plane: the closed forms do not apply
  const i128 nn = dot(n, n);
  auto lift = [](const V3& v, std::int64_t d) { return v.x * v.x + v.y * v.y + v.z * v.z - d; };
  const std::int64_t l1 = lift(e1, dw[0]), l2 = lift(e2, dw[1]), lt = lift(t, dw[2]);
  const i128 det = i128(lt) * nn - i128(l1) * dot(n, cross(t, e2)) - i128(l2) * dot(n, cross(e1, t));
  if (det != 0 || !perturb) {
    out = static_cast<Sign>(-sign_of(det));
    return true;
  }
  perturbed = true;
  // Rows 0 (p), 1 (q), 2 (r), 3 (s, exact.cpp's row 4) in decreasing lexicographic order, ties
  // (duplicates, a violated precondition) in row order as exact.cpp's stable_sort.
  const Point3* key[4] = {&p, &q, &r, &s};
  int idx[4] = {0, 1, 2, 3};
  for (int i = 1; i < 4; ++i)
    for (int j = i; j > 0 && lex_greater(*key[idx[j]], *key[idx[j - 1]]); --j) {
      const int x = idx[j];
      idx[j] = idx[j - 1];
      idx[j - 1] = x;
    }
  for (const int i : idx) {
    int o = 0;
    switch (i) {
      case 0: o = -sign_of(dot(sub(e2, e1), cross(n, sub(t, e1)))); break;
      case 1: o = sign_of(dot(e2, cross(n, t))); break;
      case 2: o = -sign_of(dot(e1, cross(n, t))); break;
      default: out = Sign::NEGATIVE; return true;
    }
    if (o != 0) {
      out = static_cast<Sign>(o);
      return true;
    }
  }
  out = Sign::ZERO;  // not reached: the query row always decides
  return true;
}

}  // namespace

}  // namespace tessera::kernel::exact::small
