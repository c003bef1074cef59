// SPDX-License-Identifier: MIT
// Constructions (constructions.h): floating-point stage with a rigorous a-posteriori error bound,
// falling back to the exact stage (constructions_exact.cpp) when the bound is too large.
#include "tessera/kernel/constructions.h"

#include <cmath>
#include <cstring>
#include <string>

#include "constructions_exact.h"
#include "constructions_formulas.h"
#include "tessera/common/error.h"

namespace tessera::kernel {
namespace {

using detail::Vp;
using detail::V3;

constexpr double kU = 0x1p-53;
/// Acceptance threshold of the double stage, in units of u times the output scale (see
/// constructions.h). The Higham bound overestimates the actual error by a factor 10..30
/// (test_constructions.cpp measures both): at 64, jittered-regular ("well-shaped") tetrahedra
/// never take the exact stage and their measured error is <= 5 ulps of the scale, while random
/// 4-point tetrahedra take it ~45% of the time; at 32 half the well-shaped ones would.
/// The macro exists only to let an experiment measure the raw double-stage error.
#ifndef TESSERA_CONSTRUCTIONS_ACCEPT_ULPS
constexpr double kAcceptUlps = 64;
#else
constexpr double kAcceptUlps = TESSERA_CONSTRUCTIONS_ACCEPT_ULPS;
#endif
/// The radius is accepted if its bound is within this many u of it (twice the center's, since
/// r^2 = |x|^2 doubles the relative error of x, plus the rounding of the sum).
constexpr double kAcceptRadiusUlps = 2 * kAcceptUlps + 8;
/// Inflation covering the roundings made while computing the error bounds themselves.
constexpr double kInflate = 1.001;

thread_local ConstructionCounters tl_counters;

/// 2^k for |k| <= 1000 (built from the bits; exact).
inline double pow2(int k) {
  const std::uint64_t bits = std::uint64_t(1023 + k) << 52;
  double r;
  std::memcpy(&r, &bits, sizeof r);
  return r;
}

/// Scale exponent of m = max |translated coordinate|: m * 2^-e is in [1, 2). Returns false if m
/// is zero, not finite, or so extreme that the scaled weights or products could leave the range.
inline bool scale_exponent(double m, int& e) {
  if (!(m > 0) || !std::isfinite(m)) return false;
  std::uint64_t bits;
  std::memcpy(&bits, &m, sizeof bits);
  e = int((bits >> 52) & 0x7ff) - 1023;  // ilogb(m) for normal m (subnormal m: < -960 anyway)
  // Keeps 2^e and 2^-e normal and the unscaled outputs (>= 2^e u) out of the subnormal range.
  return e > -960 && e < 1000;
}

/// max(m, |x|) without std::fmax (a libm call without -ffinite-math-only); a NaN x is
/// ignored here and caught by the finiteness checks of the results.
inline double max_abs(double m, double x) {
  const double a = std::fabs(x);
  return a > m ? a : m;
}
inline double max2(double a, double b) { return a > b ? a : b; }

[[noreturn, gnu::cold, gnu::noinline]] void throw_non_finite(const char* what, const char* kind,
                                                         const char* arg) {
  throw InvalidInput(std::string(what) + ": non-finite " + kind + " of " + arg);
}
inline void check_finite(const Point3& p, const char* what, const char* arg) {
  if (!is_finite(p)) [[unlikely]] throw_non_finite(what, "coordinate", arg);
}
inline void check_finite(const Point4& p, const char* what, const char* arg) {
  if (!is_finite(p)) [[unlikely]] throw_non_finite(what, "coordinate", arg);
}
inline void check_weight(double w, const char* what, const char* arg) {
  if (!std::isfinite(w)) [[unlikely]] throw_non_finite(what, "weight", arg);
}

const char* const kArg[5] = {"a", "b", "c", "d", "e"};

/// Shared tail of the double stage. Given the scaled numerators num[0..N), denominator den
/// (x_scaled = num / (2 den)), the first vertex p0, the scale 2^e and the scaled weight w0s,
/// writes center and squared radius and returns true if the error bounds pass.
template <int N>
bool finish_double(const Vp* num, const Vp& den, const double* p0, int e, double w0s,
                   double* center, double& squared_radius) {
  const double eD = detail::error_bound(den);
  const double aden = std::fabs(den.v);
  if (!(eD < 0.5 * aden)) return false;  // nearly flat (or flat): exact stage decides
  // x_j = num_j * (0.5 / den): two roundings (relative 2u + u^2) instead of a division each.
  // |num/den - N/D| <= (e_num + |num/den| e_den) / (|den| - e_den).
  const double half_inv = 0.5 / den.v;
  const double err_scale = kInflate * 0.5 / (aden - eD);
  double x[N], ex[N], xmax = 0;
  for (int j = 0; j < N; ++j) {
    x[j] = num[j].v * half_inv;
    ex[j] = err_scale * (detail::error_bound(num[j]) + 2 * std::fabs(x[j]) * eD) +
            (2.001 * kU) * std::fabs(x[j]);
    xmax = max_abs(xmax, x[j]);
  }
  const double up = pow2(e), down = pow2(-e);
  double r2 = 0, er = 0;
  for (int j = 0; j < N; ++j) {
    center[j] = p0[j] + x[j] * up;
    if (!std::isfinite(center[j])) return false;
    const double scale = max2(std::fabs(center[j]) * down, xmax);
    if (!(ex[j] <= kAcceptUlps * kU * scale)) return false;
    r2 += x[j] * x[j];
    er += (2 * std::fabs(x[j]) + ex[j]) * ex[j];
  }
  const double rho = r2 - w0s;
  er = kInflate * (er + (N * kU) * r2 + kU * std::fabs(rho));
  if (!(er <= kAcceptRadiusUlps * kU * std::fabs(rho))) return false;
  squared_radius = (rho * up) * up;
  // Overflow, or a (weighted, cancelling) result in the subnormal range: exact stage.
  if (!std::isfinite(squared_radius)) return false;
  if (squared_radius != 0 && std::fabs(squared_radius) < 0x1p-1022) return false;
  return true;
}

template <bool Weighted>
Sphere3 triangle_sphere(const WeightedPoint3 p[3], const char* what) {
  for (int i = 0; i < 3; ++i) {
    check_finite(p[i].p, what, kArg[i]);
    if (Weighted) check_weight(p[i].w, what, kArg[i]);
  }
  ++tl_counters.calls;
  const Point3 a = p[0].p, u1 = p[1].p - a, u2 = p[2].p - a;
  double m = 0;
  for (int j = 0; j < 3; ++j) m = max_abs(max_abs(m, u1[j]), u2[j]);
  int e = 0;
  if (scale_exponent(m, e)) {
    const double s = pow2(-e);
    const V3<Vp> d1{detail::rounded_leaf(u1.x * s), detail::rounded_leaf(u1.y * s),
                    detail::rounded_leaf(u1.z * s)};
    const V3<Vp> d2{detail::rounded_leaf(u2.x * s), detail::rounded_leaf(u2.y * s),
                    detail::rounded_leaf(u2.z * s)};
    Vp W1, W2;
    double w0s = 0;
    if (Weighted) {
      W1 = detail::rounded_leaf((p[1].w - p[0].w) * s * s);
      W2 = detail::rounded_leaf((p[2].w - p[0].w) * s * s);
      w0s = p[0].w * s * s;
    }
    V3<Vp> num;
    Vp den;
    detail::triangle_formula(d1, d2, Weighted ? &W1 : nullptr, Weighted ? &W2 : nullptr, num, den);
    const Vp nums[3] = {num.x, num.y, num.z};
    const double p0[3] = {a.x, a.y, a.z};
    double c[3];
    Sphere3 out;
    if (std::isfinite(w0s) && finish_double<3>(nums, den, p0, e, w0s, c, out.squared_radius)) {
      out.center = {c[0], c[1], c[2]};
      return out;
    }
  }
  ++tl_counters.exact;
  return detail::triangle_exact(p, Weighted, what);
}

template <bool Weighted>
Sphere3 tet_sphere(const WeightedPoint3 p[4], const char* what) {
  for (int i = 0; i < 4; ++i) {
    check_finite(p[i].p, what, kArg[i]);
    if (Weighted) check_weight(p[i].w, what, kArg[i]);
  }
  ++tl_counters.calls;
  const Point3 a = p[0].p;
  const Point3 u[3] = {p[1].p - a, p[2].p - a, p[3].p - a};
  double m = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m = max_abs(m, u[i][j]);
  int e = 0;
  if (scale_exponent(m, e)) {
    const double s = pow2(-e);
    V3<Vp> d[3];
    Vp W[3];
    double w0s = 0;
    for (int i = 0; i < 3; ++i) {
      d[i] = {detail::rounded_leaf(u[i].x * s), detail::rounded_leaf(u[i].y * s),
              detail::rounded_leaf(u[i].z * s)};
      if (Weighted) W[i] = detail::rounded_leaf((p[i + 1].w - p[0].w) * s * s);
    }
    if (Weighted) w0s = p[0].w * s * s;
    V3<Vp> num;
    Vp den;
    detail::tet_formula(d[0], d[1], d[2], Weighted ? &W[0] : nullptr, Weighted ? &W[1] : nullptr,
                        Weighted ? &W[2] : nullptr, num, den);
    const Vp nums[3] = {num.x, num.y, num.z};
    const double p0[3] = {a.x, a.y, a.z};
    double c[3];
    Sphere3 out;
    if (std::isfinite(w0s) && finish_double<3>(nums, den, p0, e, w0s, c, out.squared_radius)) {
      out.center = {c[0], c[1], c[2]};
      return out;
    }
  }
  ++tl_counters.exact;
  return detail::tet_exact(p, Weighted, what);
}

template <bool Weighted>
Sphere4 simplex4_sphere(const WeightedPoint4 p[5], const char* what) {
  for (int i = 0; i < 5; ++i) {
    check_finite(p[i].p, what, kArg[i]);
    if (Weighted) check_weight(p[i].w, what, kArg[i]);
  }
  ++tl_counters.calls;
  double u[4][4], m = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) m = max_abs(m, u[i][j] = p[i + 1].p[j] - p[0].p[j]);
  int e = 0;
  if (scale_exponent(m, e)) {
    const double s = pow2(-e);
    Vp d[4][4], W[4];
    double w0s = 0;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) d[i][j] = detail::rounded_leaf(u[i][j] * s);
      if (Weighted) W[i] = detail::rounded_leaf((p[i + 1].w - p[0].w) * s * s);
    }
    if (Weighted) w0s = p[0].w * s * s;
    Vp num[4], den;
    detail::simplex4_formula(d, Weighted ? W : nullptr, num, den);
    Sphere4 out;
    if (std::isfinite(w0s) &&
        finish_double<4>(num, den, p[0].p.c.data(), e, w0s, out.center.c.data(),
                         out.squared_radius))
      return out;
  }
  ++tl_counters.exact;
  return detail::simplex4_exact(p, Weighted, what);
}

