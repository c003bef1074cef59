// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The top-level mesher: Delaunay refinement of a domain given by an oracle.
///
/// Surface: Chew, "Guaranteed-quality mesh generation for curved surfaces" (SoCG 1993) and
/// Boissonnat & Oudot, "Provably good sampling and meshing of surfaces" (Graphical Models 2005):
/// insert the centres of the surface Delaunay balls of bad restricted facets, largest ball first,
/// until every facet satisfies FacetCriteria; with FacetCriteria::manifold, then also refine
/// around every vertex whose restricted facets do not form a disk (largest incident ball first),
/// as CGAL's Manifold_tag does.
/// Volume: Oudot, Rineau & Yvinec, "Meshing volumes bounded by smooth surfaces" (IMR 2005) and
/// Rineau & Yvinec's Mesh_3 rules: a bad facet always before a bad cell; a bad cell (radius-edge
/// ratio or circumradius too large) gets its circumcenter, unless that point lies inside a
/// surface Delaunay ball, in which case that facet is refined instead.
/// The output surface is the restricted Delaunay surface, which is exactly the boundary of the
/// labelled cells (see restricted_complex.h).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tessera/common/mesh_data.h"
#include "tessera/oracles/oracle.h"
#include "tessera/refine/criteria.h"

namespace tessera::refine {

/// Why refinement stopped.
enum class MeshStatus {
  Done,          ///< every element satisfies the criteria
  VertexBudget,  ///< Budget::max_vertices reached
  TimeBudget,    ///< Budget::max_seconds reached
  NotManifold,   ///< every queue emptied, but the manifold criterion failed at some vertex whose
                 ///< refinement point was already a vertex: the surface is not a manifold
};

/// "done", "vertex budget", "time budget" or "not manifold" (the tools' `status` JSON value).
const char* to_string(MeshStatus status);

/// A progress report, sent about every MeshOptions::progress_seconds.
struct MeshProgress {
  const char* phase = "";        ///< "surface" or "volume"
  std::size_t vertices = 0;      ///< vertices in the triangulation (far points excluded)
  std::size_t surface_facets = 0;
  std::size_t bad_facets = 0;    ///< facet queue size (stale entries included)
  std::size_t bad_cells = 0;     ///< cell queue size (stale entries included)
  double seconds = 0;            ///< elapsed wall time
};

/// Options of mesh_domain().
struct MeshOptions {
  FacetCriteria facet;           ///< surface criteria (CGAL names)
  CellCriteria cell;             ///< cell criteria (CGAL names), ignored when surface_only
  Budget budget;                 ///< vertex and time budgets
  bool surface_only = false;     ///< stop after the surface (no cell refinement, no TetMesh)
  std::uint64_t seed = 0;        ///< reserved for randomized choices (none yet)
  std::size_t initial_points = 40;  ///< hint passed to Oracle::initial_points()
  bool validate = false;         ///< at the end, run the triangulation's and the complex's checks
  bool measure = true;           ///< fill MeshResult::surface_stats (costs one oracle query per
                                 ///< triangle for max_surface_distance)
  /// Called with progress about every progress_seconds (never called when empty).
  std::function<void(const MeshProgress&)> progress;
  double progress_seconds = 1.0;
};

/// Topology and geometry summary of the output surface.
struct SurfaceStats {
  std::size_t vertices = 0;          ///< vertices of the surface mesh
  std::size_t facets = 0;            ///< triangles
  std::size_t edges = 0;             ///< distinct edges
  int components = 0;                ///< connected components (through shared edges)
  long euler_characteristic = 0;     ///< V - E + F
  bool manifold = false;             ///< every edge in two triangles, every vertex link a disk
  bool watertight = false;           ///< no edge in fewer than two triangles
  bool oriented = false;             ///< every edge used once in each direction
  double min_facet_angle_deg = 180;  ///< smallest triangle angle (180 when no triangle)
  /// Largest |circumcenter(f) - c_f| over the facets (the facet-distance criterion's measure).
  double max_center_distance = 0;
  /// Largest distance from a facet centroid to the boundary, measured with the oracle along the
  /// facet normal (0 when the oracle finds no crossing within the facet's circumradius).
  double max_surface_distance = 0;
};

/// Result of mesh_domain().
struct MeshResult {
  MeshStatus status = MeshStatus::Done;
  TriangleSurface surface;      ///< restricted Delaunay surface, outward oriented (normals point
                                ///< to the lower label), with patch indices
  TetMesh volume;               ///< cells with label != 0 (empty when surface_only)
  /// The surface Delaunay ball (c_f, r_f) of each triangle of `surface` (same order).
  std::vector<oracles::Sphere3> surface_balls;
  SurfaceStats surface_stats;   ///< measured on `surface`
  std::size_t surface_vertices_inserted = 0;  ///< initial points and surface-ball centres
  std::size_t volume_vertices_inserted = 0;   ///< cell circumcenters
  std::size_t far_vertices = 0;               ///< bounding points (not in the output)
  std::size_t encroachments = 0;  ///< cell circumcenters rejected for a surface ball
  std::size_t manifold_steps = 0; ///< insertions made for the manifold criterion
  std::size_t sliver_steps = 0;   ///< cells refined only for CellCriteria::min_dihedral_deg
  bool sliver_budget_reached = false;  ///< the dihedral bound was dropped (see CellCriteria)
  std::size_t missed_crossings = 0;  ///< bipolar dual edges where the oracle found no crossing
  std::size_t duplicate_points = 0;  ///< refinement points that were already vertices
  double volume_measure = 0;    ///< total volume of the output cells
  /// With MeshOptions::validate: the triangulation's validate() and the restricted complex's
  /// from-scratch comparison (RestrictedComplex::validate); true when not asked.
  bool triangulation_valid = true;
  bool complex_valid = true;
  std::string validation_message;   ///< first failure, empty when valid
  double seconds_refine = 0;    ///< refinement (surface + volume)
  double seconds_surface = 0;   ///< of which before the first cell refinement (the surface phase)
  double seconds_extract = 0;   ///< building the outputs and stats
  double seconds_total = 0;
};

/// The scale of a domain that mesh_domain() accepts (and of a mesh that optimize::mesh_quality()
/// measures): coordinates within kMaxDomainScale, a bounding radius (an extent) of at least
/// kMinDomainScale. Lengths are squared and multiplied in double: the octahedron scaled by 2^k
/// meshed identically for |k| <= 125, then silently wrong; 2^100 leaves a margin.
inline constexpr double kMaxDomainScale = 0x1p100;
inline constexpr double kMinDomainScale = 0x1p-100;

/// Throws InvalidInput (one line, starting with `what`, saying "rescale the input") unless
/// size >= kMinDomainScale and reach <= kMaxDomainScale (false on NaN): `size` a bounding radius
/// or extent, `reach` the largest absolute coordinate. The one range test of mesh_domain() and
/// optimize::mesh_quality().
void check_scale(const std::string& what, double size, double reach);

/// check_scale() on the oracle's bounding sphere. mesh_domain() calls it first; a tool may call
/// it before deriving defaults from the domain's size.
void check_domain_scale(const oracles::Oracle& oracle);

/// Meshes the domain of `oracle`: surface refinement, then (unless options.surface_only) volume
/// refinement. Throws InvalidInput for invalid criteria, an empty domain, or a domain outside
/// kMinDomainScale..kMaxDomainScale (rescale such input). Never loops forever:
/// the budgets stop it and `status` says so.
MeshResult mesh_domain(const oracles::Oracle& oracle, const MeshOptions& options);

class MeshComplex;

/// As above, refining into `complex` (which must be empty, built over the oracle to mesh) and
/// leaving the triangulation and restricted complex there for the optimizers (optimize/). A
/// regular `complex` (Triangulation3::Kind::regular) gives the same mesh up to the
/// perturbation of degenerate cases, and is what sliver exudation needs.
MeshResult mesh_domain(MeshComplex& complex, const MeshOptions& options);

/// Rebuilds the outputs of `result` (surface, surface balls, volume, volume_measure, surface
/// stats, validation, missed_crossings, seconds_extract) from the current state of `complex`,
/// e.g. after an optimizer changed it. The other fields are left as they are.
void extract_result(const MeshComplex& complex, const MeshOptions& options, MeshResult& result);

/// Measures a triangle surface (components, Euler characteristic, manifoldness, orientation,
/// min angle). Distances are left at 0 (they need the oracle).
SurfaceStats surface_topology(const TriangleSurface& surface);

}  // namespace tessera::refine
