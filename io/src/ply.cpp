// SPDX-License-Identifier: MIT
#include "tessera/io/ply.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "tessera/common/error.h"
#include "tessera/io/io_util.h"

namespace tessera::io {

using detail::fail;

namespace {

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };

bool parse_type(std::string_view s, Type& t) {
  static const std::pair<const char*, Type> names[] = {
      {"char", Type::i8},    {"int8", Type::i8},     {"uchar", Type::u8},    {"uint8", Type::u8},
      {"short", Type::i16},  {"int16", Type::i16},   {"ushort", Type::u16},  {"uint16", Type::u16},
      {"int", Type::i32},    {"int32", Type::i32},   {"uint", Type::u32},    {"uint32", Type::u32},
      {"float", Type::f32},  {"float32", Type::f32}, {"double", Type::f64},  {"float64", Type::f64}};
  for (const auto& [n, ty] : names)
    if (s == n) return t = ty, true;
  return false;
}

std::size_t type_size(Type t) {
  switch (t) {
    case Type::i8: case Type::u8: return 1;
    case Type::i16: case Type::u16: return 2;
    case Type::i32: case Type::u32: case Type::f32: return 4;
    case Type::f64: return 8;
  }
  return 1;
}

bool is_integer(Type t) { return t != Type::f32 && t != Type::f64; }

struct Property {
  std::string name;
  Type type = Type::f32;
  bool list = false;
  Type count_type = Type::u8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
};

/// Reads numbers of the body, ASCII or binary, with bounds checks.
class Body {
 public:
  Body(std::string_view data, PlyFormat f, const std::string& name)
      : data_(data), tr_(data, false), format_(f), name_(name) {}

