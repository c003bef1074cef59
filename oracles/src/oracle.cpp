// SPDX-License-Identifier: MIT
#include "tessera/oracles/oracle.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tessera/common/error.h"

namespace tessera::oracles {

std::optional<Intersection> Oracle::intersect_ray(const Point3& a, const Point3& dir) const {
  Box3 box = bbox();
  // Enlarge by 1% of the diagonal (and at least a little) so the cut point is off the domain.
  const double diag = distance(box.lo, box.hi);
  const double m = 0.01 * diag + 1e-300;
  box.lo = box.lo - Point3{m, m, m};
  box.hi = box.hi + Point3{m, m, m};
  const double len = norm(dir);
  TESSERA_ASSERT_MSG(len > 0 && std::isfinite(len), "intersect_ray: zero or non-finite direction");
  // Parametrise with a far point so that the whole box is within t in [0, 1].
  const double far = (distance(a, box.lo) + distance(a, box.hi) + diag + m) / len;
  const Point3 b = a + far * dir;
  const auto span = clip_to_box(a, b, box, 0.0, 1.0);
  if (!span) return std::nullopt;
  const Point3 exit = a + span->second * (b - a);
  if (span->second <= 0.0) return std::nullopt;
  return intersect(a, exit);
}

std::size_t Oracle::intersect_all(const Point3& a, const Point3& b, Intersection* out,
                                  std::size_t capacity) const {
  const auto x = intersect(a, b);
  if (!x) return 0;
  if (capacity > 0) out[0] = *x;
  return 1;
}

std::optional<Point3> Oracle::normal(const Point3& p) const {
  auto g = gradient(p);
  if (!g) return std::nullopt;
  const double n = norm(*g);
  if (!(n > 0) || !std::isfinite(n)) return std::nullopt;
  return (1.0 / n) * *g;
}

int pair_patch_id(int a, int b) {
  const int lo = std::min(a, b), hi = std::max(a, b);
  TESSERA_ASSERT_MSG(lo >= 0 && lo < hi && hi <= 46340, "pair_patch_id: bad label pair");
  return hi * (hi - 1) / 2 + lo;
}

std::pair<int, int> patch_labels(int patch) {
  TESSERA_ASSERT(patch >= 0);
  int hi = int((1.0 + std::sqrt(1.0 + 8.0 * double(patch))) / 2.0);
  while (hi * (hi - 1) / 2 > patch) --hi;
  while ((hi + 1) * hi / 2 <= patch) ++hi;
  return {patch - hi * (hi - 1) / 2, hi};
}

std::optional<std::pair<double, double>> clip_to_box(const Point3& a, const Point3& b,
                                                     const Box3& box, double tmin, double tmax) {
  const Point3 d = b - a;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (a[i] < box.lo[i] || a[i] > box.hi[i]) return std::nullopt;
      continue;
    }
    const double inv = 1.0 / d[i];
    double t0 = (box.lo[i] - a[i]) * inv, t1 = (box.hi[i] - a[i]) * inv;
    if (t0 > t1) std::swap(t0, t1);
    tmin = std::max(tmin, t0);
    tmax = std::min(tmax, t1);
    if (tmin > tmax) return std::nullopt;
  }
  return std::make_pair(tmin, tmax);
}

std::optional<std::pair<double, double>> clip_to_ball(const Point3& a, const Point3& b,
                                                      const Sphere3& s, double tmin, double tmax) {
  // |a - c + t d|^2 = r^2  <=>  A t^2 + 2 B t + C = 0.
  const Point3 d = b - a, e = a - s.center;
  const double A = dot(d, d), B = dot(e, d), C = dot(e, e) - s.radius * s.radius;
  if (A == 0.0) {
    if (C > 0) return std::nullopt;
    return std::make_pair(tmin, tmax);
  }
  const double disc = B * B - A * C;
  if (disc < 0) return std::nullopt;
  const double sq = std::sqrt(disc);
  // Numerically stable roots.
  const double q = -(B + std::copysign(sq, B));
  double t0, t1;
  if (q == 0.0) {
    t0 = t1 = 0.0;
  } else {
    t0 = q / A;
    t1 = C / q;
  }
  if (t0 > t1) std::swap(t0, t1);
  tmin = std::max(tmin, t0);
  tmax = std::min(tmax, t1);
  if (tmin > tmax) return std::nullopt;
  return std::make_pair(tmin, tmax);
}

}  // namespace tessera::oracles
