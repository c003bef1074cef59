// SPDX-License-Identifier: MIT
// Triangulation3: construction, cell allocation, the first tetrahedron, insertion of one vertex
// and of a batch (with the batch's static filter bounds). Layout and orientation:
// delaunay/anatomy.h. Conflict search: triangulation3_conflict.cpp; star of the region:
// triangulation3_star.cpp; location: triangulation3_locate.cpp.
#include "tessera/delaunay/triangulation3.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "tessera/common/error.h"
#include "tessera/delaunay/spatial_sort.h"
#include "tessera/kernel/predicates.h"
#include "tessera/delaunay/huge_pages.h"
#include "triangulation3_filters.h"

namespace tessera::delaunay {

namespace kp = tessera::kernel;

namespace {
/// Cells are appended in chunks so that the arrays grow without a resize per cell.
constexpr Index CELL_CHUNK = 256;
}  // namespace

Triangulation3::Triangulation3(Kind kind) : kind_(kind) {}

// ---- small helpers ---------------------------------------------------------------------------

Index Triangulation3::add_vertex_(const Point3& p, double w, VertexState s) {
  const Index id = Index(points_.size());
  // One at a time (single insertions; a batch reserves ahead): doubled on huge pages.
  detail::grow_huge_pages(points_, points_.size() + 1);
  detail::grow_huge_pages(vertex_cell_, vertex_cell_.size() + 1);
  detail::grow_huge_pages(vertex_tag_, vertex_tag_.size() + 1);
  if (is_regular()) detail::grow_huge_pages(weights_, weights_.size() + 1);
  points_.push_back(p);
  if (is_regular()) weights_.push_back(w);
  vertex_cell_.push_back(NONE);
  vertex_state_.push_back(s);
  vertex_tag_.push_back(NONE);
  return id;
}

void Triangulation3::drop_vertex_slots_(std::size_t n) {
  points_.resize(n);
  if (is_regular()) weights_.resize(n);
  vertex_cell_.resize(n);
  vertex_state_.resize(n);
  vertex_tag_.resize(n + 2);
}

Index Triangulation3::new_cell_() {
  if (!free_cells_.empty()) {
    const Index c = free_cells_.back();
    free_cells_.pop_back();
    return c;
  }
  // Append a chunk of free cells; return the first, keep the others on the free list (popped
  // in increasing order).
  const Index c = Index(cell_mark_.size());
  TESSERA_ASSERT_MSG(c < (NONE >> 2) - CELL_CHUNK, "Triangulation3: too many cells for 32-bit ids");
  // Past the reserved capacity (single insertions; a batch reserves ahead): doubled on huge pages.
  const std::size_t c1 = std::size_t(c) + CELL_CHUNK;
  detail::grow_huge_pages(cell_vertex_, 4 * c1);
  detail::grow_huge_pages(cell_neighbor_, 4 * c1);
  detail::grow_huge_pages(cell_mark_, c1);
  cell_vertex_.resize(cell_vertex_.size() + 4 * CELL_CHUNK, NONE);
  cell_neighbor_.resize(cell_neighbor_.size() + 4 * CELL_CHUNK);  // (default-init: no fill)
  cell_mark_.resize(cell_mark_.size() + CELL_CHUNK, 0);
  const std::size_t f0 = free_cells_.size();  // c + CHUNK - 1, ..., c + 1 (one resize)
  free_cells_.resize(f0 + CELL_CHUNK - 1);
  for (Index i = 0; i + 1 < CELL_CHUNK; ++i) free_cells_[f0 + i] = c + CELL_CHUNK - 1 - i;
  return c;
}

void Triangulation3::free_cell_(Index c) {
  cell_vertex_[4 * c] = NONE;
  cell_mark_[c] = 0;
  free_cells_.push_back(c);
}

// ---- first tetrahedron -----------------------------------------------------------------------

void Triangulation3::build_first_cell_(Index a, Index b, Index c, Index d) {
  if (orient_(points_[a], points_[b], points_[c], points_[d]) == Sign::NEGATIVE) std::swap(a, b);
  const Index c0 = new_cell_();
  const Index vs[4] = {a, b, c, d};
  for (int k = 0; k < 4; ++k) cell_vertex_[4 * c0 + Index(k)] = vs[k];
  Index cells[5] = {c0, NONE, NONE, NONE, NONE};
  for (int k = 0; k < 4; ++k) {
    const Index ik = new_cell_();
    cells[k + 1] = ik;
    Index* cv = &cell_vertex_[4 * ik];
    for (int j = 0; j < 4; ++j) cv[j] = vs[j];
    cv[k] = INFINITE_VERTEX;
    // c0 with v_k := infinite would induce the same orientation on facet k as c0: swap two
    // finite vertices so that the two cells induce opposite orientations (anatomy.h).
    std::swap(cv[(k + 1) & 3], cv[(k + 2) & 3]);
  }
  // Link the five cells by matching their facets (sorted vertex triples).
  for (int x = 0; x < 5; ++x)
    for (int kx = 0; kx < 4; ++kx) {
      std::array<Index, 3> fx;
      for (int t = 0; t < 3; ++t) fx[t] = cell_vertex_[4 * cells[x] + Index(FACET_VERTEX[kx][t])];
      std::sort(fx.begin(), fx.end());
      for (int y = 0; y < 5; ++y) {
        if (y == x) continue;
        for (int ky = 0; ky < 4; ++ky) {
          std::array<Index, 3> fy;
          for (int t = 0; t < 3; ++t)
            fy[t] = cell_vertex_[4 * cells[y] + Index(FACET_VERTEX[ky][t])];
          std::sort(fy.begin(), fy.end());
          if (fx == fy) cell_neighbor_[4 * cells[x] + Index(kx)] = 4 * cells[y] + Index(ky);
        }
      }
    }
  for (int k = 0; k < 4; ++k) {
    vertex_cell_[vs[k]] = c0;
    vertex_state_[vs[k]] = VertexState::alive;
  }
  infinite_cell_ = cells[1];
  alive_vertices_ += 4;
  last_cell_ = c0;
  built_ = true;
}

// ---- insertion of one vertex slot ------------------------------------------------------------

InsertOutcome Triangulation3::insert_vertex_(Index v, Index hint) {
  const Point3& p = points_[v];
  const Location loc = locate_(p, hint, true);
  if (loc.type == LocateType::on_vertex) {
    const Index u = cell_vertex_[4 * loc.cell + Index(loc.li)];
    if (!is_regular() || weights_[u] == weights_[v]) {
      vertex_state_[v] = VertexState::dead;
      vertex_cell_[v] = u;  // a dead slot remembers the vertex it was merged into
      ++duplicate_count_;
      return InsertOutcome::duplicate;
    }
    if (weights_[v] < weights_[u]) {
      vertex_state_[v] = VertexState::hidden;
      ++hidden_count_;
      attach_hidden_(v, loc.cell);
      return InsertOutcome::hidden;
    }
    // A heavier point at the place of u: v takes u's place in u's star (all of it is in
    // conflict), the region grows by the cells in conflict with v, and u becomes hidden.
    std::vector<Index> star;
    incident_cells_from_(u, loc.cell, star);
    for (const Index c : star) {
      Index* cv = &cell_vertex_[4 * c];
      for (int k = 0; k < 4; ++k)
        if (cv[k] == u) cv[k] = v;
      cell_mark_[c] |= MARK_CONFLICT;
    }
    conflict_cells_ = star;
    find_conflicts_(NONE, v);  // grows the pre-filled region
    vertex_state_[v] = VertexState::alive;
    ++alive_vertices_;
    star_conflict_region_(v);
    // u is no longer referenced by any cell.
    vertex_state_[u] = VertexState::hidden;
    --alive_vertices_;
    ++hidden_count_;
    attach_hidden_(u, vertex_cell_[v]);
    if (observer_ != nullptr) observer_->vertex_hidden(u);
    return InsertOutcome::inserted;
  }
  Index seed = loc.cell;
  // Delaunay: the closed cell containing p (p not a vertex) is strictly inside its circumsphere,
  // and an infinite cell whose hull facet p sees strictly is in conflict. Regular: test it.
  if (is_regular() && loc.type != LocateType::outside_hull && !in_conflict_(seed, v)) {
    vertex_state_[v] = VertexState::hidden;
    ++hidden_count_;
    attach_hidden_(v, seed);
    return InsertOutcome::hidden;
  }
  find_conflicts_(seed, v);
  if (veto_ != nullptr && (*veto_)(std::span<const Index>(conflict_cells_))) {
    // Refused: unmark the region and its tested neighbours; the caller drops the slot.
    // (the search may leave TESTED on region cells too, and MARK_BOUNDARY bits when regular)
    for (const Index c : conflict_cells_) cell_mark_[c] &= MARK_HIDDEN;
    for (const Index f : boundary_facets_) cell_mark_[cell_neighbor_[f] >> 2] &= std::uint8_t(~MARK_TESTED);
    return InsertOutcome::vetoed;
  }
  vertex_state_[v] = VertexState::alive;
  ++alive_vertices_;
  star_conflict_region_(v);
  return InsertOutcome::inserted;
}

// ---- degenerate start ------------------------------------------------------------------------

namespace {
/// Finds four affinely independent points among the n vertices id(0), ..., id(n - 1) (in
/// order); `out` receives their positions i. Returns false if there are none.
template <class IdOf, class GetPoint>
bool find_simplex(std::size_t n, IdOf&& id, GetPoint&& pt, std::array<std::size_t, 4>& out) {
  if (n < 4) return false;
  auto p = [&](std::size_t i) -> const Point3& { return pt(id(i)); };
  std::size_t i1 = 1;
  while (i1 < n && p(i1) == p(0)) ++i1;
  if (i1 >= n) return false;
  std::size_t i2 = i1 + 1;
  while (i2 < n && kp::coplanar_orient(p(0), p(i1), p(i2)) == Sign::ZERO) ++i2;
  if (i2 >= n) return false;
  std::size_t i3 = i2 + 1;
  while (i3 < n && kp::orient3d(p(0), p(i1), p(i2), p(i3)) == Sign::ZERO) ++i3;
  if (i3 >= n) return false;
  out = {0, i1, i2, i3};
  return true;
}
}  // namespace

void Triangulation3::try_build_() {
  if (built_) return;
  std::array<std::size_t, 4> s;
  if (!find_simplex(pending_.size(), [&](std::size_t i) { return pending_[i]; },
                    [&](Index v) -> const Point3& { return points_[v]; }, s))
    return;
  build_first_cell_(pending_[s[0]], pending_[s[1]], pending_[s[2]], pending_[s[3]]);
  std::vector<Index> rest;
  for (std::size_t i = 0; i < pending_.size(); ++i)
    if (i != s[0] && i != s[1] && i != s[2] && i != s[3]) rest.push_back(pending_[i]);
  pending_.clear();
  for (const Index v : rest) insert_vertex_(v, last_cell_);
}

// ---- public insertion ------------------------------------------------------------------------

namespace {
void check_finite(const Point3& p, double w, std::size_t i) {
  if (!is_finite(p) || !std::isfinite(w))
    throw InvalidInput("Triangulation3::insert: point " + std::to_string(i) +
                       " has a NaN or infinite coordinate or weight");
}
}  // namespace

std::vector<Index> Triangulation3::insert(std::span<const Point3> points) {
  for (std::size_t i = 0; i < points.size(); ++i) check_finite(points[i], 0.0, i);
  return insert_batch_(points, {});
}

std::vector<Index> Triangulation3::insert(std::span<const WeightedPoint3> points) {
  if (!is_regular())
    throw InvalidInput("Triangulation3::insert: weighted points given to a Delaunay triangulation");
  for (std::size_t i = 0; i < points.size(); ++i) check_finite(points[i].p, points[i].w, i);
  return insert_batch_({}, points);
}

std::vector<Index> Triangulation3::insert_batch_(std::span<const Point3> points,
                                                 std::span<const WeightedPoint3> weighted) {
  const std::size_t n = weighted.empty() ? points.size() : weighted.size();
  const Index base = Index(points_.size());
  const std::size_t nb0 = points_.size(), nv = nb0 + n;
  // Huge pages (reserve_huge_pages) for the vertex arrays read at random by the search and the
  // star, before their first touch (the fills below touch the new slots nb0..nv - 1 exactly).
  detail::reserve_huge_pages(points_, nv);
  // ~6.7 cells per vertex for uniform points; reserved pages never touched cost no RSS.
  const std::size_t want = std::size_t(7.0 * double(nv)) + 64;
  if (cell_mark_.capacity() < want) {
    cell_vertex_.reserve(4 * want);
    cell_neighbor_.reserve(4 * want);
    cell_mark_.reserve(want);
  }
  // Huge pages for the cell arrays, which the insertions read at random
  // (advise_huge_pages_filled; before the sort, which uses their front, below). They are filled
  // in order from the front as cells are created: advised up to a low estimate of the cells the
  // batch makes, 5.5 per point (measured: 5.9 on integer grids, 6.4 per vertex and 5.8 per point
  // with uniform weights in [0,1e-4), 6.7 uniform), so that the last, partly used huge page is
  // rarely one of them; points on a sphere (3 per point) or heavily hidden weighted points make
  // fewer, and then up to 2 MiB per array is resident unused.
  // The rest of the batch's cells (uniform: a sixth of them, the last 20 MiB of each array, 10^4
  // page faults) is advised as the batch goes, up to a projection of the final count (see the
  // insertion loop below).
  const std::size_t cells0 = cell_mark_.size();
  std::size_t advised_cells = cells0 + std::size_t(5.5 * double(n));
  auto advise_cells = [&](std::size_t c1) {
    const std::size_t min_bytes = 2 * detail::kHugePageBytes;
    detail::advise_huge_pages_filled(cell_vertex_, 4 * cells0, 4 * c1, min_bytes);
    detail::advise_huge_pages_filled(cell_neighbor_, 4 * cells0, 4 * c1, min_bytes);
    detail::advise_huge_pages_filled(cell_mark_, cells0, c1, min_bytes);
  };
  advise_cells(advised_cells);

  // The sort's temporary arrays (keys, rounds, radix buffers: about 25 bytes per point) go to
  // the front of cell_vertex_'s reserved capacity, which the batch's first cells fill next: their
  // pages are faulted in (and zeroed by the kernel) once, not once for the sort and once more for
  // the cells (about a tenth of the batch's fresh memory; its system time is mostly that).
  SpatialSortOptions sort_options;
  sort_options.scratch = cell_vertex_.data() + cell_vertex_.size();
  sort_options.scratch_bytes = (cell_vertex_.capacity() - cell_vertex_.size()) * sizeof(Index);
  // Ranks, not the order: input point i becomes vertex base + rank[i] (see below), placed by a
  // scatter, and the answer is a map over the same buffer at the end (the order would need a
  // gather here and, at the end, the inverse permutation in place: a chain of dependent loads).
  sort_options.ranks = true;
  std::vector<Index> rank;
  if (weighted.empty()) {
    rank = spatial_sort(points, sort_options);
  } else {
    // The sort reads packed coordinates: the new slots of points_ hold them in input order
    // meanwhile (no copy of the input: 32 bytes per point less at the peak, fewer fresh pages).
    points_.resize(nv);
    for (std::size_t i = 0; i < n; ++i) points_[nb0 + i] = weighted[i].p;
    rank = spatial_sort(std::span<const Point3>(points_).subspan(nb0), sort_options);
  }
  detail::reserve_huge_pages(vertex_cell_, nv);
  vertex_state_.reserve(nv);
  detail::reserve_huge_pages(vertex_tag_, nv + 2);
  if (is_regular()) detail::reserve_huge_pages(weights_, nv);
  // Vertex ids follow the insertion order, so that consecutive insertions touch neighbouring
  // memory (points_, vertex_cell_): input point i becomes vertex base + rank[i].
  // (add_vertex_ in bulk: one resize per array instead of a push_back per array and point)
  const std::size_t nadd = n;
  points_.resize(nb0 + nadd);
  vertex_cell_.resize(nb0 + nadd, NONE);
  vertex_state_.resize(nb0 + nadd, VertexState::pending);
  vertex_tag_.resize(nb0 + nadd + 2, NONE);
  if (is_regular()) weights_.resize(nb0 + nadd);  // 0 for unweighted points
  if (weighted.empty()) {
    for (std::size_t i = 0; i < nadd; ++i) points_[nb0 + rank[i]] = points[i];
  } else {
    // One scatter for point and weight (sequential reads of the input, independent stores).
    for (std::size_t i = 0; i < nadd; ++i) {
      const std::size_t r = nb0 + rank[i];
      points_[r] = weighted[i].p;
      weights_[r] = weighted[i].w;
    }
  }

  std::array<std::size_t, 4> simplex{};
  bool build_now = false;
  if (!built_) {
    // Candidates: pending vertices first, then the new points in insertion order. A degenerate
    // input is found before any cell changes and leaves the triangulation as it was (its new
    // slots are dropped). (Listed on the fly: the candidates are rarely more than the first few.)
    const std::size_t np = pending_.size();
    auto cand = [&](std::size_t i) { return i < np ? pending_[i] : base + Index(i - np); };
    auto pt = [&](Index v) -> const Point3& { return points_[v]; };
    if (!find_simplex(np + nadd, cand, pt, simplex)) {
      drop_vertex_slots_(nb0);
      throw InvalidInput("Triangulation3::insert: all points lie in one plane (fewer than 4 "
                         "affinely independent points)");
    }
    build_now = true;
    for (std::size_t& x : simplex) x = cand(x);  // now vertex ids
  }
  // Static in-sphere bound for the batch (Meyer & Pion's static filters, as CGAL's Epick):
  // with W_k >= every |fl(p_k - q_k)| for p, q in the bounding box of all vertex slots
  // (rounding is monotone, so W_k = (hi_k - lo_k) rounded up bounds every computed difference),
  // the kernel's semi-static bound (predicates_filter.h, insphere: C = 377u) evaluated on
  // W_x, W_y, W_z instead of the per-call column maxima is at least as large as the per-call
  // bound (monotone again), hence certified for every call of the batch. Used only when every
  // W_k is in the kernel's safe range [kSphere3Lo, kSphere3Hi] (no overflow; underflowed
  // products are negligible against the bound). All slots are in the box during the batch:
  // nothing moves until it returns.
  {
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (const Point3& q : points_)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], q[std::size_t(k)]);
        hi[k] = std::max(hi[k], q[std::size_t(k)]);
      }
    double w[3];
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      w[k] = (hi[k] - lo[k]) * (1.0 + 0x1p-50);
      ok = ok && w[k] >= kp::filter::kSphere3Lo && w[k] <= kp::filter::kSphere3Hi;
    }
    // orient3d (the walk): detail::orient3d_filter's bound ORIENT_STATIC * X * Y * Z on the
    // widths (the per-call maxima are below them; the range checks are the filter's on the
    // widths, which bound the per-call values; its underflow margin holds with the larger bound).
    {
      const double ob = detail::ORIENT_STATIC * w[0] * w[1] * w[2];
      const bool range = std::max(std::max(w[0], w[1]), w[2]) < detail::MAX_DIFF;
      static_orient_eps_ = range && ob > detail::MIN_BOUND ? ob : 0.0;
    }
    static_insphere_eps_ =
        ok ? kp::filter::kInsphereC * w[0] * w[1] * w[2] * ((w[0] * w[0] + w[1] * w[1]) + w[2] * w[2])
           : 0.0;
    // Small integer input (integer grids: a third of the in-sphere tests are exact zeros): with
    // integer coordinates of magnitude <= 2^31 and box widths <= 256 = 2^8, every difference is
    // an exact integer <= 2^8, the lifts <= 3 * 2^16, the 2x2 minors <= 2^17, the 3x3 terms
    // < 2^27 and the determinant and its partial sums < 36 * 2^41 < 2^53: every operation of
    // the double evaluation is exact, so its sign is the exact sign, zero included.
    static_exact_insphere_ = false;
    if (!is_regular() && static_insphere_eps_ > 0 && hi[0] - lo[0] <= 256 && hi[1] - lo[1] <= 256 &&
        hi[2] - lo[2] <= 256) {
      static_exact_insphere_ = std::all_of(points_.begin(), points_.end(), [](const Point3& q) {
        return detail::small_integer_coordinate(q.x) && detail::small_integer_coordinate(q.y) &&
               detail::small_integer_coordinate(q.z);
      });
    }
    // Power test: the same with Wt >= every |fl(w_i - w_q)| added to the lift bound
    // (kernel: C = 401u, Wt <= kSphere3Hi^2).
    static_power_eps_ = 0;
    if (ok && is_regular()) {
      double wlo = INFINITY, whi = -INFINITY;
      for (const double x : weights_) {
        wlo = std::min(wlo, x);
        whi = std::max(whi, x);
      }
      const double wt = (whi - wlo) * (1.0 + 0x1p-50);
      if (wt <= kp::filter::kSphere3Hi * kp::filter::kSphere3Hi)
        static_power_eps_ = kp::filter::kPower3C * w[0] * w[1] * w[2] *
                            (((w[0] * w[0] + w[1] * w[1]) + w[2] * w[2]) + wt);
    }
  }
  struct ClearStatic {
    double& a;
    double& b;
    double& c;
    bool& exact;
    ~ClearStatic() {
      a = b = c = 0;
      exact = false;
    }
  } clear_static{static_insphere_eps_, static_power_eps_, static_orient_eps_,
                 static_exact_insphere_};
  // During the batch only the new vertex's cell is recorded; all vertex -> cell links are
  // rebuilt in one sequential pass at the end (saves four scattered stores per new cell).
  lazy_vertex_cells_ = true;
  if (build_now) {
    build_first_cell_(Index(simplex[0]), Index(simplex[1]), Index(simplex[2]), Index(simplex[3]));
    std::vector<Index> rest;
    for (const Index v : pending_)
      if (v != simplex[0] && v != simplex[1] && v != simplex[2] && v != simplex[3]) rest.push_back(v);
    pending_.clear();
    for (const Index v : rest) insert_vertex_(v, last_cell_);
  }
  std::pair<std::size_t, std::size_t> half{0, 0};  // (points, cells) at half of the batch
  for (std::size_t r = 0; r < nadd; ++r) {
    const Index v = base + Index(r);
    if (vertex_state_[v] == VertexState::pending) insert_vertex_(v, last_cell_);
    // Huge pages for the cells still to come: every 4096 points of the second half of the
    // batch (most of the last BRIO round, whose cells per point are steady; earlier rounds make
    // more per point on grids), up to 98% of the count projected from the cells per point of
    // that half so far, so that the last advised huge page is rarely a partly used one (unless
    // at least 3/4 of it is used: advise_huge_pages_filled).
    if (r + 1 == nadd / 2) half = {r + 1, cell_mark_.size()};
    if ((r & 4095) == 4095 && half.first > 0 && 8 * r > 5 * nadd) {
      const double per_point =
          double(cell_mark_.size() - half.second) / double(r + 1 - half.first);
      const std::size_t c1 =
          cell_mark_.size() + std::size_t(per_point * double(nadd - r - 1) * 0.98);
      if (c1 > advised_cells + 4 * CELL_CHUNK) {
        advised_cells = c1;
        advise_cells(c1);
      }
    }
  }
  lazy_vertex_cells_ = false;
  rebuild_vertex_cells_();
  // Second pass: a dead slot's merge target is final only once every point is in.
  // result[i] = the vertex of slot base + rank[i], in the buffer of `rank` (one array of 4 bytes
  // per point less at the peak, and no zeroed fresh pages).
  std::vector<Index> result = std::move(rank);
  for (Index& x : result) {
    const Index v = base + x;
    x = vertex_state_[v] == VertexState::dead ? vertex_cell_[v] : v;
  }
  return result;
}

