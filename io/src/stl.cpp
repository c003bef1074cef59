// SPDX-License-Identifier: MIT
#include "tessera/io/stl.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "tessera/common/error.h"
#include "tessera/io/io_util.h"

namespace tessera::io {

using detail::fail;

namespace {

/// Exact welding: a map from the bit patterns of (x, y, z), with -0 folded onto +0.
class Welder {
 public:
  explicit Welder(TriangleSurface& s, std::size_t expected) : s_(s) { map_.reserve(expected); }
  Index add(double x, double y, double z) {
    Key k{bits(x), bits(y), bits(z)};
    auto [it, inserted] = map_.try_emplace(k, static_cast<Index>(s_.vertices.size()));
    if (inserted) s_.vertices.push_back({x + 0.0, y + 0.0, z + 0.0});
    return it->second;
  }

 private:
  struct Key {
    std::uint64_t a, b, c;
    bool operator==(const Key&) const = default;
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = k.a * 0x9E3779B97F4A7C15ull;
      h ^= k.b + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
      h ^= k.c + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
      return static_cast<std::size_t>(h ^ (h >> 31));
    }
  };
  static std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v + 0.0); }  // -0 + 0 = +0
  TriangleSurface& s_;
  std::unordered_map<Key, Index, Hash> map_;
};

std::uint32_t load_u32le(const char* p) {
  unsigned char b[4];
  std::memcpy(b, p, 4);
  return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
         (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}
float load_f32le(const char* p) { return std::bit_cast<float>(load_u32le(p)); }

void store_u32le(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}
void store_f32le(std::string& out, float f) { store_u32le(out, std::bit_cast<std::uint32_t>(f)); }

bool starts_with_solid(std::string_view data) {
  std::string_view t = detail::trim(data.substr(0, 512));
  return t.size() >= 5 && detail::to_lower(t.substr(0, 5)) == "solid";
}

TriangleSurface parse_binary(std::string_view data, const std::string& name) {
  if (data.size() < 84)
    fail(name, "truncated binary STL: " + std::to_string(data.size()) + " bytes, the header alone needs 84");
  const std::uint64_t n = load_u32le(data.data() + 80);
  const std::uint64_t need = 84 + 50 * n;
  if (data.size() < need)
    fail(name, "truncated binary STL: header says " + std::to_string(n) + " triangles (" + std::to_string(need) +
                   " bytes), file has " + std::to_string(data.size()) + " bytes");
  if (n == 0) fail(name, "binary STL without triangles");
  TriangleSurface s;
  s.triangles.reserve(n);
  Welder weld(s, n / 2 + 16);
  const char* p = data.data() + 84;
  for (std::uint64_t t = 0; t < n; ++t, p += 50) {
    std::array<Index, 3> tri;
    for (int c = 0; c < 3; ++c) {
      const char* q = p + 12 + 12 * c;
      double x = load_f32le(q), y = load_f32le(q + 4), z = load_f32le(q + 8);
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        fail(name, "triangle " + std::to_string(t) + ": NaN or infinite coordinate");
      tri[c] = weld.add(x, y, z);
    }
    s.triangles.push_back(tri);
  }
  return s;
}

TriangleSurface parse_ascii(std::string_view data, const std::string& name) {
  detail::TokenReader tr(data, false);
  std::string_view tok;
  TriangleSurface s;
  Welder weld(s, data.size() / 200 + 16);
  auto expect = [&](const char* word) {
    if (!tr.next(tok)) fail(name, tr.line_number(), std::string("truncated file: expected '") + word + "'");
    if (detail::to_lower(tok) != word)
      fail(name, tr.line_number(), std::string("expected '") + word + "', got '" + std::string(tok) + "'");
  };
  auto number = [&]() {
    double v;
    if (!tr.next(tok)) fail(name, tr.line_number(), "truncated file: expected a number");
    if (!detail::parse_double(tok, v)) fail(name, tr.line_number(), "not a number: '" + std::string(tok) + "'");
    if (!std::isfinite(v)) fail(name, tr.line_number(), "NaN or infinite coordinate");
    return v;
  };
  bool in_solid = false;
  while (tr.next(tok)) {
    std::string w = detail::to_lower(tok);
    if (w == "solid") {
      if (in_solid) fail(name, tr.line_number(), "'solid' inside a solid");
      in_solid = true;
      tr.skip_line();  // the solid's name
    } else if (w == "endsolid") {
      if (!in_solid) fail(name, tr.line_number(), "'endsolid' without 'solid'");
      in_solid = false;
      tr.skip_line();
    } else if (w == "facet") {
      if (!in_solid) fail(name, tr.line_number(), "'facet' outside a solid");
      expect("normal");
      number(), number(), number();
      expect("outer");
      expect("loop");
      std::array<Index, 3> tri;
      for (int c = 0; c < 3; ++c) {
        expect("vertex");
        double x = number(), y = number(), z = number();
        tri[c] = weld.add(x, y, z);
      }
      expect("endloop");
      expect("endfacet");
      s.triangles.push_back(tri);
    } else {
      fail(name, tr.line_number(), "unexpected '" + std::string(tok) + "' in ASCII STL");
    }
  }
  if (in_solid) fail(name, tr.line_number(), "truncated file: missing 'endsolid'");
  if (s.triangles.empty()) fail(name, "no triangles");
  return s;
}

}  // namespace

