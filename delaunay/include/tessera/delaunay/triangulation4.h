// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Triangulation4: incremental Delaunay and regular (weighted Delaunay) triangulation of points
/// of R^4, for spatio-temporal meshing and weighted 3D problems lifted to 4D.
///
/// Algorithm: Bowyer-Watson (Bowyer 1981, Watson 1981) — locate, grow the conflict region by
/// adjacency with the exact perturbed in-sphere / power test, star it from the new point.
/// Point location is a visibility walk (Devillers, Pion, Teillaud, "Walking in a triangulation",
/// 2002): a floating-point walk first, then an exact walk, which cannot loop in a Delaunay or
/// regular triangulation by Edelsbrunner's acyclicity theorem ("An acyclicity theorem for cell
/// complexes in d dimensions", 1990). Batch insertion follows a BRIO + Hilbert order (Amenta,
/// Choi, Rote, "Incremental constructions con BRIO", 2003) from spatial_sort.h. Degeneracies are
/// resolved by the symbolic perturbation of kernel/predicates.h (Devillers & Teillaud), so the
/// result is unique for any input, including grids and cospherical sets.
///
/// Cell layout, orientation and the infinite vertex are described in anatomy4.h.
///
/// Vertex ids: the i-th point ever given to insert() (batch or single) is vertex i, whatever
/// becomes of it: a live vertex of the triangulation, a duplicate merged into an earlier vertex,
/// a hidden weighted point (kept, counted, not part of the triangulation), or pending (the
/// triangulation is not yet 4-dimensional).

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "tessera/delaunay/anatomy4.h"
#include "tessera/delaunay/huge_page_allocator.h"
#include "tessera/kernel/point.h"

namespace tessera::delaunay {

/// What became of an inserted point.
enum class VertexStatus4 : std::uint8_t {
  Live = 0,       ///< a vertex of the triangulation
  Hidden = 1,     ///< weighted point that is not a vertex of the regular triangulation (kept)
  Duplicate = 2,  ///< same point (and same weight) as an earlier vertex; merged into it
  Pending = 3,    ///< waiting: the points so far lie in one 3-flat, no 4-simplex yet
};

/// Options of Triangulation4 (defaults are the ones the tools use).
struct Triangulation4Options {
  bool weighted = false;   ///< regular triangulation with power tests (weights = squared radii)
  std::uint64_t seed = 0;  ///< seed of the BRIO shuffle and of the walk's random facet order
  bool spatial_sort = true;  ///< batch insertion in BRIO + Hilbert order (false: input order)
};

/// Counters of a Triangulation4 (the tool's --stats-json keys).
struct Triangulation4Stats {
  std::size_t input_points = 0;   ///< points given to insert(), all calls together
  std::size_t vertices = 0;       ///< live finite vertices
  std::size_t hidden_points = 0;  ///< weighted points hidden by heavier neighbours
  std::size_t duplicates = 0;     ///< points merged into an earlier identical vertex
  std::size_t pending = 0;        ///< points waiting for a full-dimensional start
  std::size_t finite_cells = 0;   ///< 4-simplices without the infinite vertex
  std::size_t cells = 0;          ///< all cells, infinite ones included
  std::size_t memory_bytes = 0;   ///< heap bytes held by the triangulation's arrays (capacity)
};

/// Result of Triangulation4::validate().
struct Validation4 {
  bool valid = true;        ///< every check passed
  std::string message;      ///< first failure, empty when valid
  /// Simplices of the closed triangulation of S^4 (infinite vertex included): vertices, edges,
  /// triangles, tetrahedra, 4-cells; euler = V - E + F - T + C, which must be 2.
  std::int64_t V = 0, E = 0, F = 0, T = 0, C = 0, euler = 0;
};

/// A 3-facet (tetrahedron) of the triangulation: facet `index` (opposite local vertex `index`)
/// of cell `cell`.
struct Facet4 {
  Index cell = NONE;
  int index = 0;
};

/// Voronoi (power diagram) edge dual to a 3-facet: the segment between the circumcenters
/// (orthocenters) of its two cells, or, for a hull facet, the ray from the finite cell's center
/// along the outward normal of the facet.
struct DualEdge4 {
  bool is_ray = false;  ///< true: ray source + t * direction, t >= 0
  Point4 source;        ///< center of the first (finite) cell
  Point4 target;        ///< segment: center of the second cell; ray: unit outward direction
};

namespace detail {

/// A growing array of T (the few std::vector members Triangulation4 uses) whose elements -2 and
/// -1 exist and hold `sentinel`: the entries of INFINITE_VERTEX4 and NONE read as signed 32-bit
/// numbers, so that a cell's five vertex numbers index the point array without a test (the
/// conflict determinants of triangulation4_lanes.h get NaN for an infinite cell).
template <class T>
class SentinelArray {
 public:
  /// An empty array with its two sentinels.
  explicit SentinelArray(const T& sentinel) : v_(2, sentinel) {}
  SentinelArray(const SentinelArray&) = default;
  SentinelArray& operator=(const SentinelArray&) = default;
  /// Moves leave `other` empty, with its sentinels.
  SentinelArray(SentinelArray&& other) : v_(std::move(other.v_)) {
    other.v_.assign(v_.begin(), v_.begin() + 2);
  }
  SentinelArray& operator=(SentinelArray&& other) {
    if (this != &other) {
      v_ = std::move(other.v_);
      other.v_.assign(v_.begin(), v_.begin() + 2);
    }
    return *this;
  }
  /// Number of elements (sentinels excluded).
  std::size_t size() const { return v_.size() - 2; }
  /// Elements allocated (sentinels included).
  std::size_t capacity() const { return v_.capacity(); }
  /// Room for n elements.
  void reserve(std::size_t n) { v_.reserve(n + 2); }
  /// Appends x.
  void push_back(const T& x) { v_.push_back(x); }
  /// Element i (i < size()).
  T& operator[](std::size_t i) { return v_[i + 2]; }
  const T& operator[](std::size_t i) const { return v_[i + 2]; }
  /// Element 0; data()[-2] and data()[-1] are the sentinels.
  const T* data() const { return v_.data() + 2; }

