// SPDX-License-Identifier: MIT
// Triangulation3::move() and Triangulation3::set_weight(): vertex relocation and weight changes,
// exact. Anatomy: delaunay/anatomy.h. Removal itself: triangulation3_remove.cpp.
//
// move(v, p) (the strategy of CGAL's Triangulation_3::move, Delaunay and regular):
// - p is first located in the current triangulation (exact walk from v's cell); if it is an
//   existing vertex u != v, or if the move does not keep the star of v valid, v is removed and its
//   slot re-inserted at p; otherwise v moves in place. The in-place test: with v at p, every
//   finite cell of the star is positively oriented and every facet of every star cell (the star's
//   inner facets and its boundary facets) is locally Delaunay / regular with the perturbed
//   predicates (one side per facet: both sides evaluate the same perturbed determinant). Facets not incident to a star cell do not involve v, so by Delaunay's
//   lemma (local Delaunay everywhere => Delaunay) the result is the triangulation of the moved
//   set. Regular: a star that carries hidden points always takes the removal path.
// - Returned index: v, except when p equals the point of another vertex u with the same weight
//   (always, for a Delaunay triangulation): then v's slot is dead (merged into u, counted as a
//   duplicate) and u is returned. In the regular case a move onto a vertex with another weight
//   follows the insertion rules (the lighter one is hidden).
// - If removal would leave fewer than 4 affinely independent vertices (all others coplanar), the
//   whole triangulation is rebuilt from its vertices (O(n); only then); if the moved set itself is
//   degenerate, InvalidInput is thrown and nothing changes.
// - Observer: an in-place move reports the star as destroyed then created (same ids, the
//   circumcenters changed); otherwise removal and insertion report as they do.
//
// set_weight(v, w) (regular triangulations; Delaunay ones throw InvalidInput):
// - larger weight: every cell of v's star is in conflict with the heavier point (its power to
//   their orthospheres drops by w - w_old > 0), so the star is the seed of a Bowyer-Watson
//   conflict region which is re-starred from v, as an insertion; vertices swallowed by it become
//   hidden (observer vertex_hidden);
// - smaller weight: v is removed (hidden points of its star reappear) and re-inserted with the
//   new weight, possibly as a hidden point (observer vertex_hidden(v));
// - a hidden v is re-inserted with its new weight (it may appear);
// - if removal would leave fewer than 4 affinely independent vertices, InvalidInput is thrown and
//   nothing changes.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tessera/common/error.h"
#include "tessera/delaunay/triangulation3.h"
#include "tessera/kernel/predicates.h"

