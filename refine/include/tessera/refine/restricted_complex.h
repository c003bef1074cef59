// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The restricted Delaunay complex of a domain, maintained incrementally (design guide,
/// "Refinement engine"; Boissonnat & Oudot, "Provably good sampling and meshing of surfaces",
/// Graphical Models 2005; Oudot, Rineau & Yvinec, "Meshing volumes bounded by smooth surfaces",
/// IMR 2005; Pons, Ségonne, Boissonnat, Rineau, Yvinec, Keriven, "High-quality consistent
/// meshing of multi-label datasets", IPMI 2007).
///
/// - Every live finite cell carries its circumcenter, squared circumradius and its label: the
///   oracle's label at the circumcenter (cells with a far bounding vertex are label 0, see
///   below).
/// - A facet is *restricted* (a surface facet) when its dual Voronoi edge joins two circumcenters
///   of different labels — the "bipolar" oracle of the seeds (Vor^{+-}_{|S}: Voronoi edges that
///   meet the boundary an odd number of times; for several subdomains, "boundary facet: dual to a
///   Voronoi edge whose endpoints have two different labels"). Its surface Delaunay ball is
///   centred at c_f = the oracle's crossing on the dual edge, with radius r_f = |c_f - p| for a
///   vertex p of the facet; the patch index comes with the crossing. With this definition the
///   boundary of the labelled tet complex and the surface facets agree exactly. The segment given
///   to the oracle starts at the circumcenter of larger label and is projected onto the facet's
///   Voronoi line (robust triangle circumcenter of kernel/constructions.h and facet normal), so
///   c_f is equidistant from the facet's vertices up to the construction's few ulps.
/// - Over a regular triangulation (sliver exudation gives vertices weights) "circumcenter" reads
///   "orthocenter" everywhere: labels at the dual power-diagram vertices, dual edges on the
///   facet's power line, radii as power radii (|c - p|^2 - w_p).
/// - Cell circumcenters are checked constructions (tetrahedron_circumcenter: never the garbage a
///   plain formula gives on a nearly flat cell): they decide labels and approximate conflict
///   tests; every combinatorial decision of the triangulation stays exact.
/// - Far vertices: the refiner first inserts a few bounding points far from the domain (at more
///   than 3 bounding radii from its centre). No point of the domain can then lie in the Voronoi
///   cell of a far vertex (a surface sample is always nearer), so facets and cells with a far
///   vertex are never restricted and need no oracle call.
///
/// Update rule (never a global recomputation): after one insertion, the records of the destroyed
/// cells are released first (their ids may already be recycled by the triangulation), then the
/// created cells are evaluated, then every facet of a created cell.
/// Lazy deletion: facet records carry a generation and cells a stamp, so queue entries that refer
/// to a released record or a recycled cell id are recognised and dropped.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "tessera/delaunay/huge_page_allocator.h"
#include "tessera/delaunay/triangulation3.h"
#include "tessera/kernel/point.h"
#include "tessera/oracles/oracle.h"

namespace tessera::refine {

/// What a vertex of the refinement triangulation is.
enum class VertexKind : std::uint8_t {
  Far = 0,      ///< bounding point, never part of the output
  Surface = 1,  ///< on the boundary (initial point or center of a surface Delaunay ball)
  Volume = 2,   ///< circumcenter of a cell inside the domain
};

/// One restricted (surface) facet and its surface Delaunay ball.
struct SurfaceFacet {
  std::array<Index, 3> v{NONE, NONE, NONE};  ///< vertex ids, normal (b-a)x(c-a) toward cell[1]
  std::array<Index, 2> cell{NONE, NONE};     ///< the two cells sharing the facet
  std::array<std::uint8_t, 2> index{0, 0};   ///< facet index of the facet in cell[0], cell[1]
  Point3 center;                             ///< c_f: on the boundary, on the dual Voronoi edge
  double radius2 = 0;                        ///< r_f^2 = |c_f - v0|^2
  int patch = 0;                             ///< surface-patch index of the crossing
  std::uint32_t gen = 0;                     ///< bumped whenever the record is released
  bool alive = false;                        ///< true while the facet is restricted
};

/// Outputs of one update: the elements whose status changed, for the refiner's queues.
struct ComplexChanges {
  std::vector<Index> new_facets;        ///< ids of facet records created by the update
  std::vector<Index> new_cells;         ///< created cells with label != 0
  std::vector<Index> touched_vertices;  ///< vertices of released or created facets (repeats)
  void clear() {
    new_facets.clear();
    new_cells.clear();
    touched_vertices.clear();
  }
};

/// The restricted Delaunay complex over a triangulation and an oracle (see the file comment).
class RestrictedComplex {
 public:
  /// Binds the complex to a triangulation and an oracle; both must outlive it. Feed it every
  /// insertion's destroyed and created cells (a delaunay::Triangulation3Observer collects them),
  /// starting with all the live cells as "created" once far points surround the domain.
  RestrictedComplex(const delaunay::Triangulation3& dt, const oracles::Oracle& oracle);

  /// Records the kind of a new vertex (call before update() for the insertion that made it).
  void set_vertex_kind(Index v, VertexKind kind);
  /// Kind of vertex v (Far for the infinite vertex).
  VertexKind vertex_kind(Index v) const;

  /// Applies one insertion: releases the records of `destroyed` cells, then evaluates the
  /// `created` cells and their facets. Fills `changes` (cleared first).
  void update(const std::vector<Index>& destroyed, const std::vector<Index>& created,
              ComplexChanges& changes);

