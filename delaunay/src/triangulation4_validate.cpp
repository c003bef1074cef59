// SPDX-License-Identifier: MIT
/// \file
/// Triangulation4::validate(): combinatorial and geometric checks with exact predicates.

#include <algorithm>
#include <sstream>

#include "tessera/delaunay/triangulation4.h"
#include "tessera/kernel/predicates.h"

namespace tessera::delaunay {

namespace {

std::array<Index, 4> facet_vertices(const std::array<Index, 5>& c, int f) {
  std::array<Index, 4> k{};
  int n = 0;
  for (int i = 0; i < 5; ++i)
    if (i != f) k[n++] = c[i];
  std::sort(k.begin(), k.end());
  return k;
}

}  // namespace

Validation4 Triangulation4::validate() const {
  Validation4 r;
  auto fail = [&](const std::string& msg) {
    if (r.valid) {
      r.valid = false;
      r.message = msg;
    }
  };
  const std::size_t nv = pts_.size();
  const std::size_t ncap = cell_capacity();

  // Vertex statuses and counters.
  std::size_t live = 0, hidden = 0, dup = 0, pend = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    switch (VertexStatus4(status_[v])) {
      case VertexStatus4::Live: ++live; break;
      case VertexStatus4::Hidden: ++hidden; break;
      case VertexStatus4::Duplicate: {
        ++dup;
        const Index u = vertex_cell_[v];
        if (u >= nv || status_[u] != std::uint8_t(VertexStatus4::Live) || !(pts_[u] == pts_[v]) ||
            iweight(u) != iweight(Index(v)))
          fail("duplicate " + std::to_string(v) + " is not merged into an identical live vertex");
        break;
      }
      case VertexStatus4::Pending: ++pend; break;
    }
  }
  if (live != num_live_ || hidden != num_hidden_ || dup != num_duplicates_)
    fail("vertex counters disagree with the statuses");
  if (!options_.weighted && hidden != 0) fail("hidden points in an unweighted triangulation");
  if (!built_) {
    if (live != 0 || num_cells_ != 0) fail("cells or live vertices before the first 4-simplex");
    return r;
  }
  if (pend != 0) fail("pending points in a 4-dimensional triangulation");

  // Free list.
  std::size_t nfree = 0, listed = 0;
  for (std::size_t c = 0; c < ncap; ++c) nfree += is_free(Index(c));
  for (const Index c : free_cells_) {
    if (c >= ncap || !is_free(c)) {
      fail("free list holds a live or out-of-range cell");
      break;
    }
    ++listed;
  }
  if (listed != nfree) fail("free list length differs from the number of free cells");
  if (ncap - nfree != num_cells_) fail("cell counter differs from the live cells");

  // Cells: vertices, neighbour symmetry, orientation, local Delaunay / regular property.
  std::size_t ninf = 0;
  for (std::size_t ci = 0; ci < ncap && r.valid; ++ci) {
    const Index c = Index(ci);
    if (is_free(c)) continue;
    const auto cv = icell(c);
    int inf = -1, ninfv = 0;
    for (int k = 0; k < 5; ++k) {
      if (cv[k] == INFINITE_VERTEX4) {
        inf = k;
        ++ninfv;
      } else if (cv[k] >= nv || status_[cv[k]] != std::uint8_t(VertexStatus4::Live)) {
        fail("cell " + std::to_string(c) + " uses a vertex that is not live");
      }
      for (int j = 0; j < k; ++j)
        if (cv[j] == cv[k]) fail("cell " + std::to_string(c) + " repeats a vertex");
    }
    if (ninfv > 1) fail("cell " + std::to_string(c) + " has two infinite vertices");
    ninf += inf >= 0;
    for (int f = 0; f < 5 && r.valid; ++f) {
      const Index ref = cells_[10 * ci + 5 + f];
      const Index n = facet_cell4(ref);
      const int g = facet_index4(ref);
      if (n >= ncap || is_free(n) || n == c) {
        fail("cell " + std::to_string(c) + " has an invalid neighbour");
        break;
      }
      if (cells_[10 * std::size_t(n) + 5 + g] != encode_facet4(c, f)) {
        fail("neighbour relation of cell " + std::to_string(c) + " is not symmetric");
        break;
      }
      const auto nvx = icell(n);
      if (facet_vertices(cv, f) != facet_vertices(nvx, g) || nvx[g] == cv[f]) {
        fail("cells " + std::to_string(c) + " and " + std::to_string(n) +
             " do not share the facet they claim");
        break;
      }
      // Local Delaunay / regular property: the opposite vertex is not in conflict with c.
      if (nvx[g] != INFINITE_VERTEX4 && in_conflict(c, nvx[g]))
        fail("facet " + std::to_string(f) + " of cell " + std::to_string(c) +
             " is not locally " + (options_.weighted ? "regular" : "Delaunay"));
    }
    if (inf < 0) {
      if (kernel::orient4d(pts_[cv[0]], pts_[cv[1]], pts_[cv[2]], pts_[cv[3]],
                           pts_[cv[4]]) != Sign::POSITIVE)
        fail("finite cell " + std::to_string(c) + " is not positively oriented");
    } else {
      // The apex of the finite cell behind the hull facet must be on the inner side.
      const Index n = neighbor(c, inf);
      const Index apex = ivertex(n, mirror_index(c, inf));
      if (apex == INFINITE_VERTEX4) {
        fail("hull facet of cell " + std::to_string(c) + " has an infinite cell on both sides");
      } else {
        const Point4* p[5];
        for (int k = 0; k < 5; ++k) p[k] = k == inf ? &pts_[apex] : &pts_[cv[k]];
        if (kernel::orient4d(*p[0], *p[1], *p[2], *p[3], *p[4]) != Sign::NEGATIVE)
          fail("infinite cell " + std::to_string(c) + " is not positively oriented");
      }
    }
  }
  if (!r.valid) return r;
  if (ninf != num_infinite_cells_) fail("infinite cell counter is wrong");