namespace tessera::delaunay {

namespace kp = tessera::kernel;

namespace {
void check_vertex(const char* fn, Index v, Index capacity) {
  if (v == INFINITE_VERTEX || v >= capacity)
    throw InvalidInput(std::string("Triangulation3::") + fn + ": vertex " + std::to_string(v) +
                       " does not exist");
}

/// Affine rank (0..4, capped) of the points given by ids, with a replacement point for one id.
template <class GetPoint>
int affine_rank(const std::vector<Index>& ids, GetPoint&& pt) {
  std::vector<Point3> b;
  for (const Index u : ids) {
    const Point3& q = pt(u);
    bool up = false;
    switch (b.size()) {
      case 0: up = true; break;
      case 1: up = !(b[0] == q); break;
      case 2: up = kp::coplanar_orient(b[0], b[1], q) != Sign::ZERO; break;
      default: up = kp::orient3d(b[0], b[1], b[2], q) != Sign::ZERO; break;
    }
    if (up) b.push_back(q);
    if (b.size() == 4) return 4;
  }
  return int(b.size());
}
}  // namespace

Index Triangulation3::move(Index v, const Point3& p) {
  check_vertex("move", v, vertex_capacity());
  if (!is_finite(p))
    throw InvalidInput("Triangulation3::move: target point of vertex " + std::to_string(v) +
                       " has a NaN or infinite coordinate");
  const VertexState state = vertex_state_[v];
  if (state == VertexState::dead)
    throw InvalidInput("Triangulation3::move: vertex " + std::to_string(v) +
                       " was removed or merged into another vertex");
  if (points_[v] == p) return v;

  if (state == VertexState::pending) {
    for (const Index u : pending_)
      if (u != v && points_[u] == p && weight(u) == weight(v)) {
        pending_.erase(std::find(pending_.begin(), pending_.end(), v));
        vertex_state_[v] = VertexState::dead;
        vertex_cell_[v] = u;
        ++duplicate_count_;
        return u;
      }
    points_[v] = p;
    try_build_();
    return vertex_state_[v] == VertexState::dead ? vertex_cell_[v] : v;
  }

  // Re-inserts slot v (state dead after remove()) at its current point and weight.
  auto reinsert = [&]() -> Index {
    vertex_state_[v] = VertexState::pending;
    const InsertOutcome out = insert_vertex_(v, last_cell_);
    if (out == InsertOutcome::duplicate) return vertex_cell_[v];
    if (out == InsertOutcome::hidden && state == VertexState::alive && observer_ != nullptr)
      observer_->vertex_hidden(v);
    return v;
  };

  if (state == VertexState::hidden) {
    remove(v);
    points_[v] = p;
    return reinsert();
  }

  // ---- alive: in place if the star stays valid ----------------------------------------------
  const Location loc = locate_(p, vertex_cell_[v]);
  const bool collision = loc.type == LocateType::on_vertex;  // p is another vertex's point
  bool in_place = !collision;
  std::vector<Index> star;
  star.reserve(64);
  if (in_place) {
    // The star, breadth-first through the facets that contain v; MARK_CONFLICT marks its cells
    // while the test runs (cleared below on every path).
    star.push_back(vertex_cell_[v]);
    cell_mark_[vertex_cell_[v]] |= MARK_CONFLICT;
    for (std::size_t i = 0; i < star.size(); ++i) {
      const Index c = star[i];
      for (int k = 0; k < 4; ++k) {
        if (cell_vertex_[4 * c + Index(k)] == v) continue;
        const Index n = cell_neighbor_[4 * c + Index(k)] >> 2;
        if (cell_mark_[n] & MARK_CONFLICT) continue;
        cell_mark_[n] |= MARK_CONFLICT;
        star.push_back(n);
      }
    }
    if (is_regular())
      for (const Index c : star) in_place = in_place && !(cell_mark_[c] & MARK_HIDDEN);
  }
  if (in_place) {
    const Point3 old = points_[v];
    points_[v] = p;
    for (const Index c : star) {
      if (is_infinite_cell(c)) continue;
      const Index* cv = &cell_vertex_[4 * c];
      if (orient_(points_[cv[0]], points_[cv[1]], points_[cv[2]], points_[cv[3]]) !=
          Sign::POSITIVE) {
        in_place = false;
        break;
      }
    }
    // Every facet of a star cell once (the test of a facet from either side is the same
    // perturbed determinant): inner facets from their smaller cell, boundary facets from inside.
    for (std::size_t i = 0; in_place && i < star.size(); ++i) {
      const Index c = star[i];
      for (int k = 0; k < 4 && in_place; ++k) {
        const Index g = cell_neighbor_[4 * c + Index(k)];
        const Index n = g >> 2;
        if ((cell_mark_[n] & MARK_CONFLICT) && n < c) continue;
        const Index qn = cell_vertex_[g];                 // apex of the neighbour
        const Index qc = cell_vertex_[4 * c + Index(k)];  // apex of c
        if (qn != INFINITE_VERTEX) in_place = !in_conflict_(c, qn);
        else in_place = !in_conflict_(n, qc);
      }
    }
    points_[v] = old;
    for (const Index c : star) cell_mark_[c] &= std::uint8_t(~MARK_CONFLICT);
    if (in_place) {
      if (observer_ != nullptr) observer_->cells_destroyed(star);
      points_[v] = p;
      if (observer_ != nullptr) observer_->cells_created(star);
      return v;
    }
  } else {
    for (const Index c : star) cell_mark_[c] &= std::uint8_t(~MARK_CONFLICT);  // empty on collision
  }

  // ---- removal and re-insertion ---------------------------------------------------------------
  bool removed = true;
  try {
    remove(v);
  } catch (const InvalidInput&) {
    removed = false;  // all other vertices are coplanar: rebuild below
  }
  if (removed) {
    points_[v] = p;
    return reinsert();
  }

  // Rebuild from scratch (degenerate remainder only). Checked first, so a degenerate moved set
  // throws with the triangulation unchanged.
  std::vector<Index> keep;
  for (Index u = 0; u < vertex_capacity(); ++u)
    if (vertex_state_[u] == VertexState::alive || vertex_state_[u] == VertexState::hidden)
      keep.push_back(u);
  if (affine_rank(keep, [&](Index u) -> const Point3& { return u == v ? p : points_[u]; }) < 4)
    throw InvalidInput("Triangulation3::move: moving vertex " + std::to_string(v) +
                       " would make all vertices coplanar");
  std::vector<Index> old_cells;
  for (Index c = 0; c < cell_capacity(); ++c)
    if (is_cell_alive(c)) old_cells.push_back(c);
  if (observer_ != nullptr) observer_->cells_destroyed(old_cells);
  cell_vertex_.clear();
  cell_neighbor_.clear();
  cell_mark_.clear();
  free_cells_.clear();
  hidden_head_.clear();
  built_ = false;
  infinite_cell_ = NONE;
  last_cell_ = NONE;
  for (const Index u : keep) {
    vertex_state_[u] = VertexState::pending;
    vertex_cell_[u] = NONE;
    if (is_regular()) hidden_next_(u) = NONE;
  }
  alive_vertices_ = 0;
  hidden_count_ = 0;
  points_[v] = p;
  pending_ = keep;
  try_build_();
  TESSERA_ASSERT_MSG(built_, "Triangulation3::move: rebuild failed");
  std::vector<Index> new_cells;
  for (Index c = 0; c < cell_capacity(); ++c)
    if (is_cell_alive(c)) new_cells.push_back(c);
  if (observer_ != nullptr) observer_->cells_created(new_cells);
  return vertex_state_[v] == VertexState::dead ? vertex_cell_[v] : v;
}

void Triangulation3::set_weight(Index v, double w) {
  check_vertex("set_weight", v, vertex_capacity());
  if (!is_regular())
    throw InvalidInput("Triangulation3::set_weight: vertex " + std::to_string(v) +
                       ": a Delaunay triangulation has no weights");
  if (!std::isfinite(w))
    throw InvalidInput("Triangulation3::set_weight: weight of vertex " + std::to_string(v) +
                       " is NaN or infinite");
  const VertexState state = vertex_state_[v];
  if (state == VertexState::dead)
    throw InvalidInput("Triangulation3::set_weight: vertex " + std::to_string(v) +
                       " was removed or merged into another vertex");
  const double old = weights_[v];
  if (old == w) return;
  if (state == VertexState::pending) {
    weights_[v] = w;
    return;
  }
  if (state == VertexState::hidden) {
    remove(v);  // unlinks it from its cell
    weights_[v] = w;
    vertex_state_[v] = VertexState::pending;
    insert_vertex_(v, last_cell_);
    return;
  }
  if (w > old) {
    // Heavier: the star is in conflict; grow the region and re-star it from v.
    weights_[v] = w;
    std::vector<Index> star;
    incident_cells(v, star);
    for (const Index c : star) cell_mark_[c] |= MARK_CONFLICT;
    conflict_cells_ = star;
    find_conflicts_(NONE, v);
    star_conflict_region_(v);
    return;
  }
  // Lighter: remove (hidden points of the star may reappear), then insert with the new weight.
  remove(v);  // throws InvalidInput, unchanged, if the rest is degenerate
  weights_[v] = w;
  vertex_state_[v] = VertexState::pending;
  const InsertOutcome out = insert_vertex_(v, last_cell_);
  if (out == InsertOutcome::hidden && observer_ != nullptr) observer_->vertex_hidden(v);
}

}  // namespace tessera::delaunay
