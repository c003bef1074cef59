// SPDX-License-Identifier: MIT
/// \file
/// Triangulation4: one Bowyer-Watson insertion (Bowyer 1981, Watson 1981). Locate the point, grow
/// the conflict region by adjacency with the exact perturbed in-sphere / power test, replace it
/// by the star of the new vertex on the region's boundary (the new cells are linked to one
/// another in triangulation4_glue.cpp), and, when weighted, hide the vertices that vanished.
/// Cell anatomy, orientation and the conflict rule: anatomy4.h.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "tessera/common/error.h"
#include "tessera/delaunay/triangulation4.h"
#include "tessera/kernel/predicate_stats.h"
#include "tessera/kernel/predicates.h"
#include "triangulation4_filters.h"
#include "triangulation4_glue_lanes.h"
#include "triangulation4_lanes.h"

namespace tessera::delaunay {

namespace {

/// Marks of the conflict search, kept in the cell itself (no line of a separate array to wait
/// for): the top bit of neighbour slot 0 says the cell was seen (queued for its test or tested),
/// the top bit of neighbour slot 1 that it is in conflict. Neighbour references are below 2^31
/// (cell indices below kMaxCells4 = 2^31 / 5, new_cell()), so these bits are free; they are set
/// only during one insertion, on the conflict cells (freed at the end, their slots rewritten
/// when reused) and on the cells tested outside (each behind a boundary facet, where
/// star_conflicts() clears them). Slots read while marks are set are masked with kRefMask.
constexpr Index kMarkBit = 0x80000000u;
constexpr Index kRefMask = 0x7fffffffu;

/// Adds the conflict tests decided by the static stage to the kernel's call counters (one
/// thread-local update per insertion instead of one per call).
void count_static_calls(std::uint64_t n, bool weighted) {
  kernel::detail::count(weighted ? kernel::PredicateId::power_test4 : kernel::PredicateId::insphere4,
                        kernel::detail::CounterKind::calls, n);
}
}  // namespace

void Triangulation4::insert_vertex(Index v, Index hint_cell) {
  const Point4& q = pts_[v];
  const Index c0 = walk_exact(q, walk_inexact(q, start_cell(hint_cell)));

  // A point equal to an existing vertex is in the closure of the located cell, so it is one of
  // that cell's vertices (a vertex lies in no other cell's closure).
  replaced_ = NONE;
  const Index* cv0 = cell_ptr(c0);
  for (int k = 0; k < 5; ++k) {
    const Index u = cv0[k];
    if (u == INFINITE_VERTEX4 || !(pts_[u] == q)) continue;
    if (!options_.weighted || wts_[v] == wts_[u]) {
      status_[v] = std::uint8_t(VertexStatus4::Duplicate);
      vertex_cell_[v] = u;
      ++num_duplicates_;
      return;
    }
    if (wts_[v] < wts_[u]) {
      status_[v] = std::uint8_t(VertexStatus4::Hidden);
      ++num_hidden_;
      return;
    }
    replaced_ = u;  // heavier point at the same place: u becomes hidden below
  }

  if (!in_conflict(c0, v)) {
    TESSERA_ASSERT_MSG(options_.weighted,
                       "Triangulation4: the cell containing an unweighted point is not in conflict");
    status_[v] = std::uint8_t(VertexStatus4::Hidden);
    ++num_hidden_;
    return;
  }

  find_conflicts(c0, v);

  const Index nl = star_conflicts(v);
  glue_new_cells(nl);

  // The conflict cells are freed (their infinite ones were counted by find_conflicts()): only
  // writes, to lines the gluing may have pushed out of L1. Their search marks stay: a free cell
  // is never searched, and its neighbour slots are all rewritten when it is reused.
  Index* const cells = cells_.data();
  if (options_.weighted) {
    // Vertices of the conflict region that no new cell uses are now hidden (regular
    // triangulations only: in the lifted picture the new point's lower-hull facets swallow them).
    // The new cells' vertices are v and the boundary vertices, which are exactly the vertices
    // star_conflicts() gave a local id, i.e. a tag >= tb (its tag base; every tag is below
    // tag_base_ = tb + nl, never-tagged slots hold 0 < tb): one load-and-compare per vertex.
    // Vertex u has tag slot u + 2, u read as signed (the infinite vertex, -2, has slot 0). The
    // conflict cells are still intact (the new cells took slots freed by earlier insertions);
    // each is freed once its vertices are read.
    const Index tb = tag_base_ - nl;
    const Index* const vt2 = vertex_tag_.data() + 2;
    const Index* const cq = conflict_.data();
    for (std::size_t i = 0, nc = num_conflict_; i < nc; ++i) {
      Index* const cv = cells + 10 * std::size_t(cq[i]);
#pragma GCC unroll 5
      for (int k = 0; k < 5; ++k) {
        const Index u = cv[k];
        if (vt2[std::int32_t(u)] >= tb) [[likely]] continue;
        if (u == INFINITE_VERTEX4 || status_[u] != std::uint8_t(VertexStatus4::Live)) continue;
        status_[u] = std::uint8_t(VertexStatus4::Hidden);
        vertex_cell_[u] = NONE;
        --num_live_;
        ++num_hidden_;
      }
      cv[0] = NONE;  // freed; the free list is appended below
    }
  } else {
    for (std::size_t i = 0; i < num_conflict_; ++i) cells[10 * std::size_t(conflict_[i])] = NONE;
  }
  num_infinite_cells_ -= num_conflict_infinite_;
  free_cells_.insert(free_cells_.end(), conflict_.begin(),
                     conflict_.begin() + std::ptrdiff_t(num_conflict_));
  num_cells_ += num_boundary_;
  num_cells_ -= num_conflict_;
  // The next walk starts from the new cell on the first boundary facet: one of the first
  // conflict cells', around the point's own cell (the next point is near).
  last_cell_ = created_[0];
  status_[v] = std::uint8_t(VertexStatus4::Live);
  ++num_live_;

  replaced_ = NONE;
}

void Triangulation4::find_conflicts(Index c0, Index v) {
  // conflict_ doubles as the work queue (breadth first). The untested neighbours of the queued
  // cells are collected (seen mark, "pending") until at least kBatch of them wait, then their
  // determinants are evaluated together (triangulation4_lanes.h: several cells per vector
  // operation) and their answers applied: conflict cells (conflict mark) join the queue, the
  // others are outside. Every cell next to the region is tested once. When the region is
  // complete, one pass over the queued cells' facets lists the boundary facets (those towards a
  // cell without the conflict mark), cell by cell in queue order. The arrays are raw buffers,
  // kept with room for the worst case of each step, and the answers advance counts without a
  // branch of their own. The loop waits on the neighbours' vertex and mark slots (and their
  // points): the neighbours of a cell are decoded and requested as soon as it is queued, well
  // before its turn.
  static const detail::SphereDets4 sphere_dets = detail::pick_sphere_dets4();
  static const detail::PowerDets4 power_dets = detail::pick_power_dets4();
  static const detail::SplitBatch4 split_batch = detail::pick_split_batch4();
  // The order in which cells are queued does not depend on kBatch (the pending cells are the
  // first-seen neighbours in scan order, whatever the batching), so it only trades the batch's
  // bookkeeping (a mispredicted loop exit or two per batch) against how far ahead of their test
  // the pending cells are collected.
  constexpr std::size_t kBatch = 48;
  static_assert(kBatch + 4 <= 64, "detail::SplitBatch4 takes at most 64 cells");
  auto room = [](std::vector<Index>& a, std::size_t need) {
    if (a.size() < need) a.resize(std::max<std::size_t>(2 * a.size(), need + 64));
  };
  Index* const cells = cells_.data();
  static_assert(sizeof(Point4) == 4 * sizeof(double), "Point4: four packed doubles");
  const double* const pts4 = reinterpret_cast<const double*>(pts_.data());
  const Point4 q = pts_[v];
  const bool plain = !options_.weighted;
  const bool power = options_.weighted && replaced_ == NONE;
  const double* const wts = wts_.data();
  const double wq = options_.weighted ? wts_[v] : 0.0;
  const double seps = static_eps_;
  std::uint64_t tested = 0, slow = 0;  // tests; those the static stage left to in_conflict()
  // Conflict cells with the infinite vertex: every infinite cell takes the slow stage (NaN).
  std::size_t ninf = std::size_t(is_infinite(c0));
  room(conflict_, kBatch + 8);
  conflict_[0] = c0;
  cells[10 * std::size_t(c0) + 5] |= kMarkBit;  // seen; decode() marks it in conflict
  Index pn[kBatch + 4];                          // pending cells
  double det[kBatch + 4];
  // The neighbours of queue entry k, decoded (and requested) as soon as it is queued: at
  // neighbours_[8 k + f] (a shift to address, and 8 k + f names the facet in boundary_). The
  // queued cell gets its conflict mark here, where its slots are read anyway.
  auto decode = [&](const Index* cq, Index* nbr, std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to; ++k) {
      Index* pv = cells + 10 * std::size_t(cq[k]);
      std::uint64_t s[5];  // (64-bit: no register copy before the multiply of facet_cell4)
      for (int f = 0; f < 5; ++f) s[f] = pv[5 + f];
      pv[6] = Index(s[1]) | kMarkBit;
      for (int f = 0; f < 5; ++f) {
        // The marks are in slots 0 and 1 only.
        const std::size_t n = facet_cell4(Index(f < 2 ? s[f] & kRefMask : s[f]));
        nbr[8 * k + std::size_t(f)] = Index(n);
        __builtin_prefetch(cells + 10 * n);
        __builtin_prefetch(cells + 10 * n + 9);
      }
    }
  };
  room(neighbours_, 8 * (kBatch + 8));
  decode(conflict_.data(), neighbours_.data(), 0, 1);
  std::size_t nq = 1, i = 0;
  Index *cq = nullptr, *nbr = nullptr;
  std::size_t capq = 0, capn = 0;  // their sizes
  for (;;) {
    // Room for this round: the queue grows by < kBatch + 4.
    if (nq + kBatch + 8 > capq || 8 * (nq + kBatch + 8) > capn) [[unlikely]] {
      room(conflict_, nq + kBatch + 8);
      room(neighbours_, 8 * (nq + kBatch + 8));
      cq = conflict_.data();
      nbr = neighbours_.data();
      capq = conflict_.size();
      capn = neighbours_.size();
    }
    std::size_t np = 0;
    for (; i < nq && np < kBatch; ++i) {
      // No branch: unseen neighbours become pending (seen).
      Index ring[5];
      for (int f = 0; f < 5; ++f) ring[f] = nbr[8 * i + std::size_t(f)];
      for (int f = 0; f < 5; ++f) {
        const Index n = ring[f];
        Index* const nv = cells + 10 * std::size_t(n);
        const Index s0 = nv[5];
        pn[np] = n;
        np += ~s0 >> 31;
        nv[5] = s0 | kMarkBit;
      }
    }
    if (np == 0) break;  // then i == nq: the region is complete
    if (plain) {
      sphere_dets(cells, pts4, pn, np, q.c.data(), det);
    } else if (power) {
      power_dets(cells, pts4, wts, pn, np, q.c.data(), wq, det);
    } else {
      for (std::size_t t = 0; t < np; ++t) det[t] = __builtin_nan("");
    }
    // The answers: conflict cells join the queue (decode() marks them). The static stage first
    // (triangulation4_filters.h); when it cannot decide one of them (a cell with the infinite
    // vertex or a lighter point at the same place being replaced: NaN; or |det| within the
    // bound), the batch is answered again with in_conflict() (the kernel's predicate, out of
    // line) for those.
    const std::size_t nq0 = nq;
    bool sure = true;
    if (split_batch != nullptr) {
      sure = split_batch(det, np, seps, pn, cq, nq);
    } else {
      for (std::size_t t = 0; t < np; ++t) {
        sure &= std::fabs(det[t]) > seps;
        cq[nq] = pn[t];
        nq += std::size_t(det[t] > 0);
      }
    }
    if (!sure) [[unlikely]] {
      nq = nq0;
      for (std::size_t t = 0; t < np; ++t) {
        const Index n = pn[t];
        bool conflict = det[t] > 0;
        if (!(std::fabs(det[t]) > seps)) {
          ++slow;
          conflict = in_conflict(n, v);
          const Index* pv = cells + 10 * std::size_t(n);
          ninf += std::size_t(conflict) &
                  std::size_t((pv[0] == INFINITE_VERTEX4) | (pv[1] == INFINITE_VERTEX4) |
                              (pv[2] == INFINITE_VERTEX4) | (pv[3] == INFINITE_VERTEX4) |
                              (pv[4] == INFINITE_VERTEX4));
        }
        cq[nq] = n;
        nq += std::size_t(conflict);
      }
    }
    decode(cq, nbr, nq0, nq);
    tested += np;
  }
  // The boundary facets 8 k + f (facet f of queue entry k): towards the neighbours without the
  // conflict mark (the outside ones). At most 4 per cell but the first (which has none towards
  // its finder); readable up to the gluing's lanes.
  room(boundary_, 4 * nq + 1 + detail::kGlueLanes);
  Index* const bq = boundary_.data();
  std::size_t nbf = 0;
  for (std::size_t k = 0; k < nq; ++k) {
    for (int f = 0; f < 5; ++f) {
      const std::size_t e = 8 * k + std::size_t(f);
      bq[nbf] = Index(e);
      nbf += std::size_t(cells[10 * std::size_t(nbr[e]) + 6] >> 31) ^ 1u;
    }
  }
  num_conflict_ = nq;
  num_conflict_infinite_ = ninf;
  num_boundary_ = nbf;
  count_static_calls(tested - slow, options_.weighted);
}

