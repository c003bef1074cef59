// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Stage 1 of the predicates (predicates.h): semi-static floating-point filters.
///
/// Each filter evaluates the predicate's determinant in double on coordinates translated to one
/// of the points, and accepts its sign when |det| > eps, where eps = C * (product of the maximum
/// absolute values of the translated columns) is a certified bound on the rounding error. A filter
/// returns +1 or -1 when certain, 0 when it cannot decide (the caller then runs the exact stage,
/// exact.h). It also returns 0 whenever an input is NaN or infinite (the determinant or the
/// column maxima are then NaN or infinite, so no comparison succeeds), so the fast path needs no
/// separate finiteness test; the exact stage throws InvalidInput for such inputs.
///
/// ## Derivation of the constants (valid for IEEE double, round-to-nearest, no FMA contraction:
/// the build uses -ffp-contract=off)
///
/// u = 2^-53 is the unit roundoff. For each computed quantity q we track a bound V(q) on |q| and
/// a bound E(q) on |fl(q) - q_exact|, where q_exact uses the *exact* differences of the input
/// doubles. Inputs: a translated coordinate x = fl(b_k - a_k) has V = X (the column maximum, taken
/// over the computed values, which is what the code measures) and E = u X (fl(b-a) = (b-a)(1+d)).
/// To first order in u:
///   product  q = r*s : V = V(r)V(s),      E = V(r)E(s) + V(s)E(r) + u V(r)V(s)
///   sum      q = r±s : V = V(r)+V(s),     E = E(r) + E(s) + u (V(r)+V(s))
/// Every C below is (the first-order coefficient + 1) u: the extra u dominates all higher-order
/// terms (they are below (k u)^2 relative for a coefficient k < 3000, i.e. < 1e-25) and the at
/// most 10 roundings made while computing eps itself (relative 10 u of eps).
///
/// Underflow/overflow: the bound above ignores underflow. A product that underflows has an
/// absolute error of at most eta = 2^-1075 more; it is harmless when every column maximum is at
/// least `lo` (then each product node has V >= lo^2 and eta is < 1e-100 u V), and when eps itself
/// is a normal number. Overflow is excluded by an upper bound `hi` on every column maximum such
/// that V(det) stays below DBL_MAX. Outside [lo, hi] the filter answers 0 (undecided).
///
/// Per predicate (X, Y, Z, T: column maxima; L: bound of the lift column):
/// - orient2d (projected, 2x2): minor V = 2XY, E = 8uXY  => C = 9u,       lo = 1e-146, hi = 1e153.
/// - orient3d: det = (u_x m1 - v_x m2) + w_x m3, 2x2 minors m: V = 2YZ, E = 8uYZ; a term
///   x*m: V = 2XYZ, E = 12uXYZ; two terms: E = 28u, V = 4; three: V = 6XYZ, E = 46uXYZ
///   => C = 47u = 5.2180e-15,  lo = 1e-97 (eps >= 5e-306), hi = 1e102 (6 hi^3 < DBL_MAX).
/// - insphere: rows translated by the query; xy minors (8u), xyz minors as orient3d (V = 6XYZ,
///   E = 46u); lift l = (x^2 + y^2) + z^2: V = L = X^2+Y^2+Z^2, E = 5uL; term l*minor:
///   V = 6XYZL, E = (46 + 30 + 6)u = 82u; det = (t1 - t2) + (t3 - t4): E = 2(164 + 12)u + 24u
///   = 376u, V = 24XYZL  => C = 377u, lo = 1e-58, hi = 1e61 (24*3*hi^5 < DBL_MAX).
/// - power_test3: lift l = s - fl(w_i - w_q), s as above, Wt = max |fl(w_i - w_q)|:
///   V = L' = L + Wt, E = 5uL + uWt + u(L + Wt) <= 6uL'; term: E = (46 + 36 + 6)u = 88u;
///   total E = 2(176 + 12)u + 24u = 400u, V = 24XYZL'  => C = 401u, same lo/hi, and Wt <= hi^2.
/// - orient4d: Laplace expansion on columns (x,y) | (z,t): six products m_xy * M_zt, each
///   V = 4XYZT, E = (16 + 16 + 4)u = 36u, summed as ((p1-p2)+(p3+p4)) - (p5-p6):
///   E = 6*36u + (8+8+16+8+24)u = 280u, V = 24XYZT  => C = 281u, lo = 1e-73, hi = 1e76.
/// - insphere4: rows translated by the query, expansion along the lift column:
///   det = ((l_a D_a - l_b D_b) + (l_c D_c - l_d D_d)) + l_e D_e, D = 4x4 minors as orient4d
///   (V = 24XYZT, E = 280u); lift ((x^2+y^2)+z^2)+t^2: V = L, E = 6uL; term: V = 24XYZTL,
///   E = (280 + 144 + 24)u = 448u; sum: E = 5*448u + (48 + 48 + 96 + 120)u = 2552u,
///   V = 120XYZTL  => C = 2553u, lo = 1e-48, hi = 1e50 (120*4*hi^6 < DBL_MAX).
/// - power_test4: lift E <= 7uL', term E = (280 + 168 + 24)u = 472u, total
///   5*472u + 312u = 2672u  => C = 2673u, same lo/hi, Wt <= hi^2.
/// - compare_squared_distance: s1 - s2 with s = (x^2+y^2)+z^2: V = S1+S2, E = 6u(S1+S2)
///   => C = 7u; weighted (s1 - w1) - (s2 - w2): E <= 7u(S1+S2+|w1|+|w2|) => C = 8u;
///   accepted only when the bound B = S1+S2(+|w1|+|w2|) is in [1e-290, 1e300].
/// - side_of_diametric_sphere: t'.N - |t'|^2 |w|^2 (see exact.cpp), bounded with one maximum M
///   over all translated coordinates (V = M, E = uM for every input): w = u x v: V = 2M^2,
///   E = 8uM^2; v x w, w x u: V = 4M^3, E = 28uM^3; |u|^2: V = 3M^2, E = 5uM^2;
///   |u|^2 (v x w)_k + |v|^2 (w x u)_k: V = 24M^5, E = 256uM^5; t'.N: V = 72M^6, E = 1032uM^6;
///   |w|^2: V = 12M^4, E = 128uM^4; |t'|^2 |w|^2: V = 36M^6, E = 480uM^6; difference:
///   V = 108M^6, E = 1620uM^6  => C = 1621u, lo = 1e-48, hi = 1e50. (With a single M an
///   underflowing node of degree k costs at most eta M^(6-k), negligible against u M^6 when
///   M >= 1e-48.)
/// - The coplanar / cohyperplanar tests need no filter of their own: they are insphere/power
///   tests with an auxiliary apex (exact.cpp); the filtered versions build a double apex
///   a' = p + s n' (n' the normal computed in double, s > 0 a scale) and use the orient3d and
///   insphere filters on the actual doubles a', which is exact for any apex strictly off the
///   flat, since for a query in the flat the answer does not depend on the apex.
///
/// The tests (tests/kernel/test_filter_bounds.cpp) check each filter against the exact stage on
/// adversarial near-degenerate input: a filter may defer but must never give a wrong sign.

