// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Triangulation3: the 3D Delaunay or regular (weighted Delaunay) triangulation every refiner and
/// optimizer works in. Cell layout, numbering and orientation: delaunay/anatomy.h.
///
/// Algorithms:
/// - insertion is Bowyer-Watson (Bowyer 1981, Watson 1981): the conflict region of the new point
///   (cells whose circumsphere / orthosphere it violates, tested with the symbolically perturbed
///   predicates of kernel/predicates.h, Devillers & Teillaud 2011) is found by a breadth-first
///   search from the cell containing the point and re-triangulated by starring its boundary from
///   the point;
/// - point location is a visibility walk (Devillers, Pion, Teillaud, "Walking in a
///   triangulation", 2002): first a cheap walk with plain double orientations (bounded number of
///   steps), then a stochastic walk with exact orientations, which terminates with probability 1
///   and whose answer is exact;
/// - batch insertion orders the points by BRIO rounds along a Hilbert curve (Amenta, Choi, Rote,
///   2003; delaunay/spatial_sort.h) and uses the last created cell as walk hint;
/// - the regular triangulation keeps points whose power cell is empty as hidden points attached
///   to the finite cell that contains them (as CGAL's Regular_triangulation_3 does), so that
///   removal or a weight change can reconsider them.
///
/// Vertex indices are stable once given. A batch `insert(points)` numbers the new vertices in its
/// (spatially sorted) insertion order, for memory locality, and returns the map input index ->
/// vertex index; a single insert() takes the next index. A duplicate point gets no vertex (its
/// slot is dead) and insert() returns the existing vertex.

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "tessera/delaunay/anatomy.h"
#include "tessera/delaunay/huge_page_allocator.h"
#include "tessera/delaunay/index_map.h"
#include "tessera/kernel/sign.h"
#include "tessera/kernel/point.h"

