// SPDX-License-Identifier: MIT
// Triangulation3: construction, Bowyer-Watson insertion, star of the conflict region, hidden
// points. Layout and orientation: delaunay/anatomy.h. Location: triangulation3_locate.cpp.
#include "tessera/delaunay/triangulation3.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "tessera/common/error.h"
#include "tessera/delaunay/spatial_sort.h"
#include "tessera/kernel/predicates.h"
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
  points_.push_back(p);
  if (is_regular()) {
    weights_.push_back(w);
    hidden_next_.push_back(NONE);
  }
  vertex_cell_.push_back(NONE);
  vertex_state_.push_back(s);
  vertex_tag_.push_back(NONE);
  return id;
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
  cell_vertex_.resize(cell_vertex_.size() + 4 * CELL_CHUNK, NONE);
  cell_neighbor_.resize(cell_neighbor_.size() + 4 * CELL_CHUNK, NONE);
  cell_mark_.resize(cell_mark_.size() + CELL_CHUNK, 0);
  for (Index i = CELL_CHUNK - 1; i > 0; --i) free_cells_.push_back(c + i);
  return c;
}

void Triangulation3::free_cell_(Index c) {
  cell_vertex_[4 * c] = NONE;
  cell_mark_[c] = 0;
  free_cells_.push_back(c);
}

Sign Triangulation3::orient_(const Point3& a, const Point3& b, const Point3& c,
                             const Point3& d) const {
  ++counters_.orient_calls;
  const Sign s = detail::orient3d_filter(a, b, c, d);
  if (s != Sign::ZERO) return s;
  ++counters_.orient_filter_failures;
  bool small = false;
  const Sign x = detail::orient3d_small_integer(a, b, c, d, small);
  return small ? x : kp::orient3d(a, b, c, d);
}

Sign Triangulation3::insphere_(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                               const Point3& e) const {
  ++counters_.insphere_calls;
  const Sign s = detail::insphere_filter(a, b, c, d, e);
  if (s != Sign::ZERO) return s;
  ++counters_.insphere_filter_failures;
  bool small = false;
  const Sign x = detail::insphere_small_integer(a, b, c, d, e, small);
  if (!small) return kp::insphere_perturbed(a, b, c, d, e);
  if (x != Sign::ZERO) return x;
  ++counters_.insphere_perturbed;
  const Sign y = detail::insphere_perturbation(
      a, b, c, d, e, [this](const Point3& p, const Point3& q, const Point3& r, const Point3& t) {
        return orient_(p, q, r, t);
      });
  return y != Sign::ZERO ? y : kp::insphere_perturbed(a, b, c, d, e);
}

// ---- conflict test (anatomy.h, "Conflict") ---------------------------------------------------

bool Triangulation3::in_conflict_(Index c, Index v) const {
  const Index* cv = &cell_vertex_[4 * c];
  const Point3& p = points_[v];
  int inf = -1;
  for (int k = 0; k < 4; ++k)
    if (cv[k] == INFINITE_VERTEX) inf = k;
  if (inf < 0) {
    const Point3& a = points_[cv[0]];
    const Point3& b = points_[cv[1]];
    const Point3& cc = points_[cv[2]];
    const Point3& d = points_[cv[3]];
    if (!is_regular()) return insphere_(a, b, cc, d, p) == Sign::POSITIVE;
    ++counters_.power_calls;
    const Sign f = detail::power_filter(a, weights_[cv[0]], b, weights_[cv[1]], cc, weights_[cv[2]],
                                        d, weights_[cv[3]], p, weights_[v]);
    if (f != Sign::ZERO) return f == Sign::POSITIVE;
    ++counters_.power_filter_failures;
    return kp::power_test3_perturbed({a, weights_[cv[0]]}, {b, weights_[cv[1]]},
                                      {cc, weights_[cv[2]]}, {d, weights_[cv[3]]},
                                      {p, weights_[v]}) == Sign::POSITIVE;
  }
  Point3 q[4];
  for (int k = 0; k < 4; ++k) q[k] = k == inf ? p : points_[cv[k]];
  const Sign o = orient_(q[0], q[1], q[2], q[3]);
  if (o != Sign::ZERO) return o == Sign::POSITIVE;
  const int* fv = FACET_VERTEX[inf];
  if (!is_regular())
    return kp::coplanar_side_of_bounded_circle_perturbed(q[fv[0]], q[fv[1]], q[fv[2]], p) ==
           Sign::POSITIVE;
  const Index a = cv[fv[0]], b = cv[fv[1]], d = cv[fv[2]];
  return kp::coplanar_power_test_perturbed({points_[a], weights_[a]}, {points_[b], weights_[b]},
                                           {points_[d], weights_[d]},
                                           {p, weights_[v]}) == Sign::POSITIVE;
}