#include <cmath>


/// Forces inlining of the filters into their callers: a filter that is called (struct return
/// through memory) or compiled with data-dependent branches costs several times its arithmetic.
#define TESSERA_FILTER_INLINE inline __attribute__((always_inline))

#include "tessera/kernel/point.h"

namespace tessera::kernel::filter {

inline constexpr double kU = 0x1p-53;  ///< unit roundoff

inline constexpr double kOrient2dC = 9 * kU;
inline constexpr double kOrient2dLo = 1e-146, kOrient2dHi = 1e153;
inline constexpr double kOrient3dC = 47 * kU;
inline constexpr double kOrient3dLo = 1e-97, kOrient3dHi = 1e102;
inline constexpr double kInsphereC = 377 * kU;
inline constexpr double kPower3C = 401 * kU;
inline constexpr double kSphere3Lo = 1e-58, kSphere3Hi = 1e61;
inline constexpr double kOrient4dC = 281 * kU;
inline constexpr double kOrient4dLo = 1e-73, kOrient4dHi = 1e76;
inline constexpr double kInsphere4C = 2553 * kU;
inline constexpr double kPower4C = 2673 * kU;
inline constexpr double kSphere4Lo = 1e-48, kSphere4Hi = 1e50;
inline constexpr double kDistC = 7 * kU;
inline constexpr double kPowerDistC = 8 * kU;
inline constexpr double kDistLo = 1e-290, kDistHi = 1e300;
inline constexpr double kDiametricC = 1621 * kU;
inline constexpr double kDiametricLo = 1e-48, kDiametricHi = 1e50;

/// max(a, b) and min(a, b) as single maxsd/minsd instructions: never a data-dependent branch
/// (GCC 12 -O3 turns some of these selects into unpredictable jumps, and the SSE intrinsics add
/// lane-clearing moves). NaN may be dropped: the determinant carries NaN instead.
TESSERA_FILTER_INLINE double vmax(double a, double b) {
#if defined(__SSE2__) && defined(__GNUC__)
  asm("maxsd %1, %0" : "+x"(a) : "xm"(b));  // a = a > b ? a : b
  return a;
#else
  return a > b ? a : b;
#endif
}
TESSERA_FILTER_INLINE double vmin(double a, double b) {
#if defined(__SSE2__) && defined(__GNUC__)
  asm("minsd %1, %0" : "+x"(a) : "xm"(b));  // a = a < b ? a : b
  return a;
#else
  return a < b ? a : b;
#endif
}
/// max(|a|, |b|).
TESSERA_FILTER_INLINE double amax(double a, double b) { return vmax(std::fabs(a), std::fabs(b)); }

/// Certified sign of det, or 0 when |det| <= eps or the input is out of range (`ok` false).
/// Branch-free: the sign of a random determinant is unpredictable, a branch on it would cost a
/// misprediction per call; the caller's single test `!= 0` is almost always taken.
TESSERA_FILTER_INLINE int decide(double det, double eps, bool ok) {
  const int s = int(det > eps) - int(det < -eps);
  return s & -int(ok);
}

/// A filter's raw evaluation: the double determinant, its error bound, and whether the input is
/// in the range where the bound holds. Exposed so that the tests can check |det - exact| <= eps.
struct FilterValue {
  double det, eps;
  bool ok;
};

/// Raw evaluation behind orient2d(): det = (q-p)_i (r-p)_j - (q-p)_j (r-p)_i.
TESSERA_FILTER_INLINE FilterValue orient2d_value(const Point3& p, const Point3& q, const Point3& r, int i, int j) {
  const double ux = q[i] - p[i], uy = q[j] - p[j];
  const double vx = r[i] - p[i], vy = r[j] - p[j];
  const double mx = amax(ux, vx), my = amax(uy, vy);
  const double det = ux * vy - uy * vx;
  const double lo = vmin(mx, my), hi = vmax(mx, my);
  return FilterValue{det, kOrient2dC * mx * my, bool((lo >= kOrient2dLo) & (hi <= kOrient2dHi))};
}

/// orient2d of p, q, r projected on coordinates (i, j).
TESSERA_FILTER_INLINE int orient2d(const Point3& p, const Point3& q, const Point3& r, int i, int j) {
  const FilterValue v = orient2d_value(p, q, r, i, j);
  return decide(v.det, v.eps, v.ok);
}

/// Raw evaluation behind orient3d() (determinant).
TESSERA_FILTER_INLINE FilterValue orient3d_value(const Point3& a, const Point3& b, const Point3& c,
                                  const Point3& d) {
  const double bax = b.x - a.x, bay = b.y - a.y, baz = b.z - a.z;
  const double cax = c.x - a.x, cay = c.y - a.y, caz = c.z - a.z;
  const double dax = d.x - a.x, day = d.y - a.y, daz = d.z - a.z;
  const double m1 = cay * daz - caz * day;
  const double m2 = bay * daz - baz * day;
  const double m3 = bay * caz - baz * cay;
  const double det = (bax * m1 - cax * m2) + dax * m3;
  const double mx = amax(amax(bax, cax), dax);
  const double my = amax(amax(bay, cay), day);
  const double mz = amax(amax(baz, caz), daz);
  const double eps = kOrient3dC * mx * my * mz;
  const double lo = vmin(vmin(mx, my), mz);
  const double hi = vmax(vmax(mx, my), mz);
  return FilterValue{det, eps, bool((lo >= kOrient3dLo) & (hi <= kOrient3dHi))};
}
/// orient3d(a,b,c,d) = sign det[b-a; c-a; d-a].
TESSERA_FILTER_INLINE int orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const FilterValue v = orient3d_value(a, b, c, d);
  return decide(v.det, v.eps, v.ok);
}