 private:
  std::vector<T> v_;
};

}  // namespace detail

/// Delaunay / regular triangulation of points of R^4 closed by one infinite vertex.
class Triangulation4 {
 public:
  /// Most points (all insert() calls together) a triangulation takes: kMaxCells4 / 32 (cell
  /// numbers must stay below kMaxCells4 = floor(2^31 / 5), and random points make about 31
  /// cells per vertex), 13421772.
  static constexpr std::size_t kMaxPoints = kMaxCells4 / 32;

  /// An empty triangulation.
  explicit Triangulation4(const Triangulation4Options& options = {});

  // ---- insertion ------------------------------------------------------------------------------

  /// Inserts `points` (n points) with `weights` (n weights, or empty for weight 0; must be empty
  /// when the triangulation is unweighted) in BRIO + Hilbert order. The i-th point becomes vertex
  /// number_of_input_points() + i (before the call). Duplicates are merged and counted, hidden
  /// weighted points kept and counted.
  /// Throws InvalidInput (and changes nothing) for a NaN/infinite coordinate or weight, for a
  /// weight count mismatch, when the triangulation is still empty and all the points (with the
  /// pending ones) lie in one 3-flat, or when it would hold more than kMaxPoints points.
  void insert(std::span<const Point4> points, std::span<const double> weights = {});

  /// Inserts one point with weight `weight` (ignored when unweighted), walking from `hint_cell`
  /// (any live cell; NONE = a new cell of the last insertion). Returns its vertex id. While the
  /// points so far lie in one 3-flat the point is Pending; the 4-simplex is built as soon as one
  /// point leaves the flat. Throws InvalidInput for NaN/infinite coordinates or weight, or
  /// beyond kMaxPoints.
  Index insert(const Point4& p, double weight = 0.0, Index hint_cell = NONE);

