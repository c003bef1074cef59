// SPDX-License-Identifier: MIT
// Polyhedral-surface oracle. Self-intersection test for two triangles (v,a,b), (v,c,d) sharing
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

/// Deterministic pseudo-random unit direction number k (splitmix64).
Point3 ray_direction(std::uint64_t k) {
  auto next = [&k]() {
    std::uint64_t z = (k += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return double(z >> 11) * 0x1.0p-53 * 2.0 - 1.0;
  };
  for (;;) {
    const Point3 d{next(), next(), next()};
    const double n = norm(d);
    if (n > 0.1 && n <= 1.0) return (1.0 / n) * d;
  }
}

struct HalfEdge {
  Index lo, hi, tri;
  bool forward;  // runs lo -> hi in its triangle
};


// The crossing of segment ab at parameter t with the surface feature it goes through: the
// triangle (n = 3), an edge (n = 2) or a vertex (n = 1, the crossing is that vertex). A
// coordinate that the segment keeps constant (a_k == b_k), or that every point of the feature
// shares (an axis-aligned face or edge), is taken exactly; the others are a + t (b - a), kept in
// the segment's box. a + t (b - a) alone rounds a point of the face z = 0.5 to
// 0.49999999999999994 and a point of an edge off the edge: samples one ulp inside a planar face
// or beside a sharp edge made the restricted Delaunay triangulation of an axis-aligned cube
// collapse into ever smaller facets (runaway refinement on some of its faces and edges).
Point3 crossing_point(const Point3& a, const Point3& b, double t, const Point3* const* f, int n) {
  if (t <= 0.0) return a;
  if (t >= 1.0) return b;
  if (n == 1) return *f[0];
  Point3 x;
  for (std::size_t k = 0; k < 3; ++k) {
    bool shared = n > 0;
    for (int i = 1; i < n; ++i) shared = shared && (*f[i])[k] == (*f[0])[k];
    if (a[k] == b[k]) {
      x[k] = a[k];
    } else if (shared) {
      x[k] = (*f[0])[k];
    } else {
      x[k] = std::clamp(a[k] + t * (b[k] - a[k]), std::min(a[k], b[k]), std::max(a[k], b[k]));
    }
  }
  return x;
}

// Exact: the bounding boxes of segment ab and triangle pqr are disjoint (no orient3d needed).
bool boxes_apart(const Point3& a, const Point3& b, const Point3& p, const Point3& q, const Point3& r) {
  for (std::size_t i = 0; i < 3; ++i)
    if (std::max(a[i], b[i]) < std::min({p[i], q[i], r[i]}) ||
        std::min(a[i], b[i]) > std::max({p[i], q[i], r[i]}))
      return true;
  return false;
}

// The exact signs o[k] of the line ab against the edges (v_k, v_k+1) of triangle pqr; false when
// the line misses the closed triangle (mixed signs; the first two often decide, then o[2] is
// not computed).
bool line_meets_triangle(const Point3& a, const Point3& b, const Point3& p, const Point3& q,
                         const Point3& r, Sign o[3]) {
  o[0] = orient3d(a, b, p, q), o[1] = orient3d(a, b, q, r);
  if (o[0] != o[1] && o[0] != Sign::ZERO && o[1] != Sign::ZERO) return false;
  o[2] = orient3d(a, b, r, p);
  const bool pos = o[0] == Sign::POSITIVE || o[1] == Sign::POSITIVE || o[2] == Sign::POSITIVE;
  const bool neg = o[0] == Sign::NEGATIVE || o[1] == Sign::NEGATIVE || o[2] == Sign::NEGATIVE;
  return !(pos && neg);
}

// The feature of a triangle that a segment meeting it (not in its plane) goes through, from the
// exact signs o[k] of the segment against its edges k = (v_k, v_k+1): its local vertices are
// written to f, their number returned (3: the open triangle, 2: an edge, 1: a vertex).
int contact_feature(const Sign o[3], int f[3]) {
  int zeros = 0, last = -1;
  for (int k = 0; k < 3; ++k)
    if (o[k] == Sign::ZERO) ++zeros, last = k;
  if (zeros == 1) {
    f[0] = last, f[1] = (last + 1) % 3;
    return 2;
  }
  if (zeros == 2)  // two edges through the contact: edges k and k + 1 share vertex k + 1
    for (int k = 0; k < 3; ++k)
      if (o[k] == Sign::ZERO && o[(k + 1) % 3] == Sign::ZERO) {
        f[0] = (k + 1) % 3;
        return 1;
      }
  f[0] = 0, f[1] = 1, f[2] = 2;
  return 3;
}

// Fast path of the edge and vertex checks of validate_and_index(): directed edges bucketed by
// their start vertex (counting sort, each bucket sorted by end vertex). True iff every directed
// edge u -> v occurs once and its reverse v -> u once (every edge in exactly two triangles, run in
// opposite directions) and the triangles around every vertex form one fan; `parent` is then the
// union-find forest of the triangles joined across their edges. False leaves the diagnosis (and
// the message) to the sorting path.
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

int SurfaceOracle::crossing_weight(const Point3& p, const Point3& q, Index t, Sign s1,
                                   bool& degenerate) const {
  const auto& V = surface_.vertices;
  const auto& T = surface_.triangles;
  const Point3 &a = V[T[t][0]], &b = V[T[t][1]], &c = V[T[t][2]];
  Sign o[3];
  if (!line_meets_triangle(p, q, a, b, c, o)) return 0;  // misses
  if (o[0] == Sign::ZERO || o[1] == Sign::ZERO || o[2] == Sign::ZERO) {
    degenerate = true;  // through an edge or a vertex
    return 0;
  }
  return side_weight(t, s1);
}

int SurfaceOracle::side_weight(Index t, Sign s1) const {
  // Leaving through the back (p behind the outward normal) counts +1.
  return (s1 == Sign::NEGATIVE ? 1 : -1) * orientation_[std::size_t(component_[t])];
}

int SurfaceOracle::winding(const Point3& p) const {
  // Outside the (exact) vertex box nothing encloses p; this also keeps the far point of the ray
  // beyond the box for every p tested below (far_ > the box diagonal).
  for (std::size_t i = 0; i < 3; ++i)
    if (p[i] < box_.lo[i] || p[i] > box_.hi[i]) return 0;
  const auto& V = surface_.vertices;
  const auto& T = surface_.triangles;
  // The ray leaves through the nearest face of the box (the axis direction towards it, tilted by
  // a pseudo-random vector of length <= 0.5 so that it does not run along the axis-aligned
  // features of CAD models): it meets far fewer triangles and tree nodes than a ray across the
  // whole model. Any far point outside the box is a valid reference (winding 0 there).
  std::size_t axis = 0;
  int side = -1;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < 3; ++i) {
    if (p[i] - box_.lo[i] < nearest) nearest = p[i] - box_.lo[i], axis = i, side = -1;
    if (box_.hi[i] - p[i] < nearest) nearest = box_.hi[i] - p[i], axis = i, side = 1;
  }
  // A point exactly on the surface belongs to the side behind the surface (the closed set of
  // the inside): found on the first ray (p on a triangle), then the ray is re-shot inward
  // through the whole model. Without this, boundary points of an axis-aligned box (whose faces
  // are its bounding box's) were all outside, and a cube whose cells all had circumcenters on
  // its faces came out as an empty mesh. At an edge or a vertex the inward direction is behind
  // the planes of all the triangles through p (minus the sum of their unit outward normals),
  // tilted by less than its angle to the nearest of those planes: the tilt of a single face's
  // normal could leave the solid at once through a neighbouring face, and label a point on an
  // edge of a cube outside.
  bool inward = false;
  Point3 inward_dir{0, 0, 0};
  double tilt = 0.25;
  for (std::uint64_t attempt = 0;; ++attempt) {
    Point3 dir;
    double len;
    if (inward) {
      dir = inward_dir + tilt * ray_direction(attempt * 7919u + 17u);
      len = far_ / norm(dir);
    } else if (attempt == 0 && options_.first_ray_direction) {
      dir = (1.0 / norm(*options_.first_ray_direction)) * *options_.first_ray_direction;
      len = far_;
    } else {
      dir = 0.5 * ray_direction(attempt * 7919u + 17u);
      dir[axis] = double(side);
      // Beyond the face along `axis` (the axis component is exactly +-1): outside the box.
      len = nearest + 1e-3 * far_;
    }
    const Point3 q = p + len * dir;
    int w = 0;
    bool degenerate = false, on_surface = false;
    double tmax = 1.0;
    tree_.query_segment(p, q, tmax, [&](Index t) {
      const Point3 &a = V[T[t][0]], &b = V[T[t][1]], &c = V[T[t][2]];
      const Sign s1 = orient3d(a, b, c, p), s2 = orient3d(a, b, c, q);
      if (s2 == Sign::ZERO) {  // the far point on a triangle's plane: re-shoot
        degenerate = true;
        return false;
      }
      if (s1 == Sign::ZERO && !inward && coplanar_point_in_triangle(p, a, b, c)) {
        // p on the surface: shoot again, into the side behind triangle t's outward normal.
        const Point3 n = cross(b - a, c - a);
        inward_dir = (-double(orientation_[std::size_t(component_[t])]) / norm(n)) * n;
        on_surface = true;
        return false;
      }
      if (s1 == Sign::ZERO || s1 == s2) return true;  // p on the plane: leaves it, no crossing
      w += crossing_weight(p, q, t, s1, degenerate);
      return !degenerate;
    });
    if (on_surface) {
      inward = true;
      Point3 sum{0, 0, 0};
      Point3 u[16];
      int n_u = 0;
      tree_.query_box({p, p}, [&](Index t) {
        const Point3 &a = V[T[t][0]], &b = V[T[t][1]], &c = V[T[t][2]];
        if (orient3d(a, b, c, p) != Sign::ZERO || !coplanar_point_in_triangle(p, a, b, c))
          return true;
        const Point3 n = cross(b - a, c - a);
        const Point3 out = (double(orientation_[std::size_t(component_[t])]) / norm(n)) * n;
        sum = sum + out;
        if (n_u < 16) u[n_u++] = out;
        return true;
      });
      const double len_sum = norm(sum);
      if (n_u > 1 && len_sum > 0) {
        inward_dir = (-1.0 / len_sum) * sum;
        double m = 1.0;
        for (int i = 0; i < n_u; ++i) m = std::min(m, -dot(inward_dir, u[i]));
        tilt = m > 0 ? std::min(0.25, 0.5 * m) : 0.25;
      }
      continue;
    }
    if (!degenerate) return w;
  }
}

