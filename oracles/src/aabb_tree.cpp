// SPDX-License-Identifier: MIT
#include "tessera/oracles/aabb_tree.h"

#include <cmath>
#include <limits>
#include <numeric>

#include "tessera/common/error.h"

namespace tessera::oracles {

namespace {
// Half the surface area of the box [lo, hi] (the SAH cost weight).
double box_half_area(const Point3& lo, const Point3& hi) {
  const Point3 e = hi - lo;
  return e.x * e.y + e.y * e.z + e.z * e.x;
}
}  // namespace

void AabbTree::build(const std::vector<Box3>& boxes, double inflate, int leaf_size) {
  TESSERA_ASSERT(inflate >= 0 && leaf_size >= 1);
  TESSERA_ASSERT(boxes.size() < (std::size_t(1) << 31));
  inflate_ = inflate;
  nodes_.clear();
  grid_.clear();
  prims_.resize(boxes.size());
  prim_boxes_.clear();
  if (boxes.empty()) return;
  // The boxes travel with their primitive ids through the splits (contiguous partitioning, no
  // indirect access).
  std::vector<BuildItem> items(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) items[i] = {boxes[i], Index(i)};
  std::vector<BinaryNode> bin;
  bin.reserve(2 * (boxes.size() / std::size_t(leaf_size)) + 2);
  build_range(bin, items, 0, Index(boxes.size()), leaf_size, 0);
  prim_boxes_.resize(boxes.size());
  for (std::size_t k = 0; k < items.size(); ++k) {
    prims_[k] = items[k].id;
    prim_boxes_[k] = boxes[items[k].id];
  }
  nodes_.reserve(bin.size() / 2 + 1);
  collapse(bin, 0);
  build_grid(boxes);
}

Index AabbTree::build_range(std::vector<BinaryNode>& out, std::vector<BuildItem>& items,
                            Index begin, Index end, int leaf_size, int depth) {
  // Centroid coordinates, doubled (lo + hi): only their order and ratios matter.
  auto cen = [](const BuildItem& it, std::size_t axis) {
    return it.box.lo[axis] + it.box.hi[axis];
  };
  const Index self = Index(out.size());
  out.push_back({});
  const Point3 e{inflate_, inflate_, inflate_};
  if (end - begin <= Index(leaf_size)) {
    Point3 lo = items[begin].box.lo, hi = items[begin].box.hi;
    for (Index k = begin + 1; k < end; ++k) {
      const Box3& b = items[k].box;
      for (std::size_t i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], b.lo[i]);
        hi[i] = std::max(hi[i], b.hi[i]);
      }
    }
    out[self].lo = lo - e;
    out[self].hi = hi + e;
    out[self].first = begin;
    out[self].count = end - begin;
    return self;
  }
  // Median split on the longest axis of the centroid box (equal counts: depth <= log2 n + 1).
  Point3 clo, chi;
  for (std::size_t i = 0; i < 3; ++i) clo[i] = chi[i] = cen(items[begin], i);
  for (Index k = begin + 1; k < end; ++k)
    for (std::size_t i = 0; i < 3; ++i) {
      clo[i] = std::min(clo[i], cen(items[k], i));
      chi[i] = std::max(chi[i], cen(items[k], i));
    }
  const Point3 ext = chi - clo;
  Index mid = begin;
  if (depth < kSahDepth) {
    // Binned surface-area heuristic (Wald 2007): kBins slabs of the centroid box per axis.
    constexpr int kBins = 12;
    double best = std::numeric_limits<double>::infinity();
    int best_axis = -1, best_split = 0;
    for (std::size_t axis = 0; axis < 3; ++axis) {
      // A subnormal extent makes the scale infinite, an overflowed one (centroids beyond
      // DBL_MAX / 2) makes it 0 or NaN: bin indices would then be int(NaN). Such axes take
      // the median split.
      const double scale = kBins / ext[axis];
      if (!(ext[axis] > 0) || !std::isfinite(ext[axis]) || !std::isfinite(scale)) continue;
      Index count[kBins] = {};
      Point3 blo[kBins], bhi[kBins];
      for (int i = 0; i < kBins; ++i)
        for (std::size_t k = 0; k < 3; ++k)
          blo[i][k] = std::numeric_limits<double>::infinity(), bhi[i][k] = -blo[i][k];
      for (Index k = begin; k < end; ++k) {
        const int bin = std::min(kBins - 1, int((cen(items[k], axis) - clo[axis]) * scale));
        ++count[bin];
        const Box3& b = items[k].box;
        for (std::size_t i = 0; i < 3; ++i) {
          blo[bin][i] = std::min(blo[bin][i], b.lo[i]);
          bhi[bin][i] = std::max(bhi[bin][i], b.hi[i]);
        }
      }
      double right_area[kBins];
      Index right_count[kBins];
      {
        Point3 lo = blo[kBins - 1], hi = bhi[kBins - 1];
        Index n = 0;
        for (int i = kBins - 1; i > 0; --i) {
          for (std::size_t k = 0; k < 3; ++k)
            lo[k] = std::min(lo[k], blo[i][k]), hi[k] = std::max(hi[k], bhi[i][k]);
          n += count[i];
          right_area[i] = n ? box_half_area(lo, hi) : 0.0;
          right_count[i] = n;
        }
      }
      Point3 lo = blo[0], hi = bhi[0];
      Index n = 0;
      for (int i = 0; i + 1 < kBins; ++i) {  // split between bins i and i + 1
        for (std::size_t k = 0; k < 3; ++k)
          lo[k] = std::min(lo[k], blo[i][k]), hi[k] = std::max(hi[k], bhi[i][k]);
        n += count[i];
        if (n == 0 || right_count[i + 1] == 0) continue;
        const double cost =
            box_half_area(lo, hi) * double(n) + right_area[i + 1] * double(right_count[i + 1]);
        if (cost < best) best = cost, best_axis = int(axis), best_split = i;
      }
    }
    if (best_axis >= 0) {
      const std::size_t axis = std::size_t(best_axis);
      const double scale = kBins / ext[axis];
      const double c0 = clo[axis];
      mid = Index(std::partition(items.begin() + begin, items.begin() + end,
                                 [&](const BuildItem& it) {
                                   return std::min(kBins - 1, int((cen(it, axis) - c0) * scale)) <=
                                          best_split;
                                 }) -
                  items.begin());
    }
  }
  if (mid == begin || mid == end) {
    // Median split on the longest axis of the centroid box (equal counts).
    const std::size_t axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
    mid = begin + (end - begin) / 2;
    std::nth_element(
        items.begin() + begin, items.begin() + mid, items.begin() + end,
        [&](const BuildItem& a, const BuildItem& b) { return cen(a, axis) < cen(b, axis); });
  }
  build_range(out, items, begin, mid, leaf_size, depth + 1);  // left child = self + 1
  const Index right = build_range(out, items, mid, end, leaf_size, depth + 1);
  // The box: the union of the children's (already enlarged) boxes.
  const BinaryNode &l = out[self + 1], &r = out[right];
  for (std::size_t i = 0; i < 3; ++i) {
    out[self].lo[i] = std::min(l.lo[i], r.lo[i]);
    out[self].hi[i] = std::max(l.hi[i], r.hi[i]);
  }
  out[self].first = right;
  out[self].count = 0;
  return self;
}