namespace tessera::delaunay {

/// Receives the cells each insertion (or removal) destroys and creates; this is how the restricted
/// Delaunay complex is maintained incrementally. Cell ids are recycled: a destroyed id may come
/// back among the created ones of the same operation, so destroyed cells are always reported
/// first. Callbacks are made once per operation (not per cell); they must not modify the
/// triangulation.
class Triangulation3Observer {
 public:
  virtual ~Triangulation3Observer() = default;
  /// Called before any destroyed cell is overwritten: `cells` still hold their old vertices and
  /// neighbours (neighbour pointers may already point to cells of the same list).
  virtual void cells_destroyed(std::span<const Index> cells) { (void)cells; }
  /// Called when the new cells are fully linked and the triangulation is valid again.
  virtual void cells_created(std::span<const Index> cells) { (void)cells; }
  /// Called (regular triangulations) when vertex `v` stops being a vertex because a heavier point
  /// hid it; called after cells_created of the same operation.
  virtual void vertex_hidden(Index v) { (void)v; }
};

/// What happened to a point given to insert().
enum class InsertOutcome : std::uint8_t {
  inserted,   ///< a new vertex
  duplicate,  ///< equal to an existing vertex (and weight): the existing vertex is returned
  hidden,     ///< regular only: its power cell is empty; stored as a hidden point
  pending,    ///< fewer than 4 affinely independent points so far: stored, no cells yet
  vetoed,     ///< insert_unless(): the veto refused the conflict region; nothing changed
};

/// insert_unless()'s veto: sees the conflict region of the point about to be inserted (the
/// cells whose circumsphere, or power sphere, holds it; exact) and returns true to refuse it.
using ConflictVeto = std::function<bool(std::span<const Index> conflict_cells)>;

/// Where locate() found a point.
enum class LocateType : std::uint8_t {
  outside_hull,  ///< `cell` is an infinite cell whose hull facet the point sees strictly
  in_cell,       ///< strictly inside finite cell `cell`
  on_facet,      ///< on facet `li` of `cell` (relative interior)
  on_edge,       ///< on the edge {li, lj} of `cell` (relative interior)
  on_vertex,     ///< equal to vertex `li` of `cell`
  no_cells,      ///< the triangulation has no cells yet (dimension < 3)
};

/// Result of locate().
struct Location {
  Index cell = NONE;
  LocateType type = LocateType::no_cells;
  int li = -1, lj = -1;  ///< local indices, see LocateType
};

/// The Voronoi dual of a facet: the segment between the circumcenters (orthocenters) of its two
/// cells, or, for a hull facet, the ray from the finite cell's circumcenter in the direction of
/// the outward facet normal.
struct DualOfFacet {
  bool is_ray = false;
  Point3 source;     ///< circumcenter of the finite cell (of the first cell for a segment)
  Point3 target;     ///< segment: the other circumcenter; ray: unused (== source)
  Point3 direction;  ///< ray: outward normal of the hull facet (not normalized); segment: target-source
};

/// Counters of one triangulation (cheap; `memory_bytes` sums the capacities of its arrays).
struct Triangulation3Stats {
  std::size_t vertices = 0;       ///< finite vertices (alive)
  std::size_t hidden_points = 0;  ///< regular: points stored as hidden
  std::size_t duplicates = 0;     ///< points merged into an existing vertex
  std::size_t pending = 0;        ///< points waiting for the first non-degenerate tetrahedron
  std::size_t finite_cells = 0;
  std::size_t infinite_cells = 0;
  std::size_t memory_bytes = 0;   ///< bytes held by the arrays (capacity, not size)
  std::uint64_t walk_steps = 0;       ///< cells visited by point location (both walks)
  std::uint64_t exact_walk_restarts = 0;  ///< inexact walks that hit their step bound
  std::uint64_t orient_calls = 0, orient_filter_failures = 0;    ///< in-line filter of orient3d
  std::uint64_t insphere_calls = 0, insphere_filter_failures = 0;  ///< in-line filter of insphere
  std::uint64_t insphere_perturbed = 0;  ///< decided by perturbation on the small-integer path
  std::uint64_t power_calls = 0, power_filter_failures = 0;  ///< in-line filter of power_test3
};

/// Result of validate(): `ok` and, if not, what failed first (one line each, at most a few).
struct Triangulation3Report {
  bool ok = true;
  std::string message;          ///< empty when ok
  std::size_t facets_checked = 0;
  std::size_t hidden_checked = 0;
};

/// A 3D Delaunay or regular triangulation (see the file comment).
class Triangulation3 {
 public:
  /// Which triangulation.
  enum class Kind : std::uint8_t { delaunay, regular };

  /// An empty triangulation. `kind == regular` makes weights meaningful (power tests).
  explicit Triangulation3(Kind kind = Kind::delaunay);

  // ---- insertion ------------------------------------------------------------------------------

  /// Inserts `points` (spatially sorted by BRIO + Hilbert first). Returns, for each input point
  /// i, its vertex index (for a duplicate, the existing vertex); the new vertices are numbered
  /// consecutively from vertex_capacity() in insertion order, not in input order. Throws InvalidInput if a
  /// coordinate is NaN or infinite (naming the point index) or if, the triangulation being
  /// empty or degenerate, all points so far lie in one plane (or there are fewer than 4 distinct
  /// points); in both cases the triangulation is unchanged.
  std::vector<Index> insert(std::span<const Point3> points);

  /// Weighted batch insertion (regular triangulations; weight = squared radius). Same contract.
  std::vector<Index> insert(std::span<const WeightedPoint3> points);

  /// Inserts one point; `hint` is a cell near the point (NONE: the last created cell). Returns
  /// the vertex index (see InsertOutcome for duplicates, hidden and pending points; `outcome`
  /// may be null). While fewer than 4 affinely independent points exist the point is kept
  /// pending (no cells); the first non-degenerate point builds the triangulation.
  Index insert(const Point3& p, Index hint = NONE, InsertOutcome* outcome = nullptr);

  /// Weighted single-point insertion (regular triangulations).
  Index insert(const WeightedPoint3& p, Index hint = NONE, InsertOutcome* outcome = nullptr);

