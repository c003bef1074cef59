// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The sliver list shared by perturbation and exudation: labelled cells whose smallest dihedral
/// angle is below a bound, worst first, each with the creation stamp that tells whether it
/// still exists when its turn comes.

#include <chrono>
#include <cstdint>
#include <functional>
#include <vector>

#include "tessera/optimize/relocation.h"

namespace tessera::optimize {

/// One sliver of the list.
struct Sliver {
  double angle_deg;
  Index cell;
  std::uint32_t stamp;
};

/// Labelled cells with smallest dihedral angle below `bound_deg`, sorted by angle (worst first).
std::vector<Sliver> collect_slivers(const Relocator& r, double bound_deg);

/// True when the sliver's cell is still the one listed (alive, same stamp).
bool sliver_alive(const Relocator& r, const Sliver& s);

/// The rounds shared by perturbation and exudation: up to `max_rounds` sweeps over the slivers
/// below `bound_deg` (worst first); for every sliver still alive, `improve(v)` is called on its
/// four vertices in turn (read before the first attempt: a refused change is undone, but cell ids
/// may differ) until one returns true, which counts the sliver as improved. Stops with
/// rep.stop = "done" when no sliver is left or a round improved none, "time limit" once
/// `max_seconds` (> 0) have passed since `t0`, else "iteration limit"; counts rounds in
/// rep.iterations.
void sliver_rounds(const Relocator& r, double bound_deg, int max_rounds, double max_seconds,
                   std::chrono::steady_clock::time_point t0,
                   const std::function<bool(Index)>& improve, PassReport& rep);

}  // namespace tessera::optimize
