// SPDX-License-Identifier: MIT
#include "tessera/optimize/smoothing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace tessera::optimize {

PassReport smooth(Relocator& r, const SmoothOptions& opt, const SmoothTarget& target,
                  const char* name) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  PassReport rep;
  rep.name = name;
  rep.min_dihedral_before = r.global_min_dihedral();
  r.counters = {};
  rep.stop = "iteration limit";
  const auto& dt = r.triangulation();
  std::vector<char> frozen;
  double floor = rep.min_dihedral_before;
  for (int it = 0; it < opt.max_iterations; ++it) {
    if (opt.max_seconds > 0 && elapsed() > opt.max_seconds) {
      rep.stop = "time limit";
      break;
    }
    ++rep.iterations;
    if (frozen.size() < dt.vertex_capacity()) frozen.resize(dt.vertex_capacity(), 0);
    double largest = 0;
    std::size_t moved = 0;
    const Index n = dt.vertex_capacity();
    for (Index v = 0; v < n; ++v) {
      if (frozen[v] || !dt.is_vertex(v)) continue;
      const VertexRole role = r.role(v);
      if (role == VertexRole::Fixed || (role == VertexRole::Surface && !opt.move_surface)) continue;
      const auto goal = target(r, v, role);
      if (!goal || !is_finite(*goal)) continue;
      const Point3 p = dt.point(v);
      const double h = r.shortest_edge(v);
      if (!(h > 0) || !std::isfinite(h)) continue;
      Point3 q = *goal;
      if (role == VertexRole::Surface) {
        const auto nrm = r.surface_normal(v);
        if (!nrm) continue;
        Point3 t = q - p;
        t = t - dot(t, *nrm) * (*nrm);
        const double len = norm(t);
        if (len > opt.surface_step * h) t = (opt.surface_step * h / len) * t;
        const auto on = r.project_to_surface(p + t, *nrm, h);
        if (!on) {
          ++r.counters.tried;
          ++r.counters.refused_projection;
          continue;
        }
        q = *on;
      }
      const double rel = norm(q - p) / h;
      if (rel < opt.freeze_ratio) {
        frozen[v] = 1;
        continue;
      }
      if (r.try_move(v, q, {Acceptance::Mode::not_below, floor})) {
        ++moved;
        largest = std::max(largest, rel);
      }
      if (opt.max_seconds > 0 && (v & 255) == 0 && elapsed() > opt.max_seconds) break;
    }
    floor = r.global_min_dihedral();
    if (moved == 0 || largest < opt.convergence) {
      rep.stop = "converged";
      break;
    }
  }
  rep.min_dihedral_after = r.global_min_dihedral();
  rep.counters = r.counters;
  rep.seconds = elapsed();
  return rep;
}

}  // namespace tessera::optimize
