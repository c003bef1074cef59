// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Farthest-point sampling steps shared by the oracles' initial_points() (private to
/// oracles/src): dist[m] is the squared distance of candidate m to the points chosen so far.

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

#include "tessera/kernel/point.h"

namespace tessera::oracles::detail {

/// Index of the first largest entry (std::max_element's answer; 0 when empty).
inline std::size_t first_max(const std::vector<double>& dist) {
  return std::size_t(std::max_element(dist.begin(), dist.end()) - dist.begin());
}

/// Adds q to the chosen points: dist[m] = min(dist[m], |pts[m] - q|^2), and returns the index
/// of the first largest new entry (the next farthest candidate), in one pass instead of a
/// min-update pass and a max_element pass.
inline std::size_t shrink_and_argmax(const std::vector<Point3>& pts, const Point3& q,
                                     std::vector<double>& dist) {
  std::size_t best = 0;
  double best_d = -std::numeric_limits<double>::infinity();
  for (std::size_t m = 0; m < pts.size(); ++m) {
    const double nd = std::min(dist[m], squared_distance(pts[m], q));
    dist[m] = nd;
    if (nd > best_d) {
      best_d = nd;
      best = m;
    }
  }
  return best;
}

}  // namespace tessera::oracles::detail
