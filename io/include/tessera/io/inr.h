// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// INRIMAGE-4 (`.inr`, `.inr.gz`) labeled 3D images into LabelImage (the image format of CGAL's
/// Mesh_3 examples).
/// The header is `#INRIMAGE-4#{` and `KEY=VALUE` lines padded with newlines to a multiple of
/// 256 bytes, closed by `##}` and a newline; the voxels follow, x fastest.
/// Read fields: XDIM, YDIM, ZDIM (> 0), VDIM (must be 1), TYPE (`unsigned fixed` or `signed
/// fixed`; `float` is rejected), PIXSIZE (`8|16|32|64 bits`), CPU (`decm`, `alpha`, `pc`: little
/// endian; `sun`, `sgi`: big endian), VX VY VZ (voxel size, default 1), origin from XO YO ZO or
/// TX TY TZ (world coordinates of voxel (0,0,0), default 0; TX.. win when both are present).
/// SCALE and `#` comment lines are ignored. `.inr.gz` (or any gzip-compressed INR) is inflated
/// first, detected by its magic bytes.
/// Write: the same fields (XO YO ZO for a non-zero origin), optionally gzip-compressed.

#include <string>
#include <string_view>

#include "tessera/common/mesh_data.h"
#include "tessera/io/image_voxels.h"

namespace tessera::io {

/// Reads an INR image (gzip-compressed or not).
/// \throws InvalidInput "path: ..." on a bad magic, a header without its end mark, a missing or bad
///         field, VDIM != 1, a float type, data shorter than the header says ("header/data size
///         mismatch"), corrupt gzip data, a value outside int32, or an empty file.
LabelImage read_inr(const std::string& path);
/// Parses INR bytes (gzip-compressed or not) held in memory; `name` is used in error messages.
LabelImage parse_inr(std::string_view data, const std::string& name);

/// How write_inr stores an image.
struct InrWriteOptions {
  VoxelType type = VoxelType::uint8;  ///< voxel type (labels must fit in it)
  bool gzip = false;                  ///< gzip the whole file (name it `.inr.gz`)
  bool big_endian = false;            ///< CPU=sun instead of CPU=decm
};

/// Writes `img` as INR.
/// \throws InvalidInput when the image is inconsistent, a label does not fit the voxel type, or
///         the file cannot be written.
void write_inr(const std::string& path, const LabelImage& img, const InrWriteOptions& options = {});

}  // namespace tessera::io
