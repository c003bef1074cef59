// SPDX-License-Identifier: MIT
#include "tessera/optimize/slivers.h"

#include <algorithm>

namespace tessera::optimize {

std::vector<Sliver> collect_slivers(const Relocator& r, double bound_deg) {
  std::vector<Sliver> out;
  r.triangulation().for_each_finite_cell([&](Index c) {
    if (r.restricted().label(c) == 0) return;
    const double a = r.cell_min_dihedral(c);
    if (a < bound_deg) out.push_back({a, c, r.restricted().stamp(c)});
  });
  std::sort(out.begin(), out.end(), [](const Sliver& a, const Sliver& b) {
    return a.angle_deg != b.angle_deg ? a.angle_deg < b.angle_deg : a.cell < b.cell;
  });
  return out;
}

bool sliver_alive(const Relocator& r, const Sliver& s) {
  return r.triangulation().is_cell_alive(s.cell) && !r.triangulation().is_infinite_cell(s.cell) &&
         r.restricted().stamp(s.cell) == s.stamp;
}

void sliver_rounds(const Relocator& r, double bound_deg, int max_rounds, double max_seconds,
                   std::chrono::steady_clock::time_point t0,
                   const std::function<bool(Index)>& improve, PassReport& rep) {
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  rep.stop = "iteration limit";
  for (int round = 0; round < max_rounds; ++round) {
    const std::vector<Sliver> slivers = collect_slivers(r, bound_deg);
    if (slivers.empty()) {
      rep.stop = "done";
      return;
    }
    ++rep.iterations;
    std::size_t improved = 0;
    for (const Sliver& s : slivers) {
      if (max_seconds > 0 && elapsed() > max_seconds) {
        rep.stop = "time limit";
        return;
      }
      if (!sliver_alive(r, s)) continue;
      Index verts[4];
      for (int k = 0; k < 4; ++k) verts[k] = r.triangulation().vertex(s.cell, k);
      for (Index v : verts)
        if (improve(v)) {
          ++improved;
          break;
        }
    }
    if (improved == 0) {
      rep.stop = "done";
      return;
    }
  }
}

}  // namespace tessera::optimize