namespace impl {
/// Shared core of insphere / power_test3: rows a..d translated by e, lifts given.
TESSERA_FILTER_INLINE double sphere3_det(double ax, double ay, double az, double al, double bx, double by,
                          double bz, double bl, double cx, double cy, double cz, double cl,
                          double dx, double dy, double dz, double dl) {
  const double ab = ax * by - bx * ay;
  const double bc = bx * cy - cx * by;
  const double cd = cx * dy - dx * cy;
  const double da = dx * ay - ax * dy;
  const double ac = ax * cy - cx * ay;
  const double bd = bx * dy - dx * by;
  const double abc = (az * bc - bz * ac) + cz * ab;
  const double bcd = (bz * cd - cz * bd) + dz * bc;
  const double cda = (cz * da + dz * ac) + az * cd;
  const double dab = (dz * ab + az * bd) + bz * da;
  return (dl * abc - cl * dab) + (bl * cda - al * bcd);
}
}  // namespace impl

/// Raw evaluation behind insphere() (det4 of the rows (x - e, |x - e|^2), a..d; the answer is
/// -sign).
TESSERA_FILTER_INLINE FilterValue insphere_value(const Point3& a, const Point3& b, const Point3& c,
                                  const Point3& d, const Point3& e) {
  const double ax = a.x - e.x, ay = a.y - e.y, az = a.z - e.z;
  const double bx = b.x - e.x, by = b.y - e.y, bz = b.z - e.z;
  const double cx = c.x - e.x, cy = c.y - e.y, cz = c.z - e.z;
  const double dx = d.x - e.x, dy = d.y - e.y, dz = d.z - e.z;
  const double al = (ax * ax + ay * ay) + az * az;
  const double bl = (bx * bx + by * by) + bz * bz;
  const double cl = (cx * cx + cy * cy) + cz * cz;
  const double dl = (dx * dx + dy * dy) + dz * dz;
  const double det =
      impl::sphere3_det(ax, ay, az, al, bx, by, bz, bl, cx, cy, cz, cl, dx, dy, dz, dl);
  const double mx = amax(amax(ax, bx), amax(cx, dx));
  const double my = amax(amax(ay, by), amax(cy, dy));
  const double mz = amax(amax(az, bz), amax(cz, dz));
  const double lo = vmin(vmin(mx, my), mz);
  const double hi = vmax(vmax(mx, my), mz);
  const double eps = kInsphereC * mx * my * mz * ((mx * mx + my * my) + mz * mz);
  return FilterValue{det, eps, bool((lo >= kSphere3Lo) & (hi <= kSphere3Hi))};
}
/// insphere(a,b,c,d,e) (POSITIVE = inside for positive orientation).
TESSERA_FILTER_INLINE int insphere(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                    const Point3& e) {
  const FilterValue v = insphere_value(a, b, c, d, e);
  return -decide(v.det, v.eps, v.ok);
}

