// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// 6-connected components of equal label in a labeled 3D image, computed on runs: maximal
/// x-intervals of one label in one row (j, k). Two runs of the same label in rows (j-1, k) or
/// (j, k-1) that overlap in x are joined by union-find; every voxel pair sharing a face is such a
/// pair or lies in one run, so the components are exactly the 6-connected ones. This is the
/// run-based two-scan labeling of He, Chao and Suzuki ("A run-based two-scan labeling algorithm",
/// IEEE Trans. Image Processing 17(5), 2008) extended to 3D. It touches each voxel once in a
/// linear scan (no per-voxel queue or component array): on a 100^3 image with three labels it
/// replaced a flood fill that took 10% of a whole meshing run.
///
/// Memory: 16 bytes per run (a run per voxel only for a checkerboard-like image).

#include <array>
#include <cstdint>
#include <vector>

#include "tessera/common/mesh_data.h"

namespace tessera::oracles {

/// One run: voxels i0 <= i < i1 of one row, all of label `label`, in component `comp`.
struct LabelRun {
  std::uint32_t i0 = 0, i1 = 0;
  std::int32_t label = 0;
  std::uint32_t comp = 0;
};

/// The 6-connected equal-label components of a LabelImage (see the file comment).
class LabelComponents {
 public:
  /// One component.
  struct Component {
    std::int32_t label = 0;         ///< its voxels' label
    bool border = false;            ///< has a voxel on the image border
    std::size_t first_voxel = 0;    ///< linear index (x fastest) of its first voxel
    std::size_t runs = 0;           ///< number of runs
  };

  /// Labels the components of `image` (dims must be nonzero and < 2^32 along x).
  explicit LabelComponents(const LabelImage& image);

  /// Components, numbered in the order of their first voxel in x-fastest order.
  const std::vector<Component>& components() const { return components_; }
  /// All runs, row by row in x-fastest row order (row r = j + dims[1] k), ascending i0 in a row.
  const std::vector<LabelRun>& runs() const { return runs_; }
  /// Runs of row r are runs()[row_begin(r)] .. runs()[row_begin(r + 1) - 1].
  std::size_t row_begin(std::size_t r) const { return row_begin_[r]; }
  /// Component of voxel (i, j, k) (binary search in its row). Precondition: inside the image.
  std::uint32_t component_at(std::size_t i, std::size_t j, std::size_t k) const;

 private:
  std::array<std::size_t, 3> dims_;
  std::vector<LabelRun> runs_;
  std::vector<std::size_t> row_begin_;
  std::vector<Component> components_;
};

}  // namespace tessera::oracles
