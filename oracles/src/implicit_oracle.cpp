// SPDX-License-Identifier: MIT
#include "tessera/oracles/implicit_oracle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "tessera/common/error.h"
#include "tessera/oracles/expression_function.h"

namespace tessera::oracles {

namespace {

std::string format_point(const Point3& p) {
  std::ostringstream os;
  os.precision(6);
  os << "(" << p.x << ", " << p.y << ", " << p.z << ")";
  return os.str();
}


}  // namespace

ImplicitOracle::ImplicitOracle(ScalarFunction f, const ImplicitOptions& options,
                               GradientFunction gradient)
    : f_(std::move(f)), grad_(std::move(gradient)), options_(options) {
  const double R = options_.bounding_sphere.radius;
  if (!(R > 0) || !std::isfinite(R))
    throw InvalidInput("implicit domain: bounding radius must be > 0 (got " + std::to_string(R) +
                       ")");
  if (!is_finite(options_.bounding_sphere.center))
    throw InvalidInput("implicit domain: bounding sphere centre is not finite");
  if (!(options_.relative_accuracy > 0) || !(options_.relative_accuracy < 1))
    throw InvalidInput("implicit domain: relative accuracy must be in (0, 1)");
  if (options_.grid_resolution < 4) options_.grid_resolution = 4;
  if (!(options_.sampling_step > 0)) options_.sampling_step = R / 32.0;
  if (!(options_.fd_step > 0))
    options_.fd_step = std::cbrt(std::numeric_limits<double>::epsilon()) * R;
  tolerance_ = options_.relative_accuracy * R;
  TESSERA_ASSERT(bool(f_));
  check_bounding_sphere();
}

ImplicitOracle ImplicitOracle::from_catalog(std::string_view name, ImplicitOptions options) {
  const CatalogSurface& s = find_implicit(name);
  if (!(options.bounding_sphere.radius > 0))
    options.bounding_sphere = {{0, 0, 0}, s.bounding_radius};
  if (!(options.reach > 0)) options.reach = s.reach;
  return ImplicitOracle(s.f, options, s.gradient);
}

ImplicitOracle ImplicitOracle::from_expression(const std::string& expression,
                                               const ImplicitOptions& options) {
  auto fn = std::make_shared<const ExpressionFunction>(expression);
  return ImplicitOracle([fn](const Point3& p) { return (*fn)(p); }, options);
}

void ImplicitOracle::check_bounding_sphere() const {
  const int n = options_.sphere_samples;
  const Sphere3& s = options_.bounding_sphere;
  // Fibonacci sphere: z uniform, longitude i times the golden angle. The longitude's cosine and
  // sine advance by a rotation (two products each) and are recomputed every 256 samples, so the
  // drift stays below ~1e-13; sincos per sample was most of the check's cost.
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  const double cg = std::cos(golden), sg = std::sin(golden);
  double c = 1, sn = 0;
  for (int i = 0; i < n; ++i) {
    if (i % 256 == 0) {
      c = std::cos(golden * i);
      sn = std::sin(golden * i);
    }
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Point3 p = s.center + s.radius * Point3{r * c, r * sn, z};
    const double c_next = c * cg - sn * sg;
    sn = sn * cg + c * sg;
    c = c_next;
    const double v = f_(p);
    if (std::isnan(v))
      throw InvalidInput("implicit domain: f is not a number at " + format_point(p) +
                         " on the bounding sphere");
    if (v <= 0) {
      std::ostringstream os;
      os << "surface meets the bounding sphere of radius " << s.radius << " (f = " << v
         << " <= 0 at " << format_point(p) << "); give a larger --bounding-radius";
      throw InvalidInput(os.str());
    }
  }
}

bool ImplicitOracle::in_ball(const Point3& p) const {
  const double R = options_.bounding_sphere.radius;
  return squared_distance(p, options_.bounding_sphere.center) <= R * R;
}

Box3 ImplicitOracle::bbox() const {
  const Sphere3& s = options_.bounding_sphere;
  const Point3 r{s.radius, s.radius, s.radius};
  return {s.center - r, s.center + r};
}

int ImplicitOracle::label(const Point3& p) const { return in_ball(p) && f_(p) < 0 ? 1 : 0; }

std::optional<Point3> ImplicitOracle::gradient(const Point3& p) const {
  if (grad_) return grad_(p);
  const double h = options_.fd_step;
  Point3 g;
  for (int i = 0; i < 3; ++i) {
    Point3 a = p, b = p;
    a[std::size_t(i)] += h;
    b[std::size_t(i)] -= h;
    g[std::size_t(i)] = (f_(a) - f_(b)) / (2 * h);
  }
  return g;
}

std::optional<Intersection> ImplicitOracle::intersect(const Point3& a, const Point3& b) const {
  return find_crossing(a, b);
}

std::size_t ImplicitOracle::intersect_all(const Point3& a, const Point3& b, Intersection* out,
                                          std::size_t capacity) const {
  return scan(a, b, out, capacity, /*count_all=*/true);
}

std::optional<Intersection> ImplicitOracle::find_crossing(const Point3& a, const Point3& b) const {
  Intersection r;
  if (scan(a, b, &r, 1, /*count_all=*/false) == 0) return std::nullopt;
  return r;
}

std::size_t ImplicitOracle::scan(const Point3& a, const Point3& b, Intersection* out,
                                 std::size_t capacity, bool count_all) const {
  const Point3 d = b - a;
  const double len = norm(d);
  if (!(len > 0)) return 0;
  const auto span = clip_to_ball(a, b, options_.bounding_sphere, 0.0, 1.0);
  if (!span) return 0;
  const double t0 = span->first, t1 = span->second;
  // g(t): f on the segment; a point outside the ball (a clipped end) counts as positive, and NaN
  // as positive, so the sign of g is exactly "not label 1".
  auto point_at = [&](double t) { return t == 1.0 ? b : a + t * d; };
  auto g_at = [&](double t, bool clipped_end) {
    const double v = f_(point_at(t));
    if (std::isnan(v)) return 1.0;
    if (clipped_end && v < 0) return std::numeric_limits<double>::min();
    return v;
  };
  const int n = std::max(1, int(std::ceil((t1 - t0) * len / options_.sampling_step)));
  std::size_t found = 0;
  double prev_t = t0, prev_g = g_at(t0, t0 > 0.0);
  for (int i = 1; i <= n; ++i) {
    const double next_t = i == n ? t1 : t0 + (t1 - t0) * double(i) / n;
    const double next_g = g_at(next_t, i == n && t1 < 1.0);
    if ((prev_g < 0) != (next_g < 0)) {
      if (found < capacity) out[found] = refine(a, b, len, prev_t, prev_g, next_t, next_g);
      ++found;
      if (!count_all && found >= capacity) return found;
    }
    prev_t = next_t;
    prev_g = next_g;
  }
  return found;
}

Intersection ImplicitOracle::refine(const Point3& a, const Point3& b, double len, double lo,
                                    double g_lo, double hi, double g_hi) const {
  const Point3 d = b - a;
  auto point_at = [&](double t) { return t == 1.0 ? b : a + t * d; };
  const bool inside_lo = g_lo < 0;
  // Illinois regula falsi with a bisection safeguard, on [lo, hi].
  const double target = 2.0 * tolerance_ / len;
  int retained = 0;  // +1: lo retained last time(s), -1: hi retained
  double width_before = hi - lo;
  int steps_since_check = 0;
  bool force_bisect = false;
  for (int it = 0; it < 300 && hi - lo > target; ++it) {
    double t;
    if (force_bisect) {
      t = 0.5 * (lo + hi);
      force_bisect = false;
    } else {
      t = hi - g_hi * (hi - lo) / (g_hi - g_lo);
      if (!(t > lo && t < hi)) t = 0.5 * (lo + hi);
    }
    if (!(t > lo && t < hi)) break;  // the bracket cannot shrink further in double
    double gt = f_(point_at(t));
    if (std::isnan(gt)) gt = 1.0;
    if ((gt < 0) == inside_lo) {
      lo = t;
      g_lo = gt;
      if (retained == -1) g_hi *= 0.5;  // hi kept twice in a row: Illinois halving
      retained = -1;
    } else {
      hi = t;
      g_hi = gt;
      if (retained == +1) g_lo *= 0.5;
      retained = +1;
    }
    if (++steps_since_check == 3) {
      // Safeguard: three steps must at least halve the bracket, else bisect once.
      if (hi - lo > 0.5 * width_before) force_bisect = true;
      width_before = hi - lo;
      steps_since_check = 0;
    }
  }
  Intersection r;
  r.t = 0.5 * (lo + hi);
  r.point = point_at(r.t);
  r.patch = 0;
  r.label_before = inside_lo ? 1 : 0;
  r.label_after = inside_lo ? 0 : 1;
  return r;
}

std::optional<std::pair<Point3, Point3>> ImplicitOracle::descend(const Point3& x0, double sign,
                                                                 double h) const {
  Point3 x = x0;
  double fx = sign * f_(x);
  if (!(fx > 0)) return std::nullopt;
  double step = h;
  for (int it = 0; it < 200; ++it) {
    const auto g0 = gradient(x);
    if (!g0) return std::nullopt;
    const Point3 g = sign * *g0;
    const double gn = norm(g);
    if (!(gn > 0) || !std::isfinite(gn)) return std::nullopt;
    const Point3 dir = (-1.0 / gn) * g;
    bool moved = false;
    while (step > 1e-7 * h) {
      const Point3 y = x + step * dir;
      if (!in_ball(y)) {
        step *= 0.5;
        continue;
      }
      const double fy = sign * f_(y);
      if (fy < 0) {
        const auto c = find_crossing(x, y);
        if (c) return std::make_pair(c->point, y);
        return std::nullopt;
      }
      if (fy < fx) {
        x = y;
        fx = fy;
        step = std::min(h, 1.5 * step);
        moved = true;
        break;
      }
      step *= 0.5;
    }
    if (!moved) return std::nullopt;  // converged to a local minimum of sign*f that is > 0
  }
  return std::nullopt;
}

}  // namespace tessera::oracles