  // ---- location -------------------------------------------------------------------------------

  /// A cell whose closure contains p (an infinite cell whose hull facet p sees strictly, when p
  /// is outside the convex hull), found by the visibility walk from `hint_cell`. Precondition:
  /// dimension() == 4.
  Index locate(const Point4& p, Index hint_cell = NONE) const;

  // ---- sizes and access -------------------------------------------------------------------------

  /// 4 when a 4-simplex exists, -1 before (points pending).
  int dimension() const { return built_ ? 4 : -1; }
  /// True for the regular (weighted) variant.
  bool is_weighted() const { return options_.weighted; }
  /// Counters (see Triangulation4Stats).
  Triangulation4Stats stats() const;
  /// Number of points ever inserted (= number of vertex ids).
  std::size_t number_of_input_points() const { return pts_.size(); }
  /// Size of the cell array, free cells included (cells are 0..cell_capacity()-1).
  std::size_t cell_capacity() const { return cells_.size() / 10; }

  /// Point of vertex v (any status). Precondition: v < number_of_input_points().
  const Point4& point(Index v) const { return pts_[int_of_[v]]; }
  /// Weight of vertex v (0 when unweighted).
  double weight(Index v) const { return iweight(int_of_[v]); }
  /// Status of vertex v.
  VertexStatus4 status(Index v) const { return VertexStatus4(status_[int_of_[v]]); }
  /// A live cell incident to live vertex v (INFINITE_VERTEX4 allowed); for a duplicate, the
  /// vertex it was merged into; NONE for hidden or pending points.
  Index vertex_cell(Index v) const;

  /// True when cell slot c is on the free list.
  bool is_free(Index c) const { return cells_[10 * std::size_t(c)] == NONE; }
  /// True when cell c has the infinite vertex.
  bool is_infinite(Index c) const;
  /// Vertex k (0..4) of live cell c (a vertex id, or INFINITE_VERTEX4).
  Index vertex(Index c, int k) const {
    const Index u = cells_[10 * std::size_t(c) + k];
    return u == INFINITE_VERTEX4 ? u : ext_of_[u];
  }
  /// The five vertices of cell c.
  std::array<Index, 5> cell(Index c) const;
  /// Cell across facet f of cell c.
  Index neighbor(Index c, int f) const { return facet_cell4(cells_[10 * std::size_t(c) + 5 + f]); }
  /// Facet of neighbor(c, f) through which it sees c.
  int mirror_index(Index c, int f) const { return facet_index4(cells_[10 * std::size_t(c) + 5 + f]); }

  // ---- iteration ------------------------------------------------------------------------------

  /// Calls f(Index cell) for every finite live cell.
  template <class F>
  void for_each_finite_cell(F&& f) const {
    const std::size_t n = cell_capacity();
    for (std::size_t c = 0; c < n; ++c)
      if (!is_free(Index(c)) && !is_infinite(Index(c))) f(Index(c));
  }

  /// Calls f(Facet4) once for every 3-facet without the infinite vertex (the tetrahedra between
  /// two cells: interior facets and hull facets), seen from the cell of smaller index (or from
  /// the finite cell for a hull facet).
  template <class F>
  void for_each_finite_facet(F&& f) const {
    const std::size_t n = cell_capacity();
    for (std::size_t c = 0; c < n; ++c) {
      if (is_free(Index(c))) continue;
      const bool inf = is_infinite(Index(c));
      for (int k = 0; k < 5; ++k) {
        if (inf && vertex(Index(c), k) != INFINITE_VERTEX4) continue;  // facet holds infinity
        const Index nb = neighbor(Index(c), k);
        if (inf || (!is_infinite(nb) && nb < c)) continue;  // counted from the other side
        f(Facet4{Index(c), k});
      }
    }
  }

  /// The finite cells as vertex 5-tuples (positively oriented), in cell order.
  std::vector<std::array<Index, 5>> finite_cells() const;

