// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Object File Format (`.off`, Geomview) triangle surfaces.
/// Read: header `OFF` (also `COFF`, `NOFF`, `CNOFF`, `STOFF`: extra per-vertex columns are
/// skipped), counts on the header line or the next, `#` comments, polygon faces
/// `n i0 ... i(n-1) [colour]` fan-triangulated from i0. Binary OFF and `4OFF`/`nOFF` are rejected.
/// Write: `OFF`, shortest round-trip decimals, `3 a b c` faces. Patches are not stored by OFF.

#include <string>
#include <string_view>

#include "tessera/common/mesh_data.h"

namespace tessera::io {

/// Reads an OFF file into a surface (patches empty).
/// \throws InvalidInput "path:line: ..." on a bad header, a non-number, NaN/inf coordinates, a
///         face with fewer than 3 vertices, an index out of range, a truncated or empty file.
TriangleSurface read_off(const std::string& path);
/// Parses OFF text held in memory; `name` is used in error messages.
TriangleSurface parse_off(std::string_view text, const std::string& name);
/// Writes `s` as OFF. \throws InvalidInput when `s` is inconsistent or the file cannot be written.
void write_off(const std::string& path, const TriangleSurface& s);

}  // namespace tessera::io