TriangleSurface parse_stl(std::string_view data, const std::string& name) {
  if (data.empty()) fail(name, "empty file");
  if (data.size() >= 84) {
    const std::uint64_t n = load_u32le(data.data() + 80);
    if (data.size() == 84 + 50 * n) {
      // Some binary writers start the header with "solid"; an ASCII file of exactly that size
      // would still end with "endsolid".
      std::string tail = detail::to_lower(data.substr(data.size() > 256 ? data.size() - 256 : 0));
      if (!starts_with_solid(data) || tail.find("endsolid") == std::string::npos) return parse_binary(data, name);
    }
  }
  // ASCII STL never holds a NUL byte; binary files almost always do (counts, attribute words).
  if (starts_with_solid(data) && data.find('\0') == std::string_view::npos) return parse_ascii(data, name);
  return parse_binary(data, name);
}

TriangleSurface read_stl(const std::string& path) { return parse_stl(detail::read_file(path), path); }

void write_stl(const std::string& path, const TriangleSurface& s, bool binary) {
  detail::check_surface(s, path);
  std::string out;
  if (binary) {
    if (s.triangles.size() > UINT32_MAX) fail(path, "too many triangles for binary STL");
    std::string header = "binary STL written by tessera";
    header.resize(80, ' ');
    out.reserve(84 + 50 * s.triangles.size());
    out += header;
    store_u32le(out, static_cast<std::uint32_t>(s.triangles.size()));
    for (const auto& t : s.triangles) {
      const Point3 &a = s.vertices[t[0]], &b = s.vertices[t[1]], &c = s.vertices[t[2]];
      Point3 nrm = cross(b - a, c - a);
      double len = norm(nrm);
      if (len > 0) nrm = (1.0 / len) * nrm;
      for (double v : {nrm.x, nrm.y, nrm.z}) store_f32le(out, static_cast<float>(v));
      for (const Point3* p : {&a, &b, &c})
        for (double v : {p->x, p->y, p->z}) store_f32le(out, static_cast<float>(v));
      out += '\0', out += '\0';
    }
  } else {
    out = "solid tessera\n";
    for (const auto& t : s.triangles) {
      const Point3 &a = s.vertices[t[0]], &b = s.vertices[t[1]], &c = s.vertices[t[2]];
      Point3 nrm = cross(b - a, c - a);
      double len = norm(nrm);
      if (len > 0) nrm = (1.0 / len) * nrm;
      out += " facet normal ";
      detail::append_double(out, nrm.x), out += ' ';
      detail::append_double(out, nrm.y), out += ' ';
      detail::append_double(out, nrm.z);
      out += "\n  outer loop\n";
      for (const Point3* p : {&a, &b, &c}) {
        out += "   vertex ";
        detail::append_double(out, p->x), out += ' ';
        detail::append_double(out, p->y), out += ' ';
        detail::append_double(out, p->z), out += '\n';
      }
      out += "  endloop\n endfacet\n";
    }
    out += "endsolid tessera\n";
  }
  detail::write_file(path, out);
}

}  // namespace tessera::io
