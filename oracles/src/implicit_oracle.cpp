// SPDX-License-Identifier: MIT
#include "tessera/oracles/implicit_oracle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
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

/// Union-find with path halving.
struct DisjointSets {
  std::vector<std::uint32_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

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
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * i;
    const Point3 p = s.center + s.radius * Point3{r * std::cos(phi), r * std::sin(phi), z};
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

std::vector<InitialPoint> ImplicitOracle::initial_points(std::size_t n_hint) const {
  const int N = options_.grid_resolution;
  const std::size_t M = std::size_t(N) + 1;  // nodes per axis
  const Sphere3& s = options_.bounding_sphere;
  const double h = 2.0 * s.radius / N;
  const Point3 origin = s.center - Point3{s.radius, s.radius, s.radius};
  auto node_point = [&](std::size_t i, std::size_t j, std::size_t k) {
    return origin + Point3{double(i) * h, double(j) * h, double(k) * h};
  };
  auto node_id = [&](std::size_t i, std::size_t j, std::size_t k) { return i + M * (j + M * k); };
  const double inf = std::numeric_limits<double>::infinity();

  // 1. Node values: +inf outside the ball (label 0 there), NaN read as +inf.
  std::vector<double> val(M * M * M);
  for (std::size_t k = 0; k < M; ++k)
    for (std::size_t j = 0; j < M; ++j)
      for (std::size_t i = 0; i < M; ++i) {
        const Point3 p = node_point(i, j, k);
        double v = in_ball(p) ? f_(p) : inf;
        if (std::isnan(v)) v = inf;
        val[node_id(i, j, k)] = v;
      }

  // 2. Crossing edges and the cells around them.
  struct Edge {
    std::size_t node;
    int axis;
  };
  std::vector<Edge> edges;
  const std::size_t C = std::size_t(N);
  auto cell_id = [&](std::size_t i, std::size_t j, std::size_t k) { return i + C * (j + C * k); };
  DisjointSets cells(C * C * C);
  std::vector<char> active(C * C * C, 0);
  for (std::size_t k = 0; k < M; ++k)
    for (std::size_t j = 0; j < M; ++j)
      for (std::size_t i = 0; i < M; ++i) {
        const std::size_t n0 = node_id(i, j, k);
        const bool neg0 = val[n0] < 0;
        for (int axis = 0; axis < 3; ++axis) {
          std::size_t c[3] = {i, j, k};
          if (c[axis] + 1 >= M) continue;
          ++c[axis];
          if ((val[node_id(c[0], c[1], c[2])] < 0) == neg0) continue;
          edges.push_back({n0, axis});
          // The up to 4 cells containing this edge: vary the two other axes by 0 / -1.
          const int u = (axis + 1) % 3, w = (axis + 2) % 3;
          std::size_t base[3] = {i, j, k};
          std::uint32_t first = UINT32_MAX;
          for (int du = 0; du < 2; ++du)
            for (int dw = 0; dw < 2; ++dw) {
              std::size_t cc[3] = {base[0], base[1], base[2]};
              if (du && cc[u] == 0) continue;
              if (dw && cc[w] == 0) continue;
              cc[u] -= std::size_t(du);
              cc[w] -= std::size_t(dw);
              if (cc[0] >= C || cc[1] >= C || cc[2] >= C) continue;
              const auto id = std::uint32_t(cell_id(cc[0], cc[1], cc[2]));
              active[id] = 1;
              if (first == UINT32_MAX)
                first = id;
              else
                cells.unite(first, id);
            }
        }
      }
  auto edge_ends = [&](const Edge& e) {
    const std::size_t i = e.node % M, j = (e.node / M) % M, k = e.node / (M * M);
    // Both ends from node_point(), exactly the points whose values classified the edge: a + h
    // rounds differently, and on a node that lies on the surface (the sphere through the grid
    // node (0.6, 0.8, 0)) the sign could flip and the crossing vanish.
    const Point3 a = node_point(i, j, k);
    const Point3 b = node_point(i + (e.axis == 0), j + (e.axis == 1), k + (e.axis == 2));
    return std::make_pair(a, b);
  };
  auto edge_cell = [&](const Edge& e) {
    std::size_t i = e.node % M, j = (e.node / M) % M, k = e.node / (M * M);
    i = std::min(i, C - 1);
    j = std::min(j, C - 1);
    k = std::min(k, C - 1);
    return std::uint32_t(cell_id(i, j, k));
  };

  // 3. One representative edge per group, then farthest-point sampling for the extras.
  std::vector<InitialPoint> out;
  std::vector<int> group_of_root(C * C * C, -1);
  std::vector<std::size_t> chosen;
  std::vector<int> chosen_component;
  int groups = 0;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const std::uint32_t root = cells.find(edge_cell(edges[e]));
    if (group_of_root[root] < 0) {
      group_of_root[root] = groups++;
      chosen.push_back(e);
      chosen_component.push_back(group_of_root[root]);
    }
  }
  if (!edges.empty() && chosen.size() < n_hint) {
    std::vector<Point3> mid(edges.size());
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const auto [a, b] = edge_ends(edges[e]);
      mid[e] = 0.5 * (a + b);
    }
    std::vector<double> dist(edges.size(), inf);
    for (std::size_t c : chosen)
      for (std::size_t e = 0; e < edges.size(); ++e)
        dist[e] = std::min(dist[e], squared_distance(mid[e], mid[c]));
    while (chosen.size() < std::min(n_hint, edges.size())) {
      const std::size_t far =
          std::size_t(std::max_element(dist.begin(), dist.end()) - dist.begin());
      if (!(dist[far] > 0)) break;
      chosen.push_back(far);
      chosen_component.push_back(group_of_root[cells.find(edge_cell(edges[far]))]);
      for (std::size_t e = 0; e < edges.size(); ++e)
        dist[e] = std::min(dist[e], squared_distance(mid[e], mid[far]));
    }
  }
  // At least min_points_per_component points per group (a lone seed often has no restricted
  // facet around it, so the refiner would never see that component): FPS inside the group.
  const std::size_t kmin = std::size_t(std::max(1, options_.min_points_per_component));
  {
    std::vector<std::size_t> per_group(std::size_t(groups), 0);
    for (int g : chosen_component) ++per_group[std::size_t(g)];
    std::vector<std::vector<std::size_t>> group_edges;
    bool needed = false;
    for (int g = 0; g < groups; ++g) needed = needed || per_group[std::size_t(g)] < kmin;
    if (needed) {
      group_edges.resize(std::size_t(groups));
      for (std::size_t e = 0; e < edges.size(); ++e) {
        const int g = group_of_root[cells.find(edge_cell(edges[e]))];
        if (per_group[std::size_t(g)] < kmin) group_edges[std::size_t(g)].push_back(e);
      }
      for (int g = 0; g < groups; ++g) {
        auto& ge = group_edges[std::size_t(g)];
        if (ge.empty()) continue;
        auto mid_of = [&](std::size_t e) {
          const auto [a, b] = edge_ends(edges[e]);
          return 0.5 * (a + b);
        };
        std::vector<double> dist(ge.size(), inf);
        for (std::size_t c = 0; c < chosen.size(); ++c)
          if (chosen_component[c] == g)
            for (std::size_t m = 0; m < ge.size(); ++m)
              dist[m] = std::min(dist[m], squared_distance(mid_of(ge[m]), mid_of(chosen[c])));
        while (per_group[std::size_t(g)] < kmin) {
          const std::size_t far =
              std::size_t(std::max_element(dist.begin(), dist.end()) - dist.begin());
          if (!(dist[far] > 0)) break;
          chosen.push_back(ge[far]);
          chosen_component.push_back(g);
          ++per_group[std::size_t(g)];
          const Point3 pf = mid_of(ge[far]);
          for (std::size_t m = 0; m < ge.size(); ++m)
            dist[m] = std::min(dist[m], squared_distance(mid_of(ge[m]), pf));
        }
      }
    }
  }
  for (std::size_t c = 0; c < chosen.size(); ++c) {
    const auto [a, b] = edge_ends(edges[chosen[c]]);
    const auto x = find_crossing(a, b);
    TESSERA_ASSERT_MSG(x.has_value(), "implicit initial_points: sign change without a crossing");
    out.push_back({x->point, chosen_component[c]});
  }

  // 4. Small components between grid nodes: descend from discrete extrema.
  if (options_.extremum_search) {
    std::vector<Point3> extra, extra_inner;
    std::size_t starts = 0;
    const std::size_t max_starts = 4096;
    for (std::size_t k = 0; k < M && starts < max_starts; ++k)
      for (std::size_t j = 0; j < M && starts < max_starts; ++j)
        for (std::size_t i = 0; i < M && starts < max_starts; ++i) {
          const double v = val[node_id(i, j, k)];
          if (!std::isfinite(v) || v == 0) continue;
          const double sg = v > 0 ? 1.0 : -1.0;
          bool extremum = true;
          for (int dk = -1; dk <= 1 && extremum; ++dk)
            for (int dj = -1; dj <= 1 && extremum; ++dj)
              for (int di = -1; di <= 1 && extremum; ++di) {
                if (!di && !dj && !dk) continue;
                const long ii = long(i) + di, jj = long(j) + dj, kk = long(k) + dk;
                if (ii < 0 || jj < 0 || kk < 0 || ii >= long(M) || jj >= long(M) || kk >= long(M))
                  continue;
                const double w = val[node_id(std::size_t(ii), std::size_t(jj), std::size_t(kk))];
                // Outside the ball (w = +inf): never lower; for ascents it is "other sign".
                if (sg > 0 ? !(v <= w) : (std::isfinite(w) && !(v >= w))) extremum = false;
                if (sg < 0 && !std::isfinite(w)) extremum = false;
              }
          if (!extremum) continue;
          ++starts;
          const auto found = descend(node_point(i, j, k), sg, h);
          if (!found) continue;
          const Point3* p = &found->first;
          // Skip points in cells the grid already saw, and duplicates of earlier descents.
          const Point3 q = (1.0 / h) * (*p - origin);
          const std::size_t ci = std::min(C - 1, std::size_t(std::max(0.0, q.x)));
          const std::size_t cj = std::min(C - 1, std::size_t(std::max(0.0, q.y)));
          const std::size_t ck = std::min(C - 1, std::size_t(std::max(0.0, q.z)));
          if (active[cell_id(ci, cj, ck)]) continue;
          bool dup = false;
          for (const Point3& e : extra)
            if (squared_distance(e, *p) < 0.25 * h * h) dup = true;
          if (!dup) {
            extra.push_back(*p);
            extra_inner.push_back(found->second);
          }
        }
    // Each new component: its point plus the first crossings of rays from the inner point found
    // by the descent in 14 directions (axes and diagonals), spread by FPS, up to kmin points.
    for (std::size_t e = 0; e < extra.size(); ++e) {
      const int g = groups++;
      out.push_back({extra[e], g});
      std::vector<Point3> hits;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const int nz = (dx != 0) + (dy != 0) + (dz != 0);
            if (nz != 1 && nz != 3) continue;
            const Point3 dir =
                (1.0 / std::sqrt(double(nz))) * Point3{double(dx), double(dy), double(dz)};
            if (const auto x = find_crossing(extra_inner[e], extra_inner[e] + 2.0 * h * dir))
              hits.push_back(x->point);
          }
      std::vector<double> dist(hits.size());
      for (std::size_t m = 0; m < hits.size(); ++m) dist[m] = squared_distance(hits[m], extra[e]);
      for (std::size_t added = 1; added < kmin && !hits.empty(); ++added) {
        const std::size_t far =
            std::size_t(std::max_element(dist.begin(), dist.end()) - dist.begin());
        if (!(dist[far] > 0)) break;
        out.push_back({hits[far], g});
        for (std::size_t m = 0; m < hits.size(); ++m)
          dist[m] = std::min(dist[m], squared_distance(hits[m], hits[far]));
      }
    }
  }
  if (out.empty())
    throw InvalidInput(
        "nothing to mesh: no point of the surface f = 0 found inside the bounding "
        "ball (f has one sign at every sample)");
  return out;
}

}  // namespace tessera::oracles