/// Raw evaluation behind power_test3() (det4 of the rows (x - e, |x - e|^2 - (w - w_e)); the answer
/// is -sign).
TESSERA_FILTER_INLINE FilterValue power_test3_value(const WeightedPoint3& A, const WeightedPoint3& B,
                                     const WeightedPoint3& C, const WeightedPoint3& D,
                                     const WeightedPoint3& E) {
  const Point3 &a = A.p, &b = B.p, &c = C.p, &d = D.p, &e = E.p;
  const double ax = a.x - e.x, ay = a.y - e.y, az = a.z - e.z;
  const double bx = b.x - e.x, by = b.y - e.y, bz = b.z - e.z;
  const double cx = c.x - e.x, cy = c.y - e.y, cz = c.z - e.z;
  const double dx = d.x - e.x, dy = d.y - e.y, dz = d.z - e.z;
  const double aw = A.w - E.w, bw = B.w - E.w, cw = C.w - E.w, dw = D.w - E.w;
  const double al = ((ax * ax + ay * ay) + az * az) - aw;
  const double bl = ((bx * bx + by * by) + bz * bz) - bw;
  const double cl = ((cx * cx + cy * cy) + cz * cz) - cw;
  const double dl = ((dx * dx + dy * dy) + dz * dz) - dw;
  const double det =
      impl::sphere3_det(ax, ay, az, al, bx, by, bz, bl, cx, cy, cz, cl, dx, dy, dz, dl);
  const double mx = amax(amax(ax, bx), amax(cx, dx));
  const double my = amax(amax(ay, by), amax(cy, dy));
  const double mz = amax(amax(az, bz), amax(cz, dz));
  const double mw = amax(amax(aw, bw), amax(cw, dw));
  const double lo = vmin(vmin(mx, my), mz);
  const double hi = vmax(vmax(mx, my), mz);
  const double eps = kPower3C * mx * my * mz * (((mx * mx + my * my) + mz * mz) + mw);
  return FilterValue{
      det, eps, bool((lo >= kSphere3Lo) & (hi <= kSphere3Hi) & (mw <= kSphere3Hi * kSphere3Hi))};
}
/// power_test3(a,b,c,d,e) (POSITIVE = e in conflict for positive orientation).
TESSERA_FILTER_INLINE int power_test3(const WeightedPoint3& A, const WeightedPoint3& B, const WeightedPoint3& C,
                       const WeightedPoint3& D, const WeightedPoint3& E) {
  const FilterValue v = power_test3_value(A, B, C, D, E);
  return -decide(v.det, v.eps, v.ok);
}

