// SPDX-License-Identifier: MIT
/// \file
/// Triangulation4: linking the new cells of one Bowyer-Watson insertion to one another.
///
/// The new cell N built on boundary facet F (v in place of F's opposite vertex f) has, besides F,
/// four facets through v, one per ridge triangle T of F (N's facet opposite its vertex j != f
/// holds v and T = N minus {v, v_j}). The cavity boundary is a triangulated 3-sphere: every T is
/// shared by exactly two boundary facets, whose new cells are neighbours across v + T.
///
/// Matching by orientation (ordinary cavities). All cells are positive (anatomy4.h), i.e.
/// consistently oriented, so two cells sharing a facet induce opposite orientations on it
/// (boundary operator: facet j of (w0..w4) is (-1)^j (w0..^wj..w4)). Writing N's facet j as
/// +-(v, T) with T's vertices in ascending order of their local ids (s0 < s1 < s2), the two new
/// cells on the same T get opposite signs, so a triangle of sign + can be entered at (s0, s1, s2)
/// and one of sign - at (s0, s2, s1), and each finds its neighbour at the other entry. The
/// boundary vertices get small local ids first, while star_conflicts() writes the new cells (one
/// pass over the occurrences, against stamped per-vertex tags; the first occurrence of a vertex,
/// about one in sixteen, is the only branch). Every entry read was written by the same
/// insertion: no clearing, no search.
/// - Up to kCubeMax boundary vertices (about 99 cavities in 100 on uniform points): one table of
///   all oriented triangles of local ids (L1-resident for typical sizes). The entries of every
///   new cell's four triangles are computed several cells per vector operation
///   (triangulation4_glue_lanes.h), then written and read back by scalar code.
/// - Up to kDenseMax: the triangles are bucketed by s0 (counting sort) and each bucket uses an
///   nl x nl matrix (L1-resident).
/// - Beyond (huge cavities of degenerate input): ridge walks. From the conflict cell under F,
///   turn around T through the conflict region (the cells around a triangle of a 4-manifold form
///   a cycle) until the other boundary facet holding T.

#include <algorithm>
#include <cstdint>

#include "tessera/common/error.h"
#include "tessera/delaunay/triangulation4.h"
#include "triangulation4_glue_lanes.h"

