// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Private to constructions*.cpp: the closed forms of constructions.h written once, generic in
/// the number type, instantiated with `Vp` (double value + permanent + rounding depth, for the
/// floating-point stage) and with `Int` (GMP integers, for the exact stage). Every formula
/// returns a numerator and a denominator with x = num / (2 den).

#include <algorithm>
#include <cmath>

#include <gmp.h>

namespace tessera::kernel::detail {

/// The double stage relies on full inlining of the formulas (no calls per operation).
#define TESSERA_FORMULA_INLINE [[gnu::always_inline]] inline

/// A double evaluated together with its permanent p (the same expression with every leaf and
/// every operation replaced by its absolute value / by +) and its depth d (the largest number
/// of roundings on a path from a leaf to this value, leaf rounding included). If every leaf is
/// its exact value times (1 + theta), |theta| <= u, then |v - exact| <= gamma_d * P where P is
/// the permanent of the exact leaves (Higham, "Accuracy and Stability of Numerical Algorithms",
/// 2nd ed., Lemma 3.1 and section 3.1), and P <= p / (1 - u)^d, so
/// |v - exact| <= (d + 1) u p for d u < 1/100. Depths are data-independent, so after inlining
/// the compiler folds them to constants. (A running error bound, Higham section 3.3, was tried:
/// it is 1.5x looser on these formulas.)
struct Vp {
  double v = 0, p = 0;
  int d = 0;
};
/// A leaf that is a rounded value (depth 1).
TESSERA_FORMULA_INLINE Vp rounded_leaf(double x) { return {x, std::fabs(x), 1}; }
/// A leaf that is exact (depth 0).
TESSERA_FORMULA_INLINE Vp exact_leaf(double x) { return {x, std::fabs(x), 0}; }
TESSERA_FORMULA_INLINE Vp operator+(const Vp& a, const Vp& b) { return {a.v + b.v, a.p + b.p, std::max(a.d, b.d) + 1}; }
TESSERA_FORMULA_INLINE Vp operator-(const Vp& a, const Vp& b) { return {a.v - b.v, a.p + b.p, std::max(a.d, b.d) + 1}; }
TESSERA_FORMULA_INLINE Vp operator*(const Vp& a, const Vp& b) { return {a.v * b.v, a.p * b.p, std::max(a.d, b.d) + 1}; }
/// Rigorous absolute error bound of a.v (see Vp), plus 2^-1000 to cover underflow (inputs are
/// scaled to magnitude ~1, an underflow costs at most 2^-1074 absolute).
TESSERA_FORMULA_INLINE double error_bound(const Vp& a) {
  constexpr double u = 0x1p-53;
  return double(a.d + 1) * u * a.p + 0x1p-1000;
}

/// A GMP integer with value semantics (only what the formulas need).
class Int {
 public:
  Int() { mpz_init(z_); }
  explicit Int(long v) { mpz_init_set_si(z_, v); }
  Int(const Int& o) { mpz_init_set(z_, o.z_); }
  Int(Int&& o) noexcept {
    mpz_init(z_);
    mpz_swap(z_, o.z_);
  }
  Int& operator=(const Int& o) {
    mpz_set(z_, o.z_);
    return *this;
  }
  Int& operator=(Int&& o) noexcept {
    mpz_swap(z_, o.z_);
    return *this;
  }
  ~Int() { mpz_clear(z_); }
  mpz_ptr get() { return z_; }
  mpz_srcptr get() const { return z_; }
  int sign() const { return mpz_sgn(z_); }
  friend Int operator+(const Int& a, const Int& b) {
    Int r;
    mpz_add(r.z_, a.z_, b.z_);
    return r;
  }
  friend Int operator-(const Int& a, const Int& b) {
    Int r;
    mpz_sub(r.z_, a.z_, b.z_);
    return r;
  }
  friend Int operator*(const Int& a, const Int& b) {
    Int r;
    mpz_mul(r.z_, a.z_, b.z_);
    return r;
  }