namespace impl {
/// 4x4 determinant of rows r0..r3 (x,y,z,t) by Laplace expansion on columns (x,y) | (z,t).
struct Minors4 {
  double xy[5][5], zt[5][5];
};
TESSERA_FILTER_INLINE double det4_from_minors(const Minors4& m, int r0, int r1, int r2, int r3) {
  const double p1 = m.xy[r0][r1] * m.zt[r2][r3];
  const double p2 = m.xy[r0][r2] * m.zt[r1][r3];
  const double p3 = m.xy[r0][r3] * m.zt[r1][r2];
  const double p4 = m.xy[r1][r2] * m.zt[r0][r3];
  const double p5 = m.xy[r1][r3] * m.zt[r0][r2];
  const double p6 = m.xy[r2][r3] * m.zt[r0][r1];
  return ((p1 - p2) + (p3 + p4)) - (p5 - p6);
}
TESSERA_FILTER_INLINE double det4(const double (*r)[4]) {
  Minors4 m;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      m.xy[i][j] = r[i][0] * r[j][1] - r[j][0] * r[i][1];
      m.zt[i][j] = r[i][2] * r[j][3] - r[j][2] * r[i][3];
    }
  return det4_from_minors(m, 0, 1, 2, 3);
}
TESSERA_FILTER_INLINE bool col_range(const double (*r)[4], int n, double lo_bound, double hi_bound, double* mx) {
  for (int k = 0; k < 4; ++k) {
    double m = 0;
    for (int i = 0; i < n; ++i) m = amax(m, r[i][k]);
    mx[k] = m;
  }
  double lo = mx[0], hi = mx[0];
  for (int k = 1; k < 4; ++k) {
    lo = vmin(lo, mx[k]);
    hi = vmax(hi, mx[k]);
  }
  return (lo >= lo_bound) & (hi <= hi_bound);
}
/// 5x5 determinant [rows (x,y,z,t,l)] expanded along the lift column.
TESSERA_FILTER_INLINE double det5_lift(const double (*r)[4], const double* l) {
  Minors4 m;
  for (int i = 0; i < 5; ++i)
    for (int j = i + 1; j < 5; ++j) {
      m.xy[i][j] = r[i][0] * r[j][1] - r[j][0] * r[i][1];
      m.zt[i][j] = r[i][2] * r[j][3] - r[j][2] * r[i][3];
    }
  // cofactor of (row i, column 5) is (-1)^(i+5) D_i (1-based i): + - + - + for i = 1..5
  const double t1 = l[0] * det4_from_minors(m, 1, 2, 3, 4);
  const double t2 = l[1] * det4_from_minors(m, 0, 2, 3, 4);
  const double t3 = l[2] * det4_from_minors(m, 0, 1, 3, 4);
  const double t4 = l[3] * det4_from_minors(m, 0, 1, 2, 4);
  const double t5 = l[4] * det4_from_minors(m, 0, 1, 2, 3);
  return ((t1 - t2) + (t3 - t4)) + t5;
}
}  // namespace impl