  /// insert(p, hint), unless `veto` refuses the conflict region: then nothing changes, NONE is
  /// returned and the outcome is `vetoed`. The two halves of an insertion, as CGAL's
  /// find_conflicts / insert_in_hole: a Delaunay refiner reads the region the point would
  /// destroy (Oudot-Rineau-Yvinec: the restricted facets whose surface ball holds a cell's
  /// circumcenter) before deciding, without a second search of its own. A point equal to a
  /// vertex, a hidden point and points before the first cell are never shown to the veto.
  Index insert_unless(const Point3& p, Index hint, const ConflictVeto& veto,
                      InsertOutcome* outcome = nullptr);

  // ---- removal and relocation (delaunay/src/triangulation3_remove.cpp) -----------------------

  /// Removes finite vertex `v` (alive or hidden); the hole is re-triangulated and hidden points
  /// that become visible are re-inserted. Reports to the observer.
  void remove(Index v);
  /// Moves vertex `v` to `p`; returns the vertex index of the moved point (v, or an existing
  /// vertex if p is a duplicate of it).
  Index move(Index v, const Point3& p);
  /// Sets the weight of vertex `v` (regular triangulations), hiding or revealing points.
  void set_weight(Index v, double w);

  // ---- observer -------------------------------------------------------------------------------

  /// Installs (or, with nullptr, removes) the observer; not owned.
  void set_observer(Triangulation3Observer* observer) { observer_ = observer; }

  // ---- location and queries -------------------------------------------------------------------

  /// Exact point location of `p` starting at cell `hint` (NONE: the last created cell).
  Location locate(const Point3& p, Index hint = NONE) const;

  /// Finite vertex nearest to `p` (Euclidean; ties broken arbitrarily but exactly), found by
  /// location then greedy descent over vertex neighbours with exact compare_squared_distance.
  /// NONE when there are no vertices in cells.
  Index nearest_vertex(const Point3& p, Index hint = NONE) const;

  /// Cells incident to vertex `v` (finite or INFINITE_VERTEX), appended to `out` (cleared first).
  void incident_cells(Index v, std::vector<Index>& out) const;
  /// Facets (names 4*c+k) incident to `v`, each once, appended to `out` (cleared first).
  void incident_facets(Index v, std::vector<Index>& out) const;
  /// Vertices joined to `v` by an edge (may include INFINITE_VERTEX), `out` cleared first.
  void adjacent_vertices(Index v, std::vector<Index>& out) const;

  /// Calls f(c) for every finite cell.
  template <class F> void for_each_finite_cell(F&& f) const {
    const Index n = Index(cell_mark_.size());
    for (Index c = 0; c < n; ++c)
      if (is_finite_cell(c)) f(c);
  }
  /// Calls f(facet_name) once per finite facet (named from the cell with the smaller id).
  template <class F> void for_each_finite_facet(F&& f) const {
    const Index n = Index(cell_mark_.size());
    for (Index c = 0; c < n; ++c) {
      if (!is_cell_alive(c)) continue;
      for (int k = 0; k < 4; ++k) {
        const Index g = cell_neighbor_[4 * c + k];
        if (facet_cell(g) < c) continue;
        if (!is_finite_facet(4 * c + Index(k))) continue;
        f(4 * c + Index(k));
      }
    }
  }
  /// Every finite edge once, as (a, b) with a < b.
  std::vector<std::array<Index, 2>> finite_edges() const;
  /// Every finite cell id.
  std::vector<Index> finite_cells() const;

  /// Circumcenter of finite cell c (orthocenter when regular), in double.
  Point3 circumcenter(Index c) const;
  /// Voronoi dual of facet `f` (name 4*c+k) whose vertices are finite.
  DualOfFacet dual(Index f) const;

  // ---- validation and statistics --------------------------------------------------------------

