// SPDX-License-Identifier: MIT
#include "tessera/optimize/perturb.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "tessera/optimize/quality.h"
#include "tessera/optimize/slivers.h"

namespace tessera::optimize {
namespace {

// Smallest dihedral angle over the labelled cells of `star` with v placed at p.
double star_min_at(const Relocator& r, const std::vector<Index>& star, Index v, const Point3& p) {
  const auto& dt = r.triangulation();
  double m = 180;
  for (Index c : star) {
    if (r.restricted().label(c) == 0) continue;
    Point3 q[4];
    for (int k = 0; k < 4; ++k) {
      const Index w = dt.vertex(c, k);
      q[k] = w == v ? p : dt.point(w);
    }
    const auto ang = dihedral_angles_deg(q[0], q[1], q[2], q[3]);
    m = std::min(m, *std::min_element(ang.begin(), ang.end()));
  }
  return m;
}

// Tries to improve the star of v by moving it along `dir` (unit) with decreasing steps.
bool try_direction(Relocator& r, Index v, VertexRole role, Point3 dir, double h) {
  const Point3 p = r.triangulation().point(v);
  std::optional<Point3> nrm;
  if (role == VertexRole::Surface) {
    nrm = r.surface_normal(v);
    if (!nrm) return false;
    dir = dir - dot(dir, *nrm) * (*nrm);
    const double len = norm(dir);
    if (!(len > 1e-12)) return false;
    dir = (1.0 / len) * dir;
  }
  for (double step : {0.2, 0.1, 0.05, 0.025}) {
    Point3 q = p + (step * h) * dir;
    if (role == VertexRole::Surface) {
      const auto on = r.project_to_surface(q, *nrm, h);
      if (!on) {
        ++r.counters.tried;
        ++r.counters.refused_projection;
        continue;
      }
      q = *on;
    }
    if (r.try_move(v, q, {Acceptance::Mode::improve, 0})) return true;
  }
  return false;
}

}  // namespace

PassReport perturb(Relocator& r, const PerturbOptions& opt) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  PassReport rep;
  rep.name = "perturb";
  rep.min_dihedral_before = r.global_min_dihedral();
  r.counters = {};
  std::mt19937_64 rng(opt.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const auto& dt = r.triangulation();
  std::vector<Index> star;
  sliver_rounds(r, opt.bound_deg, opt.max_rounds, opt.max_seconds, t0, [&](Index v) {
    const VertexRole role = r.role(v);
    if (role == VertexRole::Fixed || (role == VertexRole::Surface && !opt.move_surface)) return false;
    const double h = r.shortest_edge(v);
    if (!(h > 0) || !std::isfinite(h)) return false;
    dt.incident_cells(v, star);
    const Point3 p = dt.point(v);
    // Gradient of the star's smallest dihedral angle, central differences.
    const double d = 1e-3 * h;
    Point3 g{0, 0, 0};
    for (int i = 0; i < 3; ++i) {
      Point3 e{0, 0, 0};
      e[std::size_t(i)] = d;
      const double f = star_min_at(r, star, v, p + e) - star_min_at(r, star, v, p - e);
      g[std::size_t(i)] = f / (2 * d);
    }
    const double gl = norm(g);
    if (gl > 0 && std::isfinite(gl) && try_direction(r, v, role, (1.0 / gl) * g, h)) return true;
    for (int t = 0; t < opt.random_tries; ++t) {
      Point3 dir{gauss(rng), gauss(rng), gauss(rng)};
      const double l = norm(dir);
      if (l > 0 && try_direction(r, v, role, (1.0 / l) * dir, h)) return true;
    }
    return false;
  }, rep);
  rep.min_dihedral_after = r.global_min_dihedral();
  rep.counters = r.counters;
  rep.seconds = elapsed();
  return rep;
}

}  // namespace tessera::optimize