int SurfaceOracle::label(const Point3& p) const { return winding(p); }

bool SurfaceOracle::segment_meets_surface(const Point3& a, const Point3& b) const {
  const auto& V = surface_.vertices;
  const auto& T = surface_.triangles;
  bool meets = false;
  double tmax = 1.0;
  tree_.query_segment(a, b, tmax, [&](Index t) {
    meets = segment_triangle(a, b, V[T[t][0]], V[T[t][1]], V[T[t][2]]) != SegmentTriangle::Disjoint;
    return !meets;
  });
  return meets;
}

int SurfaceOracle::label_near(const Point3& p, const Point3& q, int label_q) const {
  for (std::size_t i = 0; i < 3; ++i)
    if (p[i] < box_.lo[i] || p[i] > box_.hi[i]) return 0;
  if (!is_finite(q) || p == q) return p == q ? label_q : winding(p);
  // winding(p) = winding(q) + the signed proper crossings of pq, counted as winding() counts
  // those of its ray (q in place of the far point). Any contact at an edge, a vertex, an end or
  // along a plane falls back to the ray.
  const auto& V = surface_.vertices;
  const auto& T = surface_.triangles;
  int w = 0;
  bool degenerate = false;
  double tmax = 1.0;
  tree_.query_segment(p, q, tmax, [&](Index t) {
    const Point3 &a = V[T[t][0]], &b = V[T[t][1]], &c = V[T[t][2]];
    if (boxes_apart(p, q, a, b, c)) return true;
    const Sign s1 = orient3d(a, b, c, p), s2 = orient3d(a, b, c, q);
    if (s1 == s2 && s1 != Sign::ZERO) return true;  // one side
    if (s1 == Sign::ZERO || s2 == Sign::ZERO) {
      degenerate = segment_triangle(p, q, a, b, c) != SegmentTriangle::Disjoint;
      return !degenerate;
    }
    w += crossing_weight(p, q, t, s1, degenerate);
    return !degenerate;
  });
  return degenerate ? winding(p) : label_q + w;
}

