// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Stanford PLY (`.ply`) triangle surfaces: `ascii 1.0`, `binary_little_endian 1.0` and
/// `binary_big_endian 1.0`.
/// Read: element `vertex` with scalar properties x, y, z of any numeric type (other vertex
/// properties skipped); element `face` with a list property `vertex_indices` (or `vertex_index`)
/// of any integer count and index types (polygons fan-triangulated), and an optional integer
/// scalar `patch` (read into TriangleSurface::patches); every other element and property is
/// parsed and skipped. Type names: char/int8, uchar/uint8, short/int16, ushort/uint16, int/int32,
/// uint/uint32, float/float32, double/float64. `comment` and `obj_info` lines are ignored.
/// Write: double x y z, `list uchar int vertex_indices`, and `int patch` when patches are set.

#include <string>
#include <string_view>

#include "tessera/common/mesh_data.h"

namespace tessera::io {

/// Storage format of a PLY file.
enum class PlyFormat { ascii, binary_little_endian, binary_big_endian };

/// Reads a PLY file into a surface.
/// \throws InvalidInput on a bad header (with its line), a truncated binary body ("truncated
///         binary PLY: ..."), a non-number in an ASCII body, NaN/inf coordinates, an index out of
///         range, a face with fewer than 3 vertices, no vertex/face element, or an empty file.
TriangleSurface read_ply(const std::string& path);
/// Parses PLY bytes held in memory; `name` is used in error messages.
TriangleSurface parse_ply(std::string_view data, const std::string& name);
/// Writes `s` as PLY in `format` (default binary little endian).
/// \throws InvalidInput when `s` is inconsistent or the file cannot be written.
void write_ply(const std::string& path, const TriangleSurface& s,
               PlyFormat format = PlyFormat::binary_little_endian);

}  // namespace tessera::io
