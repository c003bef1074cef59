// SPDX-License-Identifier: MIT
#include "tessera/io/obj.h"

#include <charconv>
#include <cstring>
#include <cmath>

#include "tessera/common/error.h"
#include "tessera/io/io_util.h"

namespace tessera::io {

using detail::fail;

namespace {
inline bool blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
}  // namespace

TriangleSurface parse_obj(std::string_view text, const std::string& name) {
  if (detail::trim(text).empty()) fail(name, "empty file");
  TriangleSurface s;
  s.vertices.reserve(text.size() / 40);
  s.triangles.reserve(text.size() / 20);
  std::vector<std::int64_t> corner;
  std::int64_t max_index = 0;       // largest positive index seen, checked once all vertices are known
  std::size_t max_index_line = 0;
  std::size_t line_no = 0;
  const char* p = text.data();
  const char* const end = p + text.size();
  while (p < end) {
    ++line_no;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (!eol) eol = end;
    const char* q = p;
    p = eol + 1;
    while (q < eol && blank(*q)) ++q;
    if (q + 1 >= eol || q[1] == '\0') continue;
    if (q[0] == 'v' && blank(q[1])) {
      q += 2;
      double c[3];
      for (double& x : c) {
        while (q < eol && blank(*q)) ++q;
        const char* t = q;
        while (q < eol && !blank(*q)) ++q;
        if (t == q) fail(name, line_no, "vertex needs 3 coordinates");
        if (!detail::parse_double(std::string_view(t, static_cast<std::size_t>(q - t)), x))
          fail(name, line_no, "not a number: '" + std::string(t, q) + "'");
        if (!std::isfinite(x)) fail(name, line_no, "NaN or infinite coordinate");
      }
      if (s.vertices.size() >= NONE - 1) fail(name, line_no, "too many vertices");
      s.vertices.push_back({c[0], c[1], c[2]});
    } else if (q[0] == 'f' && blank(q[1])) {
      q += 2;
      corner.clear();
      while (true) {
        while (q < eol && blank(*q)) ++q;
        if (q >= eol || *q == '#') break;
        const char* t = q;
        while (q < eol && !blank(*q)) ++q;
        const char* slash = t;
        while (slash < q && *slash != '/') ++slash;
        std::int64_t v;
        if (!detail::parse_int64(std::string_view(t, static_cast<std::size_t>(slash - t)), v))
          fail(name, line_no, "bad face corner '" + std::string(t, q) + "'");
        if (v < 0) {
          v += static_cast<std::int64_t>(s.vertices.size());
          if (v < 0) fail(name, line_no, "negative index " + std::string(t, slash) + " before that many vertices");
        } else if (v == 0) {
          fail(name, line_no, "vertex index 0 (OBJ indices start at 1)");
        } else {
          --v;
          if (v > max_index) max_index = v, max_index_line = line_no;
        }
        corner.push_back(v);
      }
      if (corner.size() < 3) fail(name, line_no, "face with fewer than 3 corners");
      for (std::size_t k = 1; k + 1 < corner.size(); ++k)
        s.triangles.push_back({static_cast<Index>(corner[0]), static_cast<Index>(corner[k]),
                               static_cast<Index>(corner[k + 1])});
    }
  }
  if (max_index >= static_cast<std::int64_t>(s.vertices.size()) && !s.triangles.empty())
    fail(name, max_index_line,
         "vertex index " + std::to_string(max_index + 1) + " out of range (" + std::to_string(s.vertices.size()) +
             " vertices)");
  if (s.vertices.empty()) fail(name, "no vertices");
  if (s.triangles.empty()) fail(name, "no faces");
  return s;
}

TriangleSurface read_obj(const std::string& path) { return parse_obj(detail::read_file(path), path); }

void write_obj(const std::string& path, const TriangleSurface& s) {
  detail::check_surface(s, path);
  std::string out = "# tessera\n";
  out.reserve(s.vertices.size() * 60 + s.triangles.size() * 24);
  for (const Point3& p : s.vertices) {
    out += "v ";
    detail::append_double(out, p.x), out += ' ';
    detail::append_double(out, p.y), out += ' ';
    detail::append_double(out, p.z), out += '\n';
  }
  for (const auto& t : s.triangles) {
    out += 'f';
    for (Index v : t) out += ' ', detail::append_int(out, static_cast<std::int64_t>(v) + 1);
    out += '\n';
  }
  detail::write_file(path, out);
}

}  // namespace tessera::io
