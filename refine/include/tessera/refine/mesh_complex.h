// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The state a refiner leaves behind and an optimizer works on: a Triangulation3 together with
/// its restricted Delaunay complex, kept in step through the triangulation's observer (CGAL
/// calls the equivalent "C3T3", Mesh_complex_3_in_triangulation_3).
///
/// Every operation (insert, move, set_weight) goes to the triangulation and then updates the
/// complex from the cells the operation destroyed and created; the restricted facets the
/// operation released are recorded (as vertex triples with their label pair) before they are
/// lost, so that a caller can tell whether the boundary changed (surface_changed()).

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "tessera/delaunay/triangulation3.h"
#include "tessera/oracles/oracle.h"
#include "tessera/refine/restricted_complex.h"

namespace tessera::refine {

/// One restricted facet, independent of record ids: sorted vertex triple and its two labels
/// (smaller first).
struct FacetKey {
  std::array<Index, 3> v{};
  int label_lo = 0, label_hi = 0;
  auto operator<=>(const FacetKey&) const = default;
};

/// Triangulation + restricted complex + the glue between them (see the file comment).
class MeshComplex {
 public:
  /// An empty complex over `oracle` (which must outlive it). `kind == regular` is needed by
  /// sliver exudation (vertex weights); refinement inserts weight-0 points either way.
  explicit MeshComplex(const oracles::Oracle& oracle,
                       delaunay::Triangulation3::Kind kind = delaunay::Triangulation3::Kind::delaunay);
  MeshComplex(const MeshComplex&) = delete;
  MeshComplex& operator=(const MeshComplex&) = delete;
  ~MeshComplex();

  const delaunay::Triangulation3& triangulation() const { return dt_; }
  const RestrictedComplex& complex() const { return rc_; }
  const oracles::Oracle& oracle() const { return oracle_; }

  /// Inserts the far bounding points (8 cube corners at 4 bounding radii) and evaluates the
  /// initial cells. Must be the first operation.
  void insert_far_points();
  /// Number of far vertices.
  std::size_t far_vertices() const { return far_count_; }

  /// Inserts p as a vertex of kind `kind`; NONE when p was already a vertex (`outcome` says
  /// what happened). Updates the complex; changes() lists what changed.
  Index insert(const Point3& p, Index hint, VertexKind kind,
               delaunay::InsertOutcome* outcome = nullptr);
  /// insert(), unless `veto` refuses p's conflict region (Triangulation3::insert_unless): then
  /// nothing changes and NONE is returned (outcome `vetoed`).
  Index insert_unless(const Point3& p, Index hint, VertexKind kind, const delaunay::ConflictVeto& veto,
                      delaunay::InsertOutcome* outcome = nullptr);
  /// Moves vertex v to p (Triangulation3::move) and updates the complex. Returns the vertex
  /// index of the moved point (v unless p duplicates another vertex, which then absorbs v).
  Index move(Index v, const Point3& p);
  /// Sets the weight of vertex v (regular kind only) and updates the complex.
  void set_weight(Index v, double w);

  /// What the last operation changed in the complex.
  const ComplexChanges& changes() const { return changes_; }

  /// Whether operations keep the history read by the accessors below (destroyed_cells() ...
  /// created_facets(), surface_changed()). On by default (the optimizers need it); a refiner
  /// that reads only changes() turns it off: sorting the released and created facet keys and
  /// copying the destroyed cells was about 10% of a small volume run. While off, those
  /// accessors return empty lists.
  void record_history(bool on);
  bool records_history() const;
  /// Cells destroyed / created by the last operation (ids of the triangulation).
  const std::vector<Index>& destroyed_cells() const;
  const std::vector<Index>& created_cells() const;
  /// Labels of the cells destroyed by the last operation (same order as destroyed_cells()),
  /// read before the operation overwrote them.
  const std::vector<int>& destroyed_labels() const;
  /// Vertices of the cells destroyed by the last operation, four per cell (same order as
  /// destroyed_cells()), read before the operation overwrote them.
  const std::vector<std::array<Index, 4>>& destroyed_vertices() const;
  /// Restricted facets released by the last operation, as keys (sorted; a facet released twice
  /// within one operation, e.g. a move by removal and insertion, appears twice).
  const std::vector<FacetKey>& released_facets() const;
  /// Restricted facets created by the last operation, as keys (sorted, counted as above). The
  /// surface after the operation is the one before, minus released, plus created (multisets).
  const std::vector<FacetKey>& created_facets() const;
  /// True when the last operation changed the restricted surface (a facet appeared, vanished
  /// or changed labels); re-evaluated facets that came back identical do not count.
  bool surface_changed() const { return created_facets() != released_facets(); }

  /// Key of the live restricted facet record `id`.
  FacetKey key(Index id) const;

 private:
  struct Collector;
  /// insert() and insert_unless(): veto null for a plain insertion.
  Index insert_with(const Point3& p, Index hint, VertexKind kind, const delaunay::ConflictVeto* veto,
                    delaunay::InsertOutcome* outcome);

  const oracles::Oracle& oracle_;
  delaunay::Triangulation3 dt_;
  RestrictedComplex rc_;
  std::unique_ptr<Collector> collector_;
  ComplexChanges changes_;
  std::size_t far_count_ = 0;
};

}  // namespace tessera::refine
