// SPDX-License-Identifier: MIT
// Triangulation3: the star of a conflict region (Bowyer-Watson's re-triangulation, shared by
// insertion, removal and set_weight), hidden points, vertex -> cell links.
// Layout and orientation: delaunay/anatomy.h. The search of the region:
// triangulation3_conflict.cpp.
#include <algorithm>
#include <cstdint>
#include <cstring>

#include "tessera/common/error.h"
#include "tessera/delaunay/triangulation3.h"

namespace tessera::delaunay {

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
  const std::size_t nf = boundary_facets_.size();
  const std::size_t nc = conflict_cells_.size();
  const Index* const bf = boundary_facets_.data();
  const bool regular = is_regular();

  // (1) Boundary vertices get small local ids used to link the new cells in (5). The new cell
  // of boundary facet 4c+k is c with v_k := v (same local numbering, hence positive: v is on
  // v_k's side of facet k). It is written to a fresh cell (the free list: mostly the cells the
  // previous insertion destroyed, still in cache), so the destroyed cells stay intact until the
  // end and are read in place: no scratch copy.
  // Occurrence o = 3i+t is vertex FACET_VERTEX[k][t] of boundary facet i (the order (5) reads).
  // Pass A (backwards, stores only) lists the occurrences and leaves in the vertex's tag slot
  // its first occurrence; pass B (in (5)) reads it back: o is a vertex's first occurrence iff it
  // reads itself, and takes the next local id, the later ones copy it. No load depends on a
  // store of the same pass, so the passes run at throughput (a read-modify-write of the tags in
  // one pass is a serial chain of store-to-load forwardings, which dominated the star).
  // Tag slots: vertex u has slot u + 2 of vertex_tag_ (32-bit wrap-around: INFINITE_VERTEX =
  // NONE - 1 has slot 0, so it needs no test). A slot is only read for a vertex that pass A has
  // just written, so the slots are never cleared: between operations they hold garbage (and a
  // hidden vertex's slot its link, hidden_next_(): only cell vertices, alive, are tagged).
  // u is a boundary vertex iff its slot r satisfies r < 3nf and occ[r] == u (used by (2)).
  const std::size_t nocc = 3 * nf + (regular ? 4 * nc : 0);  // (2) appends to the list
  TESSERA_ASSERT(vertex_tag_.size() == points_.size() + 2);
  if (tagged_.size() < nocc + 6 * nf + 1) tagged_.resize(nocc + 6 * nf + 1);  // (+1: see (2))
  Index* const vt = vertex_tag_.data();
  Index* const occ = tagged_.data();     // [0, 3nf): vertex of occurrence o; then (2)'s list
  Index* const cid = occ + nocc;         // 3nf: local id given at first occurrence o
  Index* const rdx = cid + 3 * nf;       // 3nf: per new cell, the matrix entries it reads
  auto slot = [](Index u) { return std::size_t(Index(u + 2)); };
  {
    const Index* const cvx = cell_vertex_.data();
    for (std::size_t i = nf; i-- > 0;) {
      const Index* src = cvx + 4 * (bf[i] >> 2);
      const int* fv = FACET_VERTEX[bf[i] & 3u];
      const Index u0 = src[fv[0]], u1 = src[fv[1]], u2 = src[fv[2]];
      occ[3 * i] = u0;
      occ[3 * i + 1] = u1;
      occ[3 * i + 2] = u2;
      vt[slot(u2)] = Index(3 * i + 2);
      vt[slot(u1)] = Index(3 * i + 1);
      vt[slot(u0)] = Index(3 * i);
    }
  }