WeightedPoint3 unweighted(const Point3& p) { return {p, 0.0}; }
WeightedPoint4 unweighted(const Point4& p) { return {p, 0.0}; }

}  // namespace

Sphere3 circumsphere(const Point3& a, const Point3& b, const Point3& c) {
  const WeightedPoint3 p[3] = {unweighted(a), unweighted(b), unweighted(c)};
  return triangle_sphere<false>(p, "circumsphere(triangle)");
}

Sphere3 circumsphere(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const WeightedPoint3 p[4] = {unweighted(a), unweighted(b), unweighted(c), unweighted(d)};
  return tet_sphere<false>(p, "circumsphere(tetrahedron)");
}

Sphere4 circumsphere(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                     const Point4& e) {
  const WeightedPoint4 p[5] = {unweighted(a), unweighted(b), unweighted(c), unweighted(d),
                               unweighted(e)};
  return simplex4_sphere<false>(p, "circumsphere(4-simplex)");
}

Sphere3 orthosphere(const WeightedPoint3& a, const WeightedPoint3& b, const WeightedPoint3& c) {
  const WeightedPoint3 p[3] = {a, b, c};
  return triangle_sphere<true>(p, "orthosphere(triangle)");
}

Sphere3 orthosphere(const WeightedPoint3& a, const WeightedPoint3& b, const WeightedPoint3& c,
                    const WeightedPoint3& d) {
  const WeightedPoint3 p[4] = {a, b, c, d};
  return tet_sphere<true>(p, "orthosphere(tetrahedron)");
}

