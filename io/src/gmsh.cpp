// SPDX-License-Identifier: MIT
#include "tessera/io/gmsh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include "tessera/common/error.h"
#include "tessera/io/io_util.h"

namespace tessera::io {

using detail::fail;

namespace {

/// Distinct values, increasing; physical tag of each (value or shifted value).
struct Groups {
  std::vector<int> values;
  int shift = 0;  // physical tag = value + shift
  explicit Groups(const std::vector<int>& v) : values(v) {
    std::sort(values.begin(), values.end());
    values.erase(std::unique(values.begin(), values.end()), values.end());
    if (!values.empty() && values.front() < 1) shift = 1 - values.front();
  }
  int entity(int v) const {
    return static_cast<int>(std::lower_bound(values.begin(), values.end(), v) - values.begin()) + 1;
  }
};

void put_bbox(std::string& out, const std::array<double, 6>& b) {
  for (double v : b) detail::append_double(out, v), out += ' ';
}

/// Number of nodes of the MSH element types we can skip.
int nodes_of_type(std::int64_t t) {
  switch (t) {
    case 1: return 2;   case 2: return 3;   case 3: return 4;   case 4: return 4;
    case 5: return 8;   case 6: return 6;   case 7: return 5;   case 8: return 3;
    case 9: return 6;   case 10: return 9;  case 11: return 10; case 12: return 27;
    case 13: return 18; case 14: return 14; case 15: return 1;  case 16: return 8;
    case 17: return 20; case 18: return 15; case 19: return 13; case 20: return 9;
    case 21: return 10; case 26: return 4;  case 27: return 5;  case 28: return 6;
    case 29: return 20; case 36: return 16; case 37: return 25; case 92: return 64;
    default: return -1;
  }
}

}  // namespace

void write_gmsh(const std::string& path, const TetMesh& m) {
  detail::check_tet_mesh(m, path);
  if (m.tets.empty() && m.triangles.empty()) fail(path, "gmsh: the mesh has no element to write");
  const Groups pg(m.triangle_patches), lg(m.tet_labels);
  std::array<double, 6> bb{0, 0, 0, 0, 0, 0};
  if (!m.vertices.empty()) {
    bb = {m.vertices[0].x, m.vertices[0].y, m.vertices[0].z, m.vertices[0].x, m.vertices[0].y, m.vertices[0].z};
    for (const Point3& p : m.vertices)
      for (int a = 0; a < 3; ++a) bb[a] = std::min(bb[a], p[a]), bb[a + 3] = std::max(bb[a + 3], p[a]);
  }
  std::string out;
  out.reserve(m.vertices.size() * 72 + m.tets.size() * 48 + m.triangles.size() * 40 + 4096);
  out += "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n";
  detail::append_int(out, static_cast<std::int64_t>(pg.values.size() + lg.values.size()));
  out += '\n';
  for (int v : pg.values) {
    out += "2 ", detail::append_int(out, v + pg.shift), out += " \"patch=", detail::append_int(out, v), out += "\"\n";
  }
  for (int v : lg.values) {
    out += "3 ", detail::append_int(out, v + lg.shift), out += " \"label=", detail::append_int(out, v), out += "\"\n";
  }
  out += "$EndPhysicalNames\n$Entities\n0 0 ";
  detail::append_int(out, static_cast<std::int64_t>(pg.values.size()));
  out += ' ';
  detail::append_int(out, static_cast<std::int64_t>(lg.values.size()));
  out += '\n';
  // Entities: tag, bounding box, one physical tag, no bounding entities.
  for (std::size_t i = 0; i < pg.values.size(); ++i) {
    detail::append_int(out, static_cast<std::int64_t>(i + 1)), out += ' ';
    put_bbox(out, bb);
    out += "1 ", detail::append_int(out, pg.values[i] + pg.shift), out += " 0\n";
  }
  for (std::size_t i = 0; i < lg.values.size(); ++i) {
    detail::append_int(out, static_cast<std::int64_t>(i + 1)), out += ' ';
    put_bbox(out, bb);
    out += "1 ", detail::append_int(out, lg.values[i] + lg.shift), out += " 0\n";
  }
  out += "$EndEntities\n$Nodes\n";
  const std::int64_t nv = static_cast<std::int64_t>(m.vertices.size());
  out += nv ? "1 " : "0 ";
  detail::append_int(out, nv), out += " 1 ", detail::append_int(out, nv), out += '\n';
  if (nv) {
    out += m.tets.empty() ? "2 1 0 " : "3 1 0 ";
    detail::append_int(out, nv), out += '\n';
    for (std::int64_t i = 1; i <= nv; ++i) detail::append_int(out, i), out += '\n';
    for (const Point3& p : m.vertices) {
      detail::append_double(out, p.x), out += ' ';
      detail::append_double(out, p.y), out += ' ';
      detail::append_double(out, p.z), out += '\n';
    }
  }
  out += "$EndNodes\n$Elements\n";
  // One block per (dimension, entity); elements keep their order inside a block.
  std::vector<std::vector<std::size_t>> tri_blocks(pg.values.size()), tet_blocks(lg.values.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) tri_blocks[pg.entity(m.triangle_patches[t]) - 1].push_back(t);
  for (std::size_t t = 0; t < m.tets.size(); ++t) tet_blocks[lg.entity(m.tet_labels[t]) - 1].push_back(t);
  const std::int64_t ne = static_cast<std::int64_t>(m.triangles.size() + m.tets.size());
  detail::append_int(out, static_cast<std::int64_t>(tri_blocks.size() + tet_blocks.size())), out += ' ';
  detail::append_int(out, ne), out += " 1 ", detail::append_int(out, ne), out += '\n';
  std::int64_t tag = 1;
  for (std::size_t b = 0; b < tri_blocks.size(); ++b) {
    out += "2 ", detail::append_int(out, static_cast<std::int64_t>(b + 1)), out += " 2 ";
    detail::append_int(out, static_cast<std::int64_t>(tri_blocks[b].size())), out += '\n';
    for (std::size_t t : tri_blocks[b]) {
      detail::append_int(out, tag++);
      for (Index v : m.triangles[t]) out += ' ', detail::append_int(out, static_cast<std::int64_t>(v) + 1);
      out += '\n';
    }
  }
  for (std::size_t b = 0; b < tet_blocks.size(); ++b) {
    out += "3 ", detail::append_int(out, static_cast<std::int64_t>(b + 1)), out += " 4 ";
    detail::append_int(out, static_cast<std::int64_t>(tet_blocks[b].size())), out += '\n';
    for (std::size_t t : tet_blocks[b]) {
      detail::append_int(out, tag++);
      for (Index v : m.tets[t]) out += ' ', detail::append_int(out, static_cast<std::int64_t>(v) + 1);
      out += '\n';
    }
  }
  out += "$EndElements\n";
  detail::write_file(path, out);
}

TetMesh parse_gmsh(std::string_view text, const std::string& name) {
  if (detail::trim(text).empty()) fail(name, "empty file");
  detail::TokenReader tr(text, false);
  std::string_view tok;
  auto next = [&](const char* what) {
    if (!tr.next(tok)) fail(name, tr.line_number(), std::string("truncated file: expected ") + what);
    return tok;
  };
  auto next_int = [&](const char* what) {
    std::int64_t v;
    next(what);
    if (!detail::parse_int64(tok, v)) fail(name, tr.line_number(), std::string("bad ") + what + ": '" + std::string(tok) + "'");
    return v;
  };
  auto next_count = [&](const char* what) {
    std::int64_t v = next_int(what);
    if (v < 0 || static_cast<std::uint64_t>(v) > text.size())
      fail(name, tr.line_number(), std::string("bad ") + what + " " + std::to_string(v));
    return static_cast<std::size_t>(v);
  };
  auto next_double = [&]() {
    double v;
    next("a coordinate");
    if (!detail::parse_double(tok, v)) fail(name, tr.line_number(), "not a number: '" + std::string(tok) + "'");
    if (!std::isfinite(v)) fail(name, tr.line_number(), "NaN or infinite coordinate");
    return v;
  };
  auto as_int = [&](std::int64_t v) {
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
      fail(name, tr.line_number(), "tag out of the int range");
    return static_cast<int>(v);
  };
  std::map<std::pair<int, std::int64_t>, int> name_value;   // (dim, physical tag) -> value from the name
  std::map<std::pair<int, std::int64_t>, std::int64_t> entity_phys;  // (dim, entity) -> first physical tag
  std::unordered_map<std::int64_t, Index> node_index;
  TetMesh m;
  struct Raw {
    int dim;
    std::int64_t entity;
    std::int64_t nodes[4];
    std::size_t line;
  };
  std::vector<Raw> raw;
  bool saw_format = false;
  while (tr.next(tok)) {
    const std::size_t ln = tr.line_number();
    if (tok.empty() || tok[0] != '$') fail(name, ln, "expected a $Section, got '" + std::string(tok) + "'");
    const std::string sec(tok.substr(1));
    if (sec == "MeshFormat") {
      next("version");
      if (tok != "4.1") fail(name, ln, "unsupported MSH version " + std::string(tok) + " (only 4.1 ASCII)");
      if (next_int("file type") != 0) fail(name, ln, "binary MSH is not supported (only 4.1 ASCII)");
      next_int("data size");
      saw_format = true;
    } else if (!saw_format) {
      fail(name, ln, "bad header: $MeshFormat must come first");
    } else if (sec == "PhysicalNames") {
      std::size_t n = next_count("physical name count");
      for (std::size_t i = 0; i < n; ++i) {
        int dim = as_int(next_int("dimension"));
        std::int64_t tag = next_int("physical tag");
        // The name is a quoted string that may contain spaces: read tokens up to the closing quote.
        std::string nm(next("a name"));
        while (nm.size() < 2 || nm.back() != '"') nm += ' ', nm += next("a name");
        nm = nm.substr(1, nm.size() - 2);
        std::int64_t v;
        for (const char* prefix : {"patch=", "label="})
          if (nm.rfind(prefix, 0) == 0 && detail::parse_int64(std::string_view(nm).substr(6), v))
            name_value[{dim, tag}] = as_int(v);
      }
    } else if (sec == "Entities") {
      std::size_t counts[4];
      for (std::size_t& c : counts) c = next_count("entity count");
      for (int dim = 0; dim < 4; ++dim)
        for (std::size_t i = 0; i < counts[dim]; ++i) {
          std::int64_t tag = next_int("entity tag");
          for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) next_double();
          std::size_t np = next_count("physical tag count");
          for (std::size_t j = 0; j < np; ++j) {
            std::int64_t p = next_int("physical tag");
            if (j == 0) entity_phys[{dim, tag}] = p;
          }
          if (dim > 0) {
            std::size_t nb = next_count("bounding entity count");
            for (std::size_t j = 0; j < nb; ++j) next_int("bounding entity");
          }
        }
    } else if (sec == "PartitionedEntities") {
      fail(name, ln, "partitioned MSH files are not supported");
    } else if (sec == "Nodes") {
      std::size_t blocks = next_count("node block count");
      std::size_t total = next_count("node count");
      next_int("min node tag"), next_int("max node tag");
      // A node takes at least 8 bytes of text (tag and three coordinates).
      m.vertices.reserve(std::min(total, text.size() / 8));
      node_index.reserve(std::min(total, text.size() / 8));
      for (std::size_t b = 0; b < blocks; ++b) {
        int dim = as_int(next_int("entity dimension"));
        next_int("entity tag");
        std::int64_t param = next_int("parametric flag");
        std::size_t n = next_count("node count");
        std::vector<std::int64_t> tags(n);
        for (auto& t : tags) t = next_int("node tag");
        for (std::size_t i = 0; i < n; ++i) {
          double x = next_double(), y = next_double(), z = next_double();
          if (param) for (int k = 0; k < dim; ++k) next_double();
          if (m.vertices.size() >= NONE - 1) fail(name, tr.line_number(), "too many nodes");
          if (!node_index.emplace(tags[i], static_cast<Index>(m.vertices.size())).second)
            fail(name, tr.line_number(), "duplicate node tag " + std::to_string(tags[i]));
          m.vertices.push_back({x, y, z});
        }
      }
    } else if (sec == "Elements") {
      std::size_t blocks = next_count("element block count");
      next_count("element count");
      next_int("min element tag"), next_int("max element tag");
      for (std::size_t b = 0; b < blocks; ++b) {
        int dim = as_int(next_int("entity dimension"));
        std::int64_t entity = next_int("entity tag");
        std::int64_t type = next_int("element type");
        std::size_t n = next_count("element count");
        int k = nodes_of_type(type);
        if (k < 0) fail(name, tr.line_number(), "unsupported element type " + std::to_string(type));
        for (std::size_t i = 0; i < n; ++i) {
          next_int("element tag");
          Raw r{dim, entity, {0, 0, 0, 0}, tr.line_number()};
          for (int j = 0; j < k; ++j) {
            std::int64_t v = next_int("node tag");
            if (j < 4) r.nodes[j] = v;
          }
          if (type == 2 || type == 4) {
            r.dim = type == 2 ? 2 : 3;
            raw.push_back(r);
          }
        }
      }
    } else if (sec.rfind("End", 0) == 0) {
      fail(name, ln, "unexpected '" + std::string(tok) + "'");
    } else {
      // Unknown section ($NodeData, $Periodic, ...): skip to its end marker.
      const std::string end = "$End" + sec;
      bool found = false;
      while (tr.next(tok))
        if (tok == end) { found = true; break; }
      if (!found) fail(name, tr.line_number(), "truncated file: no " + end);
      continue;
    }
    next("section end");
    if (tok != "$End" + sec) fail(name, tr.line_number(), "expected $End" + sec + ", got '" + std::string(tok) + "'");
  }
  if (!saw_format) fail(name, "bad header: no $MeshFormat");
  for (const Raw& r : raw) {
    int value;
    auto ep = entity_phys.find({r.dim, r.entity});
    if (ep == entity_phys.end()) {
      value = as_int(r.entity);
    } else {
      auto nv = name_value.find({r.dim, ep->second});
      value = nv != name_value.end() ? nv->second : as_int(ep->second);
    }
    Index v[4];
    for (int j = 0; j < (r.dim == 2 ? 3 : 4); ++j) {
      auto it = node_index.find(r.nodes[j]);
      if (it == node_index.end()) fail(name, r.line, "unknown node tag " + std::to_string(r.nodes[j]));
      v[j] = it->second;
    }
    if (r.dim == 2) {
      m.triangles.push_back({v[0], v[1], v[2]});
      m.triangle_patches.push_back(value);
    } else {
      m.tets.push_back({v[0], v[1], v[2], v[3]});
      m.tet_labels.push_back(value);
    }
  }
  if (m.vertices.empty()) fail(name, "no nodes");
  return m;
}

TetMesh read_gmsh(const std::string& path) { return parse_gmsh(detail::read_file(path), path); }

}  // namespace tessera::io