Index Triangulation3::insert(const Point3& p, Index hint, InsertOutcome* outcome) {
  return insert(WeightedPoint3{p, 0.0}, hint, outcome);
}

Index Triangulation3::insert(const WeightedPoint3& wp, Index hint, InsertOutcome* outcome) {
  check_finite(wp.p, wp.w, 0);
  InsertOutcome out;
  Index result;
  if (!built_) {
    // Exact duplicates of pending points are merged right away (their answer must not change).
    for (const Index u : pending_)
      if (points_[u] == wp.p && weight(u) == (is_regular() ? wp.w : 0.0)) {
        ++duplicate_count_;
        if (outcome) *outcome = InsertOutcome::duplicate;
        return u;
      }
    const Index v = add_vertex_(wp.p, wp.w, VertexState::pending);
    pending_.push_back(v);
    try_build_();
    out = built_ ? (vertex_state_[v] == VertexState::hidden ? InsertOutcome::hidden
                                                            : InsertOutcome::inserted)
                 : InsertOutcome::pending;
    result = v;
    if (vertex_state_[v] == VertexState::dead) {
      out = InsertOutcome::duplicate;
      result = vertex_cell_[v];
    }
  } else {
    const Index v = add_vertex_(wp.p, wp.w, VertexState::pending);
    out = insert_vertex_(v, hint);
    result = out == InsertOutcome::duplicate ? vertex_cell_[v] : v;
  }
  if (outcome) *outcome = out;
  return result;
}

Index Triangulation3::insert_unless(const Point3& p, Index hint, const ConflictVeto& veto,
                                    InsertOutcome* outcome) {
  // Before the first cell insert() may run several pending insertions: no veto there.
  if (!built_) return insert(p, hint, outcome);
  struct Reset {
    const ConflictVeto*& slot;
    ~Reset() { slot = nullptr; }
  } reset{veto_};
  veto_ = &veto;
  InsertOutcome out = InsertOutcome::inserted;
  const Index v = insert(p, hint, &out);
  if (outcome) *outcome = out;
  if (out != InsertOutcome::vetoed) return v;
  // v is the last slot and nothing refers to it: drop it.
  TESSERA_ASSERT(Index(points_.size()) == v + 1);
  drop_vertex_slots_(v);
  return NONE;
}

}  // namespace tessera::delaunay
