// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Refinement criteria with CGAL Mesh_3's names and meanings (design guide, "Refinement
/// engine": criteria are plain structs with documented defaults; sizing fields are callables).
///
/// Surface criteria follow Boissonnat & Oudot, "Provably good sampling and meshing of surfaces"
/// (Graphical Models 2005) and Chew, "Guaranteed-quality mesh generation for curved surfaces"
/// (SoCG 1993); cell criteria follow Oudot, Rineau & Yvinec, "Meshing volumes bounded by smooth
/// surfaces" (IMR 2005).

#include <functional>

#include "tessera/kernel/point.h"

namespace tessera::refine {

/// A sizing field: the bound to use at a point (must be > 0 where it is evaluated).
using SizingField = std::function<double(const Point3&)>;

/// Criteria on restricted (surface) facets. A facet is bad when any bound is violated, or when
/// one of its vertices is not on the surface (Oudot-Rineau-Yvinec). The topological guarantee of
/// Boissonnat-Oudot needs a size (or distance) bound small enough for the surface: with neither
/// (angle and manifold criteria only) refinement still terminates, but a coarse sample can miss
/// handles or merge components (e.g. the tangle cube: 3 components instead of 1).
struct FacetCriteria {
  /// Lower bound on the facet's minimum angle, in degrees; 0 disables. Termination is
  /// guaranteed for angles <= 30 degrees (Chew; Boissonnat-Oudot).
  double angle_deg = 30.0;
  /// Upper bound on the radius r_f of the surface Delaunay ball; 0 disables.
  double size = 0.0;
  /// Optional sizing field for the radius bound (overrides `size` where set).
  SizingField size_field;
  /// Upper bound on the distance between the facet's circumcenter and the center c_f of its
  /// surface Delaunay ball; 0 disables.
  double distance = 0.0;
  /// Refine until the restricted Delaunay surface is a 2-manifold (every restricted edge has two
  /// facets, every vertex's facets form a disk) and every facet has its vertices on the surface.
  bool manifold = true;
};

/// Criteria on cells of the volume mesh.
struct CellCriteria {
  /// Upper bound on circumradius / shortest edge; 0 disables. Termination is guaranteed for
  /// ratios >= 2 (Oudot-Rineau-Yvinec; Shewchuk).
  double radius_edge_ratio = 2.0;
  /// Upper bound on the circumradius; 0 disables.
  double size = 0.0;
  /// Lower bound on the cell's smallest dihedral angle, in degrees; 0 disables. Not one of
  /// CGAL's criteria: a sliver (four nearly cospherical vertices, radius-edge ratio fine,
  /// volume nearly zero) passes the two above, and Delaunay refinement alone leaves them (CGAL
  /// relies on the perturbation and exudation optimizers). A cell below the bound is refined
  /// like any bad cell (its circumcenter, or the surface facet it encroaches), after the size
  /// and ratio bounds (it is queued by its circumradius like the others). This carries no
  /// termination guarantee (Cheng, Dey & Shewchuk, "Delaunay Mesh Generation", 2012, ch. 8:
  /// only perturbation and exudation are proven to remove slivers), so the refiner spends at
  /// most as many insertions on it as on everything else and then stops applying it (reported
  /// in MeshResult::sliver_budget_reached). Measured: 5 degrees costs 1-5% more vertices on the
  /// catalog, the shared surfaces and labeled images, and removes every cell below it.
  double min_dihedral_deg = 5.0;
  /// Optional sizing field for the circumradius bound (overrides `size` where set).
  SizingField size_field;
};

/// Budgets that make every refiner stop even for inadmissible parameters (reported as status).
struct Budget {
  std::size_t max_vertices = 50'000'000;  ///< stop when the triangulation has this many vertices
  double max_seconds = 0.0;               ///< stop after this wall time; 0 = no limit
};

/// Checks the values (finite, non-negative, angle < 60 degrees since no triangle has a larger
/// minimum angle, ratio either 0 or > 0) and throws tessera::InvalidInput naming the criterion.
void validate(const FacetCriteria& c);
/// Checks the values of cell criteria; throws tessera::InvalidInput naming the criterion. The
/// radius-edge ratio must be 0 (no bound) or at least kMinRadiusEdgeRatio.
void validate(const CellCriteria& c);
/// Checks a budget (max_vertices > 0, max_seconds finite and >= 0); throws tessera::InvalidInput.
void validate(const Budget& b);

/// sqrt(6)/4 (rounded up), the radius-edge ratio of the regular tetrahedron, the smallest of any
/// tetrahedron: a bound below it can never be met.
inline constexpr double kMinRadiusEdgeRatio = 0.61238;

/// The facet size bound at p: size_field(p) if set, else `size` (0 = unbounded).
double facet_size_at(const FacetCriteria& c, const Point3& p);
/// The cell size bound at p: size_field(p) if set, else `size` (0 = unbounded).
double cell_size_at(const CellCriteria& c, const Point3& p);

}  // namespace tessera::refine