Index AabbTree::collapse(const std::vector<BinaryNode>& bin, Index b) {
  // The children of the binary node b, then repeatedly the inner one of largest box (surface
  // area) replaced by its two children, up to four. A binary leaf root gives one leaf child.
  Index kids[4];
  int n = 0;
  if (bin[b].count > 0) {
    kids[n++] = b;
  } else {
    kids[n++] = b + 1;
    kids[n++] = bin[b].first;
    while (n < 4) {
      int best = -1;
      double area = -1;
      for (int k = 0; k < n; ++k) {
        const BinaryNode& c = bin[kids[k]];
        if (c.count > 0) continue;
        const double s = box_half_area(c.lo, c.hi);
        if (s > area) area = s, best = k;
      }
      if (best < 0) break;
      const Index inner = kids[best];
      kids[best] = inner + 1;
      kids[n++] = bin[inner].first;
    }
  }
  const Index self = Index(nodes_.size());
  nodes_.emplace_back();
  {
    Node& node = nodes_[self];
    constexpr double inf = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < 4; ++j) {
      for (std::size_t i = 0; i < 3; ++i) node.lo[i][j] = inf, node.hi[i][j] = -inf;
      node.first[j] = 0;
      node.count[j] = 0;
    }
  }
  for (int k = 0; k < n; ++k) {
    const BinaryNode& c = bin[kids[k]];
    const std::size_t j = std::size_t(k);
    Index first = c.first, count = c.count;
    if (count == 0) first = collapse(bin, kids[k]);  // may reallocate nodes_
    Node& node = nodes_[self];
    for (std::size_t i = 0; i < 3; ++i) node.lo[i][j] = c.lo[i], node.hi[i][j] = c.hi[i];
    node.first[j] = first;
    node.count[j] = count;
  }
  return self;
}

void AabbTree::build_grid(const std::vector<Box3>& boxes) {
  grid_.clear();
  Point3 lo{0, 0, 0}, hi{0, 0, 0};
  for (std::size_t i = 0; i < 3; ++i) {
    lo[i] = std::numeric_limits<double>::infinity();
    hi[i] = -lo[i];
    for (std::size_t j = 0; j < 4; ++j)
      lo[i] = std::min(lo[i], nodes_[0].lo[i][j]), hi[i] = std::max(hi[i], nodes_[0].hi[i][j]);
  }
  const Point3 ext = hi - lo;
  const double longest = std::max({ext.x, ext.y, ext.z});
  const double cell = longest / kGridCells;
  // The grid stays off for an empty, overflowed or subnormal extent (1 / cell infinite: the
  // cell indices would be int(NaN)).
  if (!(longest > 0) || !std::isfinite(longest) || !std::isfinite(1.0 / cell)) return;
  grid_origin_ = lo;
  grid_inv_cell_ = 1.0 / cell;
  for (std::size_t i = 0; i < 3; ++i)
    grid_n_[i] = std::clamp(int(std::ceil(ext[i] / cell)), 1, kGridCells);
  grid_words_ = (grid_n_[2] + 63) / 64;
  grid_.assign(std::size_t(grid_n_[0]) * std::size_t(grid_n_[1]) * std::size_t(grid_words_), 0);
  for (const Box3& b : boxes) {
    int c0[3], c1[3];
    for (std::size_t i = 0; i < 3; ++i)
      cell_range(i, b.lo[i] - inflate_, b.hi[i] + inflate_, c0[i], c1[i]);
    for (int x = c0[0]; x <= c1[0]; ++x)
      for (int y = c0[1]; y <= c1[1]; ++y) {
        std::uint64_t* row =
            grid_.data() + std::size_t(x * grid_n_[1] + y) * std::size_t(grid_words_);
        for (int z = c0[2]; z <= c1[2]; ++z) row[z >> 6] |= std::uint64_t(1) << (z & 63);
      }
  }
}

}  // namespace tessera::oracles
