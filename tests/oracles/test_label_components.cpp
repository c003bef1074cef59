// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "tessera/oracles/label_components.h"

using tessera::LabelImage;
using tessera::oracles::LabelComponents;

namespace {

// Reference: flood fill over face neighbours, components numbered by first voxel.
std::vector<std::uint32_t> flood_components(const LabelImage& im, std::vector<bool>& border) {
  const auto& d = im.dims;
  std::vector<std::uint32_t> comp(im.labels.size(), UINT32_MAX);
  std::uint32_t n = 0;
  std::vector<std::size_t> stack;
  for (std::size_t s = 0; s < im.labels.size(); ++s) {
    if (comp[s] != UINT32_MAX) continue;
    comp[s] = n;
    border.push_back(false);
    stack = {s};
    while (!stack.empty()) {
      const std::size_t x = stack.back();
      stack.pop_back();
      const std::size_t c[3] = {x % d[0], (x / d[0]) % d[1], x / (d[0] * d[1])};
      const std::size_t stride[3] = {1, d[0], d[0] * d[1]};
      for (int ax = 0; ax < 3; ++ax) {
        if (c[ax] == 0 || c[ax] + 1 == d[ax]) border[n] = true;
        if (c[ax] > 0 && im.labels[x - stride[ax]] == im.labels[s] && comp[x - stride[ax]] == UINT32_MAX) {
          comp[x - stride[ax]] = n;
          stack.push_back(x - stride[ax]);
        }
        if (c[ax] + 1 < d[ax] && im.labels[x + stride[ax]] == im.labels[s] && comp[x + stride[ax]] == UINT32_MAX) {
          comp[x + stride[ax]] = n;
          stack.push_back(x + stride[ax]);
        }
      }
    }
    ++n;
  }
  return comp;
}

void check_against_flood_fill(const LabelImage& im) {
  std::vector<bool> border;
  const auto ref = flood_components(im, border);
  const LabelComponents cc(im);
  const auto& comps = cc.components();
  REQUIRE(comps.size() == border.size());
  std::vector<std::size_t> first(comps.size(), SIZE_MAX), runs_seen(comps.size(), 0);
  const auto& d = im.dims;
  for (std::size_t k = 0; k < d[2]; ++k)
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 0; i < d[0]; ++i) {
        const std::size_t s = im.index(i, j, k);
        const std::uint32_t c = cc.component_at(i, j, k);
        // Both number components by first voxel in x-fastest order: the ids agree exactly.
        REQUIRE(c == ref[s]);
        CHECK(comps[c].label == im.labels[s]);
        if (first[c] == SIZE_MAX) first[c] = s;
      }
  for (std::size_t c = 0; c < comps.size(); ++c) {
    CHECK(comps[c].first_voxel == first[c]);
    CHECK(comps[c].border == border[c]);
  }
  // Runs: maximal, in order, covering every row.
  for (std::size_t r = 0; r < d[1] * d[2]; ++r) {
    std::uint32_t x = 0;
    for (std::size_t q = cc.row_begin(r); q < cc.row_begin(r + 1); ++q) {
      const auto& run = cc.runs()[q];
      CHECK(run.i0 == x);
      CHECK(run.i1 > run.i0);
      if (q > cc.row_begin(r)) CHECK(cc.runs()[q - 1].label != run.label);
      ++runs_seen[run.comp];
      x = run.i1;
    }
    CHECK(x == d[0]);
  }
  for (std::size_t c = 0; c < comps.size(); ++c) CHECK(comps[c].runs == runs_seen[c]);
}

}  // namespace

TEST_CASE("label_components: random images agree with a flood fill") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 60; ++trial) {
    LabelImage im;
    im.dims = {1 + rng() % 9, 1 + rng() % 9, 1 + rng() % 9};
    const int nlabels = 1 + int(rng() % 3);
    im.labels.resize(im.dims[0] * im.dims[1] * im.dims[2]);
    // Blobby: copy a neighbour's label most of the time, so that components are not all tiny.
    for (std::size_t s = 0; s < im.labels.size(); ++s)
      im.labels[s] = (s > 0 && rng() % 4 != 0) ? im.labels[s - 1 - (rng() % 2 ? 0 : std::min<std::size_t>(s - 1, im.dims[0] - 1))]
                                              : std::int32_t(rng() % std::uint32_t(nlabels));
    CAPTURE(trial);
    check_against_flood_fill(im);
  }
}

TEST_CASE("label_components: a U-shaped run pattern joined only through a later row") {
  // Two runs of label 1 in row 0 are separate until row 1 connects them; the later union must
  // merge them into one component whose first voxel is the first run's.
  LabelImage im;
  im.dims = {5, 2, 1};
  im.labels = {1, 0, 0, 0, 1,
               1, 1, 1, 1, 1};
  const LabelComponents cc(im);
  REQUIRE(cc.components().size() == 2);
  CHECK(cc.component_at(0, 0, 0) == cc.component_at(4, 0, 0));
  CHECK(cc.components()[0].label == 1);
  CHECK(cc.components()[0].first_voxel == 0);
  CHECK(cc.components()[1].label == 0);
  CHECK(cc.components()[1].first_voxel == 1);
  check_against_flood_fill(im);
}

TEST_CASE("label_components: an enclosed cavity is not on the border") {
  LabelImage im;
  im.dims = {5, 5, 5};
  im.labels.assign(125, 0);
  for (std::size_t k = 1; k < 4; ++k)
    for (std::size_t j = 1; j < 4; ++j)
      for (std::size_t i = 1; i < 4; ++i) im.labels[im.index(i, j, k)] = 2;
  im.labels[im.index(2, 2, 2)] = 0;
  const LabelComponents cc(im);
  REQUIRE(cc.components().size() == 3);
  CHECK(cc.components()[0].border);                     // the outside
  CHECK_FALSE(cc.components()[1].border);               // the shell
  CHECK_FALSE(cc.components()[2].border);               // the cavity
  CHECK(cc.component_at(2, 2, 2) == 2);
  CHECK(cc.components()[2].first_voxel == im.index(2, 2, 2));
  check_against_flood_fill(im);
}