  /// Full check with exact predicates: neighbour symmetry and opposite induced orientations,
  /// positive finite cells, local Delaunay / regular property of every facet (perturbed tests),
  /// vertex -> cell consistency, Euler characteristic V - E + F - C == 0 of the triangulation of
  /// S^3 (infinite vertex included), every hidden point really hidden. O(cells).
  bool validate(Triangulation3Report* report = nullptr) const;
  /// Counters and memory footprint.
  Triangulation3Stats stats() const;

  // ---- elementary access ----------------------------------------------------------------------

  Kind kind() const { return kind_; }
  bool is_regular() const { return kind_ == Kind::regular; }
  /// 3 once the first tetrahedron exists, else -1 (no cells yet).
  int dimension() const { return built_ ? 3 : -1; }
  /// Number of vertex slots (alive, hidden, pending or dead); vertex ids are < this.
  Index vertex_capacity() const { return Index(points_.size()); }
  /// Number of cell slots (alive or free); cell ids are < this.
  Index cell_capacity() const { return Index(cell_mark_.size()); }
  std::size_t number_of_vertices() const { return alive_vertices_; }
  std::size_t number_of_finite_cells() const;
  std::size_t number_of_hidden_points() const { return hidden_count_; }
  std::size_t number_of_duplicates() const { return duplicate_count_; }

  /// Local vertex k of cell c (INFINITE_VERTEX possible).
  Index vertex(Index c, int k) const { return cell_vertex_[4 * c + Index(k)]; }
  /// The 4 vertex slots of cell c.
  const Index* cell_vertices(Index c) const { return &cell_vertex_[4 * c]; }
  /// The cell across facet k of c.
  Index neighbor(Index c, int k) const { return cell_neighbor_[4 * c + Index(k)] >> 2; }
  /// The mirror facet of facet f: the same facet named from the other cell.
  Index mirror_facet(Index f) const { return cell_neighbor_[f]; }
  /// Local index of vertex v in cell c, or -1.
  int index_in_cell(Index c, Index v) const {
    for (int k = 0; k < 4; ++k)
      if (cell_vertex_[4 * c + Index(k)] == v) return k;
    return -1;
  }
  bool is_cell_alive(Index c) const { return cell_vertex_[4 * c] != NONE; }
  bool is_infinite_cell(Index c) const {
    const Index* v = &cell_vertex_[4 * c];
    return v[0] == INFINITE_VERTEX || v[1] == INFINITE_VERTEX || v[2] == INFINITE_VERTEX ||
           v[3] == INFINITE_VERTEX;
  }
  bool is_finite_cell(Index c) const { return is_cell_alive(c) && !is_infinite_cell(c); }
  /// True when the three vertices of facet f are finite.
  bool is_finite_facet(Index f) const {
    const Index c = facet_cell(f);
    const int k = facet_index(f);
    for (int i = 0; i < 3; ++i)
      if (cell_vertex_[4 * c + Index(FACET_VERTEX[k][i])] == INFINITE_VERTEX) return false;
    return true;
  }
  /// Point of finite vertex v.
  const Point3& point(Index v) const { return points_[v]; }
  /// Weight of v (0 in a Delaunay triangulation).
  double weight(Index v) const { return weights_.empty() ? 0.0 : weights_[v]; }
  /// One cell incident to alive vertex v (for a hidden point: the cell it is attached to).
  Index vertex_cell(Index v) const { return v == INFINITE_VERTEX ? infinite_cell_ : vertex_cell_[v]; }
  bool is_vertex(Index v) const { return v < points_.size() && vertex_state_[v] == VertexState::alive; }
  bool is_hidden(Index v) const { return v < points_.size() && vertex_state_[v] == VertexState::hidden; }
  /// Hidden points attached to cell c (regular), appended to `out` (cleared first).
  void hidden_points_of_cell(Index c, std::vector<Index>& out) const;