/// Raw evaluation behind orient4d() (determinant).
TESSERA_FILTER_INLINE FilterValue orient4d_value(const Point4& a, const Point4& b, const Point4& c,
                                  const Point4& d, const Point4& e) {
  double r[4][4];
  const Point4* p[4] = {&b, &c, &d, &e};
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) r[i][k] = (*p[i])[k] - a[k];
  const double det = impl::det4(r);
  double mx[4];
  const bool ok = impl::col_range(r, 4, kOrient4dLo, kOrient4dHi, mx);
  return FilterValue{det, kOrient4dC * mx[0] * mx[1] * mx[2] * mx[3], ok};
}
/// orient4d(a..e) = sign det[b-a; c-a; d-a; e-a].
TESSERA_FILTER_INLINE int orient4d(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                    const Point4& e) {
  const FilterValue v = orient4d_value(a, b, c, d, e);
  return decide(v.det, v.eps, v.ok);
}

/// Raw evaluation behind insphere4() (determinant).
TESSERA_FILTER_INLINE FilterValue insphere4_value(const Point4& a, const Point4& b, const Point4& c,
                                   const Point4& d, const Point4& e, const Point4& f) {
  double r[5][4], l[5];
  const Point4* p[5] = {&a, &b, &c, &d, &e};
  for (int i = 0; i < 5; ++i) {
    for (int k = 0; k < 4; ++k) r[i][k] = (*p[i])[k] - f[k];
    l[i] = ((r[i][0] * r[i][0] + r[i][1] * r[i][1]) + r[i][2] * r[i][2]) + r[i][3] * r[i][3];
  }
  const double det = impl::det5_lift(r, l);
  double mx[4];
  const bool ok = impl::col_range(r, 5, kSphere4Lo, kSphere4Hi, mx);
  const double L = ((mx[0] * mx[0] + mx[1] * mx[1]) + mx[2] * mx[2]) + mx[3] * mx[3];
  return FilterValue{det, kInsphere4C * mx[0] * mx[1] * mx[2] * mx[3] * L, ok};
}
/// insphere4(a..e, f) (POSITIVE = inside for positive orientation). With the rows translated by
/// the query, Det6 = -det5, hence the answer is +sign(det5) (see exact.cpp for Det6).
TESSERA_FILTER_INLINE int insphere4(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                     const Point4& e, const Point4& f) {
  const FilterValue v = insphere4_value(a, b, c, d, e, f);
  return decide(v.det, v.eps, v.ok);
}

/// Raw evaluation behind power_test4() (determinant).
TESSERA_FILTER_INLINE FilterValue power_test4_value(const WeightedPoint4& a, const WeightedPoint4& b,
                                     const WeightedPoint4& c, const WeightedPoint4& d,
                                     const WeightedPoint4& e, const WeightedPoint4& f) {
  double r[5][4], l[5];
  const WeightedPoint4* p[5] = {&a, &b, &c, &d, &e};
  double mw = 0;
  for (int i = 0; i < 5; ++i) {
    for (int k = 0; k < 4; ++k) r[i][k] = p[i]->p[k] - f.p[k];
    const double w = p[i]->w - f.w;
    mw = amax(mw, w);
    l[i] = (((r[i][0] * r[i][0] + r[i][1] * r[i][1]) + r[i][2] * r[i][2]) + r[i][3] * r[i][3]) - w;
  }
  const double det = impl::det5_lift(r, l);
  double mx[4];
  const bool ok =
      impl::col_range(r, 5, kSphere4Lo, kSphere4Hi, mx) & (mw <= kSphere4Hi * kSphere4Hi);
  const double L = (((mx[0] * mx[0] + mx[1] * mx[1]) + mx[2] * mx[2]) + mx[3] * mx[3]) + mw;
  return FilterValue{det, kPower4C * mx[0] * mx[1] * mx[2] * mx[3] * L, ok};
}
/// power_test4(a..e, f) (POSITIVE = f in conflict for positive orientation).
TESSERA_FILTER_INLINE int power_test4(const WeightedPoint4& a, const WeightedPoint4& b, const WeightedPoint4& c,
                       const WeightedPoint4& d, const WeightedPoint4& e, const WeightedPoint4& f) {
  const FilterValue v = power_test4_value(a, b, c, d, e, f);
  return decide(v.det, v.eps, v.ok);
}

