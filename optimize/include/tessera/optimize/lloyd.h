// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Lloyd relaxation toward a centroidal Voronoi tessellation: Du, Faber, Gunzburger,
/// "Centroidal Voronoi tessellations: applications and algorithms" (SIAM Review 1999); as a
/// mesh optimizer in Tournois, Wormser, Alliez, Desbrun (SIGGRAPH 2009). An interior vertex
/// moves to the centroid of its Voronoi cell (the convex polyhedron whose vertices are the
/// circumcenters of its incident cells, decomposed into cones from the vertex over the faces
/// dual to its edges). A surface vertex moves to the centroid of its restricted Voronoi region
/// on the surface, approximated on its restricted facets by the barycentric dual region
/// (v, edge midpoints, facet centroids), tangential part only, then projected onto the surface.
/// Weakness: the Voronoi cell of an interior vertex next to the boundary is not clipped by the
/// surface (a move that would change the surface is refused by the Relocator instead).

#include "tessera/optimize/smoothing.h"

namespace tessera::optimize {

/// Options of lloyd().
struct LloydOptions {
  SmoothOptions sweep;
};

/// Lloyd target of vertex v (see the file comment); nullopt when undefined.
std::optional<Point3> lloyd_target(const Relocator& r, Index v, VertexRole role);

/// Runs Lloyd sweeps on the complex (see smoothing.h for the rules every move obeys).
PassReport lloyd(Relocator& r, const LloydOptions& options = {});

}  // namespace tessera::optimize
