// SPDX-License-Identifier: MIT
// The plain-double visibility walk of Triangulation3::walk_inexact_ (triangulation3_locate.cpp),
// as a template on the four orientations of a step. No include guard and no namespace on
// purpose: the .cpp includes it twice, once plainly and once inside a `#pragma GCC
// target("avx2")` region (in another namespace), so that the AVX2 orientations are inlined into
// their own copy of the loop (as triangulation3_conflict_search.h). Private to delaunay/src.

/// The walk from cell c towards p: at most INEXACT_WALK_STEPS steps; `steps` receives their
/// number, `certified` whether the returned cell was certified, `signs` walk_inexact_'s signs.
/// `orient4(a, b, c, d, cert_eps, above)` returns the 4-bit mask of the negative ones among
/// orient3d_value(p, b, c, d), (a, p, c, d), (a, b, p, d), (a, b, c, p) (bit k: vertex k
/// replaced), with the mask of the positive ones in bits 4..7, and sets `above` when all four
/// exceed cert_eps; every copy must compute exactly orient3d_value's operations, so that the
/// walk takes the same steps.
template <class Orient4>
[[gnu::always_inline]] inline Index walk_loop(Index c, const Index* const cvx,
                                              const Index* const cnb, const Point3* const pts,
                                              std::uint64_t& rng, std::uint64_t& steps,
                                              double cert_eps, bool& certified,
                                              unsigned& signs, Orient4&& orient4) {
  // Plain doubles, no guarantee: may stop early or wander; the exact walk checks and finishes.
  // A step evaluates the four orientations (no branch on them) and crosses the first facet, in
  // the order start, start + 1, ... (start random), that p sees from outside, the facet back to
  // the previous cell excepted: the walk of one test per facet until the first negative, with
  // the same steps and the same random draws, without its unpredictable branches.
  certified = false;
  signs = 0;
  Index prev = NONE;
  for (int step = 0; step < INEXACT_WALK_STEPS; ++step) {
    const Index* cv = cvx + 4 * std::size_t(c);
    // INFINITE_VERTEX has the top bit set (so would a slot >= 2^31: the test below is exact)
    if ((cv[0] | cv[1] | cv[2] | cv[3]) >> 31) [[unlikely]] {
      int inf = -1;
      for (int k = 0; k < 4; ++k)
        if (cv[k] == INFINITE_VERTEX) inf = k;
      if (inf >= 0) {
        if (prev != NONE) break;  // stepped out of the hull: let the exact walk confirm
        prev = c;
        c = cnb[4 * std::size_t(c) + Index(inf)] >> 2;
        continue;
      }
    }
    const Index* cn = cnb + 4 * std::size_t(c);
    bool above = false;
    const unsigned mask = orient4(pts[cv[0]], pts[cv[1]], pts[cv[2]], pts[cv[3]], cert_eps, above);
    const unsigned negative = mask & 15u;
    // bit k: the neighbour across facet k is not the previous cell
#if defined(__SSE2__)
    const __m128i nb = _mm_srli_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(cn)), 2);
    const __m128i back = _mm_cmpeq_epi32(nb, _mm_set1_epi32(static_cast<int>(prev)));
    const unsigned open = ~unsigned(_mm_movemask_ps(_mm_castsi128_ps(back))) & 15u;
#else
    const unsigned open = unsigned((cn[0] >> 2) != prev) | unsigned((cn[1] >> 2) != prev) << 1 |
                          unsigned((cn[2] >> 2) != prev) << 2 | unsigned((cn[3] >> 2) != prev) << 3;
#endif
    const unsigned neg = negative & open;
    const unsigned start = unsigned(xorshift(rng) & 3u);
    ++steps;
    if (neg == 0) {
      // orient3d_value is orient3d_filter's determinant: beyond the static bound its sign is
      // exact, so p is strictly inside c (cert_eps is 0 unless the bound holds for p).
      certified = cert_eps > 0 && above;
      signs = mask;
      break;
    }
    const unsigned k = (start + unsigned(__builtin_ctz(((neg | neg << 4) >> start) & 15u))) & 3u;
    prev = c;
    c = cn[k] >> 2;
  }
  return c;
}