std::optional<Intersection> SurfaceOracle::intersect(const Point3& a, const Point3& b) const {
  return first_hit(a, b, nullptr);
}

std::optional<Intersection> SurfaceOracle::intersect_from(const Point3& a, const Point3& q,
                                                          int label_q, const Point3& b) const {
  if (a == b) return std::nullopt;
  const int label_a = label_near(a, q, label_q);
  return first_hit(a, b, &label_a);
}

std::optional<Intersection> SurfaceOracle::first_hit(const Point3& a, const Point3& b,
                                                     const int* label_a) const {
  if (a == b) return std::nullopt;
  const auto& V = surface_.vertices;
  const auto& T = surface_.triangles;
  const Point3 d = b - a;
  double best = std::numeric_limits<double>::infinity(), second = best;
  Index best_tri = NONE;
  bool best_proper = false;
  Sign best_sa = Sign::ZERO, best_o[3] = {Sign::ZERO, Sign::ZERO, Sign::ZERO};
  // intersect_from() skips the tree's empty-space test (speed only): a refiner calls it on dual
  // edges between cells of different labels, which always meet the surface.
  double tmax = 1.0;
  auto visit = [&](Index tri) {
    const Point3 &p = V[T[tri][0]], &q = V[T[tri][1]], &r = V[T[tri][2]];
    // segment_triangle(a, b, p, q, r) with its plane sides kept for the parameter below; a
    // segment in the plane (Coplanar) is not reported.
    if (boxes_apart(a, b, p, q, r)) return true;
    const Sign sa = orient3d(p, q, r, a), sb = orient3d(p, q, r, b);
    if (sa == sb) return true;  // one side, or in the plane
    double t;
    bool proper = false;
    Sign o[3] = {Sign::ZERO, Sign::ZERO, Sign::ZERO};  // the line ab against the edges
    if (sa == Sign::ZERO) {
      if (!coplanar_point_in_triangle(a, p, q, r)) return true;
      t = 0.0;
    } else if (sb == Sign::ZERO) {
      if (!coplanar_point_in_triangle(b, p, q, r)) return true;
      t = 1.0;
    } else {
      if (!line_meets_triangle(a, b, p, q, r, o)) return true;
      proper = o[0] != Sign::ZERO && o[1] != Sign::ZERO && o[2] != Sign::ZERO;
      // The parameter in double from the plane equation.
      const Point3 n = cross(q - p, r - p);
      const double den = dot(n, d);
      t = den != 0.0 ? dot(n, p - a) / den : 0.0;
      t = std::clamp(t, 0.0, 1.0);
    }
    // Ties at one parameter go to the smaller triangle index, so that the result does not depend
    // on the traversal order. The signs of the best are kept for the contact feature below.
    if (t < best || (t == best && tri < best_tri)) {
      if (t < best) {
        second = best;
        best_proper = proper;
      } else {
        best_proper = false;  // two contacts at one parameter
      }
      best = t;
      best_tri = tri;
      best_sa = sa;
      for (int k = 0; k < 3; ++k) best_o[k] = o[k];
    } else if (t == best) {
      best_proper = false;
    } else if (t < second) {
      second = t;
    }
    return true;
  };
  tree_.query_segment(a, b, tmax, visit, label_a == nullptr);
  if (best_tri == NONE) return std::nullopt;
  Intersection r;
  r.t = best;
  {
    const Point3* v[3] = {&V[T[best_tri][0]], &V[T[best_tri][1]], &V[T[best_tri][2]]};
    const Point3* f[3];
    int n = 0;
    if (best > 0.0 && best < 1.0) {  // a crossing off the plane of either end: signs known
      int local[3];
      n = contact_feature(best_o, local);
      for (int i = 0; i < n; ++i) f[i] = v[local[i]];
    }
    r.point = crossing_point(a, b, best, f, n);
  }
  r.primitive = best_tri;
  r.patch = surface_.patches.empty() ? component_[best_tri] : surface_.patches[best_tri];
  r.label_before = label_a ? *label_a : winding(a);
  if (best_proper) {
    // Through the open triangle of a surface without self-intersections: the winding number
    // changes by its component's orientation, with the sign winding() gives the crossing.
    r.label_after = r.label_before - side_weight(best_tri, best_sa);
    return r;
  }
  // The label just past the hit: at the middle of the hit and the next distinct hit (or b).
  const double next = std::isfinite(second) && second > best ? second : 1.0;
  r.label_after = next > best ? winding(a + (0.5 * (best + next)) * d) : r.label_before;
  return r;
}

