// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Gmsh MSH 4.1 ASCII (`.msh`) meshes.
/// Write: $MeshFormat 4.1 0 8, $PhysicalNames, $Entities, $Nodes, $Elements. One surface entity
/// per distinct triangle patch and one volume entity per distinct tet label (entity tags 1..k in
/// increasing value order), each carrying one physical group. The physical tag is the value itself
/// when every value of that dimension is >= 1; otherwise the values are shifted to start at 1.
/// Either way the physical name is "patch=<value>" (dim 2) or "label=<value>" (dim 3), so the
/// reader recovers the exact value. All nodes sit in one block of the first volume entity (the
/// first surface entity when there are no tets). Elements: type 2 (3-node triangle) and type 4
/// (4-node tetrahedron), node order as given.
/// Read: MSH 4.1 ASCII: nodes (also parametric blocks), triangles and tets (other element types
/// are skipped), patch/label = the value in a "patch=<v>"/"label=<v>" physical name, else the
/// entity's first physical tag, else the entity tag. MSH 2.x, binary MSH and partitioned files
/// are rejected with a clear error.

#include <string>
#include <string_view>

#include "tessera/common/mesh_data.h"

namespace tessera::io {

/// Writes `m` as Gmsh MSH 4.1 ASCII.
/// \throws InvalidInput when `m` is inconsistent or has no element, or the file cannot be written.
void write_gmsh(const std::string& path, const TetMesh& m);

/// Reads a Gmsh MSH 4.1 ASCII file (triangles and tetrahedra).
/// \throws InvalidInput "path:line: ..." on an unsupported version/encoding, a truncated section,
///         a non-number, NaN/inf, an unknown node tag, an unknown element type, or an empty file.
TetMesh read_gmsh(const std::string& path);
/// Parses MSH 4.1 text held in memory; `name` is used in error messages.
TetMesh parse_gmsh(std::string_view text, const std::string& name);

}  // namespace tessera::io
