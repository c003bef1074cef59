// SPDX-License-Identifier: MIT
#include "tessera/oracles/aabb_tree.h"

#include <numeric>

#include "tessera/common/error.h"

namespace tessera::oracles {

void AabbTree::build(const std::vector<Box3>& boxes, double inflate, int leaf_size) {
  TESSERA_ASSERT(inflate >= 0 && leaf_size >= 1);
  TESSERA_ASSERT(boxes.size() < (std::size_t(1) << 31));
  inflate_ = inflate;
  nodes_.clear();
  prims_.resize(boxes.size());
  std::iota(prims_.begin(), prims_.end(), Index(0));
  if (boxes.empty()) return;
  std::vector<Point3> centroids(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) centroids[i] = 0.5 * (boxes[i].lo + boxes[i].hi);
  nodes_.reserve(2 * (boxes.size() / std::size_t(leaf_size)) + 2);
  build_range(boxes, centroids, 0, Index(boxes.size()), leaf_size);
}

Index AabbTree::build_range(const std::vector<Box3>& boxes, const std::vector<Point3>& centroids,
                            Index begin, Index end, int leaf_size) {
  const Index self = Index(nodes_.size());
  nodes_.push_back({});
  Point3 lo = boxes[prims_[begin]].lo, hi = boxes[prims_[begin]].hi;
  Point3 clo = centroids[prims_[begin]], chi = clo;
  for (Index k = begin; k < end; ++k) {
    const Box3& b = boxes[prims_[k]];
    const Point3& c = centroids[prims_[k]];
    for (std::size_t i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], b.lo[i]);
      hi[i] = std::max(hi[i], b.hi[i]);
      clo[i] = std::min(clo[i], c[i]);
      chi[i] = std::max(chi[i], c[i]);
    }
  }
  const Point3 e{inflate_, inflate_, inflate_};
  nodes_[self].lo = lo - e;
  nodes_[self].hi = hi + e;
  if (end - begin <= Index(leaf_size)) {
    nodes_[self].first = begin;
    nodes_[self].count = end - begin;
    return self;
  }
  // Median split on the longest axis of the centroid box (equal counts: depth <= log2 n + 1).
  const Point3 ext = chi - clo;
  const std::size_t axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  const Index mid = begin + (end - begin) / 2;
  std::nth_element(prims_.begin() + begin, prims_.begin() + mid, prims_.begin() + end,
                   [&](Index a, Index b) { return centroids[a][axis] < centroids[b][axis]; });
  build_range(boxes, centroids, begin, mid, leaf_size);  // left child = self + 1
  const Index right = build_range(boxes, centroids, mid, end, leaf_size);
  nodes_[self].first = right;
  nodes_[self].count = 0;
  return self;
}

}  // namespace tessera::oracles
