// SPDX-License-Identifier: MIT
// The breadth-first search of Triangulation3::find_conflicts_ (triangulation3_conflict.cpp), as a
// template on the conflict test. No include guard and no namespace on purpose: the .cpp
// includes it twice, once plainly and once inside a `#pragma GCC target("avx2")` region (in
// another namespace), so that the AVX2 sphere determinant can be inlined into its own copy of
// the loop while the other copy stays SSE2 (runtime dispatch; std templates used here are
// defined outside the region and keep the default target). Private to delaunay/src.

/// The search, level by level: `cells` holds the region found so far (its first `nq` entries,
/// all marked CONFLICT) and doubles as the queue; `facets` receives the boundary facets 4c+k (c
/// in the region, its neighbour outside); `scratch` (only grows) holds the candidates.
/// `test(n, nv)` decides the untested cell n (vertex slots nv).
/// Each level (the cells found by the previous one) runs two branch-free loops: (a) collect
/// the neighbours not seen yet (marked TESTED at once: "claimed"), requesting their vertex
/// slots; (c) test them, appending the ones in conflict (TESTED becomes CONFLICT). (Requesting the
/// candidates' points, in a loop (b) in between or a few candidates ahead in (c), was measured
/// 0-5% slower: 10^6 uniform.) The boundary facets are then listed by one pass over the
/// region; with `mark_boundary` (regular triangulations, for the star's hidden-vertex check) it
/// also sets bit 4 + k of a region cell's mark when its facet k is on the boundary
/// (Triangulation3::MARK_BOUNDARY << k), from the same loads (the star's own pass over the
/// boundary facets was a chain of read-modify-writes of one byte). Same cells in the same order
/// as a queue-driven search (a level is the FIFO queue's next stretch) and the same facets in
/// the same order (each facet of a region cell is visited once, in queue order), but no branch
/// depends on the marks or the answers: the search's
/// loads are cache misses (the cells around a new point were last touched a BRIO round ago),
/// and a mispredicted branch per visit would keep them from overlapping.
/// Returns the number of cells tested (calls of `test`).
template <class Test>
[[gnu::always_inline]] inline std::size_t conflict_search(std::vector<Index>& cells,
                                                   std::vector<Index>& facets,
                                                   std::vector<Index>& scratch, std::size_t nq,
                                                   const Index* const cnb, const Index* const cvx,
                                                   std::uint8_t* const cmk, bool mark_boundary,
                                                   Test&& test) {
  // Triangulation3::MARK_* (static_assert'ed)
  constexpr std::uint8_t CONFLICT = 1, TESTED = 2, BOUNDARY = 16;
  std::size_t lo = 0, tested = 0;
  while (lo < nq) {
    const std::size_t hi = nq;
    if (scratch.size() < 4 * (hi - lo)) scratch.resize(std::max<std::size_t>(4 * (hi - lo), 256));
    Index* const cand = scratch.data();
    const Index* cq = cells.data();
    std::size_t nc = 0;
    for (std::size_t i = lo; i < hi; ++i) {  // (a)
      const Index* const cn = cnb + 4 * std::size_t(cq[i]);
#pragma GCC unroll 4
      for (int k = 0; k < 4; ++k) {
        const Index n = cn[k] >> 2;
        const std::uint8_t m = cmk[n];
        const bool fresh = !(m & (CONFLICT | TESTED));
        cand[nc] = n;
        nc += std::size_t(fresh);
        cmk[n] = std::uint8_t(m | TESTED);  // (a region cell may get TESTED too: harmless)
        __builtin_prefetch(&cvx[4 * std::size_t(n)]);
      }
    }
    tested += nc;
    if (cells.size() < nq + nc) cells.resize(std::max(nq + nc, 2 * cells.size()));
    Index* const cw = cells.data();
    for (std::size_t j = 0; j < nc; ++j) {  // (c)
      const Index n = cand[j];
      const bool conflict = test(n, cvx + 4 * std::size_t(n));
      // a candidate has TESTED and not CONFLICT: minus 1 turns TESTED into CONFLICT
      static_assert(TESTED - 1 == CONFLICT);
      cmk[n] = std::uint8_t(cmk[n] - std::uint8_t(conflict));
      __builtin_prefetch(&cnb[4 * std::size_t(n)]);
      cw[nq] = n;
      nq += std::size_t(conflict);
    }
    lo = hi;
  }
  cells.resize(nq);
  if (facets.size() < 4 * nq) facets.resize(4 * nq);
  Index* const bq = facets.data();
  const Index* const cq = cells.data();
  std::size_t nbf = 0;
  for (std::size_t i = 0; i < nq; ++i) {
    const Index c = cq[i];
    const Index* const cn = cnb + 4 * std::size_t(c);
    std::size_t outside = 0;  // bit k: facet k is on the boundary (one type: no copies)
#pragma GCC unroll 4
    for (int k = 0; k < 4; ++k) {
      const std::size_t out = std::size_t(!(cmk[cn[k] >> 2] & CONFLICT));
      bq[nbf] = 4 * c + Index(k);
      nbf += out;
      outside |= out << k;
    }
    if (mark_boundary) cmk[c] = std::uint8_t(cmk[c] | outside * BOUNDARY);
  }
  facets.resize(nbf);
  return tested;
}
