// SPDX-License-Identifier: MIT
#include "tessera/oracles/triangle_tests.h"

#include <algorithm>

#include <cmath>

#include "tessera/kernel/exact.h"
#include "tessera/kernel/predicates.h"

namespace tessera::oracles {

namespace {

// Shortcuts for axis-aligned planes, common in CAD input (fandisk): there every orient3d is an
// exact zero and the kernel's first projection of coplanar_orient is degenerate, both of which
// cost the exact GMP path. Both shortcuts are exact.

/// orient3d, answering ZERO at once when the four points share a coordinate value.
Sign orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  for (std::size_t i = 0; i < 3; ++i)
    if (a[i] == b[i] && b[i] == c[i] && c[i] == d[i]) return Sign::ZERO;
  return kernel::orient3d(a, b, c, d);
}

/// A coherent in-plane orientation: when p, q, r share coordinate i, the plane is {x_i = const}
/// (or p, q, r are collinear), so every point of the same test shares it too and the projection
/// that drops i is used for all of them (Shewchuk's orient2d filter, exact fallback); otherwise
/// the kernel's coplanar_orient.
Sign coplanar_orient(const Point3& p, const Point3& q, const Point3& r) {
  for (int i = 0; i < 3; ++i) {
    const std::size_t k = std::size_t(i);
    if (!(p[k] == q[k] && q[k] == r[k])) continue;
    const int u = i == 0 ? 1 : 0, v = i == 2 ? 1 : 2;
    const std::size_t su = std::size_t(u), sv = std::size_t(v);
    const double l = (q[su] - p[su]) * (r[sv] - p[sv]);
    const double rr = (q[sv] - p[sv]) * (r[su] - p[su]);
    const double det = l - rr;
    const double bound = 3.3306690738754716e-16 * (std::abs(l) + std::abs(rr));
    if (det > bound) return Sign::POSITIVE;
    if (-det > bound) return Sign::NEGATIVE;
    return kernel::exact::orient2d_projected(p, q, r, u, v);
  }
  return kernel::coplanar_orient(p, q, r);
}

Sign coplanar_orient(const Point3& p, const Point3& q, const Point3& r, const Point3& s) {
  return coplanar_orient(p, q, r) * coplanar_orient(p, q, s);
}

/// For r collinear with p and q: is r in the closed segment pq? (exact on doubles)
bool collinear_between(const Point3& p, const Point3& q, const Point3& r) {
  for (std::size_t i = 0; i < 3; ++i)
    if (r[i] < std::min(p[i], q[i]) || r[i] > std::max(p[i], q[i])) return false;
  return true;
}

bool mixed(Sign a, Sign b, Sign c) {
  const bool pos = a == Sign::POSITIVE || b == Sign::POSITIVE || c == Sign::POSITIVE;
  const bool neg = a == Sign::NEGATIVE || b == Sign::NEGATIVE || c == Sign::NEGATIVE;
  return pos && neg;
}

}  // namespace

bool coplanar_point_in_triangle(const Point3& p, const Point3& a, const Point3& b,
                                const Point3& c) {
  return !mixed(coplanar_orient(a, b, p), coplanar_orient(b, c, p), coplanar_orient(c, a, p));
}

bool coplanar_segments_meet(const Point3& p, const Point3& q, const Point3& r, const Point3& s) {
  const Sign o1 = coplanar_orient(p, q, r), o2 = coplanar_orient(p, q, s);
  const Sign o3 = coplanar_orient(r, s, p), o4 = coplanar_orient(r, s, q);
  if (o1 != Sign::ZERO && o1 == o2) return false;
  if (o3 != Sign::ZERO && o3 == o4) return false;
  if (o1 != Sign::ZERO && o2 != Sign::ZERO && o3 != Sign::ZERO && o4 != Sign::ZERO) return true;
  // Some end is on the other segment's line.
  if (o1 == Sign::ZERO && collinear_between(p, q, r)) return true;
  if (o2 == Sign::ZERO && collinear_between(p, q, s)) return true;
  if (o3 == Sign::ZERO && collinear_between(r, s, p)) return true;
  if (o4 == Sign::ZERO && collinear_between(r, s, q)) return true;
  return false;
}

namespace {

/// Exact: do the bounding boxes of the closed segment pq and the triangle abc miss each other?
bool boxes_miss(const Point3& p, const Point3& q, const Point3& a, const Point3& b,
                const Point3& c) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (std::max(p[i], q[i]) < std::min({a[i], b[i], c[i]})) return true;
    if (std::min(p[i], q[i]) > std::max({a[i], b[i], c[i]})) return true;
  }
  return false;
}