std::size_t SurfaceOracle::intersect_all(const Point3& a, const Point3& b, Intersection* out,
                                         std::size_t capacity) const {
  if (a == b) return 0;
  const auto& V = surface_.vertices;
  const auto& T = surface_.triangles;
  const Point3 d = b - a;
  // Each contact is keyed by the feature it goes through, decided exactly, so that a contact at
  // an edge or a vertex shared by several triangles counts once: (tri, NONE) for a proper
  // crossing, (u, v) for the edge uv, (v, v) for the vertex v, (NONE, 0 / 1) for the end a / b.
  struct Hit {
    double t;
    Index tri, k1, k2;
  };
  constexpr std::size_t kMax = 64;
  Hit hits[kMax];
  std::size_t n = 0, overflow = 0;
  double tmax = 1.0;
  tree_.query_segment(a, b, tmax, [&](Index tri) {
    const Index i0 = T[tri][0], i1 = T[tri][1], i2 = T[tri][2];
    const Point3 &p = V[i0], &q = V[i1], &r = V[i2];
    const Sign s1 = orient3d(p, q, r, a), s2 = orient3d(p, q, r, b);
    if (s1 == s2) return true;  // same side, or coplanar (not reported)
    Hit h{0.0, tri, NONE, NONE};
    if (s1 == Sign::ZERO || s2 == Sign::ZERO) {
      if (!coplanar_point_in_triangle(s1 == Sign::ZERO ? a : b, p, q, r)) return true;
      h.t = s1 == Sign::ZERO ? 0.0 : 1.0;
      h.k1 = NONE;
      h.k2 = s1 == Sign::ZERO ? 0 : 1;
    } else {
      Sign o[3];
      if (!line_meets_triangle(a, b, p, q, r, o)) return true;
      const Index iv[3] = {i0, i1, i2};
      int local[3];
      const int nf = contact_feature(o, local);
      if (nf == 3) {
        h.k1 = tri;
      } else if (nf == 2) {
        h.k1 = std::min(iv[local[0]], iv[local[1]]);
        h.k2 = std::max(iv[local[0]], iv[local[1]]);
      } else {
        h.k1 = h.k2 = iv[local[0]];
      }
      const Point3 nrm = cross(q - p, r - p);
      const double den = dot(nrm, d);
      h.t = std::clamp(den != 0.0 ? dot(nrm, p - a) / den : 0.0, 0.0, 1.0);
    }
    for (std::size_t k = 0; k < n; ++k)
      if (hits[k].k1 == h.k1 && hits[k].k2 == h.k2) return true;  // same contact
    if (n < kMax)
      hits[n++] = h;
    else
      ++overflow;
    return true;
  });
  std::sort(hits, hits + n, [](const Hit& x, const Hit& y) { return x.t < y.t; });
  const std::size_t written = std::min(n, capacity);
  int before = written > 0 ? winding(a) : 0;
  for (std::size_t k = 0; k < written; ++k) {
    Intersection& r = out[k];
    r.t = hits[k].t;
    r.primitive = hits[k].tri;
    {
      const Hit& h = hits[k];
      const Point3* f[3];
      int nf = 0;
      if (h.k2 == NONE) {  // a proper crossing of triangle h.tri
        for (int i = 0; i < 3; ++i) f[i] = &V[T[h.tri][i]];
        nf = 3;
      } else if (h.k1 != NONE) {  // through edge (k1, k2), or vertex k1 == k2
        f[0] = &V[h.k1];
        f[1] = &V[h.k2];
        nf = h.k1 == h.k2 ? 1 : 2;
      }
      r.point = crossing_point(a, b, r.t, f, nf);
    }
    r.patch = surface_.patches.empty() ? component_[r.primitive] : surface_.patches[r.primitive];
    r.label_before = before;
    const double next = k + 1 < n ? hits[k + 1].t : 1.0;
    r.label_after = next > r.t ? winding(a + (0.5 * (r.t + next)) * d) : before;
    before = r.label_after;
  }
  return n + overflow;
}

