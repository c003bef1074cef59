// SPDX-License-Identifier: MIT
#include "tessera/io/image_voxels.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "tessera/common/error.h"
#include "tessera/io/io_util.h"

namespace tessera::io {

std::size_t voxel_size(VoxelType t) {
  switch (t) {
    case VoxelType::int8: case VoxelType::uint8: return 1;
    case VoxelType::int16: case VoxelType::uint16: return 2;
    case VoxelType::int32: case VoxelType::uint32: return 4;
    case VoxelType::int64: case VoxelType::uint64: return 8;
  }
  return 1;
}

const char* voxel_type_name(VoxelType t) {
  switch (t) {
    case VoxelType::int8: return "int8";
    case VoxelType::uint8: return "uint8";
    case VoxelType::int16: return "int16";
    case VoxelType::uint16: return "uint16";
    case VoxelType::int32: return "int32";
    case VoxelType::uint32: return "uint32";
    case VoxelType::int64: return "int64";
    case VoxelType::uint64: return "uint64";
  }
  return "?";
}

namespace detail {

namespace {
template <class T>
void decode(const char* p, bool swap, std::size_t count, std::int32_t* out, const std::string& where) {
  for (std::size_t i = 0; i < count; ++i, p += sizeof(T)) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, p, sizeof(T));
    if (swap) std::reverse(b, b + sizeof(T));
    T v;
    std::memcpy(&v, b, sizeof(T));
    if constexpr (sizeof(T) >= 4) {
      if (v > static_cast<T>(std::numeric_limits<std::int32_t>::max()) ||
          (std::numeric_limits<T>::is_signed &&
           static_cast<std::int64_t>(v) < std::numeric_limits<std::int32_t>::min()))
        fail(where, "voxel value " + std::to_string(v) + " at index " + std::to_string(i) +
                        " does not fit in an int32 label");
    }
    out[i] = static_cast<std::int32_t>(v);
  }
}

template <class T>
void encode(const std::vector<std::int32_t>& labels, bool swap, std::string& out, const std::string& where) {
  out.resize(labels.size() * sizeof(T));
  char* p = out.data();
  for (std::size_t i = 0; i < labels.size(); ++i, p += sizeof(T)) {
    const std::int64_t v = labels[i];
    if (v < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
        (sizeof(T) < 8 && v > static_cast<std::int64_t>(std::numeric_limits<T>::max())))
      fail(where, "label " + std::to_string(v) + " at index " + std::to_string(i) + " does not fit the voxel type");
    T t = static_cast<T>(v);
    unsigned char b[sizeof(T)];
    std::memcpy(b, &t, sizeof(T));
    if (swap) std::reverse(b, b + sizeof(T));
    std::memcpy(p, b, sizeof(T));
  }
}
}  // namespace

void decode_voxels(std::string_view bytes, VoxelType t, bool big_endian, std::size_t count,
                   std::vector<std::int32_t>& out, const std::string& where) {
  TESSERA_ASSERT(bytes.size() / voxel_size(t) >= count);
  out.resize(count);
  const bool swap = big_endian == host_is_little_endian();
  const char* p = bytes.data();
  switch (t) {
    case VoxelType::int8: decode<std::int8_t>(p, swap, count, out.data(), where); break;
    case VoxelType::uint8: decode<std::uint8_t>(p, swap, count, out.data(), where); break;
    case VoxelType::int16: decode<std::int16_t>(p, swap, count, out.data(), where); break;
    case VoxelType::uint16: decode<std::uint16_t>(p, swap, count, out.data(), where); break;
    case VoxelType::int32: decode<std::int32_t>(p, swap, count, out.data(), where); break;
    case VoxelType::uint32: decode<std::uint32_t>(p, swap, count, out.data(), where); break;
    case VoxelType::int64: decode<std::int64_t>(p, swap, count, out.data(), where); break;
    case VoxelType::uint64: decode<std::uint64_t>(p, swap, count, out.data(), where); break;
  }
}

std::string encode_voxels(const std::vector<std::int32_t>& labels, VoxelType t, bool big_endian,
                          const std::string& where) {
  std::string out;
  const bool swap = big_endian == host_is_little_endian();
  switch (t) {
    case VoxelType::int8: encode<std::int8_t>(labels, swap, out, where); break;
    case VoxelType::uint8: encode<std::uint8_t>(labels, swap, out, where); break;
    case VoxelType::int16: encode<std::int16_t>(labels, swap, out, where); break;
    case VoxelType::uint16: encode<std::uint16_t>(labels, swap, out, where); break;
    case VoxelType::int32: encode<std::int32_t>(labels, swap, out, where); break;
    case VoxelType::uint32: encode<std::uint32_t>(labels, swap, out, where); break;
    case VoxelType::int64: encode<std::int64_t>(labels, swap, out, where); break;
    case VoxelType::uint64: encode<std::uint64_t>(labels, swap, out, where); break;
  }
  return out;
}

void check_image(const LabelImage& img, const std::string& where) {
  std::size_t n = 0;
  if (img.dims[0] == 0 || img.dims[1] == 0 || img.dims[2] == 0) fail(where, "image has a zero dimension");
  if (!checked_volume(img.dims.data(), 3, std::numeric_limits<std::size_t>::max() / 8, n) || n != img.labels.size())
    fail(where, "image labels size does not match its dimensions");
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(img.spacing[a]) || img.spacing[a] <= 0) fail(where, "image spacing must be finite and > 0");
    if (!std::isfinite(img.origin[a])) fail(where, "image origin must be finite");
  }
}

void flip_axis(LabelImage& img, int a, double d) {
  const std::size_t nx = img.dims[0], ny = img.dims[1], nz = img.dims[2];
  const std::size_t n[3] = {nx, ny, nz};
  for (std::size_t k = 0; k < (a == 2 ? nz / 2 : nz); ++k)
    for (std::size_t j = 0; j < (a == 1 ? ny / 2 : ny); ++j)
      for (std::size_t i = 0; i < (a == 0 ? nx / 2 : nx); ++i) {
        std::size_t i2 = a == 0 ? nx - 1 - i : i, j2 = a == 1 ? ny - 1 - j : j, k2 = a == 2 ? nz - 1 - k : k;
        std::swap(img.labels[img.index(i, j, k)], img.labels[img.index(i2, j2, k2)]);
      }
  img.origin[a] += static_cast<double>(n[a] - 1) * d;
  img.spacing[a] = -d;
}

bool checked_volume(const std::size_t* dims, int n, std::size_t limit, std::size_t& out) {
  std::size_t v = 1;
  for (int i = 0; i < n; ++i) {
    if (dims[i] != 0 && v > limit / dims[i]) return false;
    v *= dims[i];
  }
  out = v;
  return v <= limit;
}

}  // namespace detail
}  // namespace tessera::io