namespace tessera::delaunay {

namespace {

using detail::kOthers;

/// Largest number of boundary vertices matched with the table of all oriented triangles
/// (2 C(64, 3) 32-bit entries, each the neighbour reference itself: 326 KiB, 56 KiB for a typical
/// 36; only the entries of the cavity's own triangles are touched).
constexpr std::size_t kCubeMax = 64;

/// Binomials C(k, 2) and C(k, 3), k <= kCubeMax: the rank of a sorted triple s0 < s1 < s2 among
/// all triples is C(s2, 3) + C(s1, 2) + s0 (combinatorial number system).
struct Binomials {
  Index c2[kCubeMax + 1], c3[kCubeMax + 1];
  constexpr Binomials() : c2(), c3() {
    for (std::size_t k = 0; k <= kCubeMax; ++k) {
      c2[k] = Index(k * (k - 1) / 2);
      c3[k] = Index(k * (k - 1) * (k - 2) / 6);
    }
  }
};
constexpr Binomials kBinom;

/// Largest number of boundary vertices matched with bucketed nl x nl matrices (nl^2 < 2^16:
/// 16-bit matrix keys).
constexpr std::size_t kDenseMax = 255;

/// One ridge triangle of a new cell: its facet j through v, sorted local ids, orientation sign.
struct Ridge {
  int j;
  Index s0, s1, s2;
  unsigned odd;  // 1: sign -
};

/// The four local ids l[0..3] tagged with their positions (4 l[q] + q) and sorted (a 5-comparator
/// network, no branch): t[r] & 3 is the position of the r-th smallest.
inline void sort_tagged4(const Index* l, Index t[4]) {
  t[0] = 4 * l[0];
  t[1] = 4 * l[1] + 1;
  t[2] = 4 * l[2] + 2;
  t[3] = 4 * l[3] + 3;
  auto cswap = [](Index& a, Index& b) {
    const Index lo = a < b ? a : b, hi = a < b ? b : a;
    a = lo;
    b = hi;
  };
  cswap(t[0], t[1]);
  cswap(t[2], t[3]);
  cswap(t[0], t[2]);
  cswap(t[1], t[3]);
  cswap(t[1], t[2]);
}

/// The four ridge triangles of the new cell whose boundary vertices (positions kOthers[f], in
/// cell order) have local ids l[0..3].
///
/// The four local ids are sorted once (with their index q among the four in the low bits); the
/// triangle without the vertex of rank r is then sorted as it stands. Sign of the facet j =
/// q + (q >= f) as (v, s0, s1, s2): (-1)^j, times (-1)^(position of v among the facet's vertices
/// in cell order, f - (f > j)), times the sign of sorting the triangle, whose inversions (in cell
/// order) have the parity of the four's inversions plus q + r (the dropped vertex is in q + r - 2A
/// of them). As j - (f > j) = q + 1 (mod 2), the sign is (-1)^(1 + f + inversions + r).
inline void cell_ridges(const Index* l, int f, Ridge out[4]) {
  const unsigned inv4 = unsigned(l[0] > l[1]) + unsigned(l[0] > l[2]) + unsigned(l[0] > l[3]) +
                        unsigned(l[1] > l[2]) + unsigned(l[1] > l[3]) + unsigned(l[2] > l[3]);
  const unsigned odd0 = (1u + unsigned(f) + inv4) & 1u;
  Index t[4];
  sort_tagged4(l, t);
  for (int r = 0; r < 4; ++r) {
    const int q = int(t[r] & 3u);
    out[r].j = q + (q >= f);
    out[r].s0 = t[r == 0 ? 1 : 0] >> 2;
    out[r].s1 = t[r <= 1 ? 2 : 1] >> 2;
    out[r].s2 = t[r <= 2 ? 3 : 2] >> 2;
    out[r].odd = odd0 ^ (unsigned(r) & 1u);
  }
}

/// The facet reference 5 c + f of the neighbour slot 10 c + 5 + f.
inline Index facet_of_slot(Index s) { return s - 5 * (s / 10) - 5; }

}  // namespace

void Triangulation4::glue_new_cells(Index nl) {
  if (nl <= kCubeMax) glue_by_cube(nl);
  else if (nl <= kDenseMax) glue_by_buckets(nl);
  else glue_by_walks();
}

void Triangulation4::glue_by_cube(Index nl) {
  static const detail::GlueRidges4 ridges = detail::pick_glue_ridges4();
  const std::size_t nb = num_boundary_;
  const std::size_t stride = detail::glue_stride(nb);
  // Entry 2 rank(s0, s1, s2) + sign of every oriented triangle: the neighbour reference of the
  // new cell's facet through v and that triangle (triangulation4_glue_lanes.h).
  const std::size_t size = 2 * std::size_t(kBinom.c3[nl]);
  if (glue_cube_.size() < size) glue_cube_.resize(size);
  if (glue_bucket_.size() < 12 * stride) glue_bucket_.resize(12 * stride);
  Index* const cells = cells_.data();
  const Index* const lid = glue_scratch_.data();
  Index* const tab = glue_cube_.data();
  Index* const entry = glue_bucket_.data();  // entry[k * stride + i]: ridge k of new cell i
  Index* const ref = entry + 4 * stride;
  Index* const slot = ref + 4 * stride;
  ridges(lid, boundary_.data(), created_.data(), nb, stride, entry, ref, slot);
  for (std::size_t k = 0; k < 4; ++k) {
    const std::size_t b = k * stride;
#pragma GCC unroll 4
    for (std::size_t i = b; i < b + nb; ++i) tab[entry[i]] = ref[i];
  }
  // The neighbour's triangle has the opposite sign: the entry next to this one.
  for (std::size_t k = 0; k < 4; ++k) {
    const std::size_t b = k * stride;
#pragma GCC unroll 4
    for (std::size_t i = b; i < b + nb; ++i) cells[slot[i]] = tab[entry[i] ^ 1u];
  }
}

void Triangulation4::glue_by_buckets(Index nl) {
  const std::size_t nb = num_boundary_;
  Index* const cells = cells_.data();
  const Index* const bq = boundary_.data();  // 8 k + f (triangulation4_insert.cpp)
  const Index* const ids = created_.data();
  const std::size_t stride = detail::glue_stride(nb);
  const Index* const lid = glue_scratch_.data();  // lid[r * stride + i]
  // The 4 nb oriented triangles, bucketed by their smallest local id (counting sort). The four
  // triangles of a cell often share their smallest vertex: they are counted in four separate
  // histograms (one per rank r), so that no increment waits on the previous one.
  const std::size_t nops = 4 * nb;
  if (glue_ops_.size() < 2 * nops) glue_ops_.resize(2 * nops);
  if (glue_count_.size() < 4 * std::size_t(nl)) glue_count_.resize(4 * std::size_t(nl));
  if (glue_matrix_.size() < std::size_t(nl) * nl) glue_matrix_.resize(std::size_t(nl) * nl);
  if (glue_bucket_.size() < nops) glue_bucket_.resize(nops);
  GlueOp* const raw = glue_ops_.data();
  GlueOp* const sorted = raw + nops;
  Index* const count = glue_count_.data();  // count[4 s0 + r]
  Index* const bucket = glue_bucket_.data();
  for (std::size_t k = 0; k < 4 * std::size_t(nl); ++k) count[k] = 0;
  for (std::size_t i = 0; i < nb; ++i) {
    const int f = int(bq[i] & 7u);
    const Index base = 10 * ids[i] + 5;
    Ridge rd[4];
    const Index l[4] = {lid[i], lid[stride + i], lid[2 * stride + i], lid[3 * stride + i]};
    cell_ridges(l, f, rd);
    for (int r = 0; r < 4; ++r) {
      GlueOp& op = raw[4 * i + Index(r)];
      op.slot = base + Index(rd[r].j);
      const Index k12 = rd[r].s1 * nl + rd[r].s2, k21 = rd[r].s2 * nl + rd[r].s1;
      op.key = std::uint16_t(rd[r].odd ? k21 : k12);
      op.mirror = std::uint16_t(rd[r].odd ? k12 : k21);
      bucket[4 * i + Index(r)] = 4 * rd[r].s0 + Index(r);
      ++count[4 * rd[r].s0 + Index(r)];
    }
  }
  Index sum = 0;
  for (std::size_t k = 0; k < 4 * std::size_t(nl); ++k) {
    const Index c = count[k];
    count[k] = sum;
    sum += c;
  }
  for (std::size_t o = 0; o < nops; ++o) sorted[count[bucket[o]]++] = raw[o];
  // count[4 k + 3] is now the end of bucket k. Per bucket: write every facet's neighbour slot
  // index at its own key, then read the neighbour's at the mirror key.
  Index* const mat = glue_matrix_.data();
  std::size_t begin = 0;
  for (Index k = 0; k < nl; ++k) {
    const std::size_t end = count[4 * k + 3];
    for (std::size_t o = begin; o < end; ++o) mat[sorted[o].key] = sorted[o].slot;
    for (std::size_t o = begin; o < end; ++o)
      cells[sorted[o].slot] = facet_of_slot(mat[sorted[o].mirror]);
    begin = end;
  }
}

void Triangulation4::glue_by_walks() {
  // Each conflict cell's slot of a boundary facet names the index of that facet (flag bit set),
  // the new cells' facets through v start unset. Neighbour references stay below the flag.
  constexpr Index kFlag = 0x80000000u;
  const std::size_t nb = num_boundary_;
  Index* const cells = cells_.data();
  // The search marks of the conflict cells (top bits of neighbour slots 0 and 1,
  // triangulation4_insert.cpp) are cleared first: the flag takes their place.
  for (std::size_t i = 0; i < num_conflict_; ++i) {
    Index* cv = cells + 10 * std::size_t(conflict_[i]);
    cv[5] &= ~kFlag;
    cv[6] &= ~kFlag;
  }
  const Index* const bq = boundary_.data();  // 8 k + f: facet f of conflict_[k]
  const Index* const cq = conflict_.data();
  const Index* const ids = created_.data();
  for (std::size_t i = 0; i < nb; ++i) {
    const int f = int(bq[i] & 7u);
    Index* p = cells + 10 * std::size_t(ids[i]);
    for (int j = 0; j < 5; ++j)
      if (j != f) p[5 + j] = NONE;
    cells[10 * std::size_t(cq[bq[i] >> 3]) + 5 + f] = kFlag | Index(i);
  }
  for (std::size_t i = 0; i < nb; ++i) {
    const Index nc = ids[i];
    const int f = int(bq[i] & 7u);
    Index* p = cells + 10 * std::size_t(nc);
    for (int j = 0; j < 5; ++j) {
      if (j == f || p[5 + j] != NONE) continue;
      Index c = cq[bq[i] >> 3];
      int a = f, e = j;  // a: side we entered through, e: side we leave through
      for (;;) {
        const Index* cv = cells + 10 * std::size_t(c);
        const Index ref = cv[5 + e];
        if (ref & kFlag) {
          // The new cell on (c, e) has v at e; its facet through v and T is opposite a.
          const Index other = ids[ref & ~kFlag];
          p[5 + j] = encode_facet4(other, a);
          cells[10 * std::size_t(other) + 5 + a] = encode_facet4(nc, j);
          break;
        }
        const Index keep = cv[a];  // on T's far side in the next cell: the next exit
        c = facet_cell4(ref);
        a = facet_index4(ref);
        const Index* nv = cells + 10 * std::size_t(c);
        e = (nv[1] == keep) + 2 * (nv[2] == keep) + 3 * (nv[3] == keep) + 4 * (nv[4] == keep);
      }
    }
  }
}

}  // namespace tessera::delaunay