std::vector<InitialPoint> SurfaceOracle::initial_points(std::size_t n_hint) const {
  const auto& V = surface_.vertices;
  const auto& T = surface_.triangles;
  std::vector<int> vcomp(V.size(), -1);
  for (std::size_t t = 0; t < T.size(); ++t)
    for (Index v : T[t]) vcomp[v] = component_[t];
  std::vector<InitialPoint> out;
  std::vector<Index> chosen;
  std::vector<char> has(std::size_t(n_components_), 0);
  for (std::size_t t = 0; t < T.size(); ++t) {
    const int c = component_[t];
    if (has[std::size_t(c)]) continue;
    has[std::size_t(c)] = 1;
    chosen.push_back(T[t][0]);
  }
  // Farthest-point sampling over the vertices used by triangles.
  std::vector<double> dist(V.size(), -1.0);
  for (std::size_t v = 0; v < V.size(); ++v)
    if (vcomp[v] >= 0) dist[v] = std::numeric_limits<double>::infinity();
  for (Index c : chosen)
    for (std::size_t v = 0; v < V.size(); ++v)
      if (dist[v] >= 0) dist[v] = std::min(dist[v], squared_distance(V[v], V[c]));
  // First at least min_points_per_component per component (FPS inside it: a lone seed may have
  // no restricted facet around it), then FPS over everything up to n_hint.
  const std::size_t kmin = std::size_t(std::max(1, options_.min_points_per_component));
  for (int c = 0; c < n_components_; ++c) {
    std::vector<double> dc(V.size(), -1.0);
    for (std::size_t v = 0; v < V.size(); ++v)
      if (vcomp[v] == c) dc[v] = dist[v];
    for (std::size_t added = 1; added < kmin; ++added) {
      const std::size_t far = std::size_t(std::max_element(dc.begin(), dc.end()) - dc.begin());
      if (!(dc[far] > 0)) break;
      chosen.push_back(Index(far));
      for (std::size_t v = 0; v < V.size(); ++v) {
        const double dd = squared_distance(V[v], V[far]);
        if (dist[v] >= 0) dist[v] = std::min(dist[v], dd);
        if (dc[v] >= 0) dc[v] = std::min(dc[v], dd);
      }
    }
  }
  while (chosen.size() < n_hint) {
    const std::size_t far = std::size_t(std::max_element(dist.begin(), dist.end()) - dist.begin());
    if (!(dist[far] > 0)) break;
    chosen.push_back(Index(far));
    for (std::size_t v = 0; v < V.size(); ++v)
      if (dist[v] >= 0) dist[v] = std::min(dist[v], squared_distance(V[v], V[far]));
  }
  for (Index v : chosen) out.push_back({V[v], vcomp[v]});
  return out;
}

}  // namespace tessera::oracles