  // (2) Regular: vertices of the region that are not on its boundary disappear: they become
  // hidden (listed once: appended to occ with their slot pointing there). Hidden points of
  // destroyed cells are re-attached after the star.
  // Vertex k of a conflict cell lies on each of the cell's facets but facet k: it is on the
  // boundary if the cell has a boundary facet other than k (the search, find_conflicts_, left
  // MARK_BOUNDARY << k in the marks of a regular region); only the others are candidates (all
  // four of a cell without boundary facet, the opposite one of a cell with one), in the order of
  // a test of every vertex. Every vertex is looked up, and only the (rare) hidden one branches:
  // which vertices are candidates and whether one is listed already depend on the cavity, and
  // those branches were a fifth of a regular star's time. (Storing every slot back, hidden or
  // not, to drop that branch too, was 14% slower overall: store-to-load forwarding chains.)
  newly_hidden_.clear();
  if (regular) {
    std::size_t n = 3 * nf;
    const Index* const cvx = cell_vertex_.data();
    const std::uint8_t* const cmk = cell_mark_.data();
    for (const Index c : conflict_cells_) {
      const std::uint8_t mark = cmk[c];
      const unsigned m = unsigned(mark) / MARK_BOUNDARY;
      const Index* const cv = cvx + 4 * c;
#pragma GCC unroll 4
      for (unsigned k = 0; k < 4; ++k) {
        const Index u = cv[k];
        const Index r = vt[slot(u)];
        // listed (on the boundary, or hidden already): occ[r] == u for r < n (n <= nocc, and
        // tagged_ has more than nocc entries: occ[n] is readable)
        const bool listed = (r < n) & (occ[std::min<std::size_t>(r, n)] == u);
        const bool hide = ((m & ~(1u << k)) == 0) & !listed & (u != v) & (u != INFINITE_VERTEX);
        if (hide) [[unlikely]] {
          vt[slot(u)] = Index(n);
          occ[n++] = u;
        }
      }
      // (touches neither the list nor the tags: it reads the links of hidden vertices only)
      if (mark & MARK_HIDDEN) detach_hidden_(c);
    }
    newly_hidden_.assign(occ + 3 * nf, occ + n);
  }

  // (3) The destroyed cells are intact (and stay so until (6)).
  if (observer_ != nullptr) observer_->cells_destroyed(conflict_cells_);

  // (4) Allocate the new cells (may grow the cell arrays: pointers are taken after this).
  created_cells_.resize(nf);
  {
    // Popped from the top of the free list in one go (same order as one pop per cell).
    const std::size_t take = std::min(nf, free_cells_.size());
    std::reverse_copy(free_cells_.end() - std::ptrdiff_t(take), free_cells_.end(),
                      created_cells_.begin());
    free_cells_.resize(free_cells_.size() - take);
    for (std::size_t i = take; i < nf; ++i) created_cells_[i] = new_cell_();
  }
  Index* const cvx = cell_vertex_.data();
  Index* const cnb = cell_neighbor_.data();
  std::uint8_t* const cmk = cell_mark_.data();
  const Index* const ids = created_cells_.data();

  // Writes new cell i (vertices, the link across its boundary facet, vertex -> cell).
  auto write_cell = [&](std::size_t i) -> Index* {
    const Index f = bf[i];
    const int k = int(f & 3u);
    const Index id = ids[i];
    Index* cv = cvx + 4 * id;
    std::memcpy(cv, cvx + 4 * (f >> 2), 4 * sizeof(Index));
    cv[k] = v;
    const Index outside = cnb[f];
    cnb[4 * id + Index(k)] = outside;
    cnb[outside] = 4 * id + Index(k);
    cmk[outside >> 2] &= std::uint8_t(~MARK_TESTED);
    if (!lazy_vertex_cells_) {
      for (int j = 0; j < 4; ++j) {
        const Index u = cv[j];
        if (u == INFINITE_VERTEX) infinite_cell_ = id;
        else vertex_cell_[u] = id;
      }
    }
    return cv;
  };

