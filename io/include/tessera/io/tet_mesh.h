// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Volume-mesh files by extension (case-insensitive): `.mesh` (Medit), `.vtu` (VTK XML, ASCII),
/// `.msh` (Gmsh 4.1 ASCII), read and written.

#include <string>

#include "tessera/common/mesh_data.h"

namespace tessera::io {

/// Reads a labeled tet mesh, choosing the reader by the file extension.
/// \throws InvalidInput on an unknown extension or any error of the chosen reader.
TetMesh read_tet_mesh(const std::string& path);

/// Writes a labeled tet mesh (tets and boundary triangles), choosing the writer by extension.
/// `.vtu` holds the tetrahedra only (the triangles when there are no tetrahedra); `.mesh` and
/// `.msh` hold both.
/// \throws InvalidInput on an unknown extension, an inconsistent mesh, or a write error.
void write_tet_mesh(const std::string& path, const TetMesh& m);

/// True when `path` has an extension read_tet_mesh knows.
bool is_tet_mesh_file(const std::string& path);

}  // namespace tessera::io
