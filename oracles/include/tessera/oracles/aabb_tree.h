// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// A bounding-volume hierarchy of axis-aligned boxes over primitives (triangles), stored in flat
/// arrays (Kay & Kajiya 1986 slab test; binned surface-area-heuristic splits, Wald 2007, in the
/// top kSahDepth levels and median splits below, as in PBRT's "equal counts" BVH), with four
/// children per node (a "BVH4": the binary tree collapsed two levels at a time, Wald, Benthin &
/// Boulos 2008; Dammertz, Hanika & Keller 2008).
///
/// Layout: nodes_ in depth-first order. A node holds the boxes of its (up to) four children in
/// structure-of-arrays form, so that one pass tests all four boxes without a branch per box (two
/// boxes per SSE2 register where available). A child is a leaf when count > 0 (primitives
/// prims_[first, first + count)), an inner node (index `first`) when count == 0, and unused when
/// its box is empty (lo = +inf, hi = -inf: never met). About 2 * #prims / (3 * leaf_size) nodes
/// of 224 bytes. A descent from the root to a leaf loads half as many nodes as in a binary tree,
/// and no box is tested before its parent is reached.
///
/// Queries are conservative filters: every box is enlarged at build time by `inflate`, so a
/// double-precision slab test never rejects a primitive whose exact box it meets; exact decisions
/// are the caller's. The slab test has no branch on zero direction components: 1/0 = +-inf, and
/// the NaN of 0 * inf (the segment on a slab plane) is ignored by the max/min updates, which is
/// the right answer (no constraint). Queries are const, allocate nothing (a fixed stack; the
/// median splits keep the depth <= kSahDepth + log2(#prims) + 1) and may run concurrently.
///
/// Empty-space grid: most queries of a mesher are short segments far from every primitive, for
/// which a descent from the root costs a box test per level while nothing is found. A bitmap over
/// a regular grid of the root box (at most kGridCells cells along its longest side, one bit per
/// cell) marks the cells met by some enlarged primitive box; a query whose bounding box covers
/// few cells (at most kGridMaxSpan along x and y), none marked, returns at once. Conservative
/// without any tolerance: the cell index, (x - origin) * inv_cell clamped to [0, n - 1] and
/// truncated, is a non-decreasing function of x in floating point, so two boxes that meet get
/// overlapping index ranges (non-finite input is not indexed: no claim).
///
/// Pairs: query_pairs() enumerates the pairs of primitives whose boxes meet by a dual descent
/// (self-intersection tests), the primitive boxes stored in leaf order for an exact filter.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "tessera/oracles/oracle.h"

namespace tessera::oracles {

/// Flat AABB tree (see the file comment).
class AabbTree {
 public:
  /// One node: the enlarged boxes of its four children (see the file comment).
  struct alignas(16) Node {
    double lo[3][4];   ///< lo[axis][child]; +inf for an unused child
    double hi[3][4];   ///< hi[axis][child]; -inf for an unused child
    Index first[4];    ///< leaf child: first primitive slot; inner child: node index
    Index count[4];    ///< leaf child: number of primitives (> 0); inner or unused child: 0
  };

  /// Builds over `boxes` (one per primitive, index = primitive id), each enlarged by `inflate`
  /// (>= 0) on every side. Leaves hold at most `leaf_size` primitives.
  void build(const std::vector<Box3>& boxes, double inflate, int leaf_size = 4);

  /// Calls visit(primitive) for every primitive whose enlarged box meets the segment
  /// a + t (b - a), t in [0, tmax] (and maybe for others). `visit` returns false to stop the
  /// traversal early; it may lower `tmax` (first-hit queries) to prune the rest. `use_grid` =
  /// false skips the empty-space test (for segments known to meet some primitive).
  template <class Visit>
  void query_segment(const Point3& a, const Point3& b, double& tmax, Visit&& visit,
                     bool use_grid = true) const;

  /// Calls visit(primitive) for every primitive whose enlarged box meets `box` (and maybe for
  /// others); visit returns false to stop.
  template <class Visit>
  void query_box(const Box3& box, Visit&& visit) const;

  /// Calls visit(p, q) once for every unordered pair of distinct primitives p, q whose boxes (as
  /// given to build(), closed, compared exactly) meet, and for no other pair: a dual descent of
  /// the tree against itself (no query per primitive), the primitive boxes kept in leaf order.
  /// visit returns false to stop; then so does query_pairs (false).
  template <class Visit>
  bool query_pairs(Visit&& visit) const;