 private:
  mpz_t z_;
};

template <class T>
struct V3 {
  T x, y, z;
};
template <class T>
TESSERA_FORMULA_INLINE V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
TESSERA_FORMULA_INLINE T dot(const V3<T>& a, const V3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
TESSERA_FORMULA_INLINE V3<T> scale(const T& s, const V3<T>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T>
TESSERA_FORMULA_INLINE V3<T> add(const V3<T>& a, const V3<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}

/// ri = |di|^2 - Wi (Wi = wi - w0); unweighted when `W` is null.
template <class T>
TESSERA_FORMULA_INLINE T lifted(const V3<T>& d, const T* W) {
  return W ? dot(d, d) - *W : dot(d, d);
}

/// Triangle p0, p0 + d1, p0 + d2: x = (r1 (d2 x n) + r2 (n x d1)) / (2 |n|^2), n = d1 x d2.
template <class T>
TESSERA_FORMULA_INLINE void triangle_formula(const V3<T>& d1, const V3<T>& d2, const T* W1, const T* W2, V3<T>& num,
                      T& den) {
  const V3<T> n = cross(d1, d2);
  num = add(scale(lifted(d1, W1), cross(d2, n)), scale(lifted(d2, W2), cross(n, d1)));
  den = dot(n, n);
}

/// Tetrahedron: x = (r1 (d2 x d3) + r2 (d3 x d1) + r3 (d1 x d2)) / (2 det[d1; d2; d3]).
template <class T>
TESSERA_FORMULA_INLINE void tet_formula(const V3<T>& d1, const V3<T>& d2, const V3<T>& d3, const T* W1, const T* W2,
                 const T* W3, V3<T>& num, T& den) {
  const V3<T> c23 = cross(d2, d3);
  num = add(add(scale(lifted(d1, W1), c23), scale(lifted(d2, W2), cross(d3, d1))),
            scale(lifted(d3, W3), cross(d1, d2)));
  den = dot(d1, c23);
}

/// det of the 4x4 matrix m[row][col], by Laplace expansion on the first two columns.
template <class T>
TESSERA_FORMULA_INLINE T det4(const T m[4][4]) {
  auto minor01 = [&](int i, int j) { return m[i][0] * m[j][1] - m[j][0] * m[i][1]; };
  auto minor23 = [&](int i, int j) { return m[i][2] * m[j][3] - m[j][2] * m[i][3]; };
  return ((minor01(0, 1) * minor23(2, 3) - minor01(0, 2) * minor23(1, 3)) +
          (minor01(0, 3) * minor23(1, 2) + minor01(1, 2) * minor23(0, 3))) +
         (minor01(2, 3) * minor23(0, 1) - minor01(1, 3) * minor23(0, 2));
}

/// 4-simplex: x_j = det(D with column j := r) / (2 det D), rows of D are d1..d4.
template <class T>
TESSERA_FORMULA_INLINE void simplex4_formula(const T d[4][4], const T* W /* 4 or null */, T num[4], T& den) {
  T r[4];
  for (int i = 0; i < 4; ++i) {
    T s = (d[i][0] * d[i][0] + d[i][1] * d[i][1]) + (d[i][2] * d[i][2] + d[i][3] * d[i][3]);
    r[i] = W ? s - W[i] : s;
  }
  den = det4(d);
  for (int j = 0; j < 4; ++j) {
    T m[4][4];
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 4; ++k) m[i][k] = (k == j) ? r[i] : d[i][k];
    num[j] = det4(m);
  }
}

/// Line o + t dir, bisector of p, q, with e = q - p, g = q - o, f = p - o:
/// t = (|g|^2 - |f|^2) / (2 e . dir).
template <class T>
TESSERA_FORMULA_INLINE void bisector_formula(const V3<T>& e, const V3<T>& g, const V3<T>& f, const V3<T>& dir, T& num,
                      T& den) {
  num = dot(g, g) - dot(f, f);
  den = dot(e, dir);
}

}  // namespace tessera::kernel::detail
