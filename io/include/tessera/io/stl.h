// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// STL (`.stl`) triangle soups, ASCII and binary, welded into an indexed surface.
/// Read: binary when the size is exactly 84 + 50 * (triangle count at byte 80), or when the file
/// does not start with `solid`, or holds a NUL byte; ASCII otherwise (`solid` ... `facet normal`
/// ... `outer loop`, three `vertex x y z`, `endloop`, `endfacet` ... `endsolid`, several solids
/// allowed, keywords case-insensitive).
/// Vertices are welded exactly: two corners are one vertex iff their coordinates compare equal
/// (so -0 and +0 weld). Normals and the binary attribute word are ignored. Patches are empty.
/// Write: binary (float32, normals from the double cross product) or ASCII (shortest round-trip
/// decimals, so ASCII round trips are exact; binary ones are exact for float-representable data).

#include <string>
#include <string_view>

#include "tessera/common/mesh_data.h"

namespace tessera::io {

/// Reads an STL file (ASCII or binary, detected) into a welded surface.
/// \throws InvalidInput on a truncated binary file ("truncated binary STL: header says N
///         triangles ..."), a bad ASCII keyword or number (with its line), NaN/inf coordinates,
///         an empty file or one without triangles.
TriangleSurface read_stl(const std::string& path);
/// Parses STL bytes held in memory; `name` is used in error messages.
TriangleSurface parse_stl(std::string_view data, const std::string& name);
/// Writes `s` as STL, binary by default. \throws InvalidInput when `s` is inconsistent or the file
/// cannot be written.
void write_stl(const std::string& path, const TriangleSurface& s, bool binary = true);

}  // namespace tessera::io
