// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Stage 2 and 3 of the predicates (predicates.h): exact evaluation with GMP integers and
/// symbolic perturbation, without any floating-point filter and without statistics.
///
/// Every function here has the name, arguments and sign convention of its counterpart in
/// predicates.h and returns the exact answer for every finite double input. Doubles are dyadic
/// rationals m * 2^e; all coordinates of one call are scaled by a common 2^-emin (weights, which
/// are squared lengths, by 2^-2emin) so that they become integers, and the determinant is
/// evaluated with mpz (fraction-free Bareiss elimination). A positive common scale never changes
/// the sign of a homogeneous determinant, so no rational arithmetic is needed.
///
/// A `_perturbed` function sets *perturbed (when given) to whether the exact value was zero and
/// the answer came from the perturbation.
///
/// These are the cold paths of predicates.h (and the reference its tests compare the filters
/// against). They throw tessera::InvalidInput on NaN or infinite input.

#include "tessera/kernel/point.h"
#include "tessera/kernel/sign.h"

namespace tessera::kernel::exact {

Sign orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d);
Sign insphere(const Point3& a, const Point3& b, const Point3& c, const Point3& d, const Point3& e);
Sign insphere_perturbed(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                        const Point3& e, bool* perturbed = nullptr);
Sign power_test3(const WeightedPoint3& a, const WeightedPoint3& b, const WeightedPoint3& c,
                 const WeightedPoint3& d, const WeightedPoint3& e);
Sign power_test3_perturbed(const WeightedPoint3& a, const WeightedPoint3& b,
                           const WeightedPoint3& c, const WeightedPoint3& d,
                           const WeightedPoint3& e, bool* perturbed = nullptr);

/// Orientation of p,q,r projected to the coordinate plane (i, j).
Sign orient2d_projected(const Point3& p, const Point3& q, const Point3& r, int i, int j);
Sign coplanar_orient(const Point3& p, const Point3& q, const Point3& r);
Sign coplanar_orient(const Point3& p, const Point3& q, const Point3& r, const Point3& s);
Sign coplanar_side_of_bounded_circle(const Point3& p, const Point3& q, const Point3& r,
                                     const Point3& s);
Sign coplanar_side_of_bounded_circle_perturbed(const Point3& p, const Point3& q, const Point3& r,
                                               const Point3& s, bool* perturbed = nullptr);
Sign coplanar_power_test(const WeightedPoint3& p, const WeightedPoint3& q, const WeightedPoint3& r,
                         const WeightedPoint3& s);
Sign coplanar_power_test_perturbed(const WeightedPoint3& p, const WeightedPoint3& q,
                                   const WeightedPoint3& r, const WeightedPoint3& s,
                                   bool* perturbed = nullptr);

Sign compare_squared_distance(const Point3& p, const Point3& q, const Point3& r);
Sign compare_power_distance(const Point3& p, const WeightedPoint3& q, const WeightedPoint3& r);
Sign side_of_diametric_sphere(const Point3& p, const Point3& q, const Point3& r, const Point3& t);

Sign orient4d(const Point4& a, const Point4& b, const Point4& c, const Point4& d, const Point4& e);
Sign insphere4(const Point4& a, const Point4& b, const Point4& c, const Point4& d, const Point4& e,
               const Point4& f);
Sign insphere4_perturbed(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                         const Point4& e, const Point4& f, bool* perturbed = nullptr);
Sign power_test4(const WeightedPoint4& a, const WeightedPoint4& b, const WeightedPoint4& c,
                 const WeightedPoint4& d, const WeightedPoint4& e, const WeightedPoint4& f);
Sign power_test4_perturbed(const WeightedPoint4& a, const WeightedPoint4& b,
                           const WeightedPoint4& c, const WeightedPoint4& d,
                           const WeightedPoint4& e, const WeightedPoint4& f,
                           bool* perturbed = nullptr);

/// Orientation of p,q,r,s projected to R^3 by dropping coordinate `drop`.
Sign orient3d_projected(const Point4& p, const Point4& q, const Point4& r, const Point4& s,
                        int drop);
Sign cohyperplanar_orient(const Point4& p, const Point4& q, const Point4& r, const Point4& s);
Sign cohyperplanar_side_of_bounded_sphere(const Point4& p, const Point4& q, const Point4& r,
                                          const Point4& s, const Point4& t);
Sign cohyperplanar_side_of_bounded_sphere_perturbed(const Point4& p, const Point4& q,
                                                    const Point4& r, const Point4& s,
                                                    const Point4& t, bool* perturbed = nullptr);
Sign cohyperplanar_power_test(const WeightedPoint4& p, const WeightedPoint4& q,
                              const WeightedPoint4& r, const WeightedPoint4& s,
                              const WeightedPoint4& t);
Sign cohyperplanar_power_test_perturbed(const WeightedPoint4& p, const WeightedPoint4& q,
                                        const WeightedPoint4& r, const WeightedPoint4& s,
                                        const WeightedPoint4& t, bool* perturbed = nullptr);

}  // namespace tessera::kernel::exact