/// Raw evaluation behind compare_squared_distance() (determinant).
TESSERA_FILTER_INLINE FilterValue compare_squared_distance_value(const Point3& p, const Point3& q,
                                                  const Point3& r) {
  const double ux = q.x - p.x, uy = q.y - p.y, uz = q.z - p.z;
  const double vx = r.x - p.x, vy = r.y - p.y, vz = r.z - p.z;
  const double s1 = (ux * ux + uy * uy) + uz * uz;
  const double s2 = (vx * vx + vy * vy) + vz * vz;
  const double B = s1 + s2;
  return FilterValue{s1 - s2, kDistC * B, bool((B >= kDistLo) & (B <= kDistHi))};
}
/// sign(|p-q|^2 - |p-r|^2).
TESSERA_FILTER_INLINE int compare_squared_distance(const Point3& p, const Point3& q, const Point3& r) {
  const FilterValue v = compare_squared_distance_value(p, q, r);
  return decide(v.det, v.eps, v.ok);
}

/// Raw evaluation behind compare_power_distance() (determinant).
TESSERA_FILTER_INLINE FilterValue compare_power_distance_value(const Point3& p, const WeightedPoint3& q,
                                                const WeightedPoint3& r) {
  const double ux = q.p.x - p.x, uy = q.p.y - p.y, uz = q.p.z - p.z;
  const double vx = r.p.x - p.x, vy = r.p.y - p.y, vz = r.p.z - p.z;
  const double s1 = (ux * ux + uy * uy) + uz * uz;
  const double s2 = (vx * vx + vy * vy) + vz * vz;
  const double B = (s1 + s2) + (std::fabs(q.w) + std::fabs(r.w));
  return FilterValue{(s1 - q.w) - (s2 - r.w), kPowerDistC * B,
                     bool((B >= kDistLo) & (B <= kDistHi))};
}
/// sign((|p-q|^2 - wq) - (|p-r|^2 - wr)).
TESSERA_FILTER_INLINE int compare_power_distance(const Point3& p, const WeightedPoint3& q,
                                  const WeightedPoint3& r) {
  const FilterValue v = compare_power_distance_value(p, q, r);
  return decide(v.det, v.eps, v.ok);
}

/// Raw evaluation behind side_of_diametric_sphere(): t'.N - |t'|^2 |w|^2 (POSITIVE inside).
TESSERA_FILTER_INLINE FilterValue side_of_diametric_sphere_value(const Point3& p, const Point3& q, const Point3& r,
                                                  const Point3& t) {
  const Point3 u = q - p, v = r - p, tp = t - p;
  const Point3 w = cross(u, v);
  const Point3 vw = cross(v, w), wu = cross(w, u);
  const double uu = (u.x * u.x + u.y * u.y) + u.z * u.z;
  const double vv = (v.x * v.x + v.y * v.y) + v.z * v.z;
  const double tt = (tp.x * tp.x + tp.y * tp.y) + tp.z * tp.z;
  const double ww = (w.x * w.x + w.y * w.y) + w.z * w.z;
  const double nx = uu * vw.x + vv * wu.x, ny = uu * vw.y + vv * wu.y, nz = uu * vw.z + vv * wu.z;
  const double tn = (tp.x * nx + tp.y * ny) + tp.z * nz;
  const double det = tn - tt * ww;
  const double m = amax(amax(amax(u.x, u.y), amax(u.z, v.x)),
                        amax(amax(v.y, v.z), amax(amax(tp.x, tp.y), tp.z)));
  const double m2 = m * m;
  return FilterValue{det, kDiametricC * (m2 * m2) * m2,
                     bool((m >= kDiametricLo) & (m <= kDiametricHi))};
}

/// side_of_diametric_sphere(p, q, r, t): POSITIVE inside.
TESSERA_FILTER_INLINE int side_of_diametric_sphere(const Point3& p, const Point3& q, const Point3& r,
                                    const Point3& t) {
  const FilterValue v = side_of_diametric_sphere_value(p, q, r, t);
  return decide(v.det, v.eps, v.ok);
}

}  // namespace tessera::kernel::filter
