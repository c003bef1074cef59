// SPDX-License-Identifier: MIT
#include "tessera/io/medit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tessera/common/error.h"
#include "tessera/io/io_util.h"

namespace tessera::io {

using detail::fail;

namespace {

/// Number of tokens per entry of the sections we skip.
int skipped_section_width(const std::string& kw) {
  static const std::pair<const char*, int> table[] = {
      {"edges", 3},          {"corners", 1},           {"ridges", 1},
      {"requiredvertices", 1}, {"requirededges", 1},   {"requiredtriangles", 1},
      {"quadrilaterals", 5}, {"prisms", 7},            {"hexahedra", 9},
      {"normals", 3},        {"tangents", 3},          {"normalatvertices", 2},
      {"tangentatvertices", 2}};
  for (const auto& [n, w] : table)
    if (kw == n) return w;
  return -1;
}

}  // namespace

TetMesh parse_medit(std::string_view text, const std::string& name) {
  if (detail::trim(text).empty()) fail(name, "empty file");
  detail::TokenReader tr(text);
  std::string_view tok;
  TetMesh m;
  bool have_vertices = false;
  auto next_tok = [&](const char* what) {
    if (!tr.next(tok)) fail(name, tr.line_number(), std::string("truncated file: expected ") + what);
    return tok;
  };
  auto next_int = [&](const char* what) {
    std::int64_t v;
    next_tok(what);
    if (!detail::parse_int64(tok, v)) fail(name, tr.line_number(), std::string("bad ") + what + ": '" + std::string(tok) + "'");
    return v;
  };
  auto next_double = [&]() {
    double v;
    next_tok("a coordinate");
    if (!detail::parse_double(tok, v)) fail(name, tr.line_number(), "not a number: '" + std::string(tok) + "'");
    if (!std::isfinite(v)) fail(name, tr.line_number(), "NaN or infinite coordinate");
    return v;
  };
  auto count = [&](const char* section) {
    std::int64_t n = next_int("entry count");
    if (n < 0) fail(name, tr.line_number(), std::string("negative count in ") + section);
    // At least two bytes a token: a count beyond that is a truncated file, not an allocation.
    if (static_cast<std::uint64_t>(n) > text.size() / 2)
      fail(name, tr.line_number(), std::string("truncated file: ") + section + " count " + std::to_string(n) +
                                       " exceeds the file");
    return static_cast<std::size_t>(n);
  };
  auto index = [&](const char* what) -> Index {
    std::int64_t v = next_int(what);
    if (v < 1 || v >= static_cast<std::int64_t>(NONE))
      fail(name, tr.line_number(), std::string(what) + " " + std::to_string(v) + " out of range");
    return static_cast<Index>(v - 1);
  };
  auto ref = [&]() -> int {
    std::int64_t v = next_int("reference");
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
      fail(name, tr.line_number(), "reference out of the int range");
    return static_cast<int>(v);
  };
  bool saw_version = false, ended = false;
  while (tr.next(tok)) {
    const std::size_t ln = tr.line_number();
    const std::string kw = detail::to_lower(tok);
    if (kw == "meshversionformatted") {
      std::int64_t v = next_int("version");
      if (v < 1 || v > 4) fail(name, ln, "unsupported MeshVersionFormatted " + std::to_string(v));
      saw_version = true;
    } else if (kw == "dimension") {
      std::int64_t d = next_int("dimension");
      if (d != 3) fail(name, ln, "only Dimension 3 is supported, got " + std::to_string(d));
    } else if (kw == "vertices") {
      std::size_t n = count("Vertices");
      m.vertices.reserve(m.vertices.size() + n);
      for (std::size_t i = 0; i < n; ++i) {
        double x = next_double(), y = next_double(), z = next_double();
        ref();
        m.vertices.push_back({x, y, z});
      }
      have_vertices = true;
    } else if (kw == "triangles") {
      std::size_t n = count("Triangles");
      for (std::size_t i = 0; i < n; ++i) {
        std::array<Index, 3> t;
        for (Index& v : t) v = index("vertex index");
        m.triangles.push_back(t);
        m.triangle_patches.push_back(ref());
      }
    } else if (kw == "tetrahedra") {
      std::size_t n = count("Tetrahedra");
      for (std::size_t i = 0; i < n; ++i) {
        std::array<Index, 4> t;
        for (Index& v : t) v = index("vertex index");
        m.tets.push_back(t);
        m.tet_labels.push_back(ref());
      }
    } else if (kw == "end") {
      ended = true;
      break;
    } else if (int w = skipped_section_width(kw); w > 0) {
      std::size_t n = count(kw.c_str());
      for (std::size_t i = 0; i < n * static_cast<std::size_t>(w); ++i) next_tok("an entry");
    } else {
      fail(name, ln, "unknown or unsupported keyword '" + std::string(tok) + "'");
    }
  }
  if (!saw_version) fail(name, "bad header: no MeshVersionFormatted");
  if (!have_vertices) fail(name, "no Vertices section");
  (void)ended;
  const std::size_t nv = m.vertices.size();
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    for (Index v : m.tets[t])
      if (v >= nv)
        fail(name, "tetrahedron " + std::to_string(t + 1) + ": vertex index " + std::to_string(v + 1) +
                       " out of range (" + std::to_string(nv) + " vertices)");
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (Index v : m.triangles[t])
      if (v >= nv)
        fail(name, "triangle " + std::to_string(t + 1) + ": vertex index " + std::to_string(v + 1) +
                       " out of range (" + std::to_string(nv) + " vertices)");
  return m;
}

TetMesh read_medit(const std::string& path) { return parse_medit(detail::read_file(path), path); }

void write_medit(const std::string& path, const TetMesh& m) {
  detail::check_tet_mesh(m, path);
  std::string out = "MeshVersionFormatted 2\nDimension 3\n";
  out.reserve(m.vertices.size() * 64 + m.tets.size() * 40 + m.triangles.size() * 32);
  out += "Vertices\n";
  detail::append_int(out, static_cast<std::int64_t>(m.vertices.size()));
  out += '\n';
  for (const Point3& p : m.vertices) {
    detail::append_double(out, p.x), out += ' ';
    detail::append_double(out, p.y), out += ' ';
    detail::append_double(out, p.z), out += " 0\n";
  }
  if (!m.triangles.empty()) {
    out += "Triangles\n";
    detail::append_int(out, static_cast<std::int64_t>(m.triangles.size()));
    out += '\n';
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      for (Index v : m.triangles[t]) detail::append_int(out, static_cast<std::int64_t>(v) + 1), out += ' ';
      detail::append_int(out, m.triangle_patches[t]), out += '\n';
    }
  }
  if (!m.tets.empty()) {
    out += "Tetrahedra\n";
    detail::append_int(out, static_cast<std::int64_t>(m.tets.size()));
    out += '\n';
    for (std::size_t t = 0; t < m.tets.size(); ++t) {
      for (Index v : m.tets[t]) detail::append_int(out, static_cast<std::int64_t>(v) + 1), out += ' ';
      detail::append_int(out, m.tet_labels[t]), out += '\n';
    }
  }
  out += "End\n";
  detail::write_file(path, out);
}

}  // namespace tessera::io