Index Triangulation4::star_conflicts(Index v) {
  // New cells take fresh slots (the conflict cells stay intact until the new cells are glued),
  // one per boundary facet, with v in place of the facet's opposite vertex: same orientation as
  // the conflict cell they come from, hence positive (anatomy4.h). The free list holds mostly
  // the previous insertion's conflict cells, still in cache.
  const std::size_t nb = num_boundary_;
  // Readable up to nb rounded up to the gluing's lanes (triangulation4_glue_lanes.h).
  if (created_.size() < nb + detail::kGlueLanes) created_.resize(2 * nb + detail::kGlueLanes);
  {
    // Popped from the top of the free list in one go (same order as one pop per cell), then
    // the array grows for the rest.
    const std::size_t take = std::min(nb, free_cells_.size());
    std::reverse_copy(free_cells_.end() - std::ptrdiff_t(take), free_cells_.end(),
                      created_.begin());
    free_cells_.resize(free_cells_.size() - take);
    // The free list is empty now: the rest are appended, in one go (same slots, same order).
    if (take < nb) append_cells(nb - take, created_.data() + take);
  }
  // Local ids of the boundary vertices, for the gluing: occurrence (i, r) is vertex
  // kOthers[f][r] of new cell i; its vertex gets the next local id at its first occurrence.
  // vertex_tag_ holds tag_base_ + local id for the vertices seen in this insertion; anything
  // below tag_base_ (0 if never tagged; tag_base_ starts at 1) is from earlier ones (the bases
  // only grow: each insertion moves past its ids). Vertex u has tag slot u + 2 (32-bit
  // wrap-around: the infinite vertex NONE - 1 has slot 0, no test). The first occurrences (about
  // one in sixteen) take the only branch, which also links the vertex to that new cell (it lies
  // in it). Per-cell arrays in lanes (triangulation4_glue_lanes.h): lid[r * stride + i], the
  // boundary facet 8 k + f of new cell i at boundary_[i] (readable up to the lanes too). The
  // conflict cell conflict_[k] and the cell behind, neighbours_[8 k + f], need no decoding.
  const std::size_t stride = detail::glue_stride(nb);
  if (glue_scratch_.size() < 4 * stride) glue_scratch_.resize(4 * stride);
  if (vertex_tag_.size() < pts_.size() + 2) vertex_tag_.resize(pts_.size() + 2, 0);
  if (tag_base_ >= 0x7fffffffu - Index(4 * nb)) {
    std::fill(vertex_tag_.begin(), vertex_tag_.end(), 0);
    tag_base_ = 1;
  }
  Index* const lid = glue_scratch_.data();
  const Index tb = tag_base_;
  Index* const vt = vertex_tag_.data();
  Index* const vcell = vertex_cell_.data();
  Index nl = 0;
  Index* const cells = cells_.data();  // after append_cells(), which may grow the array
  const Index* const bq = boundary_.data();
  const Index* const cq = conflict_.data();
  const Index* const nbr = neighbours_.data();
  const Index* const ids = created_.data();
  std::size_t ninf = 0;
  // Without an infinite conflict cell no new cell has the infinite vertex: that loop does not
  // look for it.
  auto build = [&](auto with_infinite) {
    for (std::size_t i = 0; i < nb; ++i) {
      const Index nc = ids[i];
      const Index b = bq[i];
      const std::size_t f = b & 7u;
      Index* p = cells + 10 * std::size_t(nc);
      const Index* cv = cells + 10 * std::size_t(cq[b >> 3]);
      std::memcpy(p, cv, 5 * sizeof(Index));
      p[f] = v;
      const Index outer = cv[5 + f] & kRefMask;
      p[5 + f] = outer;
      // Every cell tested outside is behind some boundary facet: its seen mark is cleared here.
      // The cell behind is n = facet_cell4(outer), already decoded; its slot towards c is
      // 10 n + 5 + (outer - 5 n).
      const std::size_t n = nbr[b];
      cells[10 * n + 5] &= kRefMask;
      cells[std::size_t(outer) + 5 * n + 5] = encode_facet4(nc, int(f));
      const int* o4 = detail::kOthers[f];
      [[maybe_unused]] Index any = 0;  // OR of the four: the infinite vertex is the only
                                       // number >= 2^31
      for (int r = 0; r < 4; ++r) {
        const Index u = cv[o4[r]];
        if constexpr (decltype(with_infinite)::value) any |= u;
        const std::size_t t = Index(u + 2);
        Index l = vt[t] - tb;
        if (l >= nl) [[unlikely]] {
          l = nl++;
          vt[t] = tb + l;
          if (decltype(with_infinite)::value && u == INFINITE_VERTEX4) infinite_cell_ = nc;
          else vcell[u] = nc;
        }
        lid[std::size_t(r) * stride + i] = l;
      }
      if constexpr (decltype(with_infinite)::value)
        if (any >> 31) [[unlikely]]  // the new cell's vertices are these four and v
          ninf += (p[o4[0]] == INFINITE_VERTEX4) | (p[o4[1]] == INFINITE_VERTEX4) |
                  (p[o4[2]] == INFINITE_VERTEX4) | (p[o4[3]] == INFINITE_VERTEX4);
    }
  };
  if (num_conflict_infinite_ != 0) build(std::true_type{});
  else build(std::false_type{});
  tag_base_ = tb + nl;
  vertex_cell_[v] = created_[0];
  num_infinite_cells_ += ninf;
  return nl;
}

}  // namespace tessera::delaunay