  /// Reads a value of type `t` as a double (integers are exact up to 2^53, enough for counts and
  /// indices that fit in uint32).
  double get(Type t, const char* what) {
    if (format_ == PlyFormat::ascii) {
      std::string_view tok;
      if (!tr_.next(tok)) fail(name_, "truncated ASCII PLY: missing " + std::string(what));
      double v;
      if (is_integer(t)) {
        std::int64_t i;
        if (!detail::parse_int64(tok, i))
          fail(name_, "body line " + std::to_string(tr_.line_number()) + ": not an integer: '" + std::string(tok) + "'");
        v = static_cast<double>(i);
      } else if (!detail::parse_double(tok, v)) {
        fail(name_, "body line " + std::to_string(tr_.line_number()) + ": not a number: '" + std::string(tok) + "'");
      }
      return v;
    }
    const std::size_t n = type_size(t);
    if (data_.size() - pos_ < n) fail(name_, "truncated binary PLY: body ends inside " + std::string(what));
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    const bool swap = (format_ == PlyFormat::binary_little_endian) != detail::host_is_little_endian();
    if (swap) std::reverse(b, b + n);
    switch (t) {
      case Type::i8: return static_cast<double>(static_cast<std::int8_t>(b[0]));
      case Type::u8: return static_cast<double>(b[0]);
      case Type::i16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
      case Type::u16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
      case Type::i32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
      case Type::u32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
      case Type::f32: { float v; std::memcpy(&v, b, 4); return v; }
      case Type::f64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0;
  }
  /// Bytes left in a binary body (a huge value for ASCII).
  std::size_t remaining() const {
    return format_ == PlyFormat::ascii ? std::numeric_limits<std::size_t>::max() : data_.size() - pos_;
  }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
  detail::TokenReader tr_;
  PlyFormat format_;
  const std::string& name_;
};

}  // namespace

TriangleSurface parse_ply(std::string_view data, const std::string& name) {
  if (data.empty()) fail(name, "empty file");
  detail::LineReader lines(data);
  std::string_view line;
  std::vector<std::string_view> tok;
  if (!lines.next(line) || detail::trim(line) != "ply") fail(name, 1, "bad header: the first line must be 'ply'");
  PlyFormat format = PlyFormat::ascii;
  bool have_format = false, ended = false;
  std::vector<Element> elements;
  while (lines.next(line)) {
    const std::size_t ln = lines.line_number();
    if (detail::split(line, tok) == 0) continue;
    if (tok[0] == "end_header") {
      ended = true;
      break;
    }
    if (tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "format") {
      if (tok.size() != 3) fail(name, ln, "bad header: 'format <type> 1.0' expected");
      if (tok[1] == "ascii") format = PlyFormat::ascii;
      else if (tok[1] == "binary_little_endian") format = PlyFormat::binary_little_endian;
      else if (tok[1] == "binary_big_endian") format = PlyFormat::binary_big_endian;
      else fail(name, ln, "bad header: unknown format '" + std::string(tok[1]) + "'");
      if (tok[2] != "1.0") fail(name, ln, "bad header: unsupported version '" + std::string(tok[2]) + "'");
      have_format = true;
    } else if (tok[0] == "element") {
      std::int64_t n;
      if (tok.size() != 3 || !detail::parse_int64(tok[2], n) || n < 0)
        fail(name, ln, "bad header: 'element <name> <count>' expected");
      elements.push_back({std::string(tok[1]), static_cast<std::uint64_t>(n), {}});
    } else if (tok[0] == "property") {
      if (elements.empty()) fail(name, ln, "bad header: property before any element");
      Property p;
      if (tok.size() == 5 && tok[1] == "list") {
        p.list = true;
        if (!parse_type(tok[2], p.count_type) || !is_integer(p.count_type) || !parse_type(tok[3], p.type))
          fail(name, ln, "bad header: bad list types '" + std::string(tok[2]) + " " + std::string(tok[3]) + "'");
        p.name = std::string(tok[4]);
      } else if (tok.size() == 3) {
        if (!parse_type(tok[1], p.type)) fail(name, ln, "bad header: unknown type '" + std::string(tok[1]) + "'");
        p.name = std::string(tok[2]);
      } else {
        fail(name, ln, "bad header: 'property <type> <name>' expected");
      }
      elements.back().props.push_back(p);
    } else {
      fail(name, ln, "bad header: unknown keyword '" + std::string(tok[0]) + "'");
    }
  }
  if (!ended) fail(name, "bad header: no 'end_header' line");
  if (!have_format) fail(name, "bad header: no 'format' line");

  TriangleSurface s;
  Body body(data.substr(lines.offset() <= data.size() ? lines.offset() : data.size()), format, name);
  bool have_vertex = false, have_face = false, have_patch = false;
  std::vector<Index> poly;
  for (const Element& e : elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    int xyz[3] = {-1, -1, -1};
    int idx = -1, patch = -1;
    std::size_t min_record = 0;
    for (std::size_t k = 0; k < e.props.size(); ++k) {
      const Property& p = e.props[k];
      min_record += p.list ? type_size(p.count_type) : type_size(p.type);
      if (is_vertex && !p.list && (p.name == "x" || p.name == "y" || p.name == "z")) xyz[p.name[0] - 'x'] = static_cast<int>(k);
      if (is_face && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
        if (!is_integer(p.type)) fail(name, "face list '" + p.name + "' must have an integer index type");
        idx = static_cast<int>(k);
      }
      if (is_face && !p.list && p.name == "patch" && is_integer(p.type)) patch = static_cast<int>(k);
    }
    // A header count never drives an allocation beyond what the body can hold.
    if (min_record > 0 && e.count > body.remaining() / min_record)
      fail(name, "truncated binary PLY: element '" + e.name + "' needs " + std::to_string(e.count) + " records");
    if (is_vertex) {
      if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) fail(name, "vertex element without x, y and z properties");
      if (e.count >= NONE) fail(name, "too many vertices");
      have_vertex = true;
      // A vertex takes at least 6 bytes of ASCII or 12 of binary data.
      s.vertices.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(e.count, data.size() / 6)));
    }
    if (is_face) {
      if (idx < 0) fail(name, "face element without a 'vertex_indices' list");
      have_face = true;
      have_patch = patch >= 0;
    }
    if (e.props.empty()) continue;  // records without properties hold no data (a count of 10^12 was a hang)
    for (std::uint64_t r = 0; r < e.count; ++r) {
      double c[3] = {0, 0, 0};
      int patch_value = 0;
      poly.clear();
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        if (p.list) {
          double n = body.get(p.count_type, "a list count");
          if (n < 0 || n > 1e6) fail(name, "element '" + e.name + "' #" + std::to_string(r) + ": bad list count");
          for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
            double v = body.get(p.type, "a list");
            if (static_cast<int>(k) == idx) {
              if (v < 0 || v >= static_cast<double>(NONE))
                fail(name, "face " + std::to_string(r) + ": vertex index out of range");
              poly.push_back(static_cast<Index>(v));
            }
          }
        } else {
          double v = body.get(p.type, "a property");
          if (is_vertex) {
            for (int a = 0; a < 3; ++a)
              if (static_cast<int>(k) == xyz[a]) {
                if (!std::isfinite(v)) fail(name, "vertex " + std::to_string(r) + ": NaN or infinite coordinate");
                c[a] = v;
              }
          }
          if (static_cast<int>(k) == patch) {
            if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
              fail(name, "face " + std::to_string(r) + ": patch out of the int range");
            patch_value = static_cast<int>(v);
          }
        }
      }
      if (is_vertex) s.vertices.push_back({c[0], c[1], c[2]});
      if (is_face) {
        if (poly.size() < 3) fail(name, "face " + std::to_string(r) + " has fewer than 3 vertices");
        for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
          s.triangles.push_back({poly[0], poly[k], poly[k + 1]});
          if (have_patch) s.patches.push_back(patch_value);
        }
      }
    }
  }
  if (!have_vertex) fail(name, "no vertex element");
  if (!have_face || s.triangles.empty()) fail(name, "no faces");
  for (std::size_t t = 0; t < s.triangles.size(); ++t)
    for (Index v : s.triangles[t])
      if (v >= s.vertices.size())
        fail(name, "triangle " + std::to_string(t) + ": vertex index " + std::to_string(v) + " out of range (" +
                       std::to_string(s.vertices.size()) + " vertices)");
  return s;
}

