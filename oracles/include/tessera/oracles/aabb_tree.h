// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// A bounding-volume hierarchy of axis-aligned boxes over primitives (triangles), stored in flat
/// arrays (Kay & Kajiya 1986 slab test; median split as in PBRT's "equal counts" BVH).
///
/// Layout: nodes_ in depth-first order. A node is a leaf when count > 0: it owns primitives
/// prims_[first, first + count). An inner node (count == 0) has its left child at index + 1 and
/// its right child at `first`. 56 bytes per node; about 2 * #prims / leaf_size nodes.
///
/// Queries are conservative filters: every box is enlarged at build time by `inflate`, so a
/// double-precision slab test never rejects a primitive whose exact box it meets; exact decisions
/// are the caller's. Queries are const, allocate nothing (a fixed 64-entry stack; the median split
/// keeps the depth <= log2(#prims) + 1) and may run concurrently.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "tessera/oracles/oracle.h"

namespace tessera::oracles {

/// Flat AABB tree (see the file comment).
class AabbTree {
 public:
  /// One node (see the file comment).
  struct Node {
    Point3 lo, hi;    ///< enlarged bounding box
    Index first = 0;  ///< leaf: first primitive slot; inner: right child
    Index count = 0;  ///< leaf: number of primitives (> 0); inner: 0
  };

  /// Builds over `boxes` (one per primitive, index = primitive id), each enlarged by `inflate`
  /// (>= 0) on every side. Leaves hold at most `leaf_size` primitives.
  void build(const std::vector<Box3>& boxes, double inflate, int leaf_size = 4);

  /// Calls visit(primitive) for every primitive whose enlarged box meets the segment
  /// a + t (b - a), t in [0, tmax]. `visit` returns false to stop the traversal early; it may
  /// lower `tmax` (first-hit queries) to prune the rest.
  template <class Visit>
  void query_segment(const Point3& a, const Point3& b, double& tmax, Visit&& visit) const;

  /// Calls visit(primitive) for every primitive whose enlarged box meets `box`; visit returns
  /// false to stop.
  template <class Visit>
  void query_box(const Box3& box, Visit&& visit) const;

  /// Number of nodes.
  std::size_t size() const { return nodes_.size(); }
  /// The nodes (for tests and statistics).
  const std::vector<Node>& nodes() const { return nodes_; }
  /// Primitive ids in leaf order.
  const std::vector<Index>& primitives() const { return prims_; }

 private:
  Index build_range(const std::vector<Box3>& boxes, const std::vector<Point3>& centroids,
                    Index begin, Index end, int leaf_size);

  std::vector<Node> nodes_;
  std::vector<Index> prims_;
  double inflate_ = 0;
};

// ---- inline traversal ---------------------------------------------------------------------

namespace detail {
/// Slab test of the segment a + t d, t in [0, tmax], against [lo, hi] (double precision).
inline bool segment_meets_box(const Point3& a, const Point3& d, const Point3& inv, double tmax,
                              const Point3& lo, const Point3& hi) {
  double t0 = 0.0, t1 = tmax;
  for (std::size_t i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (a[i] < lo[i] || a[i] > hi[i]) return false;
      continue;
    }
    double u = (lo[i] - a[i]) * inv[i], v = (hi[i] - a[i]) * inv[i];
    if (u > v) std::swap(u, v);
    t0 = std::max(t0, u);
    t1 = std::min(t1, v);
    if (t0 > t1) return false;
  }
  return true;
}
inline bool boxes_meet(const Point3& alo, const Point3& ahi, const Point3& blo, const Point3& bhi) {
  return alo.x <= bhi.x && blo.x <= ahi.x && alo.y <= bhi.y && blo.y <= ahi.y && alo.z <= bhi.z &&
         blo.z <= ahi.z;
}
}  // namespace detail

template <class Visit>
void AabbTree::query_segment(const Point3& a, const Point3& b, double& tmax, Visit&& visit) const {
  if (nodes_.empty()) return;
  const Point3 d = b - a;
  const Point3 inv{d.x != 0 ? 1.0 / d.x : 0.0, d.y != 0 ? 1.0 / d.y : 0.0,
                   d.z != 0 ? 1.0 / d.z : 0.0};
  Index stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (!detail::segment_meets_box(a, d, inv, tmax, n.lo, n.hi)) continue;
    if (n.count > 0) {
      for (Index k = n.first; k < n.first + n.count; ++k)
        if (!visit(prims_[k])) return;
    } else {
      const Index self = Index(&n - nodes_.data());
      stack[top++] = n.first;
      stack[top++] = self + 1;
    }
  }
}

template <class Visit>
void AabbTree::query_box(const Box3& box, Visit&& visit) const {
  if (nodes_.empty()) return;
  Index stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (!detail::boxes_meet(n.lo, n.hi, box.lo, box.hi)) continue;
    if (n.count > 0) {
      for (Index k = n.first; k < n.first + n.count; ++k)
        if (!visit(prims_[k])) return;
    } else {
      const Index self = Index(&n - nodes_.data());
      stack[top++] = n.first;
      stack[top++] = self + 1;
    }
  }
}

}  // namespace tessera::oracles