 private:
  // ===== internal state (shared with triangulation3_*.cpp, including removal) ===================
  //
  // Invariants between operations:
  //  I1 every alive cell c: cell_neighbor_[cell_neighbor_[4c+k]] == 4c+k, and the two cells
  //     induce opposite orientations on the shared facet (anatomy.h);
  //  I2 every finite cell is positive; every facet is locally Delaunay / regular (perturbed);
  //  I3 vertex_cell_[v] is an alive cell incident to v for every alive v; infinite_cell_ likewise
  //     for INFINITE_VERTEX; for a hidden v it is the alive finite cell containing point(v), and v
  //     is in that cell's hidden list; for a dead slot (a merged duplicate) it is the vertex the
  //     point was merged into;
  //  I4 cell_mark_[c] == 0 or MARK_HIDDEN for every cell (scratch bits are cleared by the
  //     operation that set them); MARK_HIDDEN set iff hidden_head_ has an entry for c;
  //  I5 a free cell has cell_vertex_[4c] == NONE and is in free_cells_; cells are never erased;
  //  I6 vertex_state_ says alive / hidden / pending / dead for each slot; alive_vertices_,
  //     hidden_count_ count them.
  enum class VertexState : std::uint8_t { alive, hidden, pending, dead };
  static constexpr std::uint8_t MARK_CONFLICT = 1;  ///< scratch: cell is in the conflict region
  static constexpr std::uint8_t MARK_TESTED = 2;    ///< scratch: tested, not in conflict
  static constexpr std::uint8_t MARK_HIDDEN = 4;    ///< persistent: cell has hidden points
  /// scratch of a regular search and star: MARK_BOUNDARY << k set (by find_conflicts_) when
  /// facet k of a conflict cell is on the region's boundary (bits 4..7; the star frees the cell,
  /// marks cleared, at its end; a vetoed insertion clears them)
  static constexpr std::uint8_t MARK_BOUNDARY = 16;

  Kind kind_;
  bool built_ = false;  ///< the first tetrahedron exists
  Triangulation3Observer* observer_ = nullptr;

  // The big per-vertex and per-cell arrays start on a 2 MiB boundary (huge pages, see
  // huge_page_allocator.h).
  detail::HugePageVector<Point3> points_;   ///< per vertex slot
  detail::HugePageVector<double> weights_;  ///< per vertex slot (regular only, else empty)
  detail::HugePageVector<Index> vertex_cell_;  ///< per vertex slot, see I3
  std::vector<VertexState> vertex_state_;
  Index infinite_cell_ = NONE;        ///< one cell incident to INFINITE_VERTEX

  detail::HugePageVector<Index> cell_vertex_;    ///< 4 per cell (anatomy.h)
  /// 4 per cell, encoded 4*c'+k'; garbage in free cells (not filled when appended: a new cell's
  /// four links are always written, by the star, the first cell or removal)
  std::vector<Index, detail::DefaultInitHugePageAllocator<Index>> cell_neighbor_;
  detail::HugePageVector<std::uint8_t> cell_mark_;  ///< 1 per cell
  std::vector<Index> free_cells_;     ///< free cell ids (a stack)

  /// Hidden points (regular): cell -> first hidden vertex; hidden_next_(v) chains the others.
  detail::IndexMap hidden_head_;

  std::vector<Index> pending_;        ///< vertex ids waiting for the first tetrahedron

  std::size_t alive_vertices_ = 0, hidden_count_ = 0, duplicate_count_ = 0;
  Index last_cell_ = NONE;            ///< last created cell: default walk hint
  mutable std::uint64_t rng_ = 0x9E3779B97F4A7C15ull;  ///< xorshift state of the stochastic walk
  mutable Triangulation3Stats counters_;               ///< walk / filter counters

