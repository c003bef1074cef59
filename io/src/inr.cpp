// SPDX-License-Identifier: MIT
#include "tessera/io/inr.h"

#include <cmath>
#include <limits>
#include <map>

#include "tessera/common/error.h"
#include "tessera/io/io_util.h"

namespace tessera::io {

using detail::fail;

namespace {
constexpr std::string_view kMagic = "#INRIMAGE-4#{";
constexpr std::string_view kEnd = "##}\n";
}  // namespace

LabelImage read_inr(const std::string& path) { return parse_inr(detail::read_file(path), path); }

LabelImage parse_inr(std::string_view raw, const std::string& path) {
  if (raw.empty()) fail(path, "empty file");
  // A gzip file is inflated twice: a peek at the header, then exactly the header and the voxels
  // it announces. Inflating it whole made 4 MB of gzip (a 16^3 image and 4 GiB of trailing
  // zeros) take 8 GiB of memory.
  const bool gz = detail::is_gzip(raw);
  constexpr std::size_t kMaxHeader = std::size_t(1) << 20;
  std::string inflated;
  if (gz) inflated = detail::gunzip(raw, kMaxHeader, path, false);
  std::string_view file = gz ? std::string_view(inflated) : raw;
  if (file.size() < kMagic.size() || file.substr(0, kMagic.size()) != kMagic)
    fail(path, "bad magic: not an INRIMAGE-4 file");
  // The header is a whole number of 256-byte blocks ending with "##}\n".
  std::size_t header_end = 0;
  for (std::size_t block = 256; block <= file.size(); block += 256)
    if (file.substr(block - kEnd.size(), kEnd.size()) == kEnd) {
      header_end = block;
      break;
    }
  if (header_end == 0) {
    if (file.find("##}") != std::string_view::npos)
      fail(path, "bad header: the end mark '##}' is not at the end of a 256-byte block");
    fail(path, "truncated file: header has no end mark '##}'");
  }
  std::map<std::string, std::string> fields;
  detail::LineReader lines(file.substr(0, header_end - kEnd.size()));
  std::string_view line;
  lines.next(line);  // magic
  while (lines.next(line)) {
    line = detail::trim(line);
    if (line.empty() || line[0] == '#') continue;
    std::size_t eq = line.find('=');
    if (eq == std::string_view::npos)
      fail(path, lines.line_number(), "bad header line '" + std::string(line.substr(0, 60)) + "'");
    fields[detail::to_lower(detail::trim(line.substr(0, eq)))] = std::string(detail::trim(line.substr(eq + 1)));
  }
  auto get_int = [&](const char* key, std::int64_t dflt, bool required) {
    auto it = fields.find(key);
    if (it == fields.end()) {
      if (required) fail(path, std::string("bad header: missing ") + key);
      return dflt;
    }
    std::int64_t v;
    if (!detail::parse_int64(it->second, v)) fail(path, std::string("bad header: bad ") + key + " '" + it->second + "'");
    return v;
  };
  auto get_double = [&](const char* key, double dflt) {
    auto it = fields.find(key);
    if (it == fields.end()) return dflt;
    double v;
    if (!detail::parse_double(it->second, v) || !std::isfinite(v))
      fail(path, std::string("bad header: bad ") + key + " '" + it->second + "'");
    return v;
  };
  LabelImage img;
  const char* dim_keys[3] = {"xdim", "ydim", "zdim"};
  for (int a = 0; a < 3; ++a) {
    std::int64_t d = get_int(dim_keys[a], 1, true);
    if (d <= 0) fail(path, std::string("bad header: ") + dim_keys[a] + " must be > 0");
    img.dims[a] = static_cast<std::size_t>(d);
  }
  if (get_int("vdim", 1, false) != 1) fail(path, "unsupported VDIM (only scalar images, VDIM=1)");
  const std::string type = detail::to_lower(fields.count("type") ? fields["type"] : "");
  bool is_signed;
  if (type == "unsigned fixed") is_signed = false;
  else if (type == "signed fixed") is_signed = true;
  else if (type.find("float") != std::string::npos)
    fail(path, "unsupported voxel type '" + type + "' (labels must be integers)");
  else
    fail(path, "unsupported voxel type '" + type + "'");
  std::int64_t bits = 8;
  {
    auto it = fields.find("pixsize");
    if (it == fields.end()) fail(path, "bad header: missing PIXSIZE");
    std::vector<std::string_view> tok;
    detail::split(it->second, tok);
    if (tok.empty() || !detail::parse_int64(tok[0], bits) || (tok.size() > 1 && tok[1] != "bits"))
      fail(path, "bad header: bad PIXSIZE '" + it->second + "'");
  }
  VoxelType vt;
  switch (bits) {
    case 8: vt = is_signed ? VoxelType::int8 : VoxelType::uint8; break;
    case 16: vt = is_signed ? VoxelType::int16 : VoxelType::uint16; break;
    case 32: vt = is_signed ? VoxelType::int32 : VoxelType::uint32; break;
    case 64: vt = is_signed ? VoxelType::int64 : VoxelType::uint64; break;
    default: fail(path, "unsupported voxel type: PIXSIZE " + std::to_string(bits) + " bits");
  }
  bool big = false;
  if (auto it = fields.find("cpu"); it != fields.end()) {
    std::string cpu = detail::to_lower(it->second);
    if (cpu == "decm" || cpu == "alpha" || cpu == "pc") big = false;
    else if (cpu == "sun" || cpu == "sgi") big = true;
    else fail(path, "bad header: unknown CPU '" + it->second + "'");
  }
  img.spacing = {get_double("vx", 1), get_double("vy", 1), get_double("vz", 1)};
  for (double s : img.spacing)
    if (s <= 0) fail(path, "bad header: voxel size VX/VY/VZ must be > 0");
  img.origin = {get_double("xo", 0), get_double("yo", 0), get_double("zo", 0)};
  if (fields.count("tx") || fields.count("ty") || fields.count("tz"))
    img.origin = {get_double("tx", 0), get_double("ty", 0), get_double("tz", 0)};
  std::size_t count = 0;
  if (!detail::checked_volume(img.dims.data(), 3, std::numeric_limits<std::size_t>::max() / 8, count))
    fail(path, "image sizes overflow");
  const std::size_t bytes = count * voxel_size(vt);
  if (gz) {
    if (bytes > std::numeric_limits<std::size_t>::max() - header_end) fail(path, "image sizes overflow");
    inflated = detail::gunzip(raw, header_end + bytes, path);
    file = inflated;
  }
  std::string_view data = file.substr(header_end);
  if (data.size() < bytes)
    fail(path, "header/data size mismatch: header says " + std::to_string(bytes) + " bytes of voxels, file has " +
                   std::to_string(data.size()));
  detail::decode_voxels(data, vt, big, count, img.labels, path);
  return img;
}

void write_inr(const std::string& path, const LabelImage& img, const InrWriteOptions& o) {
  detail::check_image(img, path);
  std::string body = detail::encode_voxels(img.labels, o.type, o.big_endian, path);
  const bool is_signed = o.type == VoxelType::int8 || o.type == VoxelType::int16 || o.type == VoxelType::int32 ||
                         o.type == VoxelType::int64;
  std::string h(kMagic);
  h += '\n';
  const char* keys[3] = {"XDIM=", "YDIM=", "ZDIM="};
  for (int a = 0; a < 3; ++a) h += keys[a], detail::append_int(h, static_cast<std::int64_t>(img.dims[a])), h += '\n';
  h += "VDIM=1\nTYPE=";
  h += is_signed ? "signed fixed" : "unsigned fixed";
  h += "\nPIXSIZE=";
  detail::append_int(h, static_cast<std::int64_t>(8 * voxel_size(o.type)));
  h += " bits\nSCALE=2**0\nCPU=";
  h += o.big_endian ? "sun" : "decm";
  const char* vk[3] = {"\nVX=", "\nVY=", "\nVZ="};
  for (int a = 0; a < 3; ++a) h += vk[a], detail::append_double(h, img.spacing[a]);
  if (img.origin[0] != 0 || img.origin[1] != 0 || img.origin[2] != 0) {
    const char* ok[3] = {"\nXO=", "\nYO=", "\nZO="};
    for (int a = 0; a < 3; ++a) h += ok[a], detail::append_double(h, img.origin[a]);
  }
  h += '\n';
  const std::size_t total = ((h.size() + kEnd.size() + 255) / 256) * 256;
  h.append(total - h.size() - kEnd.size(), '\n');
  h += kEnd;
  std::string out = h + body;
  if (o.gzip) out = detail::gzip_compress(out);
  detail::write_file(path, out);
}

}  // namespace tessera::io
