// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Wavefront OBJ (`.obj`) triangle surfaces.
/// Read: `v x y z [w|r g b]` lines (extra columns ignored) and `f` lines whose corners are
/// `i`, `i/t`, `i//n` or `i/t/n`; 1-based indices, negative ones relative to the vertices read so
/// far (-1 = last); polygons fan-triangulated from their first corner. Every other statement
/// (`vt vn g o s usemtl mtllib l p ...`) and `#` comments are ignored; `\` line continuations are
/// not supported. The whole file is read at once and numbers parsed with std::from_chars.
/// Write: `v` and `f a b c` lines (shortest round-trip decimals). Patches are not stored by OBJ.

#include <string>
#include <string_view>

#include "tessera/common/mesh_data.h"

namespace tessera::io {

/// Reads an OBJ file into a surface (patches empty).
/// \throws InvalidInput "path:line: ..." on a non-number, NaN/inf coordinates, a face with fewer
///         than 3 corners, an index 0 or out of range, an empty file (no vertices or no faces).
TriangleSurface read_obj(const std::string& path);
/// Parses OBJ text held in memory; `name` is used in error messages.
TriangleSurface parse_obj(std::string_view text, const std::string& name);
/// Writes `s` as OBJ. \throws InvalidInput when `s` is inconsistent or the file cannot be written.
void write_obj(const std::string& path, const TriangleSurface& s);

}  // namespace tessera::io
