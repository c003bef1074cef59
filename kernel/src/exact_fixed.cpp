// SPDX-License-Identifier: MIT
// Exact stage 2a of orient3d / insphere / power_test3: fixed-width two's-complement integers on
// the stack, before GMP (exact.cpp). Contract: exact_fixed.h.
#include "exact_fixed.h"

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>

namespace tessera::kernel::exact::fixed {
namespace {

// ---- stage 2a: fixed-width integers (no allocation) for orient3d / insphere / power_test3 ------
//
// The exact stage of the 3D predicates mostly sees ordinary coordinates whose scaled integers
// (exact.cpp's Scale) differ by at most ~60-100 bits: nearly cospherical input (points rounded onto a
// sphere) sends most in-sphere tests here. GMP's mpz costs an allocation per intermediate and a
// Bareiss elimination with exact divisions (~4 us per insphere); the same determinant evaluated
// with the filter's cofactor formula on two's-complement integers of a few 64-bit limbs, on the
// stack, is exact and several times cheaper. It is used only when every translated difference is
// below 2^kFixedDiffBits in magnitude, which bounds every intermediate (see the widths below);
// otherwise the GMP path runs. A zero result is exact too; the perturbation of a zero in-sphere
// test then takes its orientations from orient3d here as well (exact.cpp, perturbed_fixed3).

__extension__ typedef unsigned __int128 u128;  // GCC/Clang extension (limb products)

/// Signed integer of N 64-bit limbs, two's complement, little-endian.
template <int N>
struct Fx {
  std::uint64_t w[N];
};

template <int N>
[[gnu::always_inline]] inline bool fx_negative(const Fx<N>& a) {
  return (a.w[N - 1] >> 63) != 0;
}
template <int N>
[[gnu::always_inline]] inline int fx_sign(const Fx<N>& a) {
  if (fx_negative(a)) return -1;
  for (int i = 0; i < N; ++i)
    if (a.w[i] != 0) return 1;
  return 0;
}
template <int N>
[[gnu::always_inline]] inline Fx<N> fx_add(const Fx<N>& a, const Fx<N>& b) {
  Fx<N> r;
  unsigned char c = 0;
  for (int i = 0; i < N; ++i) {
    const u128 t = (u128)a.w[i] + b.w[i] + c;
    r.w[i] = std::uint64_t(t);
    c = (unsigned char)(t >> 64);
  }
  return r;
}
template <int N>
[[gnu::always_inline]] inline Fx<N> fx_neg(const Fx<N>& a) {
  Fx<N> r;
  unsigned char c = 1;
  for (int i = 0; i < N; ++i) {
    const u128 t = (u128)(~a.w[i]) + c;
    r.w[i] = std::uint64_t(t);
    c = (unsigned char)(t >> 64);
  }
  return r;
}
template <int N>
[[gnu::always_inline]] inline Fx<N> fx_sub(const Fx<N>& a, const Fx<N>& b) {
  return fx_add(a, fx_neg(b));
}
/// Full signed product (N + M limbs; exact since |a| < 2^(64N-1), |b| < 2^(64M-1)).
template <int N, int M>
[[gnu::always_inline]] inline Fx<N + M> fx_mul(const Fx<N>& a, const Fx<M>& b) {
  const bool na = fx_negative(a), nb = fx_negative(b);
  const Fx<N> ua = na ? fx_neg(a) : a;
  const Fx<M> ub = nb ? fx_neg(b) : b;
  Fx<N + M> r{};
  for (int i = 0; i < N; ++i) {
    std::uint64_t carry = 0;
    for (int j = 0; j < M; ++j) {
      const u128 t =
          (u128)ua.w[i] * ub.w[j] + r.w[i + j] + carry;
      r.w[i + j] = std::uint64_t(t);
      carry = std::uint64_t(t >> 64);
    }
    r.w[i + M] = carry;
  }
  return na != nb ? fx_neg(r) : r;
}
/// Sign-extends (or, when K < N, truncates: the caller knows the value fits) to K limbs.
template <int K, int N>
[[gnu::always_inline]] inline Fx<K> fx_resize(const Fx<N>& a) {
  Fx<K> r;
  const std::uint64_t ext = fx_negative(a) ? ~std::uint64_t(0) : 0;
  for (int i = 0; i < K; ++i) r.w[i] = i < N ? a.w[i] : ext;
  return r;
}

/// |d| = m 2^e with m odd (d finite, non-zero), from the bits (no libm).
struct Dyadic {
  std::uint64_t m;
  int e;
  bool neg;
};
Dyadic dyadic(double d) {
  const auto bits = std::bit_cast<std::uint64_t>(d);
  const int be = int((bits >> 52) & 0x7ff);
  std::uint64_t m = bits & ((std::uint64_t(1) << 52) - 1);
  int e;
  if (be == 0) {
    e = -1074;
  } else {
    m |= std::uint64_t(1) << 52;
    e = be - 1075;
  }
  const int tz = std::countr_zero(m);
  return Dyadic{m >> tz, e + tz, (bits >> 63) != 0};
}

/// Translated differences a_i - o must be below 2^kFixedDiffBits: then the 2x2 minors are below
/// 2^201 (4 limbs), the 3x3 minors below 2^303 (6 limbs), the lifts below 2^202 (4 limbs), the
/// in-sphere terms below 2^505 and the determinant below 2^507 (10 limbs; signed capacity 2^639).
/// Power test: weight differences below 2^201 as well (lift below 2^203).
constexpr int kFixedDiffBits = 100;
/// Scaled coordinates must fit 3 limbs (190 bits) before subtracting.
constexpr int kFixedCoordBits = 189;

/// Loads k points (and optional weights) as integers scaled by a common power of two and
/// translated by point `origin`: out[i][0..2] = scaled (p_i - p_origin), wd[i] = scaled
/// (w_i - w_origin). False when a value is out of the ranges above (or not finite).
template <int K>
bool fixed_load(const Point3* const* p, const double* const* w, int origin, Fx<2> (&out)[K][3],
                Fx<4>* wd) {
  Dyadic c[K][3];
  Dyadic wt[K];
  int emin = INT_MAX;
  for (int i = 0; i < K; ++i) {
    for (int k = 0; k < 3; ++k) {
      const double v = (&p[i]->x)[k];
      if (!std::isfinite(v)) return false;
      if (v == 0) {
        c[i][k] = Dyadic{0, 0, false};
        continue;
      }
      c[i][k] = dyadic(v);
      emin = std::min(emin, c[i][k].e);
    }
    if (w != nullptr) {
      const double v = *w[i];
      if (!std::isfinite(v)) return false;
      if (v == 0) {
        wt[i] = Dyadic{0, 0, false};
        continue;
      }
      wt[i] = dyadic(v);
      emin = std::min(emin, floor_half(wt[i].e));
    }
  }
  if (emin == INT_MAX) emin = 0;
  // value = m << s with s = e - mult * emin >= 0; bit length 64 - clz(m) + s.
  auto load3 = [&](const Dyadic& d, int mult, int max_bits, Fx<3>& r) -> bool {
    r = Fx<3>{};
    if (d.m == 0) return true;
    const int s = d.e - mult * emin;
    if (s < 0 || 64 - std::countl_zero(d.m) + s > max_bits) return false;
    const int limb = s / 64, off = s % 64;
    r.w[limb] = d.m << off;
    if (off != 0 && limb + 1 < 3) r.w[limb + 1] = d.m >> (64 - off);
    if (d.neg) r = fx_neg(r);
    return true;
  };
  auto small_enough = [](const Fx<3>& v, int bits) {
    // |v| < 2^bits (bits < 128), v two's complement in 3 limbs
    const Fx<3> a = fx_negative(v) ? fx_neg(v) : v;
    return a.w[2] == 0 && (bits >= 128 || (bits >= 64 ? (a.w[1] >> (bits - 64)) == 0
                                                      : a.w[1] == 0 && (a.w[0] >> bits) == 0));
  };
  Fx<3> q[K][3];
  for (int i = 0; i < K; ++i)
    for (int k = 0; k < 3; ++k)
      if (!load3(c[i][k], 1, kFixedCoordBits, q[i][k])) return false;
  for (int i = 0; i < K; ++i)
    for (int k = 0; k < 3; ++k) {
      const Fx<3> d = fx_sub(q[i][k], q[origin][k]);
      if (!small_enough(d, kFixedDiffBits)) return false;
      out[i][k] = fx_resize<2>(d);
    }
  if (w != nullptr) {
    // Weights scale by 2^(-2 emin); their integers may be up to ~200 bits: 3 limbs are not
    // enough in general, so only weights whose scaled value fits 189 bits take this path.
    Fx<3> wq[K];
    for (int i = 0; i < K; ++i)
      if (!load3(wt[i], 2, kFixedCoordBits, wq[i])) return false;
    for (int i = 0; i < K; ++i) {
      const Fx<3> d = fx_sub(wq[i], wq[origin]);
      const Fx<3> a = fx_negative(d) ? fx_neg(d) : d;
      if (a.w[2] >> 56 != 0) return false;  // |d| < 2^184 < 2^201
      wd[i] = fx_resize<4>(d);
    }
  }
  return true;
}

// Narrow variant of the in-sphere determinant for translated differences below 2^62 (the usual
// case: nearby points with 53-bit mantissas): 2x2 minors in one signed __int128 (< 2^125),
// 3x3 minors in 3 limbs (< 3 * 2^187), lifts in one unsigned __int128 (< 3 * 2^124), the
// determinant in 5 limbs (< 4 * 3 * 2^313 < 2^317). Same formula as fixed_sphere3.
__extension__ typedef __int128 i128;

/// a * b as 3 limbs (|a| < 2^63, |b| < 2^127).
[[gnu::always_inline]] inline Fx<3> mul_64_128(std::int64_t a, i128 b) {
  const bool neg = (a < 0) != (b < 0);
  const std::uint64_t ua = a < 0 ? std::uint64_t(0) - std::uint64_t(a) : std::uint64_t(a);
  const u128 ub = b < 0 ? u128(0) - u128(b) : u128(b);
  const u128 lo = u128(ua) * std::uint64_t(ub);
  const u128 hi = u128(ua) * std::uint64_t(ub >> 64) + std::uint64_t(lo >> 64);
  Fx<3> r{{std::uint64_t(lo), std::uint64_t(hi), std::uint64_t(hi >> 64)}};
  return neg ? fx_neg(r) : r;
}
/// l * t as 5 limbs (l >= 0, l < 2^127; |t| < 2^190).
[[gnu::always_inline]] inline Fx<5> mul_u128_fx3(u128 l, const Fx<3>& t) {
  const Fx<2> lf{{std::uint64_t(l), std::uint64_t(l >> 64)}};
  return fx_resize<5>(fx_mul(lf, t));
}

/// v as an int64 when |v| < 2^62: the high limb is the sign extension of the low one.
[[gnu::always_inline]] inline bool narrow62(const Fx<2>& v, std::int64_t& out) {
  const std::int64_t lo = std::int64_t(v.w[0]);
  if (v.w[1] != (lo < 0 ? ~std::uint64_t(0) : 0)) return false;
  if (lo >= (std::int64_t(1) << 62) || lo <= -(std::int64_t(1) << 62)) return false;
  out = lo;
  return true;
}

bool fixed_sphere3_narrow(const Fx<2> (&x)[5][3], int& sign) {
  std::int64_t q[4][3];
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k)
      if (!narrow62(x[i][k], q[i][k])) return false;
  const std::int64_t *a = q[0], *b = q[1], *c = q[2], *d = q[3];
  auto minor = [](const std::int64_t* r, const std::int64_t* t) {  // r_x t_y - t_x r_y
    return i128(r[0]) * t[1] - i128(t[0]) * r[1];
  };
  const i128 ab = minor(a, b), bc = minor(b, c), cd = minor(c, d);
  const i128 da = minor(d, a), ac = minor(a, c), bd = minor(b, d);
  const Fx<3> abc = fx_add(fx_sub(mul_64_128(a[2], bc), mul_64_128(b[2], ac)), mul_64_128(c[2], ab));
  const Fx<3> bcd = fx_add(fx_sub(mul_64_128(b[2], cd), mul_64_128(c[2], bd)), mul_64_128(d[2], bc));
  const Fx<3> cda = fx_add(fx_add(mul_64_128(c[2], da), mul_64_128(d[2], ac)), mul_64_128(a[2], cd));
  const Fx<3> dab = fx_add(fx_add(mul_64_128(d[2], ab), mul_64_128(a[2], bd)), mul_64_128(b[2], da));
  u128 l[4];
  for (int i = 0; i < 4; ++i)
    l[i] = u128(i128(q[i][0]) * q[i][0]) + u128(i128(q[i][1]) * q[i][1]) +
           u128(i128(q[i][2]) * q[i][2]);
  const Fx<5> det = fx_add(fx_sub(mul_u128_fx3(l[3], abc), mul_u128_fx3(l[2], dab)),
                           fx_sub(mul_u128_fx3(l[1], cda), mul_u128_fx3(l[0], bcd)));
  sign = fx_sign(det);
  return true;
}

/// Narrow variant of orient3d for translated differences below 2^62 (as fixed_sphere3_narrow):
/// 2x2 minors in one signed __int128 (< 2 * 2^124 = 2^125), their products with a difference in
/// 3 limbs (< 2^187), the determinant in 3 limbs (< 3 * 2^187 < 2^189; signed capacity 2^191).
/// Same formula as orient3d below. False when a difference is too wide.
bool fixed_orient3d_narrow(const Fx<2> (&x)[4][3], int& sign) {
  std::int64_t q[4][3];
  for (int i = 1; i < 4; ++i)
    for (int k = 0; k < 3; ++k)
      if (!narrow62(x[i][k], q[i][k])) return false;
  const i128 m1 = i128(q[2][1]) * q[3][2] - i128(q[2][2]) * q[3][1];
  const i128 m2 = i128(q[1][1]) * q[3][2] - i128(q[1][2]) * q[3][1];
  const i128 m3 = i128(q[1][1]) * q[2][2] - i128(q[1][2]) * q[2][1];
  const Fx<3> det =
      fx_add(fx_sub(mul_64_128(q[1][0], m1), mul_64_128(q[2][0], m2)), mul_64_128(q[3][0], m3));
  sign = fx_sign(det);
  return true;
}

}  // namespace

