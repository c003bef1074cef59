// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The arithmetic of Triangulation4's table gluing (triangulation4_glue.cpp, glue_by_cube),
/// several new cells per vector operation. Private to delaunay/src.
///
/// Per new cell (boundary facet f of its conflict cell, v in place of vertex f): its four
/// boundary vertices have local ids l[0..3] (positions kOthers[f], in cell order). Each ridge
/// triangle T (the four minus one) is named by the entry 2 rank(s0, s1, s2) + sign of the table
/// of all oriented triangles: s0 < s1 < s2 its local ids, rank = C(s2, 3) + C(s1, 2) + s0 (the
/// combinatorial number system), sign the orientation induced on (v, T) (see cell_ridges() in
/// triangulation4_glue.cpp: (-1)^(1 + f + inversions of l + r) for the triangle without the r-th
/// smallest id). The two new cells on T write opposite signs, so each finds its neighbour at the
/// entry next to its own. Everything here is branch-free lane arithmetic (sorting network by
/// min/max on the ids tagged with their position, comparisons as masks, binomials by products:
/// C(x, 3) = C(x, 2) (x - 2) / 3, an exact division done by the inverse of 3 modulo 2^32), so
/// one template serves SSE2 (4 cells per operation, triangulation4_lanes.cpp), AVX2 (8,
/// triangulation4_avx2.cpp) and AVX-512 (16, triangulation4_avx512.cpp), picked at run time like
/// the determinants of triangulation4_lanes.h.
/// Both compute the same integers: the gluing does not depend on the path.

#include <cstddef>
#include <cstdint>

#include "tessera/kernel/point.h"

namespace tessera::delaunay::detail {

/// kOthers[f]: the four local vertices other than f, ascending.
inline constexpr int kOthers[5][4] = {
    {1, 2, 3, 4}, {0, 2, 3, 4}, {0, 1, 3, 4}, {0, 1, 2, 4}, {0, 1, 2, 3}};

/// Number of cells one call handles per step: the arrays are padded to a multiple of it.
inline constexpr std::size_t kGlueLanes = 16;

/// Stride of the per-cell arrays of nb new cells: nb rounded up to kGlueLanes.
inline constexpr std::size_t glue_stride(std::size_t nb) {
  return (nb + kGlueLanes - 1) / kGlueLanes * kGlueLanes;
}

/// For new cells i < n (inputs readable, outputs writable up to n rounded up to kGlueLanes):
/// lid[r * stride + i] (r < 4) the local id (< 2^10) of the cell's boundary vertex at position
/// kOthers[f][r], facets[i] its boundary facet (8 k + f, Triangulation4::boundary_: facet f =
/// facets[i] & 7), ids[i] the new cell. Writes for its ridge k (the triangle without the k-th
/// smallest local id), at k * stride + i: entry = 2 rank + sign, ref = 5 ids[i] + j (the
/// neighbour reference, anatomy4.h) and slot = 10 ids[i] + 5 + j, j the cell's facet through v
/// and that triangle.
using GlueRidges4 = void (*)(const Index* lid, const Index* facets, const Index* ids, std::size_t n,
                             std::size_t stride, Index* entry, Index* ref, Index* slot);

/// The evaluators per instruction set (the wide ones exist only on x86-64 builds).
void glue_ridges4_sse2(const Index* lid, const Index* facets, const Index* ids, std::size_t n,
                       std::size_t stride, Index* entry, Index* ref, Index* slot);
#if defined(TESSERA_T4_AVX2)
void glue_ridges4_avx2(const Index* lid, const Index* facets, const Index* ids, std::size_t n,
                       std::size_t stride, Index* entry, Index* ref, Index* slot);
#endif
#if defined(TESSERA_T4_AVX512)
void glue_ridges4_avx512(const Index* lid, const Index* facets, const Index* ids, std::size_t n,
                         std::size_t stride, Index* entry, Index* ref, Index* slot);
#endif

/// The evaluator for this CPU (same choice and TESSERA_DISABLE_AVX2 switch as
/// pick_sphere_dets4()).
GlueRidges4 pick_glue_ridges4();

namespace lanes {
// Internal linkage: each file gets its own copy, built with its own instruction set.
namespace {

/// glue_ridges4 with vectors U of 32-bit unsigned lanes (GCC/Clang vector extensions).
template <class U>
inline void glue_ridges(const Index* lid, const Index* facets, const Index* ids, std::size_t n,
                        std::size_t stride, Index* entry, Index* ref, Index* slot) {
  constexpr std::size_t K = sizeof(U) / sizeof(Index);
  static_assert(kGlueLanes % K == 0, "glue lanes: padding");
  auto load = [](const Index* p) {
    U x;
    __builtin_memcpy(&x, p, sizeof(U));
    return x;
  };
  auto store = [](Index* p, U x) { __builtin_memcpy(p, &x, sizeof(U)); };
  auto cswap = [](U& a, U& b) {
    const U lo = a < b ? a : b, hi = a < b ? b : a;
    a = lo;
    b = hi;
  };
  const U one = U{} + 1u;
  for (std::size_t i = 0; i < n; i += K) {
    const U l0 = load(lid + i), l1 = load(lid + stride + i), l2 = load(lid + 2 * stride + i),
            l3 = load(lid + 3 * stride + i);
    const U f = load(facets + i) & 7u, id = load(ids + i);
    // Inversions of (l0 l1 l2 l3): each true comparison is a mask of -1.
    const U ninv = U((l0 > l1) + (l0 > l2) + (l0 > l3) + (l1 > l2) + (l1 > l3) + (l2 > l3));
    const U odd0 = (one + f - ninv) & one;
    U t0 = l0 << 2, t1 = (l1 << 2) | 1u, t2 = (l2 << 2) | 2u, t3 = (l3 << 2) | 3u;
    cswap(t0, t1);
    cswap(t2, t3);
    cswap(t0, t2);
    cswap(t1, t3);
    cswap(t1, t2);
    const U sa = t0 >> 2, sb = t1 >> 2, sc = t2 >> 2, sd = t3 >> 2;
    auto c2 = [](U x) { return (x * (x - 1u)) >> 1; };
    auto c3 = [&](U x) { return (c2(x) * (x - 2u)) * 0xAAAAAAABu; };  // exact: 3 | C(x,2)(x-2)
    const U c3d = c3(sd), c2c = c2(sc), c2b = c2(sb);
    const U rank[4] = {c3d + c2c + sb, c3d + c2c + sa, c3d + c2b + sa, c3(sc) + c2b + sa};
    const U t[4] = {t0, t1, t2, t3};
    const U r5 = id * 5u, s10 = id * 10u + 5u;
    for (int k = 0; k < 4; ++k) {
      const U q = t[k] & 3u;
      const U j = q - U(q >= f);  // kOthers[f][q] = q + (q >= f)
      const U e = (rank[k] << 1) | (odd0 ^ (unsigned(k) & 1u));
      const std::size_t o = std::size_t(k) * stride + i;
      store(entry + o, e);
      store(ref + o, r5 + j);
      store(slot + o, s10 + j);
    }
  }
}

}  // namespace
}  // namespace lanes
}  // namespace tessera::delaunay::detail
