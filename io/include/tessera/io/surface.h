// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Triangle-surface files by extension (case-insensitive): `.off`, `.obj`, `.stl`, `.ply` read
/// and written; `.vtu` written (and read: its triangle cells); `.mesh` and `.msh` written as
/// triangles-only volume-mesh files (and read: their triangles).

#include <string>

#include "tessera/common/mesh_data.h"
#include "tessera/io/ply.h"

namespace tessera::io {

/// Format choices of write_surface for formats that have variants.
struct SurfaceWriteOptions {
  PlyFormat ply = PlyFormat::binary_little_endian;  ///< PLY storage
  bool stl_binary = true;                            ///< binary (float32) or ASCII STL
};

/// Reads a triangle surface, choosing the reader by the file extension.
/// \throws InvalidInput on an unknown extension or any error of the chosen reader.
TriangleSurface read_surface(const std::string& path);

/// Writes a triangle surface, choosing the writer by the file extension.
/// \throws InvalidInput on an unknown extension, an inconsistent surface, or a write error.
void write_surface(const std::string& path, const TriangleSurface& s, const SurfaceWriteOptions& options = {});

/// True when `path` has an extension read_surface knows.
bool is_surface_file(const std::string& path);

}  // namespace tessera::io
