// SPDX-License-Identifier: MIT
#include "tessera/io/vtu.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "tessera/common/error.h"
#include "tessera/io/io_util.h"

namespace tessera::io {

using detail::fail;

namespace {

constexpr int kVtkTriangle = 5;
constexpr int kVtkTetra = 10;

void open_array(std::string& out, const char* type, const char* name, int components) {
  out += "        <DataArray type=\"";
  out += type;
  out += '"';
  if (name) out += " Name=\"", out += name, out += '"';
  if (components > 1) out += " NumberOfComponents=\"", detail::append_int(out, components), out += '"';
  out += " format=\"ascii\">\n";
}
void close_array(std::string& out) { out += "\n        </DataArray>\n"; }

void write_grid(const std::string& path, const std::vector<Point3>& pts,
                const std::vector<std::array<Index, 4>>* tets, const std::vector<int>* tet_labels,
                const std::vector<std::array<Index, 3>>* tris, const std::vector<int>* tri_labels) {
  const std::size_t nt = tets ? tets->size() : 0, nf = tris ? tris->size() : 0;
  std::string out;
  out.reserve(pts.size() * 64 + (nt + nf) * 48 + 1024);
  out += "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
         "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"";
  detail::append_int(out, static_cast<std::int64_t>(pts.size()));
  out += "\" NumberOfCells=\"";
  detail::append_int(out, static_cast<std::int64_t>(nt + nf));
  out += "\">\n      <Points>\n";
  open_array(out, "Float64", "Points", 3);
  for (const Point3& p : pts) {
    out += "          ";
    detail::append_double(out, p.x), out += ' ';
    detail::append_double(out, p.y), out += ' ';
    detail::append_double(out, p.z), out += '\n';
  }
  if (!pts.empty()) out.pop_back();
  close_array(out);
  out += "      </Points>\n      <Cells>\n";
  open_array(out, "Int64", "connectivity", 1);
  for (std::size_t t = 0; t < nt; ++t) {
    out += "          ";
    for (Index v : (*tets)[t]) detail::append_int(out, v), out += ' ';
    out.back() = '\n';
  }
  for (std::size_t t = 0; t < nf; ++t) {
    out += "          ";
    for (Index v : (*tris)[t]) detail::append_int(out, v), out += ' ';
    out.back() = '\n';
  }
  if (nt + nf) out.pop_back();
  close_array(out);
  open_array(out, "Int64", "offsets", 1);
  std::int64_t off = 0;
  for (std::size_t t = 0; t < nt + nf; ++t) {
    off += t < nt ? 4 : 3;
    out += (t % 16 == 0) ? (t ? "\n          " : "          ") : " ";
    detail::append_int(out, off);
  }
  close_array(out);
  open_array(out, "UInt8", "types", 1);
  for (std::size_t t = 0; t < nt + nf; ++t) {
    out += (t % 32 == 0) ? (t ? "\n          " : "          ") : " ";
    detail::append_int(out, t < nt ? kVtkTetra : kVtkTriangle);
  }
  close_array(out);
  out += "      </Cells>\n      <CellData Scalars=\"label\">\n";
  open_array(out, "Int32", "label", 1);
  for (std::size_t t = 0; t < nt + nf; ++t) {
    out += (t % 16 == 0) ? (t ? "\n          " : "          ") : " ";
    int v = 0;
    if (t < nt) v = (*tet_labels)[t];
    else if (tri_labels && !tri_labels->empty()) v = (*tri_labels)[t - nt];
    detail::append_int(out, v);
  }
  close_array(out);
  out += "      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  detail::write_file(path, out);
}

/// The value of attribute `attr` in the tag text `tag` (between '<' and '>'), if present.
std::optional<std::string_view> attribute(std::string_view tag, std::string_view attr) {
  std::size_t pos = 0;
  while ((pos = tag.find(attr, pos)) != std::string_view::npos) {
    const bool starts = pos > 0 && (tag[pos - 1] == ' ' || tag[pos - 1] == '\n' || tag[pos - 1] == '\t');
    std::size_t p = pos + attr.size();
    while (p < tag.size() && tag[p] == ' ') ++p;
    if (starts && p < tag.size() && tag[p] == '=') {
      ++p;
      while (p < tag.size() && tag[p] == ' ') ++p;
      if (p < tag.size() && (tag[p] == '"' || tag[p] == '\'')) {
        char q = tag[p];
        std::size_t e = tag.find(q, p + 1);
        if (e == std::string_view::npos) return std::nullopt;
        return tag.substr(p + 1, e - p - 1);
      }
    }
    pos += attr.size();
  }
  return std::nullopt;
}

struct Array {
  std::string_view name, type, format, body;
  std::size_t components = 1;
};

}  // namespace

void write_vtu(const std::string& path, const TetMesh& m, VtuCells cells) {
  detail::check_tet_mesh(m, path);
  if (cells == VtuCells::automatic) cells = m.tets.empty() ? VtuCells::triangles : VtuCells::tets;
  const bool t = cells == VtuCells::tets || cells == VtuCells::both;
  const bool f = cells == VtuCells::triangles || cells == VtuCells::both;
  write_grid(path, m.vertices, t ? &m.tets : nullptr, &m.tet_labels, f ? &m.triangles : nullptr,
             &m.triangle_patches);
}

void write_vtu(const std::string& path, const TriangleSurface& s) {
  detail::check_surface(s, path);
  write_grid(path, s.vertices, nullptr, nullptr, &s.triangles, &s.patches);
}

TetMesh parse_vtu(std::string_view text, const std::string& name) {
  if (detail::trim(text).empty()) fail(name, "empty file");
  if (text.find("<VTKFile") == std::string_view::npos || text.find("UnstructuredGrid") == std::string_view::npos)
    fail(name, "not a VTK UnstructuredGrid XML file");
  std::size_t piece = text.find("<Piece");
  if (piece == std::string_view::npos) fail(name, "no <Piece> element");
  std::size_t piece_end = text.find('>', piece);
  if (piece_end == std::string_view::npos) fail(name, "truncated file: <Piece> tag is cut");
  std::string_view ptag = text.substr(piece, piece_end - piece);
  std::int64_t npts = -1, ncells = -1;
  // from_chars stores the number of a prefix ("4x" gave 4): check the whole value parses.
  for (auto [attr, out] : {std::pair{"NumberOfPoints", &npts}, std::pair{"NumberOfCells", &ncells}})
    if (auto a = attribute(ptag, attr); a && !detail::parse_int64(*a, *out))
      fail(name, std::string("<Piece> has a bad ") + attr + " '" + std::string(*a) + "'");
  if (npts < 0 || ncells < 0) fail(name, "<Piece> needs NumberOfPoints and NumberOfCells");
  if (text.find("<Piece", piece_end) != std::string_view::npos) fail(name, "several <Piece> elements are not supported");

  // Collect the DataArrays with the section (Points, Cells, CellData, PointData) they sit in.
  std::optional<Array> points, conn, offsets, types, labels;
  std::size_t pos = piece_end;
  while ((pos = text.find("<DataArray", pos)) != std::string_view::npos) {
    std::size_t tag_end = text.find('>', pos);
    if (tag_end == std::string_view::npos) fail(name, "truncated file: <DataArray> tag is cut");
    std::string_view tag = text.substr(pos, tag_end - pos);
    Array a;
    a.name = attribute(tag, "Name").value_or("");
    a.type = attribute(tag, "type").value_or("");
    a.format = attribute(tag, "format").value_or("");
    if (auto c = attribute(tag, "NumberOfComponents")) {
      std::int64_t k;
      if (detail::parse_int64(*c, k) && k > 0) a.components = static_cast<std::size_t>(k);
    }
    const bool self_closing = tag.size() > 0 && tag.back() == '/';
    std::size_t body_end = self_closing ? tag_end : text.find("</DataArray>", tag_end);
    if (body_end == std::string_view::npos) fail(name, "truncated file: no </DataArray>");
    a.body = self_closing ? std::string_view() : text.substr(tag_end + 1, body_end - tag_end - 1);
    // Which section are we in? The last opening section tag before this array.
    std::string_view before = text.substr(0, pos);
    std::size_t ip = before.rfind("<Points"), ic = before.rfind("<Cells"), icd = before.rfind("<CellData"),
                ipd = before.rfind("<PointData");
    auto last = [](std::size_t v) { return v == std::string_view::npos ? 0 : v + 1; };
    std::size_t best = std::max({last(ip), last(ic), last(icd), last(ipd)});
    if (best == last(ip) && best) points = a;
    else if (best == last(ic) && best) {
      if (a.name == "connectivity") conn = a;
      else if (a.name == "offsets") offsets = a;
      else if (a.name == "types") types = a;
    } else if (best == last(icd) && best) {
      if (a.name == "label" || (!labels && (a.name == "medit:ref" || a.name == "patch" || a.name == "gmsh:physical")))
        labels = a;
    }
    pos = body_end;
  }
  auto need = [&](const std::optional<Array>& a, const char* what) -> const Array& {
    if (!a) fail(name, std::string("missing DataArray ") + what);
    if (a->format != "ascii")
      fail(name, std::string("DataArray ") + what + " has format '" + std::string(a->format) +
                     "': only format=\"ascii\" is supported");
    return *a;
  };
  auto ints = [&](const Array& a, std::size_t expected, const char* what) {
    std::vector<std::int64_t> v;
    v.reserve(expected);
    detail::TokenReader tr(a.body, false);
    std::string_view tok;
    while (tr.next(tok)) {
      std::int64_t x;
      if (!detail::parse_int64(tok, x)) fail(name, std::string("DataArray ") + what + ": not an integer '" + std::string(tok) + "'");
      if (v.size() >= expected) fail(name, std::string("DataArray ") + what + " has more values than expected");
      v.push_back(x);
    }
    if (v.size() != expected)
      fail(name, std::string("DataArray ") + what + " has " + std::to_string(v.size()) + " values, expected " +
                     std::to_string(expected));
    return v;
  };
  const std::size_t np = static_cast<std::size_t>(npts), nc = static_cast<std::size_t>(ncells);
  if (np > text.size() || nc > text.size()) fail(name, "NumberOfPoints/NumberOfCells exceed the file size");
  TetMesh m;
  {
    const Array& a = need(points, "Points");
    if (a.components != 3) fail(name, "Points must have 3 components");
    detail::TokenReader tr(a.body, false);
    std::string_view tok;
    std::vector<double> c;
    c.reserve(3 * np);
    while (tr.next(tok)) {
      double x;
      if (!detail::parse_double(tok, x)) fail(name, "Points: not a number '" + std::string(tok) + "'");
      if (!std::isfinite(x)) fail(name, "Points: NaN or infinite coordinate");
      if (c.size() >= 3 * np) fail(name, "Points has more values than NumberOfPoints says");
      c.push_back(x);
    }
    if (c.size() != 3 * np) fail(name, "header/data size mismatch: Points has " + std::to_string(c.size()) + " values, expected " + std::to_string(3 * np));
    m.vertices.resize(np);
    for (std::size_t i = 0; i < np; ++i) m.vertices[i] = {c[3 * i], c[3 * i + 1], c[3 * i + 2]};
  }
  std::vector<std::int64_t> ty = ints(need(types, "types"), nc, "types");
  std::vector<std::int64_t> off = ints(need(offsets, "offsets"), nc, "offsets");
  std::size_t total = 0;
  for (std::int64_t t : ty) {
    if (t == kVtkTetra) total += 4;
    else if (t == kVtkTriangle) total += 3;
    else fail(name, "unsupported VTK cell type " + std::to_string(t) + " (only 5 triangle and 10 tetra)");
  }
  std::vector<std::int64_t> cv = ints(need(conn, "connectivity"), total, "connectivity");
  std::vector<std::int64_t> lab = labels ? ints(need(labels, "label"), nc, "label") : std::vector<std::int64_t>(nc, 0);
  std::int64_t prev = 0;
  for (std::size_t c = 0; c < nc; ++c) {
    const std::int64_t k = ty[c] == kVtkTetra ? 4 : 3;
    if (off[c] != prev + k) fail(name, "offsets disagree with the cell types at cell " + std::to_string(c));
    if (lab[c] < std::numeric_limits<int>::min() || lab[c] > std::numeric_limits<int>::max())
      fail(name, "label out of the int range at cell " + std::to_string(c));
    for (std::int64_t j = prev; j < prev + k; ++j)
      if (cv[j] < 0 || cv[j] >= npts)
        fail(name, "cell " + std::to_string(c) + ": point index " + std::to_string(cv[j]) + " out of range");
    if (k == 4) {
      m.tets.push_back({static_cast<Index>(cv[prev]), static_cast<Index>(cv[prev + 1]),
                        static_cast<Index>(cv[prev + 2]), static_cast<Index>(cv[prev + 3])});
      m.tet_labels.push_back(static_cast<int>(lab[c]));
    } else {
      m.triangles.push_back({static_cast<Index>(cv[prev]), static_cast<Index>(cv[prev + 1]),
                             static_cast<Index>(cv[prev + 2])});
      m.triangle_patches.push_back(static_cast<int>(lab[c]));
    }
    prev += k;
  }
  return m;
}

TetMesh read_vtu(const std::string& path) { return parse_vtu(detail::read_file(path), path); }

}  // namespace tessera::io