// ---- Bowyer-Watson conflict region -----------------------------------------------------------

void Triangulation3::find_conflicts_(Index seed, Index v) {
  boundary_facets_.clear();
  if (seed != NONE) {
    conflict_cells_.clear();
    cell_mark_[seed] |= MARK_CONFLICT;
    conflict_cells_.push_back(seed);
  }
  // conflict_cells_ doubles as the work queue (cells are appended as they are found).
  for (std::size_t i = 0; i < conflict_cells_.size(); ++i) {
    const Index c = conflict_cells_[i];
    // The loop is bound by cache misses on the neighbours' vertex and mark slots: ask for all
    // four at once before testing any.
    for (int k = 0; k < 4; ++k) {
      const Index n = cell_neighbor_[4 * c + Index(k)] >> 2;
      __builtin_prefetch(&cell_vertex_[4 * n]);
      __builtin_prefetch(&cell_mark_[n]);
    }
    for (int k = 0; k < 4; ++k) {
      const Index f = 4 * c + Index(k);
      const Index n = cell_neighbor_[f] >> 2;
      const std::uint8_t m = cell_mark_[n];
      if (m & MARK_CONFLICT) continue;
      if (!(m & MARK_TESTED)) {
        if (in_conflict_(n, v)) {
          cell_mark_[n] = std::uint8_t(m | MARK_CONFLICT);
          conflict_cells_.push_back(n);
          continue;
        }
        cell_mark_[n] = std::uint8_t(m | MARK_TESTED);
      }
      boundary_facets_.push_back(f);
    }
  }
}

// ---- star of the conflict region -------------------------------------------------------------

namespace {
inline std::uint64_t edge_key(Index a, Index b) {
  return a < b ? (std::uint64_t(a) << 32) | b : (std::uint64_t(b) << 32) | a;
}
inline std::size_t edge_hash(std::uint64_t key) {
  return std::size_t((key * 0x9E3779B97F4A7C15ull) >> 32);
}
constexpr std::uint64_t EMPTY_KEY = ~std::uint64_t(0);
/// OTHER_TWO[k][j] (k != j): the two local vertices other than k and j (an edge of facet j).
constexpr int OTHER_TWO[4][4][2] = {
    {{-1, -1}, {2, 3}, {1, 3}, {1, 2}},
    {{2, 3}, {-1, -1}, {0, 3}, {0, 2}},
    {{1, 3}, {0, 3}, {-1, -1}, {0, 1}},
    {{1, 2}, {0, 2}, {0, 1}, {-1, -1}}};

}  // namespace