  /// False only if no primitive's enlarged box meets `box` (the grid test; see the file comment).
  /// True when it cannot tell cheaply (the box spans more than kGridMaxSpan cells along x or y).
  bool may_meet(const Box3& box) const;

  /// Number of nodes.
  std::size_t size() const { return nodes_.size(); }
  /// The nodes (for tests and statistics).
  const std::vector<Node>& nodes() const { return nodes_; }
  /// Primitive ids in leaf order.
  const std::vector<Index>& primitives() const { return prims_; }

 private:
  struct BinaryNode {
    Point3 lo, hi;
    Index first = 0;  // leaf: first primitive slot; inner: right child (left = index + 1)
    Index count = 0;  // leaf: > 0; inner: 0
  };
  struct BuildItem {
    Box3 box;  // the primitive's box (not enlarged)
    Index id;
  };
  Index build_range(std::vector<BinaryNode>& out, std::vector<BuildItem>& items, Index begin,
                    Index end, int leaf_size, int depth);
  Index collapse(const std::vector<BinaryNode>& bin, Index b);
  void build_grid(const std::vector<Box3>& boxes);
  /// Depth-first traversal: children whose bit is set in mask_of(node) are entered, leaves'
  /// primitives visited (stops when visit returns false).
  template <class Mask, class Visit>
  void descend(Mask&& mask_of, Visit& visit) const;
  template <class Visit>
  bool pairs_below(Index node, Visit& visit) const;
  template <class Visit>
  bool pairs_across(Index na, std::size_t ja, Index nb, std::size_t jb, Visit& visit) const;
  bool children_meet(const Node& a, std::size_t ja, const Node& b, std::size_t jb) const {
    for (std::size_t i = 0; i < 3; ++i)
      if (!(a.lo[i][ja] <= b.hi[i][jb] && b.lo[i][jb] <= a.hi[i][ja])) return false;
    return true;
  }
  static double half_area(const Node& n, std::size_t j) {
    const double x = n.hi[0][j] - n.lo[0][j], y = n.hi[1][j] - n.lo[1][j],
                 z = n.hi[2][j] - n.lo[2][j];
    return x * y + y * z + z * x;
  }
  /// Grid cell range [c0, c1] along axis i of the interval [lo, hi] (finite).
  void cell_range(std::size_t i, double lo, double hi, int& c0, int& c1) const {
    // Clamped to [0, n - 1] first, the truncation is the floor (and no libm call).
    const double top = double(grid_n_[i] - 1);
    c0 = int(std::clamp((lo - grid_origin_[i]) * grid_inv_cell_, 0.0, top));
    c1 = int(std::clamp((hi - grid_origin_[i]) * grid_inv_cell_, 0.0, top));
  }

  static constexpr int kGridCells = 128;   ///< cells along the longest side of the root box
  static constexpr int kGridMaxSpan = 4;  ///< query boxes over more x or y cells skip the grid
  static constexpr int kStack = 3 * 64 + 1;  ///< >= 3 * depth + 1
  static constexpr int kSahDepth = 24;  ///< SAH splits above, median splits below (depth bound)

  static bool boxes_meet(const Box3& a, const Box3& b) {
    return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y &&
           a.lo.z <= b.hi.z && b.lo.z <= a.hi.z;
  }

