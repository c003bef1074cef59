// SPDX-License-Identifier: MIT
#include "tessera/optimize/exude.h"

#include <chrono>
#include <cmath>
#include <vector>

#include "tessera/common/error.h"
#include "tessera/optimize/slivers.h"

namespace tessera::optimize {

PassReport exude(Relocator& r, const ExudeOptions& opt) {
  if (!r.triangulation().is_regular())
    throw InvalidInput("exude: the mesh complex must be built on a regular triangulation");
  if (!(opt.alpha > 0 && opt.alpha < 0.5)) throw InvalidInput("exude: alpha must be in (0, 1/2)");
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  PassReport rep;
  rep.name = "exude";
  rep.min_dihedral_before = r.global_min_dihedral();
  r.counters = {};
  const auto& dt = r.triangulation();
  const auto& rc = r.restricted();
  // N(v), the distance to the nearest other vertex, once: points do not move here, and with the
  // weights still 0 the triangulation is Delaunay, where the nearest neighbour is adjacent.
  std::vector<double> nearest(dt.vertex_capacity(), 0.0);
  for (Index v = 0; v < dt.vertex_capacity(); ++v)
    if (dt.is_vertex(v)) nearest[v] = r.shortest_edge(v);
  sliver_rounds(r, opt.bound_deg, opt.max_rounds, opt.max_seconds, t0, [&](Index v) {
    if (rc.vertex_kind(v) == refine::VertexKind::Far) return false;
    const double n = v < nearest.size() ? nearest[v] : 0.0;
    if (!(n > 0) || !std::isfinite(n)) return false;
    const double wmax = opt.alpha * opt.alpha * n * n;
    const double w0 = dt.weight(v);
    double best_w = w0, best = -1;
    for (int i = 1; i <= opt.steps; ++i) {
      const double w = wmax * double(i) / double(opt.steps);
      if (w == w0) continue;
      double m = 0;
      if (r.try_weight(v, w, {Acceptance::Mode::improve, 0}, /*keep=*/false, &m) && m > best) {
        best = m;
        best_w = w;
      }
    }
    return best_w != w0 && r.try_weight(v, best_w, {Acceptance::Mode::improve, 0});
  }, rep);
  rep.min_dihedral_after = r.global_min_dihedral();
  rep.counters = r.counters;
  rep.seconds = elapsed();
  return rep;
}

}  // namespace tessera::optimize
