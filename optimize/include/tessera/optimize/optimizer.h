// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The optimizer sequence of `tessera-mesh --optimize odt,lloyd,perturb,exude`: each optimizer
/// is a separate pass over a refine::MeshComplex (odt.h, lloyd.h, perturb.h, exude.h), always
/// run in the literature's order ODT, Lloyd, perturbation, exudation whatever the order given
/// (as CGAL Mesh_3 does: smoothing first, then the sliver removers, exudation last because it
/// leaves weights that a later move would have to reset).

#include <string>
#include <vector>

#include "tessera/optimize/exude.h"
#include "tessera/optimize/lloyd.h"
#include "tessera/optimize/odt.h"
#include "tessera/optimize/perturb.h"

namespace tessera::optimize {

/// One optimizer.
enum class Optimizer { odt, lloyd, perturb, exude };

/// Parses "odt,lloyd,perturb,exude" (any subset, any order, no repeats); throws InvalidInput
/// naming the unknown or repeated entry. The result is in the canonical order.
std::vector<Optimizer> parse_optimizers(const std::string& list);

/// True when the list needs a regular complex (it contains exude).
bool needs_regular(const std::vector<Optimizer>& list);

/// Options of every pass and a time limit for the whole sequence.
struct OptimizeOptions {
  std::vector<Optimizer> sequence;
  OdtOptions odt;
  LloydOptions lloyd;
  PerturbOptions perturb;
  ExudeOptions exude;
  double max_seconds = 0;  ///< whole sequence; 0: no limit (each pass also has its own)
  /// The facet-angle criterion of the refinement: surface moves keep every changed triangle's
  /// smallest angle at least min(its angle before, this).
  double facet_angle_deg = 30;
  /// Let the restricted surface be re-triangulated locally (relocation.h).
  bool allow_surface_flips = true;
};

/// What optimize_mesh() did.
struct OptimizeReport {
  std::vector<PassReport> passes;
  double seconds = 0;
  double min_dihedral_before = 180, min_dihedral_after = 180;
};

/// Runs the passes of options.sequence in canonical order on `complex`. Throws InvalidInput when
/// exude is asked for on a Delaunay (not regular) complex.
OptimizeReport optimize_mesh(refine::MeshComplex& complex, const OptimizeOptions& options);

}  // namespace tessera::optimize
