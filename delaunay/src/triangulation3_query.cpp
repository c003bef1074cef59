// SPDX-License-Identifier: MIT
// Triangulation3: adjacency queries, iteration helpers, circumcenters and Voronoi duals,
// statistics. Anatomy: delaunay/anatomy.h.
#include <algorithm>
#include <unordered_set>

#include "tessera/common/error.h"
#include "tessera/delaunay/triangulation3.h"
#include "tessera/kernel/constructions.h"

namespace tessera::delaunay {

void Triangulation3::incident_cells(Index v, std::vector<Index>& out) const {
  out.clear();
  if (!built_) return;
  if (v != INFINITE_VERTEX && vertex_state_[v] != VertexState::alive) return;
  incident_cells_from_(v, vertex_cell(v), out);
}

void Triangulation3::incident_cells_from_(Index v, Index start, std::vector<Index>& out) const {
  out.clear();
  if (start == NONE) return;
  // Breadth-first over the cells around v, through the facets that contain v. Membership is a
  // linear scan while the star is small, a hash set past that (INFINITE_VERTEX's star is large).
  std::unordered_set<Index> big;
  out.push_back(start);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Index c = out[i];
    const Index* cv = &cell_vertex_[4 * c];
    for (int k = 0; k < 4; ++k) {
      if (cv[k] == v) continue;
      const Index n = cell_neighbor_[4 * c + Index(k)] >> 2;
      const bool known = big.empty() ? std::find(out.begin(), out.end(), n) != out.end()
                                     : big.count(n) != 0;
      if (known) continue;
      out.push_back(n);
      if (!big.empty()) big.insert(n);
      else if (out.size() > 48) big.insert(out.begin(), out.end());
    }
  }
}

void Triangulation3::incident_facets(Index v, std::vector<Index>& out) const {
  std::vector<Index> cells;
  incident_cells(v, cells);
  out.clear();
  for (const Index c : cells) {
    const Index* cv = &cell_vertex_[4 * c];
    for (int k = 0; k < 4; ++k) {
      if (cv[k] == v) continue;
      if ((cell_neighbor_[4 * c + Index(k)] >> 2) < c) continue;  // named once, by the smaller
      out.push_back(4 * c + Index(k));
    }
  }
}

void Triangulation3::adjacent_vertices(Index v, std::vector<Index>& out) const {
  std::vector<Index> cells;
  incident_cells(v, cells);
  out.clear();
  for (const Index c : cells)
    for (int k = 0; k < 4; ++k) {
      const Index u = cell_vertex_[4 * c + Index(k)];
      if (u != v) out.push_back(u);
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

std::vector<std::array<Index, 2>> Triangulation3::finite_edges() const {
  std::vector<std::array<Index, 2>> edges;
  std::vector<Index> nb;
  for (Index a = 0; a < vertex_capacity(); ++a) {
    if (vertex_state_[a] != VertexState::alive) continue;
    adjacent_vertices(a, nb);
    for (const Index b : nb)
      if (b != INFINITE_VERTEX && b > a) edges.push_back({a, b});
  }
  return edges;
}

std::vector<Index> Triangulation3::finite_cells() const {
  std::vector<Index> out;
  for_each_finite_cell([&](Index c) { out.push_back(c); });
  return out;
}

std::size_t Triangulation3::number_of_finite_cells() const {
  std::size_t n = 0;
  for_each_finite_cell([&](Index) { ++n; });
  return n;
}

Point3 Triangulation3::circumcenter(Index c) const {
  TESSERA_ASSERT_MSG(is_finite_cell(c), "Triangulation3::circumcenter: not a finite cell");
  const Index* cv = &cell_vertex_[4 * c];
  if (!is_regular())
    return kernel::circumcenter(points_[cv[0]], points_[cv[1]], points_[cv[2]], points_[cv[3]]);
  return kernel::orthocenter({points_[cv[0]], weights_[cv[0]]}, {points_[cv[1]], weights_[cv[1]]},
                             {points_[cv[2]], weights_[cv[2]]}, {points_[cv[3]], weights_[cv[3]]});
}

DualOfFacet Triangulation3::dual(Index f) const {
  TESSERA_ASSERT_MSG(is_finite_facet(f), "Triangulation3::dual: facet with an infinite vertex");
  const Index c = facet_cell(f);
  const Index g = cell_neighbor_[f];
  const Index n = facet_cell(g);
  DualOfFacet d;
  if (!is_infinite_cell(c) && !is_infinite_cell(n)) {
    d.source = circumcenter(c);
    d.target = circumcenter(n);
    d.direction = d.target - d.source;
    return d;
  }
  const Index fin = is_infinite_cell(c) ? n : c;
  const int k = is_infinite_cell(c) ? facet_index(g) : facet_index(f);
  const Index* cv = &cell_vertex_[4 * fin];
  const Point3& a = points_[cv[FACET_VERTEX[k][0]]];
  const Point3& b = points_[cv[FACET_VERTEX[k][1]]];
  const Point3& e = points_[cv[FACET_VERTEX[k][2]]];
  d.is_ray = true;
  d.source = circumcenter(fin);
  d.target = d.source;
  d.direction = -1.0 * cross(b - a, e - a);  // FACET_VERTEX normals point into the cell
  return d;
}

Triangulation3Stats Triangulation3::stats() const {
  Triangulation3Stats s = counters_;
  s.vertices = alive_vertices_;
  s.hidden_points = hidden_count_;
  s.duplicates = duplicate_count_;
  s.pending = pending_.size();
  s.finite_cells = 0;
  s.infinite_cells = 0;
  for (Index c = 0; c < cell_capacity(); ++c) {
    if (!is_cell_alive(c)) continue;
    if (is_infinite_cell(c)) ++s.infinite_cells;
    else ++s.finite_cells;
  }
  s.memory_bytes = points_.capacity() * sizeof(Point3) + weights_.capacity() * sizeof(double) +
                   vertex_cell_.capacity() * sizeof(Index) + vertex_state_.capacity() +
                   cell_vertex_.capacity() * sizeof(Index) +
                   cell_neighbor_.capacity() * sizeof(Index) + cell_mark_.capacity() +
                   free_cells_.capacity() * sizeof(Index) + vertex_tag_.capacity() * sizeof(Index) +
                   hidden_head_.memory_bytes() +
                   pending_.capacity() * sizeof(Index);
  return s;
}

}  // namespace tessera::delaunay