  // Scratch of one insertion, reused (never shrunk) so that the hot loop does not allocate.
  std::vector<Index> conflict_cells_;    ///< cells of the conflict region (MARK_CONFLICT set)
  std::vector<Index> boundary_facets_;   ///< facets 4c+k of conflict cells whose neighbour is outside
  std::vector<Index> created_cells_;     ///< cells created by the last star
  std::vector<Index> search_scratch_;    ///< candidates of find_conflicts_ (only grows)
  std::vector<Index> orphan_hidden_;     ///< hidden points to re-attach after a star
  std::vector<Index> newly_hidden_;      ///< vertices hidden by the last insertion
  struct EdgeSlot { std::uint64_t key; Index facet; };
  std::vector<EdgeSlot> edge_table_;     ///< edge -> facet, for huge cavities
  std::vector<Index> edge_matrix_;       ///< directed local edge -> facet, nb x nb
  /// Slot u + 2 (mod 2^32) of vertex u, INFINITE_VERTEX in slot 0; size == vertex slots + 2.
  /// For an alive vertex (and INFINITE_VERTEX): the star's scratch tag, garbage between
  /// operations (star step (1)); for a hidden vertex: the next hidden point of its cell
  /// (hidden_next_()). Tags are only read and written for vertices of cells, which are alive,
  /// and a vertex's link is written (attach_hidden_) whenever it becomes hidden, so one array
  /// serves both (regular: 4 bytes per vertex less, and fewer fresh pages).
  detail::HugePageVector<Index> vertex_tag_ = detail::HugePageVector<Index>(2, NONE);
  /// The next hidden point after hidden vertex v in its cell's list (NONE: the last).
  Index& hidden_next_(Index v) { return vertex_tag_[std::size_t(v) + 2]; }
  Index hidden_next_(Index v) const { return vertex_tag_[std::size_t(v) + 2]; }
  std::vector<Index> tagged_;            ///< scratch of the star's vertex tagging (occurrences,
                                         ///< local ids, matrix entries; see star step (1)):
                                         ///< only grows, its size is not the tag count

  /// Batch mode: star_conflict_region_ records vertex_cell_ only for the new vertex; I3 is
  /// restored by rebuild_vertex_cells_() at the end of the batch.
  bool lazy_vertex_cells_ = false;
  /// Batch mode only (0 otherwise): an in-sphere error bound valid for any five points of the
  /// batch's bounding box (insert_batch_; used by insphere_ and find_conflicts_,
  /// triangulation3_conflict.cpp); cleared when the batch ends.
  double static_insphere_eps_ = 0;
  double static_power_eps_ = 0;  ///< the same for the power test (regular), 0 when unused
  double static_orient_eps_ = 0;  ///< the same for orient3d (detail::orient3d_filter's bound)
  /// Batch mode only: every vertex slot's coordinates are integers of magnitude <= 2^31 and the
  /// bounding box is at most 256 wide on every axis, so insphere_'s double determinant is exact
  /// (see insert_batch_); cleared when the batch ends.
  bool static_exact_insphere_ = false;

