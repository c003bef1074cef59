// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// NRRD (`.nrrd`, `.nhdr`: Teem's "nearly raw raster data") labeled 3D images into LabelImage.
/// Read: magic NRRD0001..NRRD0005; `dimension: 3`; `sizes`; `type` any integer type (int8 ...
/// uint64 under every Teem spelling; every value must fit in int32, float/double are rejected);
/// `endian: little|big` (little when absent); `encoding: raw | gzip (gz) | ascii (text, txt)`;
/// `spacings` and/or `space directions` (axis-aligned only: each direction must be a multiple of
/// its own axis; a negative direction flips that axis so the stored spacing is positive; rotated
/// or permuted directions are rejected); `space origin` (centre of the first voxel); `space` and
/// `space dimension` (must be 3); `data file` (detached data, relative to the header's folder;
/// LIST and multi-file forms rejected); `line skip` and `byte skip` (-1 = data at the end, raw
/// only). Other fields (kinds, centers, units, content, key:=value) are ignored. Data longer than
/// the header says is ignored; shorter throws "header/data size mismatch".
/// Write: raw or gzip, any integer voxel type, either byte order, attached or detached
/// (`.nhdr` + data file), geometry as `space directions` + `space origin` or as `spacings`.

#include <string>
#include <string_view>

#include "tessera/common/mesh_data.h"
#include "tessera/io/image_voxels.h"

namespace tessera::io {

/// Reads a NRRD image (attached `.nrrd` or detached `.nhdr`).
/// \throws InvalidInput "path: ..." on a bad magic or header line, an unsupported type, encoding
///         or geometry, a data file that is missing or shorter than the header says ("header/data
///         size mismatch"), corrupt gzip data, a voxel value outside int32, or an empty file.
LabelImage read_nrrd(const std::string& path);
/// Parses NRRD bytes held in memory; `name` is used in messages and a detached `data file` is
/// looked up relative to `dir` (a folder path ending with '/', or "" for the current folder).
LabelImage parse_nrrd(std::string_view data, const std::string& name, const std::string& dir);

/// How write_nrrd stores an image.
struct NrrdWriteOptions {
  VoxelType type = VoxelType::int32;  ///< voxel type (labels must fit in it)
  bool gzip = false;                  ///< encoding gzip instead of raw
  bool big_endian = false;            ///< byte order of multi-byte voxels
  bool space_directions = true;       ///< `space directions`+`space origin`; false: `spacings` (origin dropped)
  bool detached = false;              ///< header at `path`, data in `path` + ".raw" (".raw.gz")
};

/// Writes `img` as NRRD.
/// \throws InvalidInput when the image is inconsistent (labels size, spacing <= 0), a label does
///         not fit the voxel type, or a file cannot be written.
void write_nrrd(const std::string& path, const LabelImage& img, const NrrdWriteOptions& options = {});

}  // namespace tessera::io
