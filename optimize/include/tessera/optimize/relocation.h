// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// What the four optimizers share: trying one vertex move or one weight change on a
/// refine::MeshComplex and keeping it only when it is safe.
///
/// A change is kept only when
/// - the restricted Delaunay surface is unchanged: the same triangles with the same label pairs
///   (MeshComplex::surface_changed()), so the boundary keeps its topology and the labelled
///   region is bounded by the same triangles; or, when `allow_surface_flips` is set (the
///   default), it changed only by a local re-triangulation that keeps it a closed 2-manifold of
///   the same topology and no worse: as many triangles as before (with the same vertices, a
///   closed manifold's Euler characteristic is V - F/2), every vertex whose facets changed still
///   has a disk of restricted facets, every new triangle has its three vertices on the surface
///   and a label pair that was there before (Alliez, Cohen-Steiner, Yvinec, Desbrun 2005 let
///   the restricted surface follow the moves the same way);
/// - the smallest angle of the changed surface triangles is at least min(their smallest angle
///   before, min_facet_angle_deg), so a surface that met the facet-angle criterion still does;
/// - no vertex is lost (a move onto another vertex) or hidden (a weight change);
/// - the quality rule of the caller holds on the cells the change created, compared with the
///   cells it destroyed (only cells with a label != 0 count): `not_below` keeps the smallest
///   dihedral angle of the region at least min(old region minimum, floor) — so the mesh's global
///   minimum never decreases when `floor` is the global minimum before the pass — and `improve`
///   asks for a strictly larger region minimum (sliver perturbation and exudation).
/// A refused change is undone (the Delaunay/regular triangulation of a point set is unique under
/// the kernel's symbolic perturbation, so undoing restores the same cells).
/// Every cell of a Delaunay or regular triangulation is positively oriented by construction, so
/// no optimizer can invert a cell; validate() of the triangulation checks it.

#include <array>
#include <cstddef>
#include <optional>
#include <string>

#include "tessera/kernel/point.h"
#include "tessera/refine/mesh_complex.h"

namespace tessera::optimize {

/// How an optimizer may treat a vertex.
enum class VertexRole {
  Fixed,     ///< far points, vertices near the far points, surface vertices on a junction of
             ///< several patches or labels, or with a non-disk restricted star: never moved
  Surface,   ///< on one smooth patch (one label pair): moved within the surface and reprojected
  Interior,  ///< inside the domain: moved freely
};

/// The quality rule a change must satisfy (see the file comment).
struct Acceptance {
  enum class Mode { not_below, improve } mode = Mode::not_below;
  double floor_deg = 0;  ///< `not_below`: the region minimum may drop to this, no further
};

/// Counts of tried and refused changes.
struct ChangeCounters {
  std::size_t tried = 0, accepted = 0;
  std::size_t refused_surface = 0;     ///< the restricted surface would change
  std::size_t refused_quality = 0;     ///< the quality rule failed
  std::size_t refused_projection = 0;  ///< no surface point found for a surface vertex
  std::size_t refused_lost = 0;        ///< the vertex would merge with another or be hidden
  ChangeCounters& operator+=(const ChangeCounters& o);
};

/// What one optimizer pass did.
struct PassReport {
  std::string name;                 ///< "odt", "lloyd", "perturb" or "exude"
  std::size_t iterations = 0;       ///< sweeps over the vertices (odt, lloyd) or sliver rounds
  double seconds = 0;
  double min_dihedral_before = 180, min_dihedral_after = 180;  ///< over labelled cells
  ChangeCounters counters;
  std::string stop;                 ///< "converged", "iteration limit", "time limit", "done"
};

/// Tries moves and weight changes on a MeshComplex (see the file comment).
class Relocator {
 public:
  explicit Relocator(refine::MeshComplex& mc);

  refine::MeshComplex& complex() { return mc_; }
  const delaunay::Triangulation3& triangulation() const { return mc_.triangulation(); }
  const refine::RestrictedComplex& restricted() const { return mc_.complex(); }

  /// Role of vertex v now (it changes as the mesh changes).
  VertexRole role(Index v) const;
  /// Smallest dihedral angle (degrees) of live finite cell c.
  double cell_min_dihedral(Index c) const;
  /// Smallest dihedral angle over the labelled cells incident to v (180 when none).
  double star_min_dihedral(Index v) const;
  /// Smallest dihedral angle over all labelled cells (180 when none).
  double global_min_dihedral() const;
  /// Unit normal of the surface at surface vertex v (area-weighted normals of its restricted
  /// facets, oriented toward the lower label); nullopt when degenerate.
  std::optional<Point3> surface_normal(Index v) const;
  /// The surface point nearest to q along the line through q with direction n (unit), searched
  /// within `reach` on both sides with the oracle; nullopt when the line misses the surface.
  std::optional<Point3> project_to_surface(const Point3& q, const Point3& n, double reach) const;
  /// Shortest edge from v to an adjacent finite vertex.
  double shortest_edge(Index v) const;

  /// Moves v to p and keeps the move when the rule holds (see the file comment); returns true
  /// when kept. `new_min`, when given, receives the created region's minimum.
  bool try_move(Index v, const Point3& p, const Acceptance& rule, double* new_min = nullptr);
  /// Sets the weight of v (regular complex) and keeps it when the rule holds; `keep == false`
  /// always undoes (a trial), reporting the created region's minimum in `new_min` and whether it
  /// would have been kept.
  bool try_weight(Index v, double w, const Acceptance& rule, bool keep = true,
                  double* new_min = nullptr);

  ChangeCounters counters;
  /// Accept local re-triangulations of the surface (see the file comment); false: the surface
  /// must stay combinatorially identical.
  bool allow_surface_flips = true;
  /// The facet-angle criterion the surface was refined with (see the file comment).
  double min_facet_angle_deg = 30;

 private:
  // The surface rule of the file comment for the last operation, v having been at v_pos.
  bool surface_ok(Index v, const Point3& v_pos) const;
  // Minimum over the labelled destroyed cells of the last operation, with v at `v_pos`.
  double destroyed_min(Index v, const Point3& v_pos) const;
  // Minimum over the labelled created cells of the last operation.
  double created_min() const;
  bool rule_holds(const Acceptance& rule, double old_min, double new_min) const;

  refine::MeshComplex& mc_;
};

}  // namespace tessera::optimize
