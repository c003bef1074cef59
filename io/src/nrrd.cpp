// SPDX-License-Identifier: MIT
#include "tessera/io/nrrd.h"

#include <cmath>
#include <limits>

#include "tessera/common/error.h"
#include "tessera/io/io_util.h"

namespace tessera::io {

using detail::fail;

namespace {

bool parse_voxel_type(const std::string& s, VoxelType& t) {
  static const std::pair<const char*, VoxelType> names[] = {
      {"signed char", VoxelType::int8}, {"int8", VoxelType::int8}, {"int8_t", VoxelType::int8},
      {"uchar", VoxelType::uint8}, {"unsigned char", VoxelType::uint8}, {"uint8", VoxelType::uint8},
      {"uint8_t", VoxelType::uint8}, {"short", VoxelType::int16}, {"short int", VoxelType::int16},
      {"signed short", VoxelType::int16}, {"signed short int", VoxelType::int16}, {"int16", VoxelType::int16},
      {"int16_t", VoxelType::int16}, {"ushort", VoxelType::uint16}, {"unsigned short", VoxelType::uint16},
      {"unsigned short int", VoxelType::uint16}, {"uint16", VoxelType::uint16}, {"uint16_t", VoxelType::uint16},
      {"int", VoxelType::int32}, {"signed int", VoxelType::int32}, {"int32", VoxelType::int32},
      {"int32_t", VoxelType::int32}, {"uint", VoxelType::uint32}, {"unsigned int", VoxelType::uint32},
      {"uint32", VoxelType::uint32}, {"uint32_t", VoxelType::uint32}, {"longlong", VoxelType::int64},
      {"long long", VoxelType::int64}, {"long long int", VoxelType::int64}, {"signed long long", VoxelType::int64},
      {"signed long long int", VoxelType::int64}, {"int64", VoxelType::int64}, {"int64_t", VoxelType::int64},
      {"ulonglong", VoxelType::uint64}, {"unsigned long long", VoxelType::uint64},
      {"unsigned long long int", VoxelType::uint64}, {"uint64", VoxelType::uint64}, {"uint64_t", VoxelType::uint64}};
  for (const auto& [n, v] : names)
    if (s == n) return t = v, true;
  return false;
}

/// Parses "(a,b,c)" vectors (or "none") from a space directions / space origin value.
bool parse_vectors(std::string_view v, std::vector<std::array<double, 3>>& out, bool& had_none) {
  out.clear();
  had_none = false;
  std::size_t i = 0;
  while (true) {
    while (i < v.size() && (v[i] == ' ' || v[i] == '\t')) ++i;
    if (i >= v.size()) return true;
    if (v.substr(i, 4) == "none") {
      had_none = true;
      i += 4;
      continue;
    }
    if (v[i] != '(') return false;
    std::size_t e = v.find(')', i);
    if (e == std::string_view::npos) return false;
    std::string_view inner = v.substr(i + 1, e - i - 1);
    std::array<double, 3> c{};
    int k = 0;
    std::size_t s = 0;
    while (s <= inner.size()) {
      std::size_t comma = inner.find(',', s);
      if (comma == std::string_view::npos) comma = inner.size();
      if (k >= 3 || !detail::parse_double(detail::trim(inner.substr(s, comma - s)), c[static_cast<std::size_t>(k)]))
        return false;
      ++k;
      s = comma + 1;
    }
    if (k != 3) return false;
    out.push_back(c);
    i = e + 1;
  }
}

}  // namespace

LabelImage read_nrrd(const std::string& path) {
  return parse_nrrd(detail::read_file(path), path, detail::directory_of(path));
}

LabelImage parse_nrrd(std::string_view file, const std::string& path, const std::string& dir) {
  if (file.empty()) fail(path, "empty file");
  detail::LineReader lines(file);
  std::string_view line;
  lines.next(line);
  if (line.size() != 8 || line.substr(0, 7) != "NRRD000" || line[7] < '1' || line[7] > '5')
    fail(path, 1, "bad magic: not a NRRD file (expected NRRD0001..NRRD0005)");
  int dimension = -1;
  std::vector<std::size_t> sizes;
  VoxelType type = VoxelType::uint8;
  bool have_type = false, big_endian = false, have_sizes = false;
  std::string encoding = "raw";
  std::vector<double> spacings;
  std::vector<std::array<double, 3>> directions;
  std::array<double, 3> origin{0, 0, 0};
  std::string data_file;
  std::int64_t line_skip = 0, byte_skip = 0;
  bool attached_end = false;
  std::size_t data_start = file.size();
  while (true) {
    if (!lines.next(line)) {
      attached_end = true;  // header without a blank line: only valid with a detached data file
      break;
    }
    const std::size_t ln = lines.line_number();
    if (line.empty()) {
      data_start = lines.offset();
      break;
    }
    if (line[0] == '#') continue;
    if (line.find(":=") != std::string_view::npos && line.find(": ") == std::string_view::npos) continue;
    std::size_t colon = line.find(": ");
    if (colon == std::string_view::npos) {
      if (detail::trim(line).empty()) fail(path, ln, "bad header: a line of blanks (the blank line must be empty)");
      fail(path, ln, "bad header line '" + std::string(line.substr(0, 60)) + "'");
    }
    const std::string key = detail::to_lower(detail::trim(line.substr(0, colon)));
    const std::string_view value = detail::trim(line.substr(colon + 2));
    std::vector<std::string_view> tok;
    detail::split(value, tok);
    if (key == "type") {
      std::string t = detail::to_lower(value);
      if (!parse_voxel_type(t, type)) {
        if (t == "float" || t == "double" || t == "block")
          fail(path, ln, "unsupported voxel type '" + std::string(value) + "' (labels must be integers)");
        fail(path, ln, "unsupported voxel type '" + std::string(value) + "'");
      }
      have_type = true;
    } else if (key == "dimension") {
      std::int64_t d;
      if (!detail::parse_int64(value, d)) fail(path, ln, "bad dimension '" + std::string(value) + "'");
      if (d != 3) fail(path, ln, "only 3D images are supported (dimension: " + std::string(value) + ")");
      dimension = static_cast<int>(d);
    } else if (key == "sizes") {
      sizes.clear();
      for (auto t : tok) {
        std::int64_t s;
        if (!detail::parse_int64(t, s) || s <= 0) fail(path, ln, "bad size '" + std::string(t) + "'");
        sizes.push_back(static_cast<std::size_t>(s));
      }
      have_sizes = true;
    } else if (key == "endian") {
      if (value == "little") big_endian = false;
      else if (value == "big") big_endian = true;
      else fail(path, ln, "bad endian '" + std::string(value) + "' (little or big)");
    } else if (key == "encoding") {
      std::string e = detail::to_lower(value);
      if (e == "gz" || e == "gzip") encoding = "gzip";
      else if (e == "raw") encoding = "raw";
      else if (e == "ascii" || e == "text" || e == "txt") encoding = "ascii";
      else fail(path, ln, "unsupported encoding '" + std::string(value) + "' (raw, gzip or ascii)");
    } else if (key == "spacings") {
      spacings.clear();
      for (auto t : tok) {
        double s;
        if (!detail::parse_double(t, s)) fail(path, ln, "bad spacing '" + std::string(t) + "'");
        spacings.push_back(s);
      }
    } else if (key == "space directions") {
      bool none;
      if (!parse_vectors(value, directions, none)) fail(path, ln, "bad space directions '" + std::string(value) + "'");
      if (none) fail(path, ln, "space directions with 'none' axes are not supported (3 spatial axes needed)");
    } else if (key == "space origin") {
      std::vector<std::array<double, 3>> o;
      bool none;
      if (!parse_vectors(value, o, none) || o.size() != 1 || none)
        fail(path, ln, "bad space origin '" + std::string(value) + "'");
      origin = o[0];
    } else if (key == "space dimension") {
      if (value != "3") fail(path, ln, "only space dimension 3 is supported");
    } else if (key == "space") {
      // Named spaces (RAS, LPS, scanner-xyz, ...) are all 3D here; we keep world coordinates as given.
      std::string s = detail::to_lower(value);
      if (s.find("time") != std::string::npos) fail(path, ln, "time-varying spaces are not supported");
    } else if (key == "data file" || key == "datafile") {
      if (tok.empty()) fail(path, ln, "empty data file");
      if (tok[0] == "LIST" || tok.size() > 1)
        fail(path, ln, "multi-file data ('" + std::string(value) + "') is not supported");
      data_file = std::string(value);
    } else if (key == "line skip" || key == "lineskip") {
      if (!detail::parse_int64(value, line_skip) || line_skip < 0) fail(path, ln, "bad line skip");
    } else if (key == "byte skip" || key == "byteskip") {
      if (!detail::parse_int64(value, byte_skip) || byte_skip < -1) fail(path, ln, "bad byte skip");
    }
    // Other fields (kinds, centers, content, units, thicknesses, min/max, ...) do not change labels.
  }
  if (dimension < 0) fail(path, "bad header: no 'dimension' field");
  if (!have_type) fail(path, "bad header: no 'type' field");
  if (!have_sizes || sizes.size() != 3) fail(path, "bad header: 'sizes' must list 3 sizes");
  if (data_file.empty() && attached_end) fail(path, "truncated file: header has no blank line before the data");

  LabelImage img;
  img.dims = {sizes[0], sizes[1], sizes[2]};
  // Geometry: space directions win over spacings.
  std::array<bool, 3> flip{false, false, false};
  if (!directions.empty()) {
    if (directions.size() != 3) fail(path, "space directions must have 3 vectors");
    for (int a = 0; a < 3; ++a) {
      for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(directions[a][c])) fail(path, "space directions: NaN or infinite value");
        if (c != a && directions[a][c] != 0)
          fail(path, "space directions are not axis-aligned (rotated or permuted axes are not supported)");
      }
      double d = directions[a][a];
      if (d == 0) fail(path, "space directions: axis " + std::to_string(a) + " has a zero vector");
      flip[a] = d < 0;
      img.spacing[a] = std::fabs(d);
    }
  } else if (!spacings.empty()) {
    if (spacings.size() != 3) fail(path, "spacings must list 3 values");
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(spacings[a]) || spacings[a] <= 0)
        fail(path, "spacings must be finite and > 0, got " + std::to_string(spacings[a]));
      img.spacing[a] = spacings[a];
    }
  }
  for (double o : origin)
    if (!std::isfinite(o)) fail(path, "space origin: NaN or infinite value");
  img.origin = origin;

  // Locate the data bytes.
  std::string detached;
  std::string_view data;
  std::string data_name = path;
  if (!data_file.empty()) {
    std::string dp = data_file[0] == '/' ? data_file : dir + data_file;
    detached = detail::read_file(dp);
    data = detached;
    data_name = dp;
  } else {
    data = file.substr(data_start);
  }
  for (std::int64_t l = 0; l < line_skip; ++l) {
    std::size_t nl = data.find('\n');
    if (nl == std::string_view::npos) fail(data_name, "header/data size mismatch: fewer lines than 'line skip'");
    data.remove_prefix(nl + 1);
  }
  const std::size_t vs = voxel_size(type);
  std::size_t count = 0, bytes = 0;
  if (!detail::checked_volume(img.dims.data(), 3, std::numeric_limits<std::size_t>::max() / 8, count) ||
      !detail::checked_volume(&count, 1, std::numeric_limits<std::size_t>::max() / vs, bytes))
    fail(path, "image sizes overflow");
  bytes = count * vs;
  std::string inflated;
  if (encoding == "gzip") {
    if (byte_skip < 0) fail(path, "byte skip -1 is only allowed with raw encoding");
    // Deflate cannot compress better than ~1032:1: a larger promise is a truncated file, and
    // refusing it early keeps a bad header from driving a huge allocation.
    const double limit = 1100.0 * static_cast<double>(data.size()) + 1e6;
    if (static_cast<double>(bytes) + static_cast<double>(byte_skip) > limit)
      fail(data_name, "header/data size mismatch: " + std::to_string(bytes) + " bytes of voxels cannot come from " +
                          std::to_string(data.size()) + " gzip bytes");
    inflated = detail::gunzip(data, bytes + static_cast<std::size_t>(byte_skip), data_name);
    data = inflated;
    data.remove_prefix(std::min<std::size_t>(data.size(), static_cast<std::size_t>(byte_skip)));
  } else if (encoding == "raw") {
    if (byte_skip == -1) {
      if (data.size() < bytes) fail(data_name, "header/data size mismatch: data is shorter than the header says");
      data = data.substr(data.size() - bytes);
    } else {
      if (data.size() < static_cast<std::size_t>(byte_skip))
        fail(data_name, "header/data size mismatch: data is shorter than 'byte skip'");
      data.remove_prefix(static_cast<std::size_t>(byte_skip));
    }
  }
  if (encoding == "ascii") {
    if (count > data.size()) fail(data_name, "header/data size mismatch: too few ASCII values");
    img.labels.reserve(count);
    detail::TokenReader tr(data, false);
    std::string_view tok;
    while (img.labels.size() < count && tr.next(tok)) {
      if (tok.back() == ',') tok.remove_suffix(1);
      std::int64_t v;
      if (!detail::parse_int64(tok, v)) fail(data_name, "not an integer voxel value '" + std::string(tok) + "'");
      if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max())
        fail(data_name, "voxel value " + std::to_string(v) + " does not fit in an int32 label");
      img.labels.push_back(static_cast<std::int32_t>(v));
    }
    if (img.labels.size() < count)
      fail(data_name, "header/data size mismatch: " + std::to_string(img.labels.size()) + " of " +
                          std::to_string(count) + " ASCII values");
  } else {
    if (data.size() < bytes)
      fail(data_name, "header/data size mismatch: header says " + std::to_string(bytes) + " bytes of voxels, data has " +
                          std::to_string(data.size()));
    detail::decode_voxels(data, type, big_endian, count, img.labels, data_name);
  }
  for (int a = 0; a < 3; ++a)
    if (flip[a]) detail::flip_axis(img, a, directions[a][a]);
  return img;
}