Sphere4 orthosphere(const WeightedPoint4& a, const WeightedPoint4& b, const WeightedPoint4& c,
                    const WeightedPoint4& d, const WeightedPoint4& e) {
  const WeightedPoint4 p[5] = {a, b, c, d, e};
  return simplex4_sphere<true>(p, "orthosphere(4-simplex)");
}

Line3 dual_line(const Point3& a, const Point3& b, const Point3& c) {
  constexpr const char* what = "dual_line";
  Line3 line;
  line.origin = circumsphere(a, b, c).center;  // checks finiteness and collinearity
  const Point3 u1 = b - a, u2 = c - a;
  double m = 0;
  for (int j = 0; j < 3; ++j) m = max_abs(max_abs(m, u1[j]), u2[j]);
  int e = 0;
  if (scale_exponent(m, e)) {
    const double s = pow2(-e);
    const V3<Vp> d1{detail::rounded_leaf(u1.x * s), detail::rounded_leaf(u1.y * s),
                    detail::rounded_leaf(u1.z * s)};
    const V3<Vp> d2{detail::rounded_leaf(u2.x * s), detail::rounded_leaf(u2.y * s),
                    detail::rounded_leaf(u2.z * s)};
    const V3<Vp> n = detail::cross(d1, d2);
    const Vp ns[3] = {n.x, n.y, n.z};
    const double nmax = max_abs(max_abs(std::fabs(n.x.v), n.y.v), n.z.v);
    bool ok = nmax > 0;
    for (int j = 0; j < 3 && ok; ++j) ok = detail::error_bound(ns[j]) <= kAcceptUlps * kU * nmax;
    if (ok) {
      line.direction = {n.x.v, n.y.v, n.z.v};  // a positive power-of-two multiple of the cross
      return line;
    }
  }
  ++tl_counters.exact;
  line.direction = detail::normal_exact(a, b, c, what);
  return line;
}