bool orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d, int& sign) {
  const Point3* p[] = {&a, &b, &c, &d};
  Fx<2> x[4][3];
  if (!fixed_load<4>(p, nullptr, 0, x, nullptr)) return false;
  if (fixed_orient3d_narrow(x, sign)) return true;
  // m1 = c_y d_z - c_z d_y etc. (rows 1..3 = b, c, d translated by a)
  const Fx<4> m1 = fx_sub(fx_mul(x[2][1], x[3][2]), fx_mul(x[2][2], x[3][1]));
  const Fx<4> m2 = fx_sub(fx_mul(x[1][1], x[3][2]), fx_mul(x[1][2], x[3][1]));
  const Fx<4> m3 = fx_sub(fx_mul(x[1][1], x[2][2]), fx_mul(x[1][2], x[2][1]));
  const Fx<6> det =
      fx_add(fx_sub(fx_mul(x[1][0], m1), fx_mul(x[2][0], m2)), fx_mul(x[3][0], m3));
  sign = fx_sign(det);
  return true;
}

bool sphere3(const Point3* const* p, const double* const* w, int& sign) {
  Fx<2> x[5][3];
  Fx<4> wd[5];
  if (!fixed_load<5>(p, w, 4, x, w != nullptr ? wd : nullptr)) return false;
  if (w == nullptr && fixed_sphere3_narrow(x, sign)) return true;
  const Fx<2>*a = x[0], *b = x[1], *c = x[2], *d = x[3];
  auto minor = [](const Fx<2>* r, const Fx<2>* s) {  // r_x s_y - s_x r_y
    return fx_sub(fx_mul(r[0], s[1]), fx_mul(s[0], r[1]));
  };
  const Fx<4> ab = minor(a, b), bc = minor(b, c), cd = minor(c, d);
  const Fx<4> da = minor(d, a), ac = minor(a, c), bd = minor(b, d);
  const Fx<6> abc = fx_add(fx_sub(fx_mul(a[2], bc), fx_mul(b[2], ac)), fx_mul(c[2], ab));
  const Fx<6> bcd = fx_add(fx_sub(fx_mul(b[2], cd), fx_mul(c[2], bd)), fx_mul(d[2], bc));
  const Fx<6> cda = fx_add(fx_add(fx_mul(c[2], da), fx_mul(d[2], ac)), fx_mul(a[2], cd));
  const Fx<6> dab = fx_add(fx_add(fx_mul(d[2], ab), fx_mul(a[2], bd)), fx_mul(b[2], da));
  Fx<4> l[4];
  for (int i = 0; i < 4; ++i) {
    l[i] = fx_add(fx_add(fx_mul(x[i][0], x[i][0]), fx_mul(x[i][1], x[i][1])),
                  fx_mul(x[i][2], x[i][2]));
    if (w != nullptr) l[i] = fx_sub(l[i], wd[i]);
  }
  const Fx<10> det = fx_add(fx_sub(fx_mul(l[3], abc), fx_mul(l[2], dab)),
                            fx_sub(fx_mul(l[1], cda), fx_mul(l[0], bcd)));
  sign = fx_sign(det);
  return true;
}

}  // namespace tessera::kernel::exact::fixed
