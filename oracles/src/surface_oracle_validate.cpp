// SPDX-License-Identifier: MIT
// SurfaceOracle, the input side: validation (closed, manifold, consistently oriented, no
// self-intersection), the index the queries use (AABB tree) and the scale.
// Self-intersection test for two triangles (v,a,b), (v,c,d) sharing
// only v: their intersection is convex and contains v; any other common point x makes the segment
// vx common to both; walking from v along it we leave one triangle through its boundary, either
// through its edge opposite v (that edge then meets the other triangle) or at a vertex end of a
// shared-direction edge (which is on the opposite edge too). So testing both opposite edges
// against the other triangle is exact and complete.
#include "tessera/oracles/surface_oracle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "tessera/common/error.h"
#include "tessera/kernel/predicates.h"
#include "tessera/oracles/triangle_tests.h"

namespace tessera::oracles {

using kernel::orient3d;

namespace {

std::string edge_name(Index a, Index b) {
  return "(" + std::to_string(std::min(a, b)) + ", " + std::to_string(std::max(a, b)) + ")";
}

struct HalfEdge {
  Index lo, hi, tri;
  bool forward;  // runs lo -> hi in its triangle
};

bool edges_and_fans_ok(const std::vector<std::array<Index, 3>>& T, std::size_t n_vertices,
                       std::vector<Index>& parent) {
  struct Out {
    Index to, tri;
  };
  std::vector<Index> start(n_vertices + 1, 0);
  for (const auto& tri : T)
    for (Index v : tri) ++start[v + 1];
  for (std::size_t v = 0; v < n_vertices; ++v) start[v + 1] += start[v];
  std::vector<Out> out(3 * T.size());
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < T.size(); ++t)
      for (std::size_t k = 0; k < 3; ++k) out[fill[T[t][k]]++] = {T[t][(k + 1) % 3], Index(t)};
  }
  for (std::size_t v = 0; v < n_vertices; ++v)  // buckets are small: insertion sort
    for (Index i = start[v] + 1; i < start[v + 1]; ++i)
      for (Index j = i; j > start[v] && out[j - 1].to > out[j].to; --j)
        std::swap(out[j - 1], out[j]);
  // The triangle holding the directed edge u -> v, NONE if none, or if several.
  auto tri_with = [&](Index u, Index v) {
    Index found = NONE;
    for (Index i = start[u]; i < start[u + 1] && out[i].to <= v; ++i)
      if (out[i].to == v) {
        if (found != NONE) return NONE;
        found = out[i].tri;
      }
    return found;
  };
  parent.resize(T.size());
  std::iota(parent.begin(), parent.end(), Index(0));
  auto find = [&](Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t u = 0; u < n_vertices; ++u)
    for (Index i = start[u]; i < start[u + 1]; ++i) {
      const Index v = out[i].to;
      if (i + 1 < start[u + 1] && out[i + 1].to == v) return false;  // u -> v twice
      const Index back = tri_with(v, Index(u));
      if (back == NONE) return false;  // no reverse, or several
      if (u < v) {
        const Index a = find(out[i].tri), b = find(back);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    }
  // One fan per vertex: across the edge {v, prev} lies the triangle holding v -> prev.
  for (std::size_t v = 0; v < n_vertices; ++v) {
    const std::size_t degree = start[v + 1] - start[v];
    if (degree == 0) continue;
    const Index t0 = out[start[v]].tri;
    Index t = t0;
    std::size_t steps = 0;
    do {
      const auto& tri = T[t];
      const int pos = tri[0] == v ? 0 : (tri[1] == v ? 1 : 2);
      t = tri_with(Index(v), tri[std::size_t((pos + 2) % 3)]);
      ++steps;
    } while (t != t0 && steps <= degree);
    if (steps != degree) return false;
  }
  return true;
}
}  // namespace

SurfaceOracle::SurfaceOracle(TriangleSurface surface, const SurfaceOptions& options)
    : surface_(std::move(surface)), options_(options) {
  validate_and_index();
  if (options_.check_self_intersections) check_self_intersections();
}

