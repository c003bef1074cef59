// SPDX-License-Identifier: MIT
#include "tessera/io/xyz.h"

#include <cmath>

#include "tessera/common/error.h"
#include "tessera/io/io_util.h"

namespace tessera::io {

std::vector<WeightedPoint3> PointSet::weighted_points3() const {
  TESSERA_ASSERT(dim == 3);
  std::vector<WeightedPoint3> r(points3.size());
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = {points3[i], weighted ? weights[i] : 0.0};
  return r;
}

std::vector<WeightedPoint4> PointSet::weighted_points4() const {
  TESSERA_ASSERT(dim == 4);
  std::vector<WeightedPoint4> r(points4.size());
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = {points4[i], weighted ? weights[i] : 0.0};
  return r;
}

PointSet parse_xyz(std::string_view text, int dim, bool weighted, const std::string& name) {
  using namespace detail;
  if (dim != 3 && dim != 4) fail(name, "dimension must be 3 or 4, got " + std::to_string(dim));
  PointSet ps;
  ps.dim = dim;
  ps.weighted = weighted;
  const std::size_t cols = static_cast<std::size_t>(dim) + (weighted ? 1 : 0);
  LineReader lines(text);
  std::string_view line;
  std::vector<std::string_view> tok;
  double v[5];
  while (lines.next(line)) {
    std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    if (split(line, tok) == 0) continue;
    const std::size_t ln = lines.line_number();
    if (tok.size() != cols)
      fail(name, ln,
           "expected " + std::to_string(cols) + " columns (" + (dim == 3 ? "x y z" : "x y z t") +
               (weighted ? " w" : "") + "), got " + std::to_string(tok.size()));
    for (std::size_t c = 0; c < cols; ++c) {
      if (!parse_double(tok[c], v[c])) fail(name, ln, "not a number: '" + std::string(tok[c]) + "'");
      if (!std::isfinite(v[c])) fail(name, ln, "NaN or infinite value: '" + std::string(tok[c]) + "'");
    }
    if (dim == 3)
      ps.points3.push_back({v[0], v[1], v[2]});
    else
      ps.points4.push_back({{v[0], v[1], v[2], v[3]}});
    if (weighted) ps.weights.push_back(v[dim]);
  }
  if (ps.size() == 0) fail(name, "empty file (no points)");
  return ps;
}

PointSet read_xyz(const std::string& path, int dim, bool weighted) {
  return parse_xyz(detail::read_file(path), dim, weighted, path);
}

namespace {
template <class F>
void write_lines(const std::string& path, std::size_t n, F&& row) {
  std::string out;
  out.reserve(n * 64);
  for (std::size_t i = 0; i < n; ++i) {
    row(out, i);
    out += '\n';
  }
  detail::write_file(path, out);
}
void put(std::string& out, double v, bool space = true) {
  if (space) out += ' ';
  detail::append_double(out, v);
}
}  // namespace

void write_xyz(const std::string& path, const PointSet& ps) {
  if (ps.dim != 3 && ps.dim != 4) detail::fail(path, "write_xyz: dimension must be 3 or 4");
  if (ps.weighted && ps.weights.size() != ps.size())
    detail::fail(path, "write_xyz: weights size does not match the number of points");
  write_lines(path, ps.size(), [&](std::string& out, std::size_t i) {
    if (ps.dim == 3) {
      put(out, ps.points3[i].x, false), put(out, ps.points3[i].y), put(out, ps.points3[i].z);
    } else {
      put(out, ps.points4[i][0], false);
      for (int c = 1; c < 4; ++c) put(out, ps.points4[i][c]);
    }
    if (ps.weighted) put(out, ps.weights[i]);
  });
}

void write_xyz(const std::string& path, std::span<const Point3> p) {
  write_lines(path, p.size(), [&](std::string& out, std::size_t i) {
    put(out, p[i].x, false), put(out, p[i].y), put(out, p[i].z);
  });
}

void write_xyz(const std::string& path, std::span<const WeightedPoint3> p) {
  write_lines(path, p.size(), [&](std::string& out, std::size_t i) {
    put(out, p[i].p.x, false), put(out, p[i].p.y), put(out, p[i].p.z), put(out, p[i].w);
  });
}

void write_xyz(const std::string& path, std::span<const Point4> p) {
  write_lines(path, p.size(), [&](std::string& out, std::size_t i) {
    put(out, p[i][0], false);
    for (int c = 1; c < 4; ++c) put(out, p[i][c]);
  });
}

void write_xyz(const std::string& path, std::span<const WeightedPoint4> p) {
  write_lines(path, p.size(), [&](std::string& out, std::size_t i) {
    put(out, p[i].p[0], false);
    for (int c = 1; c < 4; ++c) put(out, p[i].p[c]);
    put(out, p[i].w);
  });
}

}  // namespace tessera::io
