// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Medit / INRIA `.mesh` ASCII files (MeshVersionFormatted 1 or 2, Dimension 3), the format of
/// CGAL's output_to_medit and of the Mmg tools.
/// Read: `Vertices` (x y z ref; the vertex refs are dropped), `Triangles` (a b c ref -> triangle,
/// patch), `Tetrahedra` (a b c d ref -> tet, label); 1-based indices; `#` comments; keywords are
/// case-insensitive; the sections Edges, Corners, Ridges, RequiredVertices, RequiredEdges,
/// RequiredTriangles, Quadrilaterals, Prisms, Hexahedra, Normals, Tangents, NormalAtVertices and
/// TangentAtVertices are parsed and skipped; any other keyword is an error. Binary `.meshb` is not
/// supported.
/// Write: MeshVersionFormatted 2, shortest round-trip decimals, vertex refs 0.

#include <string>
#include <string_view>

#include "tessera/common/mesh_data.h"

namespace tessera::io {

/// Reads a Medit `.mesh` file.
/// \throws InvalidInput "path:line: ..." on an unknown keyword, a non-number, NaN/inf, an index out
///         of range, a truncated section, Dimension other than 3, or an empty file.
TetMesh read_medit(const std::string& path);
/// Parses Medit text held in memory; `name` is used in error messages.
TetMesh parse_medit(std::string_view text, const std::string& name);
/// Writes `m` as a Medit `.mesh` file (triangles with their patch refs, tets with their labels).
/// \throws InvalidInput when `m` is inconsistent or the file cannot be written.
void write_medit(const std::string& path, const TetMesh& m);

}  // namespace tessera::io
