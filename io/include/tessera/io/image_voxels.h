// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Integer voxel types shared by the image readers and writers (NRRD, INR): decoding raw voxel
/// bytes of any integer type and endianness into int32 labels, and encoding labels back.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "tessera/common/mesh_data.h"

namespace tessera::io {

/// Integer voxel type of an image file.
enum class VoxelType { int8, uint8, int16, uint16, int32, uint32, int64, uint64 };

/// Size in bytes of one voxel of type `t`.
std::size_t voxel_size(VoxelType t);
/// Canonical NRRD name of `t` ("int8", "uint16", ...).
const char* voxel_type_name(VoxelType t);

namespace detail {
/// Decodes `count` voxels of type `t` from `bytes` (at least count * voxel_size(t) bytes),
/// swapping bytes when `big_endian` differs from the host. Every value must fit in int32.
/// \throws InvalidInput "where: voxel value V at index I does not fit in an int32 label".
void decode_voxels(std::string_view bytes, VoxelType t, bool big_endian, std::size_t count,
                   std::vector<std::int32_t>& out, const std::string& where);
/// Encodes labels as voxels of type `t` in the given byte order.
/// \throws InvalidInput when a label does not fit in type `t`.
std::string encode_voxels(const std::vector<std::int32_t>& labels, VoxelType t, bool big_endian,
                          const std::string& where);
/// Checks what the writers need of an image: dims > 0, labels.size() == dims product, finite
/// spacing > 0 and finite origin. Throws InvalidInput "where: ..." otherwise.
void check_image(const LabelImage& img, const std::string& where);
/// Reverses the voxel order along axis `a` of an image read with a negative direction `d` along
/// that axis, so that the image keeps its world geometry with a positive spacing:
/// the new origin is the old origin + (n - 1) * d.
void flip_axis(LabelImage& img, int a, double d);
/// Multiplies image dimensions, checking for overflow against `limit`. False on overflow.
bool checked_volume(const std::size_t* dims, int n, std::size_t limit, std::size_t& out);
}  // namespace detail

}  // namespace tessera::io