void Triangulation3::star_conflict_region_(Index v) {
  const std::size_t nd = conflict_cells_.size();
  const std::size_t nf = boundary_facets_.size();

  // (1) Copy the boundary into scratch: the new cell of boundary facet 4c+k is c with v_k := v
  // (same local numbering, hence positive: v is on v_k's side of facet k). Boundary vertices get
  // small local ids (vertex_tag_, NONE between operations) used to link the new cells in (5).
  new_cells_.resize(nf);
  tagged_.clear();
  Index inf_tag = NONE;
  auto tag_of = [&](Index u) -> Index {
    Index& t = u == INFINITE_VERTEX ? inf_tag : vertex_tag_[u];
    if (t == NONE) {
      t = Index(tagged_.size());
      tagged_.push_back(u);
    }
    return t;
  };
  for (std::size_t i = 0; i < nf; ++i) {
    const Index f = boundary_facets_[i];
    const Index c = f >> 2;
    const int k = int(f & 3u);
    NewCell& nc = new_cells_[i];
    for (int j = 0; j < 4; ++j) {
      nc.v[j] = cell_vertex_[4 * c + Index(j)];
      nc.local[j] = j == k ? NONE : tag_of(nc.v[j]);
    }
    nc.v[k] = v;
    nc.outside = cell_neighbor_[f];
    nc.k = k;
    cell_mark_[nc.outside >> 2] &= std::uint8_t(~MARK_TESTED);
  }
  const std::size_t nb = tagged_.size();

  // (2) Regular: vertices of the region that are not on its boundary (untagged) disappear:
  // they become hidden. Hidden points of destroyed cells are re-attached after the star.
  newly_hidden_.clear();
  if (is_regular()) {
    constexpr Index SEEN = NONE - 1;
    for (const Index c : conflict_cells_)
      for (int k = 0; k < 4; ++k) {
        const Index u = cell_vertex_[4 * c + Index(k)];
        if (u == v || u == INFINITE_VERTEX || vertex_tag_[u] != NONE) continue;
        vertex_tag_[u] = SEEN;
        newly_hidden_.push_back(u);
      }
    for (const Index u : newly_hidden_) vertex_tag_[u] = NONE;
    for (const Index c : conflict_cells_)
      if (cell_mark_[c] & MARK_HIDDEN) detach_hidden_(c);
  }
  for (const Index u : tagged_)
    if (u != INFINITE_VERTEX) vertex_tag_[u] = NONE;

  // (3) The destroyed cells are still intact here.
  if (observer_ != nullptr) observer_->cells_destroyed(conflict_cells_);
  for (const Index c : conflict_cells_) cell_mark_[c] = 0;

  // (4) Allocate (reusing the destroyed ids first) and write the new cells.
  created_cells_.resize(nf);
  for (std::size_t i = 0; i < nf; ++i) created_cells_[i] = i < nd ? conflict_cells_[i] : new_cell_();
  for (std::size_t i = nf; i < nd; ++i) free_cell_(conflict_cells_[i]);

  // (5) Link the new cells among themselves. Facet j != k of a new cell contains v and rests on
  // the boundary edge formed by its two other vertices; each boundary edge is shared by exactly
  // two new cells, found in an nb x nb table of local ids (a hash table for huge cavities).
  const bool small = nb <= 96;
  std::size_t mask = 0;
  if (small) {
    if (edge_matrix_.size() < nb * nb) edge_matrix_.resize(nb * nb);
    std::fill_n(edge_matrix_.begin(), nb * nb, NONE);
  } else {
    std::size_t table = 16;
    while (table < 3 * nf) table <<= 1;
    if (edge_table_.size() < table) edge_table_.resize(table);
    for (std::size_t i = 0; i < table; ++i) edge_table_[i].key = EMPTY_KEY;
    mask = table - 1;
  }

  for (std::size_t i = 0; i < nf; ++i) {
    const Index id = created_cells_[i];
    const NewCell& nc = new_cells_[i];
    Index* cv = &cell_vertex_[4 * id];
    Index* cn = &cell_neighbor_[4 * id];
    for (int j = 0; j < 4; ++j) cv[j] = nc.v[j];
    cn[nc.k] = nc.outside;
    cell_neighbor_[nc.outside] = 4 * id + Index(nc.k);
    if (!lazy_vertex_cells_) {
      for (int j = 0; j < 4; ++j) {
        const Index u = nc.v[j];
        if (u == INFINITE_VERTEX) infinite_cell_ = id;
        else vertex_cell_[u] = id;
      }
    }
    for (int j = 0; j < 4; ++j) {
      if (j == nc.k) continue;
      // The two vertices of facet j other than v (at local position k).
      const int la = OTHER_TWO[nc.k][j][0], lb = OTHER_TWO[nc.k][j][1];
      const Index f = 4 * id + Index(j);
      if (small) {
        Index ta = nc.local[la], tb = nc.local[lb];
        if (ta > tb) std::swap(ta, tb);
        Index& slot = edge_matrix_[ta * nb + tb];
        if (slot == NONE) {
          slot = f;
        } else {
          cn[j] = slot;
          cell_neighbor_[slot] = f;
        }
        continue;
      }
      const std::uint64_t key = edge_key(nc.v[la], nc.v[lb]);
      std::size_t h = edge_hash(key) & mask;
      while (true) {
        EdgeSlot& s = edge_table_[h];
        if (s.key == EMPTY_KEY) {
          s.key = key;
          s.facet = f;
          break;
        }
        if (s.key == key) {
          cn[j] = s.facet;
          cell_neighbor_[s.facet] = f;
          break;
        }
        h = (h + 1) & mask;
      }
    }
  }
  if (nf > 0) last_cell_ = created_cells_[0];
  if (lazy_vertex_cells_) vertex_cell_[v] = last_cell_;

  // (6) Regular: hide the vertices that vanished, re-attach the orphaned hidden points.
  if (is_regular()) {
    for (const Index u : newly_hidden_) {
      vertex_state_[u] = VertexState::hidden;
      --alive_vertices_;
      ++hidden_count_;
      orphan_hidden_.push_back(u);
    }
    for (std::size_t i = 0; i < orphan_hidden_.size(); ++i) attach_hidden_(orphan_hidden_[i], last_cell_);
    orphan_hidden_.clear();
  }

  if (observer_ != nullptr) {
    observer_->cells_created(created_cells_);
    for (const Index u : newly_hidden_) observer_->vertex_hidden(u);
  }
}

