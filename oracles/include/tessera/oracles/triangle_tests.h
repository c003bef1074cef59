// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Exact intersection decisions between segments and triangles in R^3, built only on the
/// kernel's orient3d and coplanar_orient (exact for all double input; no epsilon). Triangles must
/// be non-degenerate (vertices not collinear); segments must have distinct ends. Used by the
/// polyhedral-surface oracle for ray parity, first hits and self-intersection checks (the
/// classic orientation-based formulation, e.g. Guigue & Devillers 2003 for triangle pairs).

#include "tessera/kernel/point.h"

namespace tessera::oracles {

/// How a closed segment pq meets a closed triangle abc.
enum class SegmentTriangle {
  Disjoint,  ///< no common point
  Proper,    ///< pq crosses the open triangle at one point interior to pq
  Touch,     ///< one common point, on the triangle's boundary or at an end of pq
  Coplanar,  ///< pq lies in the plane of abc and meets the triangle
};

/// Exact classification of closed segment pq against closed triangle abc.
SegmentTriangle segment_triangle(const Point3& p, const Point3& q, const Point3& a, const Point3& b,
                                 const Point3& c);

/// For p coplanar with the non-degenerate triangle abc: true iff p is in the closed triangle.
bool coplanar_point_in_triangle(const Point3& p, const Point3& a, const Point3& b, const Point3& c);

/// For coplanar p, q, r, s (p != q, r != s): true iff the closed segments pq and rs meet.
bool coplanar_segments_meet(const Point3& p, const Point3& q, const Point3& r, const Point3& s);

/// True iff the closed triangles abc and def (non-degenerate) have a common point.
bool triangles_meet(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                    const Point3& e, const Point3& f);

/// For triangles (v, a, b) and (v, c, d) sharing exactly the vertex v: true iff they have a
/// common point other than v.
bool triangles_meet_beyond_vertex(const Point3& v, const Point3& a, const Point3& b,
                                  const Point3& c, const Point3& d);

/// For triangles (u, v, a) and (v, u, b) sharing exactly the edge uv: true iff they have a common
/// point off the edge (they are coplanar and fold onto each other: a, b on the same side of uv).
bool triangles_overlap_beyond_edge(const Point3& u, const Point3& v, const Point3& a,
                                   const Point3& b);

}  // namespace tessera::oracles
