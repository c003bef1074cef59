// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Optimal Delaunay triangulation relaxation: Chen, "Mesh smoothing schemes based on optimal
/// Delaunay triangulations" (IMR 2004); Alliez, Cohen-Steiner, Yvinec, Desbrun, "Variational
/// tetrahedral meshing" (SIGGRAPH 2005). An interior vertex moves to sum |t| c_t / sum |t| over
/// its incident cells t (c_t the circumcenter), the minimiser of the ODT energy for a fixed
/// connectivity; the Delaunay connectivity is updated after every move (the triangulation's
/// move()). With a sizing field h, cells are weighted by the density 1/h^3 at their centroid.
/// A surface vertex gets the 2D analogue on its restricted facets (sum A_f cc_f / sum A_f, cc_f
/// the facet circumcenter), tangential part only, then projected onto the surface.

#include <functional>

#include "tessera/optimize/smoothing.h"

namespace tessera::optimize {

/// Options of odt().
struct OdtOptions {
  SmoothOptions sweep;
  /// Optional sizing field: cells weighted by 1 / h(centroid)^3. Empty: uniform density.
  std::function<double(const Point3&)> size;
};

/// ODT target of vertex v (see the file comment); nullopt when undefined (flat star).
std::optional<Point3> odt_target(const Relocator& r, Index v, VertexRole role,
                                 const std::function<double(const Point3&)>& size = {});

/// Runs ODT sweeps on the complex (see smoothing.h for the rules every move obeys).
PassReport odt(Relocator& r, const OdtOptions& options = {});

}  // namespace tessera::optimize