// ---- hidden points ---------------------------------------------------------------------------

void Triangulation3::attach_hidden_(Index v, Index hint) {
  const Location loc = locate_(points_[v], hint);
  TESSERA_ASSERT_MSG(loc.type != LocateType::outside_hull && loc.type != LocateType::no_cells,
                     "Triangulation3: a hidden point outside the convex hull");
  const Index c = loc.cell;
  auto [it, fresh] = hidden_head_.try_emplace(c, v);
  hidden_next_[v] = fresh ? NONE : it->second;
  it->second = v;
  cell_mark_[c] |= MARK_HIDDEN;
  vertex_cell_[v] = c;
}

void Triangulation3::detach_hidden_(Index c) {
  auto it = hidden_head_.find(c);
  TESSERA_ASSERT(it != hidden_head_.end());
  for (Index h = it->second; h != NONE; h = hidden_next_[h]) orphan_hidden_.push_back(h);
  hidden_head_.erase(it);
  cell_mark_[c] &= std::uint8_t(~MARK_HIDDEN);
}

void Triangulation3::hidden_points_of_cell(Index c, std::vector<Index>& out) const {
  out.clear();
  const auto it = hidden_head_.find(c);
  if (it == hidden_head_.end()) return;
  for (Index h = it->second; h != NONE; h = hidden_next_[h]) out.push_back(h);
}

void Triangulation3::rebuild_vertex_cells_() {
  const Index n = cell_capacity();
  for (Index c = 0; c < n; ++c) {
    const Index* cv = &cell_vertex_[4 * c];
    if (cv[0] == NONE) continue;
    for (int k = 0; k < 4; ++k) {
      if (cv[k] == INFINITE_VERTEX) infinite_cell_ = c;
      else vertex_cell_[cv[k]] = c;
    }
  }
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
  const Location loc = locate_(p, hint);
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
  vertex_state_[v] = VertexState::alive;
  ++alive_vertices_;
  star_conflict_region_(v);
  return InsertOutcome::inserted;
}

// ---- degenerate start ------------------------------------------------------------------------

