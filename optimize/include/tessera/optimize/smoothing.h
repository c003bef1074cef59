// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The sweep shared by the two smoothers (ODT and Lloyd): Gauss-Seidel passes over the movable
/// vertices, each moved to a target given by the smoother, surface vertices within the surface
/// (the target's tangential part, then projected onto the surface with the oracle), every move
/// checked by Relocator with the `not_below` rule (floor = the global minimum dihedral angle at
/// the start of the sweep), so that a sweep never lowers the mesh's minimum dihedral angle.
/// Freezing and convergence as in CGAL Mesh_3's global optimizers (Tournois, Wormser, Alliez,
/// Desbrun, "Interleaving Delaunay refinement and optimization", SIGGRAPH 2009): a vertex whose
/// move is below freeze_ratio times its shortest edge is frozen for the remaining sweeps; the
/// pass stops when the largest relative move of a sweep is below `convergence`.

#include <functional>
#include <optional>

#include "tessera/optimize/relocation.h"

namespace tessera::optimize {

/// Options common to ODT and Lloyd.
struct SmoothOptions {
  int max_iterations = 10;      ///< sweeps
  double max_seconds = 0;       ///< 0: no limit
  double freeze_ratio = 0.01;   ///< move / shortest edge below which a vertex freezes
  double convergence = 0.02;    ///< stop when every move / shortest edge is below this
  bool move_surface = true;     ///< move surface vertices within the surface (else keep them)
  /// Largest tangential move of a surface vertex, as a fraction of its shortest edge.
  double surface_step = 0.3;
};

/// The target of vertex v for its role (Interior or Surface); nullopt leaves v in place.
using SmoothTarget = std::function<std::optional<Point3>(const Relocator&, Index v, VertexRole role)>;

/// Runs the sweep (see the file comment) with `target`; `name` goes into the report.
PassReport smooth(Relocator& r, const SmoothOptions& options, const SmoothTarget& target,
                  const char* name);

}  // namespace tessera::optimize