bool coplanar_segment_meets_triangle(const Point3& p, const Point3& q, const Point3& a,
                                     const Point3& b, const Point3& c) {
  return coplanar_point_in_triangle(p, a, b, c) || coplanar_point_in_triangle(q, a, b, c) ||
         coplanar_segments_meet(p, q, a, b) || coplanar_segments_meet(p, q, b, c) ||
         coplanar_segments_meet(p, q, c, a);
}

/// segment_triangle() with the sides s1 = orient3d(a,b,c,p), s2 = orient3d(a,b,c,q) given.
SegmentTriangle classify(const Point3& p, const Point3& q, Sign s1, Sign s2, const Point3& a,
                         const Point3& b, const Point3& c) {
  if (s1 == Sign::ZERO && s2 == Sign::ZERO)
    return coplanar_segment_meets_triangle(p, q, a, b, c) ? SegmentTriangle::Coplanar
                                                          : SegmentTriangle::Disjoint;
  if (s1 == s2) return SegmentTriangle::Disjoint;
  if (s1 == Sign::ZERO)
    return coplanar_point_in_triangle(p, a, b, c) ? SegmentTriangle::Touch
                                                  : SegmentTriangle::Disjoint;
  if (s2 == Sign::ZERO)
    return coplanar_point_in_triangle(q, a, b, c) ? SegmentTriangle::Touch
                                                  : SegmentTriangle::Disjoint;
  // pq crosses the plane at one interior point: where does its line pass w.r.t. the edges?
  const Sign o1 = orient3d(p, q, a, b), o2 = orient3d(p, q, b, c), o3 = orient3d(p, q, c, a);
  if (mixed(o1, o2, o3)) return SegmentTriangle::Disjoint;
  if (o1 != Sign::ZERO && o2 != Sign::ZERO && o3 != Sign::ZERO) return SegmentTriangle::Proper;
  return SegmentTriangle::Touch;
}

}  // namespace

SegmentTriangle segment_triangle(const Point3& p, const Point3& q, const Point3& a, const Point3& b,
                                 const Point3& c) {
  if (boxes_miss(p, q, a, b, c)) return SegmentTriangle::Disjoint;
  return classify(p, q, orient3d(a, b, c, p), orient3d(a, b, c, q), a, b, c);
}

bool triangles_meet(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                    const Point3& e, const Point3& f) {
  // Two closed triangles meet iff an edge of one meets the other (the intersection, a convex
  // set, has its extreme points on edges). The plane sides are computed once.
  const Point3* t1[3] = {&a, &b, &c};
  const Point3* t2[3] = {&d, &e, &f};
  Sign s1[3], s2[3];
  for (int i = 0; i < 3; ++i) s1[i] = orient3d(d, e, f, *t1[i]);
  if (s1[0] != Sign::ZERO && s1[0] == s1[1] && s1[1] == s1[2]) return false;
  for (int i = 0; i < 3; ++i) s2[i] = orient3d(a, b, c, *t2[i]);
  if (s2[0] != Sign::ZERO && s2[0] == s2[1] && s2[1] == s2[2]) return false;
  if (s1[0] == Sign::ZERO && s1[1] == Sign::ZERO && s1[2] == Sign::ZERO) {
    // Coplanar: an edge of one crosses an edge of the other, or one contains the other.
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (coplanar_segments_meet(*t1[i], *t1[(i + 1) % 3], *t2[j], *t2[(j + 1) % 3])) return true;
    return coplanar_point_in_triangle(a, d, e, f) || coplanar_point_in_triangle(d, a, b, c);
  }
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    if (!boxes_miss(*t1[i], *t1[j], d, e, f) &&
        classify(*t1[i], *t1[j], s1[i], s1[j], d, e, f) != SegmentTriangle::Disjoint)
      return true;
    if (!boxes_miss(*t2[i], *t2[j], a, b, c) &&
        classify(*t2[i], *t2[j], s2[i], s2[j], a, b, c) != SegmentTriangle::Disjoint)
      return true;
  }
  return false;
}

bool triangles_meet_beyond_vertex(const Point3& v, const Point3& a, const Point3& b,
                                  const Point3& c, const Point3& d) {
  // The intersection is a convex set containing v; if it has another point it reaches a point x
  // on the boundary of one triangle away from v, and then the edge opposite v of one triangle
  // meets the other triangle (see the file comment of surface_oracle.cpp).
  return segment_triangle(a, b, v, c, d) != SegmentTriangle::Disjoint ||
         segment_triangle(c, d, v, a, b) != SegmentTriangle::Disjoint;
}

bool triangles_overlap_beyond_edge(const Point3& u, const Point3& v, const Point3& a,
                                   const Point3& b) {
  if (orient3d(u, v, a, b) != Sign::ZERO) return false;
  return coplanar_orient(u, v, a, b) == Sign::POSITIVE;
}

}  // namespace tessera::oracles
