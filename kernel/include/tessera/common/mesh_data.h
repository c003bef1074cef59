// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Plain in-memory mesh and image structs shared by the layers (design guide: io/ works on plain
/// structs, never on refiner internals). They live in the lowest layer so that oracles, refiners,
/// optimizers and io can all exchange them without crossing a layer the wrong way.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tessera/kernel/point.h"

namespace tessera {

/// A triangle surface (soup or mesh): vertices, triangles as vertex-index triples, and an
/// optional surface-patch index per triangle (empty = all patch 0). Triangles are oriented
/// counter-clockwise seen from outside when the surface is closed and oriented.
struct TriangleSurface {
  std::vector<Point3> vertices;                  ///< #V points
  std::vector<std::array<Index, 3>> triangles;   ///< #F triangles (indices into vertices)
  std::vector<int> patches;                      ///< #F patch indices, or empty
};

/// A labeled tetrahedral mesh with its boundary triangles (Medit/VTK/Gmsh exchange struct).
struct TetMesh {
  std::vector<Point3> vertices;                  ///< #V points
  std::vector<std::array<Index, 4>> tets;        ///< #T tetrahedra, positively oriented
  std::vector<int> tet_labels;                   ///< #T subdomain labels (> 0)
  std::vector<std::array<Index, 3>> triangles;   ///< #B boundary/interface triangles
  std::vector<int> triangle_patches;             ///< #B surface-patch refs (same size as triangles)
};

/// A labeled 3D image: voxel (i,j,k) has centre origin + (i*sx, j*sy, k*sz); label 0 is outside.
struct LabelImage {
  std::array<std::size_t, 3> dims{0, 0, 0};      ///< voxels along x, y, z
  std::array<double, 3> spacing{1, 1, 1};        ///< voxel size along x, y, z (> 0)
  std::array<double, 3> origin{0, 0, 0};         ///< centre of voxel (0,0,0)
  std::vector<std::int32_t> labels;              ///< dims[0]*dims[1]*dims[2] labels, x fastest

  /// Linear index of voxel (i, j, k), x fastest.
  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const {
    return i + dims[0] * (j + dims[1] * k);
  }
  /// Label of voxel (i, j, k). Precondition: inside dims.
  std::int32_t at(std::size_t i, std::size_t j, std::size_t k) const { return labels[index(i, j, k)]; }
};

}  // namespace tessera
