// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Exact stage 1b of the coplanar bounded-circle / power tests (private to kernel/src): integer
/// (or, after a common power-of-two scale, dyadic) coordinates and weights with small translated
/// differences, evaluated exactly with 64- and
/// 128-bit integers from closed forms of exact.cpp's flat_predicate determinants (derivation in
/// exact_coplanar.cpp), symbolic perturbation included. The hull facets of integer grids are
/// planar and cocircular everywhere, so the floating-point filter fails there on every call and
/// the GMP stage (a 5x5 Bareiss elimination plus up to four 4x4 ones) cost ~55k instructions a
/// call; this costs a few hundred.
///
/// The answer equals exact::coplanar_side_of_bounded_circle(_perturbed) /
/// exact::coplanar_power_test(_perturbed) (same sign, same `perturbed` flag) on every input it
/// accepts; tests/kernel/test_perturbation.cpp checks it against them.

#include "tessera/kernel/point.h"
#include "tessera/kernel/sign.h"

namespace tessera::kernel::exact::small {

/// Translated coordinate differences must be at most this in magnitude (weights: its square).
inline constexpr double kFlatBound = 0x1p19;

/// Coplanar bounded-side test of s against the circle through p, q, r (weights w[0..3] of
/// p, q, r, s when w is not null: the power test), perturbed when `perturb`. Dyadic input is
/// first scaled by a common power of two (coordinates 2^-emin, weights 2^-2emin, as exact.cpp
/// scales) when it is not integer already. Returns false and leaves `out` alone when not
/// applicable: some (scaled) coordinate or weight is not an integer of magnitude <= 2^52, a
/// difference to p exceeds kFlatBound (kFlatBound^2 for the weights), or s is not exactly
/// coplanar with p, q, r (the caller then runs the GMP stage). Collinear p, q, r give ZERO, as in
/// exact.cpp. `perturbed` is set as exact.cpp sets it.
bool coplanar_circle(const Point3& p, const Point3& q, const Point3& r, const Point3& s,
                     const double* w, bool perturb, Sign& out, bool& perturbed);

}  // namespace tessera::kernel::exact::small
