// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Sliver perturbation: Tournois, Srinivasan, Alliez, "Perturbing slivers in 3D Delaunay
/// meshes" (IMR 2009). The cells whose smallest dihedral angle is below `bound_deg` are visited
/// worst first; for each of its movable vertices v, v is moved along the gradient of the
/// smallest dihedral angle of its star (numerical central differences), with decreasing steps
/// (fractions of v's shortest edge), then along `random_tries` random directions. A move is kept
/// only when the smallest dihedral angle over the cells it changes strictly increases
/// (Relocator's `improve` rule) and the restricted surface is unchanged; surface vertices move
/// within the tangent plane and are projected back onto the surface. The pass stops when no
/// sliver below the bound can be improved, or at `max_rounds` or `max_seconds`.

#include <cstdint>

#include "tessera/optimize/relocation.h"

namespace tessera::optimize {

/// Options of perturb().
struct PerturbOptions {
  double bound_deg = 25.0;   ///< cells below this smallest dihedral angle are slivers
  int max_rounds = 6;        ///< sweeps over the slivers
  double max_seconds = 0;    ///< 0: no limit
  int random_tries = 2;      ///< random directions tried after the gradient
  bool move_surface = true;  ///< perturb surface vertices (within the surface)
  std::uint64_t seed = 1;
};

/// Runs sliver perturbation (see the file comment).
PassReport perturb(Relocator& r, const PerturbOptions& options = {});

}  // namespace tessera::optimize