  std::vector<Node> nodes_;
  std::vector<Index> prims_;
  std::vector<Box3> prim_boxes_;  // the input boxes in leaf order (prim_boxes_[k] of prims_[k])
  double inflate_ = 0;
  // Bitmap: row (x, y) holds grid_words_ 64-bit words of z bits, at (x * ny + y) * grid_words_.
  std::vector<std::uint64_t> grid_;
  Point3 grid_origin_;
  double grid_inv_cell_ = 0;
  int grid_n_[3] = {0, 0, 0};
  int grid_words_ = 0;
};

// ---- inline traversal ---------------------------------------------------------------------

namespace detail {
/// Bit j set iff the segment a + t d, t in [0, tmax], meets child box j of n (double slab test;
/// inv = 1 / d componentwise, near[i] = 1 if d_i < 0 (the entry plane is hi), else 0).
inline unsigned segment_meets_children(const AabbTree::Node& n, const Point3& a,
                                       const Point3& inv, const int near[3], double tmax) {
#if defined(__SSE2__)
  // Two children per register; _mm_max_pd(u, t) = u > t ? u : t keeps t for a NaN u.
  __m128d t0a = _mm_setzero_pd(), t0b = t0a, t1a = _mm_set1_pd(tmax), t1b = t1a;
  for (std::size_t i = 0; i < 3; ++i) {
    const double* pn = near[i] ? n.hi[i] : n.lo[i];
    const double* pf = near[i] ? n.lo[i] : n.hi[i];
    const __m128d ai = _mm_set1_pd(a[i]), ii = _mm_set1_pd(inv[i]);
    t0a = _mm_max_pd(_mm_mul_pd(_mm_sub_pd(_mm_loadu_pd(pn), ai), ii), t0a);
    t0b = _mm_max_pd(_mm_mul_pd(_mm_sub_pd(_mm_loadu_pd(pn + 2), ai), ii), t0b);
    t1a = _mm_min_pd(_mm_mul_pd(_mm_sub_pd(_mm_loadu_pd(pf), ai), ii), t1a);
    t1b = _mm_min_pd(_mm_mul_pd(_mm_sub_pd(_mm_loadu_pd(pf + 2), ai), ii), t1b);
  }
  return unsigned(_mm_movemask_pd(_mm_cmple_pd(t0a, t1a))) |
         (unsigned(_mm_movemask_pd(_mm_cmple_pd(t0b, t1b))) << 2);
#else
  double t0[4] = {0.0, 0.0, 0.0, 0.0}, t1[4] = {tmax, tmax, tmax, tmax};
  for (std::size_t i = 0; i < 3; ++i) {
    const double* pn = near[i] ? n.hi[i] : n.lo[i];
    const double* pf = near[i] ? n.lo[i] : n.hi[i];
    for (std::size_t j = 0; j < 4; ++j) {
      const double u = (pn[j] - a[i]) * inv[i], v = (pf[j] - a[i]) * inv[i];
      t0[j] = u > t0[j] ? u : t0[j];  // a NaN u (0 * inf) leaves t0 unchanged
      t1[j] = v < t1[j] ? v : t1[j];
    }
  }
  unsigned mask = 0;
  for (unsigned j = 0; j < 4; ++j) mask |= unsigned(t0[j] <= t1[j]) << j;
  return mask;
#endif
}
/// Bit j set iff child box j of n meets [lo, hi].
inline unsigned box_meets_children(const AabbTree::Node& n, const Point3& lo, const Point3& hi) {
  unsigned mask = 0;
  for (unsigned j = 0; j < 4; ++j) {
    bool m = true;
    for (std::size_t i = 0; i < 3; ++i) m = m && n.lo[i][j] <= hi[i] && lo[i] <= n.hi[i][j];
    mask |= unsigned(m) << j;
  }
  return mask;
}
}  // namespace detail

inline bool AabbTree::may_meet(const Box3& box) const {
  if (grid_.empty()) return true;
  int c0[3], c1[3];
  for (std::size_t i = 0; i < 3; ++i) {
    // Non-finite input: no claim.
    if (!(box.lo[i] - box.lo[i] == 0.0) || !(box.hi[i] - box.hi[i] == 0.0)) return true;
    cell_range(i, box.lo[i], box.hi[i], c0[i], c1[i]);
  }
  const int w0 = c0[2] >> 6, w1 = c1[2] >> 6;
  if (c1[0] - c0[0] >= kGridMaxSpan || c1[1] - c0[1] >= kGridMaxSpan || w1 > w0 + 1) return true;
  // The z bits c0[2]..c1[2] of every row: in word w0 (mask m0) and, if they straddle, w1 (m1).
  const std::uint64_t lo = ~std::uint64_t(0) << (c0[2] & 63),
                      hi = ~std::uint64_t(0) >> (63 - (c1[2] & 63));
  const std::uint64_t m0 = w0 == w1 ? lo & hi : lo, m1 = w0 == w1 ? 0 : hi;
  const std::size_t words = std::size_t(grid_words_);
  // A fixed kGridMaxSpan^2 rows, the indices clamped to the range (a row read twice changes
  // nothing): no data-dependent branch.
  std::uint64_t any = 0;
  for (int dx = 0; dx < kGridMaxSpan; ++dx) {
    const std::size_t x = std::size_t(std::min(c0[0] + dx, c1[0]));
    for (int dy = 0; dy < kGridMaxSpan; ++dy) {
      const std::size_t y = std::size_t(std::min(c0[1] + dy, c1[1]));
      const std::uint64_t* row = grid_.data() + (x * std::size_t(grid_n_[1]) + y) * words;
      any |= (row[w0] & m0) | (row[w1] & m1);
    }
  }
  return any != 0;
}

template <class Visit>
void AabbTree::query_segment(const Point3& a, const Point3& b, double& tmax, Visit&& visit,
                             bool use_grid) const {
  if (nodes_.empty()) return;
  if (use_grid &&
      !may_meet({{std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)},
                 {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}}))
    return;
  const Point3 d = b - a;
  const Point3 inv{1.0 / d.x, 1.0 / d.y, 1.0 / d.z};  // +-inf for a zero component
  const int near[3] = {std::signbit(inv.x) ? 1 : 0, std::signbit(inv.y) ? 1 : 0,
                       std::signbit(inv.z) ? 1 : 0};
  // tmax is read at every node: visit may have lowered it.
  descend([&](const Node& n) { return detail::segment_meets_children(n, a, inv, near, tmax); }, visit);
}