  // ---- internal routines (triangulation3.cpp; the predicates and the conflict search in
  // triangulation3_conflict.cpp; the star, hidden points, vertex links in triangulation3_star.cpp)
  /// Sets vertex_cell_ / infinite_cell_ from a pass over all cells (restores I3 for alive ones).
  void rebuild_vertex_cells_();
  /// incident_cells() from a known cell `start` containing v.
  void incident_cells_from_(Index v, Index start, std::vector<Index>& out) const;
  /// Resets to an empty triangulation of kind `k`, keeping the capacities of the arrays (the
  /// auxiliary triangulation of removal). Defined in triangulation3_remove.cpp: whoever adds a
  /// field to this class adds its reset there.
  void reset_(Kind k);
  /// Appends a vertex slot for (p, w) with state `s`; returns its id.
  Index add_vertex_(const Point3& p, double w, VertexState s);
  /// Drops the vertex slots from n on (that nothing refers to): every per-vertex array back to
  /// n slots (vertex_tag_ to n + 2); the undo of add_vertex_ and of a batch's bulk append.
  void drop_vertex_slots_(std::size_t n);
  /// Allocates a cell id (free list, else append); its content is garbage.
  Index new_cell_();
  /// Marks cell c free (cell_vertex_[4c] = NONE) and pushes it on the free list.
  void free_cell_(Index c);
  /// Batch insertion of `points`, or of `weighted` when it is not empty (then `points` is
  /// ignored), already checked finite.
  std::vector<Index> insert_batch_(std::span<const Point3> points,
                                   std::span<const WeightedPoint3> weighted);
  /// Tries to build the first tetrahedron from the pending vertices; then inserts the rest.
  void try_build_();
  /// Builds the initial tetrahedron a, b, c, d (affinely independent) and its 4 infinite cells.
  void build_first_cell_(Index a, Index b, Index c, Index d);
  /// Inserts alive-to-be vertex v (its slot exists) using `hint`; sets its state.
  InsertOutcome insert_vertex_(Index v, Index hint);
  const ConflictVeto* veto_ = nullptr;  ///< set by insert_unless() for one insert_vertex_()
  /// Conflict test of vertex v's point against cell c (anatomy.h "Conflict").
  bool in_conflict_(Index c, Index v) const;
  /// Bowyer-Watson search: from `seed` (already known in conflict) fills conflict_cells_ and
  /// boundary_facets_, marking MARK_CONFLICT (and MARK_TESTED on rejected neighbours, possibly on
  /// region cells too; regular: MARK_BOUNDARY << k on region cells). With seed == NONE it
  /// grows the region already in conflict_cells_ (cells marked MARK_CONFLICT).
  void find_conflicts_(Index seed, Index v);
  /// Re-triangulates the marked conflict region by starring its boundary from vertex v:
  /// precondition: conflict_cells_ / boundary_facets_ describe a region star-shaped from v
  /// (every boundary facet strictly visible from point(v) through the region), cells marked
  /// MARK_CONFLICT, rejected neighbours possibly MARK_TESTED. Reports to the observer, writes
  /// the new cells to free cells and then frees the region's cells (so the destroyed cells are
  /// read in place, never overwritten), clears the scratch marks, hides vertices of the region that are not on
  /// its boundary (regular) and re-attaches hidden points. This is the routine removal and
  /// set_weight reuse ("insert into a given conflict region").
  void star_conflict_region_(Index v);
  /// Attaches hidden vertex v to the finite cell containing its point (walk from hint).
  void attach_hidden_(Index v, Index hint);
  /// Detaches every hidden point of cell c into orphan_hidden_ (clears MARK_HIDDEN).
  void detach_hidden_(Index c);

  /// Visibility walk (triangulation3_locate.cpp).
  /// `slot_point`: p is the point of a vertex slot (then, during a batch, the static orient3d
  /// bound may certify the inexact walk's last cell, and in a small-integer batch its exact
  /// orientations may place p in it, and the exact walk is skipped).
  Location locate_(const Point3& p, Index hint, bool slot_point = false) const;
  /// Plain-double walk from c; with cert_eps > 0, *certified tells whether the four
  /// orientations of the returned cell exceed cert_eps (p strictly inside, certified).
  /// *signs (optional): when the walk stopped in a finite cell seeing no facet from outside
  /// (but the one it came through), bit k of the four orientations with vertex k replaced by p
  /// that are negative, bit 4 + k of the positive ones; else 0.
  Index walk_inexact_(const Point3& p, Index c, double cert_eps = 0, bool* certified = nullptr,
                      unsigned* signs = nullptr) const;
  Index random_cell_hint_() const;
  /// orient3d with the in-line filter of triangulation3_filters.h and the kernel fallback.
  Sign orient_(const Point3& a, const Point3& b, const Point3& c, const Point3& d) const;
  /// orient_ on four points of vertex slots (during a batch they are all in its box): with
  /// static_exact_insphere_ the plain double value, which is exact there (triangulation3_filters.h,
  /// orient3d_small_batch), else orient_.
  Sign orient_slots_(const Point3& a, const Point3& b, const Point3& c, const Point3& d) const;
  /// insphere_perturbed with the in-line filter, a small-integer exact path and the kernel.
  Sign insphere_(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                 const Point3& e) const;
};

}  // namespace tessera::delaunay