TriangleSurface read_ply(const std::string& path) { return parse_ply(detail::read_file(path), path); }

namespace {
template <class T>
void put_bin(std::string& out, T v, bool big) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big == detail::host_is_little_endian()) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}
}  // namespace

void write_ply(const std::string& path, const TriangleSurface& s, PlyFormat format) {
  detail::check_surface(s, path);
  const bool patches = !s.patches.empty();
  std::string out = "ply\nformat ";
  out += format == PlyFormat::ascii ? "ascii" : format == PlyFormat::binary_little_endian ? "binary_little_endian"
                                                                                            : "binary_big_endian";
  out += " 1.0\ncomment written by tessera\nelement vertex ";
  detail::append_int(out, static_cast<std::int64_t>(s.vertices.size()));
  out += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
  detail::append_int(out, static_cast<std::int64_t>(s.triangles.size()));
  out += "\nproperty list uchar int vertex_indices\n";
  if (patches) out += "property int patch\n";
  out += "end_header\n";
  if (format == PlyFormat::ascii) {
    for (const Point3& p : s.vertices) {
      detail::append_double(out, p.x), out += ' ';
      detail::append_double(out, p.y), out += ' ';
      detail::append_double(out, p.z), out += '\n';
    }
    for (std::size_t t = 0; t < s.triangles.size(); ++t) {
      out += '3';
      for (Index v : s.triangles[t]) out += ' ', detail::append_int(out, v);
      if (patches) out += ' ', detail::append_int(out, s.patches[t]);
      out += '\n';
    }
  } else {
    const bool big = format == PlyFormat::binary_big_endian;
    out.reserve(out.size() + 24 * s.vertices.size() + 17 * s.triangles.size());
    for (const Point3& p : s.vertices) put_bin(out, p.x, big), put_bin(out, p.y, big), put_bin(out, p.z, big);
    for (std::size_t t = 0; t < s.triangles.size(); ++t) {
      out += static_cast<char>(3);
      for (Index v : s.triangles[t]) put_bin(out, static_cast<std::int32_t>(v), big);
      if (patches) put_bin(out, static_cast<std::int32_t>(s.patches[t]), big);
    }
  }
  detail::write_file(path, out);
}

}  // namespace tessera::io