template <class Visit>
void AabbTree::query_box(const Box3& box, Visit&& visit) const {
  if (nodes_.empty() || !may_meet(box)) return;
  descend([&](const Node& n) { return detail::box_meets_children(n, box.lo, box.hi); }, visit);
}

template <class Mask, class Visit>
void AabbTree::descend(Mask&& mask_of, Visit& visit) const {
  Index stack[kStack];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    unsigned mask = mask_of(n);
    while (mask) {
      const int j = __builtin_ctz(mask);
      mask &= mask - 1;
      if (n.count[j] > 0) {
        for (Index k = n.first[j]; k < n.first[j] + n.count[j]; ++k)
          if (!visit(prims_[k])) return;
      } else {
        stack[top++] = n.first[j];
      }
    }
  }
}

template <class Visit>
bool AabbTree::query_pairs(Visit&& visit) const {
  return nodes_.empty() || pairs_below(0, visit);
}

template <class Visit>
bool AabbTree::pairs_below(Index node, Visit& visit) const {
  const Node& n = nodes_[node];
  for (std::size_t j = 0; j < 4; ++j) {
    if (!(n.lo[0][j] <= n.hi[0][j])) continue;  // unused
    if (n.count[j] > 0) {
      const Index b = n.first[j], e = b + n.count[j];
      for (Index k = b; k < e; ++k)
        for (Index l = k + 1; l < e; ++l)
          if (boxes_meet(prim_boxes_[k], prim_boxes_[l]) && !visit(prims_[k], prims_[l]))
            return false;
    } else if (!pairs_below(n.first[j], visit)) {
      return false;
    }
    for (std::size_t k = j + 1; k < 4; ++k)
      if (n.lo[0][k] <= n.hi[0][k] && children_meet(n, j, n, k) &&
          !pairs_across(node, j, node, k, visit))
        return false;
  }
  return true;
}

template <class Visit>
bool AabbTree::pairs_across(Index na, std::size_t ja, Index nb, std::size_t jb,
                            Visit& visit) const {
  // Children (na, ja) and (nb, jb), whose boxes meet, hold disjoint primitive sets.
  const Node &a = nodes_[na], &b = nodes_[nb];
  const bool a_leaf = a.count[ja] > 0, b_leaf = b.count[jb] > 0;
  if (a_leaf && b_leaf) {
    for (Index k = a.first[ja]; k < a.first[ja] + a.count[ja]; ++k)
      for (Index l = b.first[jb]; l < b.first[jb] + b.count[jb]; ++l)
        if (boxes_meet(prim_boxes_[k], prim_boxes_[l]) && !visit(prims_[k], prims_[l]))
          return false;
    return true;
  }
  // Descend the inner side (the larger one when both are inner).
  const bool down_a = !a_leaf && (b_leaf || half_area(a, ja) >= half_area(b, jb));
  const Index inner = down_a ? a.first[ja] : b.first[jb];
  const Node& c = nodes_[inner];
  for (std::size_t i = 0; i < 4; ++i) {
    if (!(c.lo[0][i] <= c.hi[0][i])) continue;
    if (down_a ? !children_meet(c, i, b, jb) : !children_meet(c, i, a, ja)) continue;
    if (!(down_a ? pairs_across(inner, i, nb, jb, visit) : pairs_across(na, ja, inner, i, visit)))
      return false;
  }
  return true;
}

}  // namespace tessera::oracles