  // (5) Link the new cells among themselves. Facet j != k of a new cell contains v and rests on
  // the boundary edge formed by its two other vertices; each boundary edge is shared by exactly
  // two new cells. The boundary triangles, ordered as FACET_VERTEX[k] of their new cell, all
  // have v on their positive side: they orient the boundary (a 2-sphere) consistently, so the
  // two triangles of an edge traverse it in opposite directions. Small cavities: every new
  // cell writes its three directed edges (local ids of the boundary vertices) into a table of
  // 2^SH x 2^SH entries, then reads its neighbours at the reversed edges: every entry read was
  // written, no clearing, no search, no branch. The boundary being a triangulated 2-sphere, it
  // has nb = nf/2 + 2 vertices (Euler), known before pass B; the ids are masked into the table
  // all the same and the count is checked after (a region that is not star-shaped would break
  // it). Huge cavities: a hash table on the undirected edge.
  const std::size_t nb = nf / 2 + 2;
  // The table has 2^SH x 2^SH entries (compile-time strides: 32 covers nearly every cavity of
  // ordinary input, 128 the rest up to the hash table's threshold).
  auto link = [&]<int SH>() {
    constexpr Index MASK = (Index(1) << SH) - 1;
    constexpr std::size_t ENTRIES = std::size_t(1) << (2 * SH);
    if (edge_matrix_.size() < ENTRIES) edge_matrix_.resize(ENTRIES);
    Index* const em = edge_matrix_.data();
    Index ntag = 0;
    for (std::size_t i = 0; i < nf; ++i) {
      write_cell(i);
      Index t[3];
      for (int q = 0; q < 3; ++q) {  // pass B
        const std::size_t o = 3 * i + std::size_t(q);
        const Index r = vt[slot(occ[o])];
        cid[o] = ntag;
        ntag += Index(r == Index(o));
        t[q] = cid[r] & MASK;
      }
      const int* fv = FACET_VERTEX[bf[i] & 3u];
      const Index base = 4 * ids[i];
      const Index r0 = t[0] << SH, r1 = t[1] << SH, r2 = t[2] << SH;
      // facet fv[0] rests on edge t1 -> t2, facet fv[1] on t2 -> t0, facet fv[2] on t0 -> t1
      em[r1 | t[2]] = base + Index(fv[0]);
      em[r2 | t[0]] = base + Index(fv[1]);
      em[r0 | t[1]] = base + Index(fv[2]);
      rdx[3 * i] = r2 | t[1];
      rdx[3 * i + 1] = r0 | t[2];
      rdx[3 * i + 2] = r1 | t[0];
    }
    TESSERA_ASSERT_MSG(ntag == nb, "Triangulation3: conflict region boundary is not a sphere");
    for (std::size_t i = 0; i < nf; ++i) {
      Index* cn = cnb + 4 * ids[i];
      const int* fv = FACET_VERTEX[bf[i] & 3u];
      cn[fv[0]] = em[rdx[3 * i]];
      cn[fv[1]] = em[rdx[3 * i + 1]];
      cn[fv[2]] = em[rdx[3 * i + 2]];
    }
  };
  if (nb <= 32) {
    link.template operator()<5>();
  } else if (nb <= 128) {
    link.template operator()<7>();
  } else {
    std::size_t table = 16;
    while (table < 3 * nf) table <<= 1;
    if (edge_table_.size() < table) edge_table_.resize(table);
    for (std::size_t i = 0; i < table; ++i) edge_table_[i].key = EMPTY_KEY;
    const std::size_t mask = table - 1;
    for (std::size_t i = 0; i < nf; ++i) {
      const Index* cv = write_cell(i);
      const int k = int(bf[i] & 3u);
      const Index id = ids[i];
      Index* cn = cnb + 4 * id;
      for (int j = 0; j < 4; ++j) {
        if (j == k) continue;
        // The two vertices of facet j other than v (at local position k).
        const int la = OTHER_TWO[k][j][0], lb = OTHER_TWO[k][j][1];
        const Index f = 4 * id + Index(j);
        const std::uint64_t key = edge_key(cv[la], cv[lb]);
        std::size_t h = edge_hash(key) & mask;
        while (true) {
          EdgeSlot& sl = edge_table_[h];
          if (sl.key == EMPTY_KEY) {
            sl.key = key;
            sl.facet = f;
            break;
          }
          if (sl.key == key) {
            cn[j] = sl.facet;
            cnb[sl.facet] = f;
            break;
          }
          h = (h + 1) & mask;
        }
      }
    }
  }

  // (6) The destroyed cells go to the free list (the next insertion's new cells).
  for (const Index c : conflict_cells_) {  // free_cell_, in line
    cvx[4 * c] = NONE;
    cmk[c] = 0;
  }
  free_cells_.insert(free_cells_.end(), conflict_cells_.begin(), conflict_cells_.end());
  if (nf > 0) last_cell_ = created_cells_[0];
  if (lazy_vertex_cells_) vertex_cell_[v] = last_cell_;

  // (7) Regular: hide the vertices that vanished, re-attach the orphaned hidden points.
  if (regular) {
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
  const Location loc = locate_(points_[v], hint, true);
  TESSERA_ASSERT_MSG(loc.type != LocateType::outside_hull && loc.type != LocateType::no_cells,
                     "Triangulation3: a hidden point outside the convex hull");
  const Index c = loc.cell;
  const auto [head, fresh] = hidden_head_.try_emplace(c, v);
  hidden_next_(v) = fresh ? NONE : *head;
  *head = v;
  cell_mark_[c] |= MARK_HIDDEN;
  vertex_cell_[v] = c;
}

void Triangulation3::detach_hidden_(Index c) {
  const Index* const head = hidden_head_.find(c);
  TESSERA_ASSERT(head != nullptr);
  for (Index h = *head; h != NONE; h = hidden_next_(h)) orphan_hidden_.push_back(h);
  hidden_head_.erase(c);
  cell_mark_[c] &= std::uint8_t(~MARK_HIDDEN);
}

void Triangulation3::hidden_points_of_cell(Index c, std::vector<Index>& out) const {
  out.clear();
  const Index* const head = hidden_head_.find(c);
  if (head == nullptr) return;
  for (Index h = *head; h != NONE; h = hidden_next_(h)) out.push_back(h);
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

}  // namespace tessera::delaunay
