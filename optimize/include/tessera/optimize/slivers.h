// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The sliver list shared by perturbation and exudation: labelled cells whose smallest dihedral
/// angle is below a bound, worst first, each with the creation stamp that tells whether it
/// still exists when its turn comes.

#include <cstdint>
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

}  // namespace tessera::optimize