void SurfaceOracle::validate_and_index() {
  const auto& V = surface_.vertices;
  const auto& T = surface_.triangles;
  if (T.empty()) throw InvalidInput("surface: no triangles");
  if (!surface_.patches.empty() && surface_.patches.size() != T.size())
    throw InvalidInput("surface: " + std::to_string(surface_.patches.size()) + " patch ids for " +
                       std::to_string(T.size()) + " triangles");
  for (std::size_t v = 0; v < V.size(); ++v)
    if (!is_finite(V[v]))
      throw InvalidInput("surface: vertex " + std::to_string(v) + " has a non-finite coordinate");
  for (std::size_t t = 0; t < T.size(); ++t) {
    const auto& tri = T[t];
    for (Index v : tri)
      if (v >= V.size())
        throw InvalidInput("surface: triangle " + std::to_string(t) + " has vertex index " +
                           std::to_string(v) + " out of range (" + std::to_string(V.size()) +
                           " vertices)");
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      throw InvalidInput("surface: triangle " + std::to_string(t) +
                         " is degenerate (repeated vertex)");
    if (kernel::coplanar_orient(V[tri[0]], V[tri[1]], V[tri[2]]) == Sign::ZERO)
      throw InvalidInput("surface: triangle " + std::to_string(t) +
                         " is degenerate (collinear vertices " + std::to_string(tri[0]) + ", " +
                         std::to_string(tri[1]) + ", " + std::to_string(tri[2]) + ")");
  }
  // Edges: every undirected edge in exactly two triangles, run in opposite directions; one fan
  // of triangles around every vertex. The fast path accepts valid input; otherwise the sorting
  // path below finds the first problem in edge / vertex order and names it.
  std::vector<Index> parent;
  if (!edges_and_fans_ok(T, V.size(), parent)) {
    std::vector<HalfEdge> he;
    he.reserve(3 * T.size());
    for (std::size_t t = 0; t < T.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const Index a = T[t][std::size_t(k)], b = T[t][std::size_t((k + 1) % 3)];
        he.push_back({std::min(a, b), std::max(a, b), Index(t), a < b});
      }
    std::sort(he.begin(), he.end(), [](const HalfEdge& x, const HalfEdge& y) {
      return x.lo != y.lo ? x.lo < y.lo : (x.hi != y.hi ? x.hi < y.hi : x.tri < y.tri);
    });
    parent.assign(T.size(), 0);
    std::iota(parent.begin(), parent.end(), Index(0));
    auto find = [&](Index x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (std::size_t i = 0; i < he.size();) {
      std::size_t j = i;
      while (j < he.size() && he[j].lo == he[i].lo && he[j].hi == he[i].hi) ++j;
      const std::size_t n = j - i;
      if (n == 1)
        throw InvalidInput("surface: open boundary edge " + edge_name(he[i].lo, he[i].hi) +
                           " (only in triangle " + std::to_string(he[i].tri) + ")");
      if (n > 2) {
        std::string list;
        for (std::size_t k = i; k < j && k < i + 6; ++k)
          list += (k > i ? ", " : "") + std::to_string(he[k].tri);
        throw InvalidInput("surface: non-manifold edge " + edge_name(he[i].lo, he[i].hi) +
                           " shared by " + std::to_string(n) + " triangles (" + list +
                           (n > 6 ? ", ..." : "") + ")");
      }
      if (he[i].forward == he[i + 1].forward)
        throw InvalidInput("surface: inconsistent orientation at edge " +
                           edge_name(he[i].lo, he[i].hi) + " between triangles " +
                           std::to_string(he[i].tri) + " and " + std::to_string(he[i + 1].tri));
      const Index a = find(he[i].tri), b = find(he[i + 1].tri);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
      i = j;
    }
    // Non-manifold vertices: with manifold, consistently oriented edges, the triangles around a
    // vertex form cycles (fans); more than one fan means the surface is pinched there. Walk the
    // fan from one incident triangle: across the edge {v, prev} lies the triangle holding the
    // directed edge v -> prev.
    {
      struct Directed {
        Index from, to, tri;
      };
      std::vector<Directed> de;
      de.reserve(3 * T.size());
      for (std::size_t t = 0; t < T.size(); ++t)
        for (int k = 0; k < 3; ++k)
          de.push_back({T[t][std::size_t(k)], T[t][std::size_t((k + 1) % 3)], Index(t)});
      std::sort(de.begin(), de.end(), [](const Directed& x, const Directed& y) {
        return x.from != y.from ? x.from < y.from : x.to < y.to;
      });
      auto tri_with = [&](Index from, Index to) {
        const auto it = std::lower_bound(de.begin(), de.end(), Directed{from, to, 0},
                                         [](const Directed& x, const Directed& y) {
                                           return x.from != y.from ? x.from < y.from : x.to < y.to;
                                         });
        TESSERA_ASSERT(it != de.end() && it->from == from && it->to == to);
        return it->tri;
      };
      // Degree of every vertex = number of directed edges leaving it.
      for (std::size_t i = 0; i < de.size();) {
        std::size_t j = i;
        while (j < de.size() && de[j].from == de[i].from) ++j;
        const Index v = de[i].from;
        const std::size_t degree = j - i;
        Index t = de[i].tri;
        std::size_t steps = 0;
        do {
          const auto& tri = T[t];
          const int pos = tri[0] == v ? 0 : (tri[1] == v ? 1 : 2);
          const Index prev = tri[std::size_t((pos + 2) % 3)];
          t = tri_with(v, prev);
          ++steps;
        } while (t != de[i].tri && steps <= degree);
        if (steps != degree)
          throw InvalidInput("surface: non-manifold vertex " + std::to_string(v) +
                             " (its triangles form several fans; the surface is pinched there)");
        i = j;
      }
    }
    TESSERA_ASSERT_MSG(false, "edges_and_fans_ok rejected a surface the sorting path accepts");
  }
  auto find = [&](Index x) {
    while (parent[x] != x) x = parent[x];
    return x;
  };

  // Components in order of their first triangle, and their orientation from the volume sign.
  component_.assign(T.size(), -1);
  std::vector<int> comp_of_root(T.size(), -1);
  n_components_ = 0;
  for (std::size_t t = 0; t < T.size(); ++t) {
    const Index r = find(Index(t));
    if (comp_of_root[r] < 0) comp_of_root[r] = n_components_++;
    component_[t] = comp_of_root[r];
  }
  std::vector<double> volume(std::size_t(n_components_), 0.0);
  const Point3 ref = V[T[0][0]];  // translate for accuracy
  for (std::size_t t = 0; t < T.size(); ++t) {
    const Point3 a = V[T[t][0]] - ref, b = V[T[t][1]] - ref, c = V[T[t][2]] - ref;
    volume[std::size_t(component_[t])] += dot(a, cross(b, c));
  }
  orientation_.assign(std::size_t(n_components_), 1);
  for (int c = 0; c < n_components_; ++c)
    orientation_[std::size_t(c)] = volume[std::size_t(c)] < 0 ? -1 : 1;

  // Bounding box and sphere of the used vertices; the tree.
  std::vector<Box3> boxes(T.size());
  box_ = {V[T[0][0]], V[T[0][0]]};
  for (std::size_t t = 0; t < T.size(); ++t) {
    Box3 b{V[T[t][0]], V[T[t][0]]};
    for (Index v : T[t])
      for (std::size_t i = 0; i < 3; ++i) {
        b.lo[i] = std::min(b.lo[i], V[v][i]);
        b.hi[i] = std::max(b.hi[i], V[v][i]);
      }
    boxes[t] = b;
    for (std::size_t i = 0; i < 3; ++i) {
      box_.lo[i] = std::min(box_.lo[i], b.lo[i]);
      box_.hi[i] = std::max(box_.hi[i], b.hi[i]);
    }
  }
  const double diag = distance(box_.lo, box_.hi);
  sphere_ = {0.5 * (box_.lo + box_.hi), 0.5 * diag * (1 + 1e-12)};
  double scale = diag;
  for (std::size_t i = 0; i < 3; ++i)
    scale = std::max({scale, std::abs(box_.lo[i]), std::abs(box_.hi[i])});
  far_ = 4.0 * diag + 1.0;
  // Boxes are enlarged far beyond the rounding error of the slab test (~1e-15 relative).
  tree_.build(boxes, 1e-9 * scale);
}

void SurfaceOracle::check_self_intersections() const {
  const auto& V = surface_.vertices;
  const auto& T = surface_.triangles;
  // The tree gives the pairs of triangles whose exact boxes meet.
  tree_.query_pairs([&](Index pi, Index pj) {
    const Index i = std::min(pi, pj), j = std::max(pi, pj);
    const auto& ti = T[i];
    const auto& tj = T[j];
    int shared = 0;
    int si[3], sj[3];  // positions of shared vertices in ti / tj
    for (int x = 0; x < 3; ++x)
      for (int y = 0; y < 3; ++y)
        if (ti[std::size_t(x)] == tj[std::size_t(y)]) {
          si[shared] = x;
          sj[shared] = y;
          ++shared;
        }
    bool meet = false;
    if (shared == 0) {
      meet = triangles_meet(V[ti[0]], V[ti[1]], V[ti[2]], V[tj[0]], V[tj[1]], V[tj[2]]);
    } else if (shared == 1) {
      const Point3& v = V[ti[std::size_t(si[0])]];
      meet = triangles_meet_beyond_vertex(
          v, V[ti[std::size_t((si[0] + 1) % 3)]], V[ti[std::size_t((si[0] + 2) % 3)]],
          V[tj[std::size_t((sj[0] + 1) % 3)]], V[tj[std::size_t((sj[0] + 2) % 3)]]);
    } else if (shared == 2) {
      const int oi = 3 - si[0] - si[1], oj = 3 - sj[0] - sj[1];
      meet = triangles_overlap_beyond_edge(V[ti[std::size_t(si[0])]], V[ti[std::size_t(si[1])]],
                                           V[ti[std::size_t(oi)]], V[tj[std::size_t(oj)]]);
    } else {
      meet = true;  // the same three vertices twice
    }
    if (meet)
      throw InvalidInput("surface: self-intersection between triangles " + std::to_string(i) +
                         " and " + std::to_string(j));
    return true;
  });
}


}  // namespace tessera::oracles
