// SPDX-License-Identifier: MIT
#include "tessera/io/off.h"

#include <algorithm>
#include <cmath>

#include "tessera/common/error.h"
#include "tessera/io/io_util.h"

namespace tessera::io {

using detail::fail;

TriangleSurface parse_off(std::string_view text, const std::string& name) {
  if (detail::trim(text).empty()) fail(name, "empty file");
  detail::TokenReader tr(text);
  std::string_view tok;
  if (!tr.next(tok)) fail(name, "empty file");
  std::string head = detail::to_lower(tok);
  if (head.size() < 3 || head.compare(head.size() - 3, 3, "off") != 0)
    fail(name, tr.line_number(), "bad header: expected 'OFF', got '" + std::string(tok) + "'");
  if (head.find('4') != std::string::npos || head.find('n') == 0)
    fail(name, tr.line_number(), "unsupported OFF variant '" + std::string(tok) + "' (only 3D OFF)");
  const bool vertex_extras = head != "off";
  auto next_int = [&](const char* what) {
    std::int64_t v;
    if (!tr.next(tok)) fail(name, tr.line_number(), std::string("truncated file: missing ") + what);
    if (detail::to_lower(tok) == "binary") fail(name, tr.line_number(), "binary OFF is not supported");
    if (!detail::parse_int64(tok, v) || v < 0)
      fail(name, tr.line_number(), std::string("bad ") + what + ": '" + std::string(tok) + "'");
    return v;
  };
  const std::int64_t nv = next_int("vertex count");
  const std::int64_t nf = next_int("face count");
  next_int("edge count");
  tr.skip_line();
  TriangleSurface s;
  // Never trust a header count for an allocation: a vertex takes at least 6 bytes of text.
  s.vertices.reserve(static_cast<std::size_t>(std::min<std::int64_t>(nv, static_cast<std::int64_t>(text.size() / 6))));
  s.triangles.reserve(static_cast<std::size_t>(std::min<std::int64_t>(nf, static_cast<std::int64_t>(text.size() / 8))));
  if (nv > static_cast<std::int64_t>(NONE) - 1) fail(name, "too many vertices: " + std::to_string(nv));
  for (std::int64_t i = 0; i < nv; ++i) {
    double c[3];
    for (double& x : c) {
      if (!tr.next(tok))
        fail(name, tr.line_number(), "truncated file: " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
      if (!detail::parse_double(tok, x)) fail(name, tr.line_number(), "not a number: '" + std::string(tok) + "'");
      if (!std::isfinite(x)) fail(name, tr.line_number(), "NaN or infinite coordinate");
    }
    s.vertices.push_back({c[0], c[1], c[2]});
    if (vertex_extras) tr.skip_line();
  }
  std::vector<Index> poly;
  for (std::int64_t f = 0; f < nf; ++f) {
    std::int64_t n;
    if (!tr.next(tok))
      fail(name, tr.line_number(), "truncated file: " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    const std::size_t ln = tr.line_number();
    if (!detail::parse_int64(tok, n) || n < 3)
      fail(name, ln, "bad face vertex count '" + std::string(tok) + "' (need an integer >= 3)");
    poly.clear();
    for (std::int64_t k = 0; k < n; ++k) {
      std::int64_t v;
      if (!tr.next(tok)) fail(name, tr.line_number(), "truncated file: face " + std::to_string(f) + " is cut");
      if (!detail::parse_int64(tok, v)) fail(name, tr.line_number(), "bad vertex index '" + std::string(tok) + "'");
      if (v < 0 || v >= nv)
        fail(name, tr.line_number(),
             "vertex index " + std::to_string(v) + " out of range [0, " + std::to_string(nv) + ")");
      poly.push_back(static_cast<Index>(v));
    }
    if (tr.line_number() == ln) tr.skip_line();  // colour columns after the indices
    for (std::size_t k = 1; k + 1 < poly.size(); ++k) s.triangles.push_back({poly[0], poly[k], poly[k + 1]});
  }
  if (s.triangles.empty()) fail(name, "no faces");
  return s;
}

TriangleSurface read_off(const std::string& path) { return parse_off(detail::read_file(path), path); }

void write_off(const std::string& path, const TriangleSurface& s) {
  detail::check_surface(s, path);
  std::string out = "OFF\n";
  detail::append_int(out, static_cast<std::int64_t>(s.vertices.size()));
  out += ' ';
  detail::append_int(out, static_cast<std::int64_t>(s.triangles.size()));
  out += " 0\n";
  for (const Point3& p : s.vertices) {
    detail::append_double(out, p.x), out += ' ';
    detail::append_double(out, p.y), out += ' ';
    detail::append_double(out, p.z), out += '\n';
  }
  for (const auto& t : s.triangles) {
    out += '3';
    for (Index v : t) out += ' ', detail::append_int(out, v);
    out += '\n';
  }
  detail::write_file(path, out);
}

}  // namespace tessera::io