  /// Label of live cell c (0 outside, for infinite cells and for cells with a far vertex).
  int label(Index c) const { return label_[c]; }
  /// Circumcenter of live finite cell c.
  const Point3& circumcenter(Index c) const { return ball_[c].center; }
  /// Squared circumradius of live finite cell c; -infinity for an infinite cell (so that
  /// "p inside the circumball" is false for it).
  double circumradius2(Index c) const { return ball_[c].r2; }
  /// Creation stamp of cell slot c (changes whenever the id is reused).
  std::uint32_t stamp(Index c) const { return stamp_[c]; }
  /// True when finite cell c has a far or infinite vertex.
  bool touches_far(Index c) const { return far_[c] != 0; }
  /// Number of cell slots with a record (>= the triangulation's cell capacity after update()).
  std::size_t cell_capacity() const { return label_.size(); }
  /// Record id of the restricted facet k of cell c, or NONE.
  Index facet_of(Index c, int k) const { return facet_of_[4 * std::size_t(c) + k]; }

  /// Facet record `id` (check `alive` and `gen` before trusting a queued id).
  const SurfaceFacet& facet(Index id) const { return facets_[id]; }
  /// Number of facet record slots (live and released).
  std::size_t facet_capacity() const { return facets_.size(); }
  /// Number of live restricted facets.
  std::size_t number_of_facets() const { return live_facets_; }
  /// Restricted facets incident to vertex v (record ids).
  const std::vector<Index>& vertex_facets(Index v) const;
  /// True when the restricted facets around v form one topological disk (each link vertex has
  /// degree two and the link is one cycle), or v has no restricted facet.
  bool vertex_is_manifold(Index v) const;
  /// Cache hint for a coming vertex_is_manifold(v): stage 0 fetches v's facet list, stage 1 the
  /// list's ids, stage 2 the facet records (each stage reads what the previous one fetched, so
  /// a caller issues them an iteration or more apart). No effect on results.
  void prefetch_vertex(Index v, int stage) const;
  /// True when the restricted facets around v separate more than one pair of labels (v is on a
  /// curve or point where three or more subdomains meet: a multi-material junction). Its star
  /// cannot be a disk; the manifold criterion does not apply there.
  bool vertex_on_junction(Index v) const;
  /// Number of oracle intersect() calls that found no crossing on a bipolar edge (should be 0).
  std::size_t missed_crossings() const { return missed_; }

  /// Recomputes everything from scratch and compares with the incremental state: every live
  /// cell's circumcenter and label, every facet's restricted status and record (cells, indices,
  /// vertices), the facet lists of the vertices and the live count. O(cells) oracle calls.
  /// Returns false with a one-line `message` on the first difference.
  bool validate(std::string& message) const;

 private:
  void grow_cells(std::size_t n);
  void grow_vertices(std::size_t n);
  Point3 cell_center(Index c) const;
  void evaluate_cell(Index c);
  void evaluate_facet(Index c, int k, ComplexChanges& changes);
  void release_facet(Index id, ComplexChanges& changes);

  const delaunay::Triangulation3& dt_;
  const oracles::Oracle& oracle_;
  struct Ball {
    Point3 center;
    double r2 = 0;
  };
  // Per cell slot, as many as the triangulation's (grow_cells; on huge pages: huge_pages.h).
  delaunay::detail::HugePageVector<Ball> ball_;  // one cache-friendly 32-byte record per cell
  delaunay::detail::HugePageVector<int> label_;
  static constexpr int kUnknownLabel = -0x7fffffff;  // created, not yet evaluated (update())
  delaunay::detail::HugePageVector<std::uint32_t> stamp_;
  delaunay::detail::HugePageVector<std::uint32_t> round_;
  delaunay::detail::HugePageVector<std::uint8_t> far_;
  delaunay::detail::HugePageVector<Index> facet_of_;  // 4 per cell
  delaunay::detail::HugePageVector<SurfaceFacet> facets_;  // (grown by grow_huge_pages)
  std::vector<Index> free_facets_;
  std::vector<VertexKind> kind_;
  delaunay::detail::HugePageVector<std::vector<Index>> vertex_facets_;  // (grow_vertices)
  std::size_t live_facets_ = 0;
  std::uint32_t round_counter_ = 0;
  std::size_t missed_ = 0;
  bool weighted_ = false;  // a regular triangulation: orthocenters instead of circumcenters
  bool label_hint_ = false;  // the oracle's label_near() uses a neighbour's dual vertex
};

/// Circumcenter of the tetrahedron a, b, c, d: Cramer's rule when its result is equidistant
/// from the vertices to 1e-6 of the squared radius, else kernel::circumcenter (correctly
/// rounded). An exactly flat tetrahedron (four cocircular coplanar vertices, which symbolic
/// perturbation admits) gets the center of their circle: the point where its degenerate Voronoi
/// vertex meets their plane. Not finite (infinities) only out of the double range.
Point3 tetrahedron_circumcenter(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

/// Orthocenter (weighted circumcenter: equal power distance to the four weighted points) of a
/// weighted tetrahedron, as tetrahedron_circumcenter (power distances, kernel::orthocenter).
Point3 tetrahedron_orthocenter(const WeightedPoint3& a, const WeightedPoint3& b,
                               const WeightedPoint3& c, const WeightedPoint3& d);

/// Circumcenter of the triangle a, b, c, evaluated in long double and rounded once (exact when
/// the exact center is a double and the triangle is well shaped).
Point3 triangle_circumcenter(const Point3& a, const Point3& b, const Point3& c);

}  // namespace tessera::refine