namespace {
/// Finds four affinely independent points among `ids` (in order); returns false if none.
template <class GetPoint>
bool find_simplex(const std::vector<Index>& ids, GetPoint&& pt, std::array<std::size_t, 4>& out) {
  const std::size_t n = ids.size();
  if (n < 4) return false;
  std::size_t i1 = 1;
  while (i1 < n && pt(ids[i1]) == pt(ids[0])) ++i1;
  if (i1 >= n) return false;
  std::size_t i2 = i1 + 1;
  while (i2 < n && kp::coplanar_orient(pt(ids[0]), pt(ids[i1]), pt(ids[i2])) == Sign::ZERO) ++i2;
  if (i2 >= n) return false;
  std::size_t i3 = i2 + 1;
  while (i3 < n && kp::orient3d(pt(ids[0]), pt(ids[i1]), pt(ids[i2]), pt(ids[i3])) == Sign::ZERO)
    ++i3;
  if (i3 >= n) return false;
  out = {0, i1, i2, i3};
  return true;
}
}  // namespace

void Triangulation3::try_build_() {
  if (built_) return;
  std::array<std::size_t, 4> s;
  if (!find_simplex(pending_, [&](Index v) -> const Point3& { return points_[v]; }, s)) return;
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
  return insert_batch_(points, nullptr);
}

std::vector<Index> Triangulation3::insert(std::span<const WeightedPoint3> points) {
  if (!is_regular())
    throw InvalidInput("Triangulation3::insert: weighted points given to a Delaunay triangulation");
  std::vector<Point3> pts(points.size());
  std::vector<double> ws(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    check_finite(points[i].p, points[i].w, i);
    pts[i] = points[i].p;
    ws[i] = points[i].w;
  }
  return insert_batch_(pts, ws.data());
}

std::vector<Index> Triangulation3::insert_batch_(std::span<const Point3> points,
                                                 const double* weights) {
  const std::vector<Index> order = spatial_sort(points);
  const Index base = Index(points_.size());

  std::array<std::size_t, 4> simplex{};
  bool build_now = false;
  if (!built_) {
    // Candidates: pending vertices first, then the new points in insertion order. Checked before
    // anything changes, so that a degenerate input leaves the triangulation as it was.
    std::vector<Index> cand = pending_;
    for (std::size_t r = 0; r < order.size(); ++r) cand.push_back(base + Index(r));
    auto pt = [&](Index v) -> const Point3& {
      return v < base ? points_[v] : points[order[v - base]];
    };
    if (!find_simplex(cand, pt, simplex))
      throw InvalidInput("Triangulation3::insert: all points lie in one plane (fewer than 4 "
                         "affinely independent points)");
    build_now = true;
    for (std::size_t& x : simplex) x = cand[x];  // now vertex ids
  }
  const std::size_t nv = points_.size() + points.size();
  points_.reserve(nv);
  vertex_cell_.reserve(nv);
  vertex_state_.reserve(nv);
  vertex_tag_.reserve(nv);
  if (is_regular()) {
    weights_.reserve(nv);
    hidden_next_.reserve(nv);
  }
  // ~6.7 cells per vertex for uniform points; reserved pages never touched cost no RSS.
  const std::size_t want = std::size_t(7.0 * double(nv)) + 64;
  if (cell_mark_.capacity() < want) {
    cell_vertex_.reserve(4 * want);
    cell_neighbor_.reserve(4 * want);
    cell_mark_.reserve(want);
  }
  // Vertex ids follow the insertion order, so that consecutive insertions touch neighbouring
  // memory (points_, vertex_cell_): input point order[r] becomes vertex base + r.
  for (const Index i : order)
    add_vertex_(points[i], weights != nullptr ? weights[i] : 0.0, VertexState::pending);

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
  std::vector<Index> result(points.size());
  for (std::size_t r = 0; r < order.size(); ++r) {
    const Index v = base + Index(r);
    if (vertex_state_[v] == VertexState::pending) insert_vertex_(v, last_cell_);
  }
  lazy_vertex_cells_ = false;
  rebuild_vertex_cells_();
  // Second pass: a dead slot's merge target is final only once every point is in.
  for (std::size_t r = 0; r < order.size(); ++r) {
    const Index v = base + Index(r);
    result[order[r]] = vertex_state_[v] == VertexState::dead ? vertex_cell_[v] : v;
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

}  // namespace tessera::delaunay
