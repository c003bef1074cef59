// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// In-line floating-point filters for the two predicates of the insertion hot loop (orient3d and
/// insphere), in front of the kernel's exact predicates. They only answer when the sign is
/// certified; otherwise they return ZERO and the caller asks kernel/predicates.h, which does its
/// own filter, the exact GMP evaluation and the perturbation. Private to delaunay/src.
///
/// Bounds: Shewchuk, "Adaptive precision floating-point arithmetic and fast robust geometric
/// predicates" (DCG 18, 1997), stage A of orient3d and insphere: with translated differences
/// computed in double, |det_computed - det_exact| <= (7 + 56 eps) eps * permanent (orient3d) and
/// <= (16 + 224 eps) eps * permanent (insphere), eps = 2^-53, permanent computed in double. We use
/// 8 eps and 17 eps, which also absorbs underflow: the answer is accepted only when the bound
/// exceeds 2^-700 and every difference is below 2^100 in magnitude, so each of the (at most 60)
/// products that may underflow contributes at most 2^-1075 * (2^100)^3 = 2^-775, far below
/// eps * 2^-700. Overflow gives inf/NaN and the comparisons fail, so it falls through too.
///
/// Sign conventions are kernel/predicates.h's: orient3d(a,b,c,d) = sign det[b-a; c-a; d-a];
/// insphere POSITIVE when e is inside the sphere of positively oriented a, b, c, d.

#include <cmath>

#include "tessera/kernel/point.h"
#include "tessera/kernel/sign.h"

namespace tessera::delaunay::detail {

inline constexpr double FILTER_EPS = 1.1102230246251565e-16;  // 2^-53
inline constexpr double ORIENT_BOUND = 8.0 * FILTER_EPS;
inline constexpr double INSPHERE_BOUND = 17.0 * FILTER_EPS;
inline constexpr double MIN_BOUND = 0x1p-700;
inline constexpr double MAX_DIFF = 0x1p100;

/// max without std::fmax's NaN rules (which cost a libm call under -fno-fast-math); a NaN
/// operand makes the caller's range test fail, which is all we need.
inline double max2(double a, double b) { return a > b ? a : b; }

/// Plain double orient3d value (no guarantee); used by the inexact walk.
inline double orient3d_value(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const double bax = b.x - a.x, bay = b.y - a.y, baz = b.z - a.z;
  const double cax = c.x - a.x, cay = c.y - a.y, caz = c.z - a.z;
  const double dax = d.x - a.x, day = d.y - a.y, daz = d.z - a.z;
  return dax * (bay * caz - baz * cay) + day * (baz * cax - bax * caz) +
         daz * (bax * cay - bay * cax);
}

/// Certified sign of orient3d, or ZERO when undecided.
inline Sign orient3d_filter(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const double bax = b.x - a.x, bay = b.y - a.y, baz = b.z - a.z;
  const double cax = c.x - a.x, cay = c.y - a.y, caz = c.z - a.z;
  const double dax = d.x - a.x, day = d.y - a.y, daz = d.z - a.z;
  const double p1 = bay * caz, p2 = baz * cay;
  const double p3 = baz * cax, p4 = bax * caz;
  const double p5 = bax * cay, p6 = bay * cax;
  const double det = dax * (p1 - p2) + day * (p3 - p4) + daz * (p5 - p6);
  const double perm = std::fabs(dax) * (std::fabs(p1) + std::fabs(p2)) +
                      std::fabs(day) * (std::fabs(p3) + std::fabs(p4)) +
                      std::fabs(daz) * (std::fabs(p5) + std::fabs(p6));
  const double bound = ORIENT_BOUND * perm;
  if (!(bound > MIN_BOUND)) return Sign::ZERO;
  // Every |difference| < 2^100 (a NaN fails the test and falls through).
  const double m1 = max2(max2(std::fabs(bax), std::fabs(bay)), max2(std::fabs(baz), std::fabs(cax)));
  const double m2 = max2(max2(std::fabs(cay), std::fabs(caz)), max2(std::fabs(dax), std::fabs(day)));
  if (!(max2(max2(m1, m2), std::fabs(daz)) < MAX_DIFF)) return Sign::ZERO;
  if (det > bound) return Sign::POSITIVE;
  if (-det > bound) return Sign::NEGATIVE;
  return Sign::ZERO;
}

/// Certified sign of insphere(a,b,c,d,e) (kernel convention), or ZERO when undecided.
inline Sign insphere_filter(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                            const Point3& e) {
  const double aex = a.x - e.x, aey = a.y - e.y, aez = a.z - e.z;
  const double bex = b.x - e.x, bey = b.y - e.y, bez = b.z - e.z;
  const double cex = c.x - e.x, cey = c.y - e.y, cez = c.z - e.z;
  const double dex = d.x - e.x, dey = d.y - e.y, dez = d.z - e.z;

  const double aexbey = aex * bey, bexaey = bex * aey;
  const double bexcey = bex * cey, cexbey = cex * bey;
  const double cexdey = cex * dey, dexcey = dex * cey;
  const double dexaey = dex * aey, aexdey = aex * dey;
  const double aexcey = aex * cey, cexaey = cex * aey;
  const double bexdey = bex * dey, dexbey = dex * bey;
  const double ab = aexbey - bexaey, bc = bexcey - cexbey, cd = cexdey - dexcey;
  const double da = dexaey - aexdey, ac = aexcey - cexaey, bd = bexdey - dexbey;

  const double abc = aez * bc - bez * ac + cez * ab;
  const double bcd = bez * cd - cez * bd + dez * bc;
  const double cda = cez * da + dez * ac + aez * cd;
  const double dab = dez * ab + aez * bd + bez * da;

  const double alift = aex * aex + aey * aey + aez * aez;
  const double blift = bex * bex + bey * bey + bez * bez;
  const double clift = cex * cex + cey * cey + cez * cez;
  const double dlift = dex * dex + dey * dey + dez * dez;
  // Shewchuk's determinant is positive for "inside" when a,b,c,d have *his* positive
  // orientation, which is the opposite of ours: negate.
  const double det = (clift * dab - dlift * abc) + (alift * bcd - blift * cda);

  const double az = std::fabs(aez), bz = std::fabs(bez), cz = std::fabs(cez), dz = std::fabs(dez);
  const double p_ab = std::fabs(aexbey) + std::fabs(bexaey);
  const double p_bc = std::fabs(bexcey) + std::fabs(cexbey);
  const double p_cd = std::fabs(cexdey) + std::fabs(dexcey);
  const double p_da = std::fabs(dexaey) + std::fabs(aexdey);
  const double p_ac = std::fabs(aexcey) + std::fabs(cexaey);
  const double p_bd = std::fabs(bexdey) + std::fabs(dexbey);
  const double perm = (p_cd * bz + p_bd * cz + p_bc * dz) * alift +
                      (p_da * cz + p_ac * dz + p_cd * az) * blift +
                      (p_ab * dz + p_bd * az + p_da * bz) * clift +
                      (p_bc * az + p_ac * bz + p_ab * cz) * dlift;
  const double bound = INSPHERE_BOUND * perm;
  if (!(bound > MIN_BOUND)) return Sign::ZERO;
  const double m = max2(max2(alift, blift), max2(clift, dlift));
  if (!(m < MAX_DIFF * MAX_DIFF)) return Sign::ZERO;  // |difference| < 2^100 on every axis
  if (det > bound) return Sign::POSITIVE;
  if (-det > bound) return Sign::NEGATIVE;
  return Sign::ZERO;
}

}  // namespace tessera::delaunay::detail
