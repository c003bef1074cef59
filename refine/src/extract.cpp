// SPDX-License-Identifier: MIT
#include "extract.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "tessera/delaunay/huge_pages.h"

namespace tessera::refine {
namespace detail {
namespace {

// Vertices of a restricted facet oriented with the normal toward the lower label. The record's
// v[] is the facet of cell[0] seen from outside cell[0] (restricted_complex.cpp's table with
// the positive orientation of anatomy.h), i.e. its normal points into cell[1].
std::array<Index, 3> oriented(const RestrictedComplex& rc, const SurfaceFacet& f) {
  if (rc.label(f.cell[0]) > rc.label(f.cell[1])) return f.v;
  return {f.v[0], f.v[2], f.v[1]};
}

struct Renumber {
  std::vector<Index> map;
  std::vector<Point3>* out;
  const delaunay::Triangulation3* dt;
  Index operator()(Index v) {
    if (v >= map.size()) map.resize(std::max<std::size_t>(v + 1, 2 * map.size()), NONE);
    if (map[v] == NONE) {
      map[v] = Index(out->size());
      out->push_back(dt->point(v));
    }
    return map[v];
  }
};

// Room for `max_vertices` output vertices and the surface triangles (the live restricted
// facets), so that the pushes never reallocate: a reallocation copies into fresh pages, a page
// fault per 4 KiB, and holds both blocks at once.
void reserve_outputs(std::vector<Point3>& vertices, std::size_t max_vertices,
                     std::vector<std::array<Index, 3>>& triangles, std::vector<int>& patches,
                     const RestrictedComplex& rc) {
  vertices.reserve(max_vertices);
  triangles.reserve(rc.number_of_facets());
  patches.reserve(rc.number_of_facets());
}

}  // namespace

TriangleSurface extract_surface(const delaunay::Triangulation3& dt, const RestrictedComplex& rc,
                                std::vector<oracles::Sphere3>* balls) {
  TriangleSurface s;
  Renumber rn{{}, &s.vertices, &dt};
  rn.map.assign(dt.vertex_capacity(), NONE);
  // A closed surface has at most as many vertices as facets (V = F/2 + chi on each component,
  // where chi <= 2 <= F/2); more only where the complex is not manifold, and then the vector
  // grows. The triangulation's count would leave a volume mesh's worth of capacity in the
  // returned surface.
  reserve_outputs(s.vertices, std::min(dt.number_of_vertices(), rc.number_of_facets()), s.triangles, s.patches,
                  rc);
  if (balls) balls->reserve(balls->size() + rc.number_of_facets());
  for (std::size_t id = 0; id < rc.facet_capacity(); ++id) {
    const SurfaceFacet& f = rc.facet(Index(id));
    if (!f.alive) continue;
    const auto t = oriented(rc, f);
    s.triangles.push_back({rn(t[0]), rn(t[1]), rn(t[2])});
    s.patches.push_back(f.patch);
    if (balls) balls->push_back({f.center, std::sqrt(f.radius2)});
  }
  return s;
}

TetMesh extract_volume(const delaunay::Triangulation3& dt, const RestrictedComplex& rc, double& volume) {
  TetMesh m;
  Renumber rn{{}, &m.vertices, &dt};
  rn.map.assign(dt.vertex_capacity(), NONE);
  const std::size_t nc = dt.cell_capacity();
  auto kept = [&](std::size_t c) { return dt.is_cell_alive(Index(c)) && rc.label(Index(c)) != 0; };
  std::size_t labelled = 0;
  for (std::size_t c = 0; c < nc; ++c) labelled += kept(c);
  m.tets.reserve(labelled);
  m.tet_labels.reserve(labelled);
  delaunay::detail::advise_huge_pages_filled(m.tets, 0, labelled);  // (filled whole, below)
  delaunay::detail::advise_huge_pages_filled(m.tet_labels, 0, labelled);
  reserve_outputs(m.vertices, dt.number_of_vertices(), m.triangles, m.triangle_patches, rc);
  for (std::size_t c = 0; c < nc; ++c) {
    if (!kept(c)) continue;
    std::array<Index, 4> t;
    for (int k = 0; k < 4; ++k) t[k] = dt.vertex(Index(c), k);
    const Point3 &a = dt.point(t[0]), &b = dt.point(t[1]), &cc = dt.point(t[2]), &d = dt.point(t[3]);
    volume += dot(b - a, cross(cc - a, d - a)) / 6.0;
    m.tets.push_back({rn(t[0]), rn(t[1]), rn(t[2]), rn(t[3])});
    m.tet_labels.push_back(rc.label(Index(c)));
  }
  for (std::size_t id = 0; id < rc.facet_capacity(); ++id) {
    const SurfaceFacet& f = rc.facet(Index(id));
    if (!f.alive) continue;
    const auto t = oriented(rc, f);
    m.triangles.push_back({rn(t[0]), rn(t[1]), rn(t[2])});
    m.triangle_patches.push_back(f.patch);
  }
  return m;
}

double max_center_distance(const delaunay::Triangulation3& dt, const RestrictedComplex& rc) {
  double worst = 0;
  for (std::size_t id = 0; id < rc.facet_capacity(); ++id) {
    const SurfaceFacet& f = rc.facet(Index(id));
    if (!f.alive) continue;
    const Point3 c = triangle_circumcenter(dt.point(f.v[0]), dt.point(f.v[1]), dt.point(f.v[2]));
    worst = std::max(worst, distance(c, f.center));
  }
  return worst;
}

double max_surface_distance(const TriangleSurface& s, const oracles::Oracle& oracle) {
  double worst = 0;
  for (const auto& t : s.triangles) {
    const Point3 &a = s.vertices[t[0]], &b = s.vertices[t[1]], &c = s.vertices[t[2]];
    const Point3 g = (1.0 / 3.0) * (a + b + c);
    Point3 n = cross(b - a, c - a);
    const double nn = norm(n);
    if (!(nn > 0)) continue;
    n = (1.0 / nn) * n;
    const double r = distance(triangle_circumcenter(a, b, c), a);
    // Nearest crossing on either side of the centroid along the normal.
    double best = -1;
    if (auto h = oracle.intersect(g, g + r * n)) best = distance(h->point, g);
    if (auto h = oracle.intersect(g, g - r * n)) {
      const double d = distance(h->point, g);
      if (best < 0 || d < best) best = d;
    }
    if (best > worst) worst = best;
  }
  return worst;
}

}  // namespace detail

SurfaceStats surface_topology(const TriangleSurface& s) {
  SurfaceStats st;
  st.facets = s.triangles.size();
  std::vector<char> used(s.vertices.size(), 0);
  for (const auto& t : s.triangles)
    for (Index v : t) used[v] = 1;
  st.vertices = std::size_t(std::count(used.begin(), used.end(), 1));
  // Edges: undirected count and directed balance.
  struct EdgeInfo {
    int count = 0;
    int forward = 0;  // uses as (min, max)
    Index first_facet = NONE;
  };
  std::unordered_map<std::uint64_t, EdgeInfo> edges;
  edges.reserve(3 * s.triangles.size());
  std::vector<Index> parent(s.triangles.size());
  std::iota(parent.begin(), parent.end(), Index(0));
  auto find = [&](Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  bool oriented = true;
  for (std::size_t i = 0; i < s.triangles.size(); ++i) {
    const auto& t = s.triangles[i];
    for (int k = 0; k < 3; ++k) {
      const Index a = t[k], b = t[(k + 1) % 3];
      const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      EdgeInfo& e = edges[key];
      ++e.count;
      if (a < b) ++e.forward;
      if (e.first_facet == NONE)
        e.first_facet = Index(i);
      else
        parent[find(Index(i))] = find(e.first_facet);
    }
  }
  st.edges = edges.size();
  bool two = true, closed = true;
  for (const auto& [key, e] : edges) {
    if (e.count != 2) two = false;
    if (e.count < 2) closed = false;
    if (e.count != 2 || e.forward != 1) oriented = false;
  }
  int comps = 0;
  for (std::size_t i = 0; i < s.triangles.size(); ++i)
    if (find(Index(i)) == i) ++comps;
  st.components = comps;
  st.euler_characteristic = long(st.vertices) - long(st.edges) + long(st.facets);
  st.watertight = closed && !s.triangles.empty();
  st.oriented = oriented && !s.triangles.empty();
  // Vertex links: with every edge in two triangles, v is manifold iff its incident triangles form
  // one fan, i.e. they are connected through edges incident to v.
  bool vertex_ok = true;
  if (two) {
    std::vector<std::vector<Index>> inc(s.vertices.size());
    for (std::size_t i = 0; i < s.triangles.size(); ++i)
      for (Index v : s.triangles[i]) inc[v].push_back(Index(i));
    for (std::size_t v = 0; v < inc.size() && vertex_ok; ++v) {
      const auto& fan = inc[v];
      if (fan.empty()) continue;
      // Walk around v through shared edges.
      std::vector<char> seen(fan.size(), 0);
      std::vector<std::size_t> stack{0};
      seen[0] = 1;
      std::size_t reached = 1;
      while (!stack.empty()) {
        const auto& t = s.triangles[fan[stack.back()]];
        stack.pop_back();
        for (std::size_t j = 0; j < fan.size(); ++j) {
          if (seen[j]) continue;
          const auto& u = s.triangles[fan[j]];
          int shared = 0;
          for (Index a : t)
            for (Index b : u) shared += (a == b);
          if (shared >= 2) {
            seen[j] = 1;
            ++reached;
            stack.push_back(j);
          }
        }
      }
      if (reached != fan.size()) vertex_ok = false;
    }
  }
  st.manifold = two && vertex_ok && !s.triangles.empty();
  double min_angle = 180;
  for (const auto& t : s.triangles) {
    const Point3 &a = s.vertices[t[0]], &b = s.vertices[t[1]], &c = s.vertices[t[2]];
    const Point3 p[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
      const Point3 u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
      const double ang = std::atan2(norm(cross(u, w)), dot(u, w)) * 180.0 / M_PI;
      min_angle = std::min(min_angle, ang);
    }
  }
  st.min_facet_angle_deg = min_angle;
  return st;
}

}  // namespace tessera::refine
