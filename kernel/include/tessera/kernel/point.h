// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Points of the kernel: plain arrays of doubles, usable as flat storage (Point3 is exactly three
/// doubles, Point4 exactly four). A weight is a squared radius; the power distance of x to the
/// weighted point (p, w) is |x - p|^2 - w (design guide, "Data conventions").

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace tessera {

/// Index type of every flat array; NONE marks "no element".
using Index = std::uint32_t;
inline constexpr Index NONE = UINT32_MAX;

/// A point (or vector) of R^3.
struct Point3 {
  double x = 0, y = 0, z = 0;
  constexpr double& operator[](std::size_t i) { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr double operator[](std::size_t i) const { return i == 0 ? x : (i == 1 ? y : z); }
  friend constexpr bool operator==(const Point3&, const Point3&) = default;
};

/// A point (or vector) of R^4 (x, y, z, t).
struct Point4 {
  std::array<double, 4> c{};
  constexpr double& operator[](std::size_t i) { return c[i]; }
  constexpr double operator[](std::size_t i) const { return c[i]; }
  friend constexpr bool operator==(const Point4&, const Point4&) = default;
};

/// A weighted point of R^3; `w` is the squared radius.
struct WeightedPoint3 {
  Point3 p;
  double w = 0;
  friend constexpr bool operator==(const WeightedPoint3&, const WeightedPoint3&) = default;
};

/// A weighted point of R^4; `w` is the squared radius.
struct WeightedPoint4 {
  Point4 p;
  double w = 0;
  friend constexpr bool operator==(const WeightedPoint4&, const WeightedPoint4&) = default;
};

static_assert(sizeof(Point3) == 3 * sizeof(double));
static_assert(sizeof(Point4) == 4 * sizeof(double));

inline constexpr Point3 operator+(const Point3& a, const Point3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline constexpr Point3 operator-(const Point3& a, const Point3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline constexpr Point3 operator*(double s, const Point3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline constexpr Point3 operator*(const Point3& a, double s) { return {s * a.x, s * a.y, s * a.z}; }
inline constexpr double dot(const Point3& a, const Point3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline constexpr Point3 cross(const Point3& a, const Point3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline constexpr double squared_norm(const Point3& a) { return dot(a, a); }
inline double norm(const Point3& a) { return std::sqrt(dot(a, a)); }
inline constexpr double squared_distance(const Point3& a, const Point3& b) { return squared_norm(a - b); }
inline double distance(const Point3& a, const Point3& b) { return std::sqrt(squared_distance(a, b)); }

inline constexpr Point4 operator-(const Point4& a, const Point4& b) {
  return {{a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3]}};
}
inline constexpr double squared_distance(const Point4& a, const Point4& b) {
  double s = 0;
  for (int i = 0; i < 4; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return s;
}

/// True when every coordinate is finite (not NaN, not infinite).
inline bool is_finite(const Point3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }
inline bool is_finite(const Point4& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && std::isfinite(p[3]);
}

}  // namespace tessera