  // Vertex -> cell incidences, stars, links and the Euler characteristic. Each vertex's star is
  // collected by adjacency from its incident cell; the stars must cover every cell five times
  // (so every star is connected) and each link must have the Euler characteristic of S^3 (0).
  std::vector<std::uint32_t> seen(ncap, 0);
  std::uint32_t stamp = 0;
  std::vector<Index> stack, others;
  std::vector<std::uint64_t> pairs;
  std::size_t star_total = 0;
  std::int64_t E = 0, F = 0;
  auto star = [&](Index x) {
    const Index c0 = x == INFINITE_VERTEX4 ? infinite_cell_ : vertex_cell_[x];
    if (c0 == NONE || c0 >= ncap || is_free(c0)) {
      fail("vertex " + std::to_string(x) + " has no live incident cell");
      return;
    }
    const auto cv0 = icell(c0);
    if (std::find(cv0.begin(), cv0.end(), x) == cv0.end()) {
      fail("incident cell of vertex " + std::to_string(x) + " does not contain it");
      return;
    }
    ++stamp;
    stack.assign(1, c0);
    seen[c0] = stamp;
    others.clear();
    pairs.clear();
    std::size_t cells_in_star = 0;
    while (!stack.empty()) {
      const Index c = stack.back();
      stack.pop_back();
      ++cells_in_star;
      const auto cv = icell(c);
      Index o[4];
      int m = 0;
      for (int k = 0; k < 5; ++k) {
        if (cv[k] == x) continue;
        o[m++] = cv[k];
        const Index n = neighbor(c, k);
        if (seen[n] != stamp) {
          seen[n] = stamp;
          stack.push_back(n);
        }
      }
      for (int i = 0; i < 4; ++i) {
        others.push_back(o[i]);
        for (int j = i + 1; j < 4; ++j) {
          const Index a = std::min(o[i], o[j]), b = std::max(o[i], o[j]);
          pairs.push_back((std::uint64_t(a) << 32) | b);
        }
      }
    }
    std::sort(others.begin(), others.end());
    others.erase(std::unique(others.begin(), others.end()), others.end());
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    // Link of x: |others| vertices, |pairs| edges, 2*cells triangles, cells tetrahedra.
    const std::int64_t link_euler = std::int64_t(others.size()) - std::int64_t(pairs.size()) +
                                    2 * std::int64_t(cells_in_star) - std::int64_t(cells_in_star);
    if (link_euler != 0)
      fail("link of vertex " + std::to_string(x) + " is not a 3-sphere (Euler characteristic " +
           std::to_string(link_euler) + ")");
    star_total += cells_in_star;
    // Count each edge and triangle once, at its smallest vertex (INFINITE_VERTEX4 is largest).
    for (const Index y : others) E += y > x;
    for (const std::uint64_t p : pairs) F += Index(p >> 32) > x;
  };
  for (std::size_t v = 0; v < nv && r.valid; ++v)
    if (status_[v] == std::uint8_t(VertexStatus4::Live)) star(Index(v));
  if (r.valid) star(INFINITE_VERTEX4);
  if (!r.valid) return r;
  if (star_total != 5 * num_cells_) fail("vertex stars do not cover every cell five times");
  r.V = std::int64_t(live) + 1;
  r.E = E;
  r.F = F;
  r.C = std::int64_t(num_cells_);
  r.T = 5 * r.C / 2;
  if ((5 * r.C) % 2 != 0) fail("odd number of cell-facet incidences");
  r.euler = r.V - r.E + r.F - r.T + r.C;
  if (r.euler != 2)
    fail("Euler characteristic " + std::to_string(r.euler) + " != 2 (S^4)");

  // Hidden points are really hidden: the cell containing each is not in conflict with it.
  if (options_.weighted) {
    for (std::size_t v = 0; v < nv && r.valid; ++v) {
      if (status_[v] != std::uint8_t(VertexStatus4::Hidden)) continue;
      const Index c = walk_exact(pts_[v], infinite_cell_);
      const auto cv = icell(c);
      bool same_place = false;
      for (const Index u : cv)
        if (u != INFINITE_VERTEX4 && pts_[u] == pts_[v]) {
          same_place = true;
          if (wts_[u] < wts_[v])
            fail("hidden point " + std::to_string(v) + " is heavier than the vertex at its place");
        }
      if (!same_place && in_conflict(c, Index(v)))
        fail("hidden point " + std::to_string(v) + " is in conflict with its cell " +
             std::to_string(c));
    }
  }
  return r;
}

}  // namespace tessera::delaunay
