// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Static stage of the 4D in-sphere and power tests of Triangulation4's conflict search, in front
/// of the kernel's predicates. Private to delaunay/src.
///
/// The kernel's semi-static filters (kernel/predicates_filter.h, insphere4_value and
/// power_test4_value) bound the error of their double determinant by
///   eps = ((C (X Z)) (Y T)) ((X^2 + Z^2) + (Y^2 + T^2) [+ Wt]),
/// X..T the largest |translated coordinate| per axis over the call's rows, Wt the largest
/// |weight difference|, valid when every maximum lies in [1e-48, 1e50] (weights: Wt <= 1e100).
/// The forward error analysis only uses X..T, Wt as upper bounds, and the rounded evaluation of
/// eps is monotone in them, so the same expression evaluated once with the widths of the box of
/// all the points (which bound every translated coordinate: |fl(a - f)| <= fl(max - min)) bounds
/// the error of every call ("static filter", Devillers & Pion, "Efficient exact geometric
/// predicates for Delaunay triangulations", ALENEX 2003). The range condition is checked on the
/// widths: an underflowing intermediate costs at most eta W^5, negligible against u W^6 for
/// W >= 1e-48. The stage reuses the kernel's determinant (its own eps and range terms are dead
/// code here and are dropped by the compiler) and defers to the kernel's full predicate (filter,
/// exact stage, perturbation) whenever |det| <= eps.

#include <cmath>
#include <limits>

#include "tessera/kernel/point.h"
#include "tessera/kernel/predicates_filter.h"

namespace tessera::delaunay::detail {

/// Static error bound of the insphere4 (weighted: power_test4) determinant for every call whose
/// points lie in the box [lo, hi] (weights in [wlo, whi]); +infinity (the stage never answers)
/// when the box is out of range.
inline double static_sphere4_eps(const double lo[4], const double hi[4], double wlo, double whi,
                                 bool weighted) {
  namespace kf = kernel::filter;
  double w[4];
  for (int i = 0; i < 4; ++i) {
    w[i] = hi[i] - lo[i];
    if (!(w[i] >= kf::kSphere4Lo && w[i] <= kf::kSphere4Hi))
      return std::numeric_limits<double>::infinity();
  }
  const double X = w[0], Y = w[1], Z = w[2], T = w[3];
  double L = (X * X + Z * Z) + (Y * Y + T * T);
  double c = kf::kInsphere4C;
  if (weighted) {
    const double wt = whi - wlo;
    if (!(wt >= 0 && wt <= kf::kSphere4Hi2)) return std::numeric_limits<double>::infinity();
    L = L + wt;
    c = kf::kPower4C;
  }
  return ((c * (X * Z)) * (Y * T)) * L;
}

}  // namespace tessera::delaunay::detail
