// SPDX-License-Identifier: MIT
// Triangulation3::validate(): the invariants of triangulation3.h (I1-I6) checked with exact
// predicates. Anatomy: delaunay/anatomy.h.
#include <algorithm>
#include <array>
#include <sstream>

#include "tessera/delaunay/triangulation3.h"
#include "tessera/kernel/predicates.h"

namespace tessera::delaunay {

namespace kp = tessera::kernel;

namespace {
/// Parity of the permutation taking triple `x` to triple `y` (same set): +1 even, -1 odd.
int triple_parity(const std::array<Index, 3>& x, const std::array<Index, 3>& y) {
  int pos[3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (y[j] == x[i]) pos[i] = j;
  // Even permutations of 3 elements are the rotations.
  return ((pos[1] - pos[0] + 3) % 3 == 1 && (pos[2] - pos[1] + 3) % 3 == 1) ? 1 : -1;
}
}  // namespace

bool Triangulation3::validate(Triangulation3Report* report) const {
  Triangulation3Report local;
  Triangulation3Report& r = report != nullptr ? *report : local;
  r = Triangulation3Report{};
  std::ostringstream msg;
  int failures = 0;
  auto fail = [&](const std::string& what) {
    r.ok = false;
    if (failures++ < 5) msg << what << "; ";
  };

  if (!built_) {
    for (Index c = 0; c < cell_capacity(); ++c)
      if (is_cell_alive(c)) fail("cells exist before the first tetrahedron");
    r.message = msg.str();
    return r.ok;
  }

  const Index nc = cell_capacity();
  std::size_t alive_cells = 0, free_count = 0;
  for (Index c = 0; c < nc && failures < 20; ++c) {
    const Index* cv = &cell_vertex_[4 * c];
    if (cv[0] == NONE) {
      ++free_count;
      if (cell_mark_[c] != 0) fail("free cell " + std::to_string(c) + " has marks");
      continue;
    }
    ++alive_cells;
    const std::uint8_t m = cell_mark_[c];
    if ((m & ~MARK_HIDDEN) != 0) fail("cell " + std::to_string(c) + " keeps scratch marks");
    if (bool(m & MARK_HIDDEN) != (hidden_head_.count(c) != 0))
      fail("cell " + std::to_string(c) + " hidden flag disagrees with the hidden lists");
    int infs = 0;
    for (int k = 0; k < 4; ++k) {
      const Index u = cv[k];
      if (u == INFINITE_VERTEX) {
        ++infs;
        continue;
      }
      if (u >= vertex_capacity() || vertex_state_[u] != VertexState::alive)
        fail("cell " + std::to_string(c) + " uses a vertex that is not alive");
      for (int j = 0; j < k; ++j)
        if (cv[j] == u) fail("cell " + std::to_string(c) + " repeats a vertex");
    }
    if (infs > 1) fail("cell " + std::to_string(c) + " has several infinite vertices");
    if (failures) continue;
    // I1: symmetric neighbours, same facet, opposite induced orientations.
    for (int k = 0; k < 4; ++k) {
      const Index g = cell_neighbor_[4 * c + Index(k)];
      const Index n = g >> 2;
      if (n >= nc || !is_cell_alive(n)) {
        fail("cell " + std::to_string(c) + " has a dead neighbour");
        continue;
      }
      if (cell_neighbor_[g] != 4 * c + Index(k)) {
        fail("neighbour of cell " + std::to_string(c) + " is not symmetric");
        continue;
      }
      std::array<Index, 3> x, y;
      for (int t = 0; t < 3; ++t) {
        x[t] = cv[FACET_VERTEX[k][t]];
        y[t] = cell_vertex_[4 * n + Index(FACET_VERTEX[g & 3u][t])];
      }
      std::array<Index, 3> xs = x, ys = y;
      std::sort(xs.begin(), xs.end());
      std::sort(ys.begin(), ys.end());
      if (xs != ys) {
        fail("cells " + std::to_string(c) + " and " + std::to_string(n) + " disagree on a facet");
        continue;
      }
      if (triple_parity(x, y) != -1)
        fail("cells " + std::to_string(c) + " and " + std::to_string(n) +
             " induce the same orientation on their facet");
    }
    // I2: positive finite cells.
    if (infs == 0 &&
        kp::orient3d(points_[cv[0]], points_[cv[1]], points_[cv[2]], points_[cv[3]]) !=
            Sign::POSITIVE)
      fail("finite cell " + std::to_string(c) + " is not positively oriented");
  }
  if (free_count != free_cells_.size()) fail("free list size disagrees with free cells");
  if (failures) {
    r.message = msg.str();
    return false;
  }

  // I2: local Delaunay / regular property of every facet, both sides (perturbed, exact).
  for (Index c = 0; c < nc && failures < 20; ++c) {
    if (!is_cell_alive(c)) continue;
    for (int k = 0; k < 4; ++k) {
      const Index g = cell_neighbor_[4 * c + Index(k)];
      const Index n = g >> 2;
      if (n < c) continue;
      ++r.facets_checked;
      const Index qn = cell_vertex_[g];       // vertex of n opposite the facet
      const Index qc = cell_vertex_[4 * c + Index(k)];
      if (qn != INFINITE_VERTEX && in_conflict_(c, qn))
        fail("facet " + std::to_string(4 * c + k) + " is not locally " +
             (is_regular() ? "regular" : "Delaunay"));
      else if (qc != INFINITE_VERTEX && in_conflict_(n, qc))
        fail("facet " + std::to_string(g) + " is not locally " +
             (is_regular() ? "regular" : "Delaunay"));
    }
  }

  // I3 / I6: vertex -> cell, states and counts.
  std::size_t alive = 0, hidden = 0;
  for (Index v = 0; v < vertex_capacity() && failures < 20; ++v) {
    const VertexState s = vertex_state_[v];
    if (s == VertexState::alive) {
      ++alive;
      const Index c = vertex_cell_[v];
      if (c >= nc || !is_cell_alive(c) || index_in_cell(c, v) < 0)
        fail("vertex " + std::to_string(v) + " points to a cell that does not contain it");
    } else if (s == VertexState::hidden) {
      ++hidden;
      ++r.hidden_checked;
      const Index c = vertex_cell_[v];
      if (!is_regular()) fail("hidden point in a Delaunay triangulation");
      if (c >= nc || !is_finite_cell(c)) {
        fail("hidden point " + std::to_string(v) + " is not attached to a finite cell");
        continue;
      }
      const Index* cv = &cell_vertex_[4 * c];
      for (int k = 0; k < 4; ++k) {
        Point3 q[4] = {points_[cv[0]], points_[cv[1]], points_[cv[2]], points_[cv[3]]};
        q[k] = points_[v];
        if (kp::orient3d(q[0], q[1], q[2], q[3]) == Sign::NEGATIVE) {
          fail("hidden point " + std::to_string(v) + " is outside its cell");
          break;
        }
      }
      if (in_conflict_(c, v)) fail("hidden point " + std::to_string(v) + " is not hidden");
      bool listed = false;
      if (const Index* const head = hidden_head_.find(c))
        for (Index h = *head; h != NONE; h = hidden_next_(h)) listed |= h == v;
      if (!listed) fail("hidden point " + std::to_string(v) + " missing from its cell's list");
    } else if (s == VertexState::pending) {
      fail("pending vertex " + std::to_string(v) + " after the first tetrahedron");
    }
  }
  if (alive != alive_vertices_) fail("alive vertex count disagrees");
  if (hidden != hidden_count_) fail("hidden point count disagrees");
  if (infinite_cell_ >= nc || !is_cell_alive(infinite_cell_) ||
      index_in_cell(infinite_cell_, INFINITE_VERTEX) < 0)
    fail("infinite vertex points to a cell that does not contain it");

  // Euler characteristic of the closed triangulation of S^3: V - E + F - C == 0, F = 2C. An edge
  // is counted from the smallest cell around it; turning around it also checks its link closes.
  std::size_t edges = 0;
  for (Index c = 0; c < nc && failures < 20; ++c) {
    if (!is_cell_alive(c)) continue;
    const Index* cv = &cell_vertex_[4 * c];
    for (const auto& e : EDGE_VERTEX) {
      const Index a = cv[e[0]], b = cv[e[1]];
      int others[2], no = 0;
      for (int k = 0; k < 4; ++k)
        if (k != e[0] && k != e[1]) others[no++] = k;
      // Turn around {a, b}: in a cell {a, b, x, y} cross the facet opposite x (it holds a, b, y);
      // in the next cell {a, b, y, z} cross the facet opposite y; stop back at c.
      Index cur = c;
      Index x = cv[others[0]];
      bool minimal = true;
      std::size_t guard = 0;
      while (true) {
        const int kx = index_in_cell(cur, x);
        const Index g = cell_neighbor_[4 * cur + Index(kx)];
        const Index nxt = g >> 2;
        Index y = NONE;
        for (int k = 0; k < 4; ++k) {
          const Index u = cell_vertex_[4 * cur + Index(k)];
          if (u != a && u != b && u != x) y = u;
        }
        cur = nxt;
        x = y;
        if (cur == c) break;
        if (cur < c) minimal = false;
        if (++guard > nc) {
          fail("the cells around an edge do not close up");
          break;
        }
      }
      if (minimal) ++edges;
    }
  }
  const long long V = (long long)alive + 1, C = (long long)alive_cells, F = 2 * C;
  const long long chi = V - (long long)edges + F - C;
  if (failures == 0 && chi != 0)
    fail("Euler characteristic V - E + F - C = " + std::to_string(chi) + " (expected 0)");

  r.message = msg.str();
  return r.ok;
}

}  // namespace tessera::delaunay
