// SPDX-License-Identifier: MIT
// SurfaceOracle, the query side: exact winding-number labels (ray parity with exact
// predicates), label_near, first and all crossings of a segment, initial points.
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
}  // namespace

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

namespace {
/// Rays winding() shoots before it gives up on a point (the last ones 2^60 times longer).
constexpr std::uint64_t kMaxRayAttempts = 2048;
}  // namespace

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
    // Far points are rounded to doubles: where the model is small against its coordinates' ulp
    // (an octahedron of radius 1 at 1e15: ulp 0.125) only a few far points exist near p, and
    // every one of them could be degenerate (the loop never ended). Each 16 further attempts
    // double the ray's length (any far point outside the box is a valid reference), so the
    // directions get finer; the first 16 rays are unchanged.
    if (attempt >= kMaxRayAttempts)
      throw InvalidInput("surface oracle: no non-degenerate ray from a point near (" + std::to_string(p.x) + ", " +
                         std::to_string(p.y) + ", " + std::to_string(p.z) +
                         ") after " + std::to_string(kMaxRayAttempts) +
                         " rays: the model is too small for the precision of its coordinates (translate it "
                         "towards the origin)");
    const double longer = std::ldexp(1.0, int(std::min<std::uint64_t>(attempt / 16, 60)));
    Point3 dir;
    double len;
    if (inward) {
      dir = inward_dir + tilt * ray_direction(attempt * 7919u + 17u);
      len = longer * far_ / norm(dir);
    } else if (attempt == 0 && options_.first_ray_direction) {
      dir = (1.0 / norm(*options_.first_ray_direction)) * *options_.first_ray_direction;
      len = far_;
    } else {
      dir = 0.5 * ray_direction(attempt * 7919u + 17u);
      dir[axis] = double(side);
      // Beyond the face along `axis` (the axis component is exactly +-1): outside the box.
      len = longer * (nearest + 1e-3 * far_);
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
