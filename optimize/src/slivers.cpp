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

}  // namespace tessera::optimize
