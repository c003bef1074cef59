// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Sliver exudation: Cheng, Dey, Edelsbrunner, Facello, Teng, "Sliver exudation" (J. ACM
/// 2000). Points do not move: the weights of the vertices of slivers change so that the
/// regular triangulation flips the slivers away. The slivers (smallest dihedral angle below
/// `bound_deg`) are visited worst first; for each vertex v of a sliver, `steps` weights in
/// (0, (alpha N(v))^2] are tried (N(v) the distance from v to its nearest other vertex, taken
/// before any weight changes, alpha < 1/2 as in the paper, so that no vertex becomes hidden —
/// checked anyway), and the weight that maximises the
/// smallest dihedral angle of the changed cells is kept when it strictly improves on the cells it
/// replaces and the restricted surface is unchanged. Needs a regular MeshComplex
/// (Triangulation3::Kind::regular); weights should start at 0 (N(v) is read from the
/// triangulation's edges, which are the nearest-neighbour edges only then).

#include "tessera/optimize/relocation.h"

namespace tessera::optimize {

/// Options of exude().
struct ExudeOptions {
  double bound_deg = 25.0;  ///< cells below this smallest dihedral angle are slivers
  double alpha = 0.45;      ///< weights stay below (alpha N(v))^2, alpha < 1/2
  int steps = 6;            ///< weights tried per vertex
  int max_rounds = 4;       ///< sweeps over the slivers
  double max_seconds = 0;   ///< 0: no limit
};

/// Runs sliver exudation (see the file comment). Throws InvalidInput when the complex is not
/// regular.
PassReport exude(Relocator& r, const ExudeOptions& options = {});

}  // namespace tessera::optimize