  // ---- Voronoi dual -----------------------------------------------------------------------------

  /// Circumcenter of finite cell c (orthocenter, i.e. center of the sphere orthogonal to the five
  /// weighted points, when weighted), from kernel::circumsphere / kernel::orthosphere (double,
  /// recomputed exactly and rounded once when ill-conditioned).
  Point4 circumcenter(Index c) const;

  /// Dual Voronoi edge of facet `facet` (which must not contain the infinite vertex).
  DualEdge4 dual(const Facet4& facet) const;

  // ---- checking -------------------------------------------------------------------------------

  /// Full check with exact predicates: free list and neighbour symmetry (mirror facets hold the
  /// same vertices), positive orientation of finite cells and of infinite cells, local
  /// Delaunay/regular property of every facet with the perturbed tests (which implies the global
  /// one, Delaunay 1934 / Edelsbrunner-Shah 1996), vertex -> cell incidences, Euler
  /// characteristic V - E + F - T + C == 2 of the closed triangulation of S^4, and that every
  /// hidden point is really hidden. Cost O(cells) plus one walk per hidden point.
  Validation4 validate() const;

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  // Internally vertices are numbered in insertion order (batches in BRIO + Hilbert order), so
  // that the points of nearby cells are close in memory; cells store these internal numbers.
  // int_of_ / ext_of_ translate between them and the public vertex ids.
  double iweight(Index u) const { return options_.weighted ? wts_[u] : 0.0; }
  Index ivertex(Index c, int k) const { return cells_[10 * std::size_t(c) + k]; }
  std::array<Index, 5> icell(Index c) const;
  // Cell storage: see anatomy4.h.
  Index* cell_ptr(Index c) { return &cells_[10 * std::size_t(c)]; }
  const Index* cell_ptr(Index c) const { return &cells_[10 * std::size_t(c)]; }

  void check_input(std::span<const Point4> points, std::span<const double> weights) const;
  /// Throws InvalidInput when `more` points would exceed kMaxPoints.
  void check_size(std::size_t more) const;
  Index append_vertex(const Point4& p, double w, Index ext);
  void build_initial_simplex();
  void insert_pending();
  /// Inserts live-candidate vertex v (already appended) into the built triangulation.
  void insert_vertex(Index v, Index hint_cell);
  /// Bowyer-Watson conflict region of v grown from conflict cell c0 (triangulation4_insert.cpp):
  /// fills conflict_ and boundary_.
  void find_conflicts(Index c0, Index v);
  /// Replaces the conflict region by the star of v on its boundary and gives the boundary
  /// vertices local ids for the gluing (triangulation4_insert.cpp); returns their number.
  Index star_conflicts(Index v);
  /// Links the new cells of star_conflicts() to one another (triangulation4_glue.cpp); nl =
  /// number of boundary vertices.
  void glue_new_cells(Index nl);
  /// The three matchings behind glue_new_cells() (nl = number of boundary vertices).
  void glue_by_cube(Index nl);
  void glue_by_buckets(Index nl);
  void glue_by_walks();
  /// The visibility walk of walk_inexact / walk_exact from `start` towards q: `sign(p)` is the
  /// orientation of the five points p[0..4] (-1, 0, 1); at most `limit` steps. `negatives`, when
  /// not null, gives at once the facets of a finite cell that `sign` would find negative (bit f:
  /// the points p[0..4] with q in place of p[f]; triangulation4_lanes.h).
  template <class Orient>
  Index visibility_walk(const Point4& q, Index start, std::size_t limit, Orient sign,
                        unsigned (*negatives)(const double* const*, const double*)) const;
  Index walk_inexact(const Point4& q, Index start) const;
  Index walk_exact(const Point4& q, Index start) const;
  bool in_conflict(Index c, Index q) const;
  Index new_cell();
  /// Reserves room for k cells in all (cells_), backed by huge pages where the system allows.
  void reserve_cells(std::size_t k);
  /// Appends k cell slots at the end of the array (the free list aside): out[0..k).
  void append_cells(std::size_t k, Index* out);
  Index start_cell(Index hint) const;

