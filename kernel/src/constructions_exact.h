// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Private to constructions*.cpp: the exact stage of constructions.h. Inputs are scaled by a
/// common power of two into GMP integers (weights, squared lengths, by its square), the closed
/// forms of constructions_formulas.h are evaluated exactly, and each output is rounded once
/// with MPFR (round to nearest). Throw tessera::InvalidInput (message prefixed by `what`) when
/// the simplex is exactly degenerate or an output is outside the double range.

#include "tessera/kernel/constructions.h"

namespace tessera::kernel::detail {

/// Exact orthosphere of the triangle p[0..2] (weights ignored unless `weighted`).
Sphere3 triangle_exact(const WeightedPoint3 p[3], bool weighted, const char* what);
/// Exact orthosphere of the tetrahedron p[0..3].
Sphere3 tet_exact(const WeightedPoint3 p[4], bool weighted, const char* what);
/// Exact orthosphere of the 4-simplex p[0..4].
Sphere4 simplex4_exact(const WeightedPoint4 p[5], bool weighted, const char* what);
/// Exact line_bisector_point().
Point3 bisector_exact(const Point3& o, const Point3& d, const Point3& p, const Point3& q,
                      const char* what);
/// 2^k (b - a) x (c - a) rounded once per component, k chosen so the largest is in [1, 2).
Point3 normal_exact(const Point3& a, const Point3& b, const Point3& c, const char* what);

}  // namespace tessera::kernel::detail