Point3 line_bisector_point(const Point3& o, const Point3& d, const Point3& p, const Point3& q) {
  constexpr const char* what = "line_bisector_point";
  check_finite(o, what, "o");
  check_finite(d, what, "d");
  check_finite(p, what, "p");
  check_finite(q, what, "q");
  ++tl_counters.calls;
  const Point3 e = q - p, g = q - o, f = p - o;
  double m = 0, md = 0;
  for (int j = 0; j < 3; ++j) {
    m = max_abs(max_abs(max_abs(m, e[j]), g[j]), f[j]);
    md = max_abs(md, d[j]);
  }
  int ex = 0, ed = 0;
  if (scale_exponent(m, ex) && scale_exponent(md, ed)) {
    const double s = pow2(-ex), sd = pow2(-ed);
    auto leaf3 = [](const Point3& v, double sc) {
      return V3<Vp>{detail::rounded_leaf(v.x * sc), detail::rounded_leaf(v.y * sc),
                    detail::rounded_leaf(v.z * sc)};
    };
    const V3<Vp> E = leaf3(e, s), G = leaf3(g, s), F = leaf3(f, s);
    const V3<Vp> D{detail::exact_leaf(d.x * sd), detail::exact_leaf(d.y * sd),
                   detail::exact_leaf(d.z * sd)};
    Vp num, den;
    detail::bisector_formula(E, G, F, D, num, den);
    const double eD = detail::error_bound(den), aden = std::fabs(den.v);
    if (eD < 0.5 * aden) {
      // t (scaled) = num / (2 den); x_j = o_j + 2^ex (t D_j).
      const double t = 0.5 * (num.v / den.v);
      const double et = kInflate * (detail::error_bound(num) + 2 * std::fabs(t) * eD) /
                            (2 * (aden - eD)) + kU * std::fabs(t);
      const double up = pow2(ex), down = pow2(-ex);
      const double dv[3] = {D.x.v, D.y.v, D.z.v};
      double off[3], offmax = 0;
      for (int j = 0; j < 3; ++j) offmax = max_abs(offmax, off[j] = t * dv[j]);
      Point3 x;
      bool ok = true;
      for (int j = 0; j < 3 && ok; ++j) {
        x[j] = o[j] + off[j] * up;
        const double dj = std::fabs(dv[j]);
        const double err = kInflate * (dj * et + kU * std::fabs(off[j]));
        ok = err <= kAcceptUlps * kU * max2(std::fabs(x[j]) * down, offmax);
      }
      if (ok && is_finite(x)) return x;
    }
  }
  ++tl_counters.exact;
  return detail::bisector_exact(o, d, p, q, what);
}

Point3 equidistant_point_on_line(const Point3& a, const Point3& b, const Point3& c,
                                 const Point3& o, const Point3& d) {
  constexpr const char* what = "equidistant_point_on_line";
  check_finite(a, what, "a");
  check_finite(b, what, "b");
  check_finite(c, what, "c");
  check_finite(o, what, "o");
  check_finite(d, what, "d");
  const Point3* pairs[3][2] = {{&a, &b}, {&b, &c}, {&c, &a}};
  int best = 0;
  double best_score = -1;
  for (int k = 0; k < 3; ++k) {
    const Point3 e = *pairs[k][1] - *pairs[k][0];
    const double n2 = squared_norm(e), ed = dot(e, d);
    const double score = n2 > 0 ? (ed * ed) / n2 : 0.0;
    if (score > best_score) {
      best_score = score;
      best = k;
    }
  }
  return line_bisector_point(o, d, *pairs[best][0], *pairs[best][1]);
}

ConstructionCounters construction_stats() { return tl_counters; }

void reset_construction_stats() { tl_counters = {}; }

}  // namespace tessera::kernel