void write_nrrd(const std::string& path, const LabelImage& img, const NrrdWriteOptions& o) {
  detail::check_image(img, path);
  std::string body = detail::encode_voxels(img.labels, o.type, o.big_endian, path);
  if (o.gzip) body = detail::gzip_compress(body);
  std::string h = "NRRD0004\n# written by tessera\ntype: ";
  h += voxel_type_name(o.type);
  h += "\ndimension: 3\nsizes: ";
  for (int a = 0; a < 3; ++a) detail::append_int(h, static_cast<std::int64_t>(img.dims[a])), h += a < 2 ? " " : "\n";
  if (o.space_directions) {
    h += "space dimension: 3\nspace directions:";
    for (int a = 0; a < 3; ++a) {
      h += " (";
      for (int c = 0; c < 3; ++c) detail::append_double(h, c == a ? img.spacing[a] : 0.0), h += c < 2 ? "," : ")";
    }
    h += "\nspace origin: (";
    for (int c = 0; c < 3; ++c) detail::append_double(h, img.origin[c]), h += c < 2 ? "," : ")\n";
  } else {
    h += "spacings:";
    for (int a = 0; a < 3; ++a) h += ' ', detail::append_double(h, img.spacing[a]);
    h += '\n';
  }
  h += "kinds: domain domain domain\n";
  if (voxel_size(o.type) > 1) h += o.big_endian ? "endian: big\n" : "endian: little\n";
  h += o.gzip ? "encoding: gzip\n" : "encoding: raw\n";
  if (o.detached) {
    std::string data_path = path + (o.gzip ? ".raw.gz" : ".raw");
    std::size_t slash = data_path.find_last_of('/');
    h += "data file: " + (slash == std::string::npos ? data_path : data_path.substr(slash + 1)) + "\n";
    detail::write_file(data_path, body);
    detail::write_file(path, h);
  } else {
    h += '\n';
    detail::write_file(path, h + body);
  }
}

}  // namespace tessera::io
