// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// VTK XML unstructured grids (`.vtu`, ParaView), ASCII encoding.
/// Write: Float64 points, Int64 connectivity/offsets, UInt8 types (10 = tetra, 5 = triangle) and
/// one Int32 cell-data array "label": the tet labels for tetrahedra, the patch refs for triangles.
/// Read (only what this writer and other ASCII writers produce): `format="ascii"` DataArrays of
/// points, connectivity, offsets, types and an optional integer cell array "label" (or
/// "medit:ref", "patch"); cells of type 10 and 5 only. Binary/appended/compressed arrays are
/// rejected with a clear error.

#include <string>
#include <string_view>

#include "tessera/common/mesh_data.h"

namespace tessera::io {

/// Which cells of a TetMesh go into a `.vtu` file.
enum class VtuCells {
  automatic,  ///< tetrahedra when there are any, else the triangles
  tets,       ///< tetrahedra only
  triangles,  ///< boundary/interface triangles only
  both        ///< tetrahedra, then triangles, in one grid
};

/// Writes `m` as ASCII `.vtu` with the chosen cells and cell data "label".
/// \throws InvalidInput when `m` is inconsistent or the file cannot be written.
void write_vtu(const std::string& path, const TetMesh& m, VtuCells cells = VtuCells::automatic);
/// Writes a triangle surface as ASCII `.vtu` (cell data "label" = patches, 0 when empty).
void write_vtu(const std::string& path, const TriangleSurface& s);

/// Reads an ASCII `.vtu` file: tetra cells into tets/tet_labels, triangle cells into
/// triangles/triangle_patches (labels 0 when the file has no label array).
/// \throws InvalidInput on a missing or non-ASCII array, a cell type other than 5 or 10, sizes that
///         disagree with NumberOfPoints/NumberOfCells, NaN/inf, an index out of range.
TetMesh read_vtu(const std::string& path);
/// Parses `.vtu` text held in memory; `name` is used in error messages.
TetMesh parse_vtu(std::string_view text, const std::string& name);

}  // namespace tessera::io
