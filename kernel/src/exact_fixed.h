// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Exact stage 2a of the 3D predicates (private to kernel/src): the determinants of orient3d and
/// of the in-sphere / power test evaluated exactly on fixed-width integers of a few 64-bit limbs
/// on the stack, after scaling every coordinate by a common power of two (doubles are dyadic).
/// Nearly cospherical input sends most in-sphere tests to the exact stage; there this is several
/// times cheaper than GMP (no allocation, no Bareiss divisions). Both return false, and leave
/// `sign` alone, when a translated difference is too wide for the fixed widths (then the GMP
/// stage of exact.cpp runs); a zero result is exact.

#include "tessera/kernel/point.h"

namespace tessera::kernel::exact {

/// floor(e / 2) for any int e (the exponent of a square root's scale, weights are squares).
inline int floor_half(int e) { return e >= 0 ? e / 2 : -((1 - e) / 2); }

namespace fixed {

/// Exact sign of det[b-a; c-a; d-a]; false when out of range.
bool orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d, int& sign);

/// Exact sign of the filter's sphere3_det (predicates_filter.h) on rows p[0..3] translated by
/// p[4], lifts |x|^2 (minus (w_i - w_4) when w is not null); the predicate's answer is minus this
/// sign. False when out of range.
bool sphere3(const Point3* const* p, const double* const* w, int& sign);

}  // namespace fixed
}  // namespace tessera::kernel::exact
