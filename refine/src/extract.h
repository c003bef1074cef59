// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Private: building the output meshes from the restricted complex (refine/mesher.h).

#include "tessera/common/mesh_data.h"
#include "tessera/oracles/oracle.h"
#include "tessera/refine/mesher.h"
#include "tessera/refine/restricted_complex.h"
#include "tessera/delaunay/triangulation3.h"

namespace tessera::refine::detail {

/// The restricted facets as an oriented triangle surface (normal toward the lower label), with
/// their patch indices; vertices renumbered 0..#V-1 in order of first use.
TriangleSurface extract_surface(const delaunay::Triangulation3& dt, const RestrictedComplex& rc,
                                std::vector<oracles::Sphere3>* balls = nullptr);

/// The cells of label != 0 (positively oriented), their labels, and the restricted facets as
/// boundary triangles (oriented as in extract_surface, with patches). Adds the total volume to
/// `volume`.
TetMesh extract_volume(const delaunay::Triangulation3& dt, const RestrictedComplex& rc, double& volume);

/// Largest |circumcenter(f) - c_f| over the live restricted facets.
double max_center_distance(const delaunay::Triangulation3& dt, const RestrictedComplex& rc);

/// Largest distance from a triangle centroid to the boundary along the triangle normal (searched
/// within the triangle's circumradius on both sides).
double max_surface_distance(const TriangleSurface& s, const oracles::Oracle& oracle);

}  // namespace tessera::refine::detail