  Triangulation4Options options_;
  // Per internal vertex number:
  // Point and weight (weighted only); elements -2 (the infinite vertex) and -1 are NaN.
  detail::SentinelArray<Point4> pts_{Point4{{kNaN, kNaN, kNaN, kNaN}}};
  detail::SentinelArray<double> wts_{kNaN};
  std::vector<Index> vertex_cell_;      // live: incident cell; duplicate: target vertex; else NONE
  std::vector<std::uint8_t> status_;    // VertexStatus4
  std::vector<Index> ext_of_;           // public vertex id
  std::vector<Index> int_of_;           // per public vertex id: internal number
  // 10 per cell (anatomy4.h); grown uninitialized by append_cells(), the cells are written whole
  std::vector<Index, detail::DefaultInitHugePageAllocator<Index>> cells_;
  std::vector<Index> free_cells_;       // free cell slots (a stack)
  Index infinite_cell_ = NONE;
  Index last_cell_ = NONE;             // default walk start: a new cell of the last insertion
  Index replaced_ = NONE;             // during one insertion: same point, lighter weight
  bool built_ = false;
  std::vector<Index> basis_;            // affinely independent pending points (<= 5)
  std::vector<Index> pending_;          // pending vertex ids (basis excluded)
  std::size_t num_live_ = 0, num_hidden_ = 0, num_duplicates_ = 0, num_cells_ = 0,
              num_infinite_cells_ = 0;
  mutable std::uint64_t rng_ = 0x9E3779B97F4A7C15ull;
  // Box of all points (and weights) appended, and the static error bound of the conflict tests
  // for points in it (triangulation4_filters.h); +infinity: no static stage.
  double box_lo_[4] = {kInf, kInf, kInf, kInf}, box_hi_[4] = {-kInf, -kInf, -kInf, -kInf};
  double wbox_lo_ = kInf, wbox_hi_ = -kInf;
  double static_eps_ = kInf;

  // Scratch of one insertion (kept to reuse capacity).
  std::vector<Index> conflict_;  // conflict cells, in the order found (also the search queue)
  std::vector<Index> neighbours_;  // per conflict_ entry k: its five neighbour cells, at 8 k + f
  std::vector<Index> boundary_;  // boundary facets 8 k + f (< 2^32): facet f of conflict_[k],
                                 // outside behind (neighbours_[8 k + f]); not a neighbour
                                 // reference
  std::vector<Index> created_;   // new cell of boundary_[i]
  std::size_t num_conflict_ = 0, num_boundary_ = 0;  // used lengths of conflict_, boundary_
  std::size_t num_conflict_infinite_ = 0;           // conflict cells with the infinite vertex
  /// One oriented ridge triangle of the cavity boundary (triangulation4_glue.cpp).
  struct GlueOp {
    Index slot;            // index in cells_ of the neighbour slot of a new cell's facet
    std::uint16_t key;     // matrix entry of this orientation
    std::uint16_t mirror;  // matrix entry of the opposite orientation (the neighbour's key)
  };
  std::vector<Index> vertex_tag_;     // slot u + 2 per vertex u (0: infinity): local ids of the
                                      // boundary vertices (gluing, weighted hiding)
  Index tag_base_ = 1;                // vertex_tag_ entries below it are stale (all are
                                      // below tag_base_ between insertions; 0: never tagged)
  std::vector<Index> glue_scratch_;   // local ids of the occurrences (in lanes)
  std::vector<GlueOp> glue_ops_;      // triangles, then bucketed by smallest local id
  std::vector<Index> glue_bucket_;    // per triangle: bucket, or entry, reference and slot
  std::vector<Index> glue_count_;     // bucket bounds
  std::vector<Index> glue_matrix_;    // nl x nl matrix (nl = boundary vertices)
  std::vector<Index> glue_cube_;      // table of all oriented triangles: neighbour references
};

}  // namespace tessera::delaunay
