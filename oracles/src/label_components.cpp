// SPDX-License-Identifier: MIT
#include "tessera/oracles/label_components.h"

#include <algorithm>

#include "tessera/common/error.h"

namespace tessera::oracles {

namespace {

std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  std::uint32_t r = x;
  while (parent[r] != r) r = parent[r];
  while (parent[x] != r) {  // path compression
    const std::uint32_t next = parent[x];
    parent[x] = r;
    x = next;
  }
  return r;
}

}  // namespace

LabelComponents::LabelComponents(const LabelImage& image) : dims_(image.dims) {
  const std::size_t d0 = dims_[0], d1 = dims_[1], d2 = dims_[2];
  TESSERA_ASSERT(d0 > 0 && d1 > 0 && d2 > 0 && d0 < (std::size_t(1) << 32));
  TESSERA_ASSERT(image.labels.size() == d0 * d1 * d2);
  const std::size_t rows = d1 * d2;
  row_begin_.resize(rows + 1);
  runs_.reserve(rows * 2);
  std::vector<std::uint32_t> parent;
  parent.reserve(rows * 2);
  // Joins the overlapping equal-label runs of rows r and q (q scanned before r).
  auto join = [&](std::size_t r, std::size_t q) {
    std::size_t a = row_begin_[r], b = row_begin_[q];
    const std::size_t ae = runs_.size(), be = row_begin_[q + 1];
    while (a < ae && b < be) {
      const LabelRun &ra = runs_[a], &rb = runs_[b];
      if (ra.label == rb.label && ra.i0 < rb.i1 && rb.i0 < ra.i1) {
        const std::uint32_t x = find_root(parent, std::uint32_t(a)), y = find_root(parent, std::uint32_t(b));
        // The smaller run index is the root: the root is the component's first run.
        if (x < y) parent[y] = x;
        else if (y < x) parent[x] = y;
      }
      if (ra.i1 <= rb.i1) ++a; else ++b;
    }
  };
  for (std::size_t k = 0; k < d2; ++k)
    for (std::size_t j = 0; j < d1; ++j) {
      const std::size_t r = j + d1 * k;
      row_begin_[r] = runs_.size();
      const std::int32_t* v = image.labels.data() + d0 * r;
      for (std::size_t i = 0; i < d0;) {
        const std::int32_t l = v[i];
        std::size_t e = i + 1;
        while (e < d0 && v[e] == l) ++e;
        if (runs_.size() >= std::size_t(UINT32_MAX))
          throw InvalidInput("image: more than 4294967294 label runs");
        parent.push_back(std::uint32_t(runs_.size()));
        runs_.push_back({std::uint32_t(i), std::uint32_t(e), l, 0});
        i = e;
      }
      if (j > 0) join(r, r - 1);
      if (k > 0) join(r, r - d1);
    }
  row_begin_[rows] = runs_.size();
  // Second scan: roots (first runs) number the components in scan order.
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t j = r % d1, k = r / d1;
    const bool row_border = j == 0 || j + 1 == d1 || k == 0 || k + 1 == d2;
    for (std::size_t x = row_begin_[r]; x < row_begin_[r + 1]; ++x) {
      LabelRun& run = runs_[x];
      const std::uint32_t root = find_root(parent, std::uint32_t(x));
      if (root == x) {
        run.comp = std::uint32_t(components_.size());
        components_.push_back({run.label, false, d0 * r + run.i0, 0});
      } else {
        run.comp = runs_[root].comp;  // root < x: already numbered
      }
      Component& c = components_[run.comp];
      ++c.runs;
      c.border = c.border || row_border || run.i0 == 0 || run.i1 == d0;
    }
  }
}

std::uint32_t LabelComponents::component_at(std::size_t i, std::size_t j, std::size_t k) const {
  const std::size_t r = j + dims_[1] * k;
  const auto first = runs_.begin() + std::ptrdiff_t(row_begin_[r]),
             last = runs_.begin() + std::ptrdiff_t(row_begin_[r + 1]);
  // The last run starting at or before i.
  const auto it = std::upper_bound(first, last, i, [](std::size_t x, const LabelRun& run) { return x < run.i0; });
  TESSERA_ASSERT(it != first);
  return (it - 1)->comp;
}

}  // namespace tessera::oracles
