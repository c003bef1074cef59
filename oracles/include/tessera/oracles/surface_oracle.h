// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Oracle of the solid bounded by closed triangle surfaces (CGAL's Polyhedral_mesh_domain_3).
///
/// Construction validates the input and throws InvalidInput naming the element:
/// vertex index out of range, non-finite coordinate, degenerate triangle (repeated or collinear
/// vertices), open boundary edge (one triangle), non-manifold edge (> 2 triangles), inconsistent
/// orientation (two triangles run through an edge in the same direction), non-manifold vertex
/// (its triangles form several fans), and self-intersection (two triangles that share no vertex
/// and meet, two sharing one vertex that meet elsewhere, two sharing an edge that fold onto each
/// other), found with an AABB tree and exact orient3d tests. Two distinct vertices at the same
/// position count as a self-intersection of the triangles using them.
///
/// Components: connected components of triangles through shared edges, numbered in order of
/// their first triangle. Each component is a closed oriented surface; its orientation is taken
/// from the sign of its volume (so inward-oriented input is accepted).
///
/// label(p) = number of components that enclose p (the winding number of p with every
/// component oriented outward): 1 inside a single surface, 2 inside a surface nested in another,
/// and so on; 0 outside. Exact for p off the surface: a ray from p to a point just outside the
/// bounding box, leaving through the box face nearest to p in a pseudo-randomly tilted direction
/// (short rays meet few triangles), is tested against the triangles with exact orient3d; if it
/// meets an edge or a vertex or its end lies in a triangle's plane (decided exactly), another
/// tilt is tried.
/// A point on the surface gets the label on the side the ray leaves it towards (one of the two
/// adjacent labels): the side behind the surface, re-shot behind the planes of all the
/// triangles through the point (so the closed inside also on edges and at vertices of a convex
/// corner).
///
/// intersect(a, b): first triangle met by the closed segment (exact decision; a segment lying in
/// a triangle's plane is not reported by that triangle), point computed in double from the plane
/// equation (a few ulps unless the segment is nearly parallel to the triangle); label_before =
/// label(a), label_after = label just past the hit (exact), so a tangential touch has equal
/// labels. patch = the input patch of the triangle if TriangleSurface::patches is given, else
/// its component index; primitive = the triangle.

#include <cstdint>
#include <optional>
#include <vector>

#include "tessera/common/mesh_data.h"
#include "tessera/kernel/sign.h"
#include "tessera/oracles/aabb_tree.h"
#include "tessera/oracles/oracle.h"

namespace tessera::oracles {

/// Options of SurfaceOracle.
struct SurfaceOptions {
  bool check_self_intersections = true;  ///< O(n log n) exact pair tests at construction
  double relative_accuracy = 1e-6;       ///< the accuracy() reported (the point is much better)
  int min_points_per_component = 4;      ///< initial_points(): at least this many per component
  /// Direction of the first label() ray (then pseudo-random ones); for tests that force the
  /// degenerate case (a ray through an edge or a vertex). Must be nonzero.
  std::optional<Point3> first_ray_direction;
};

/// Polyhedral-surface oracle (see the file comment).
class SurfaceOracle final : public Oracle {
 public:
  /// Validates and indexes `surface` (copied). Throws InvalidInput (see the file comment).
  explicit SurfaceOracle(TriangleSurface surface, const SurfaceOptions& options = {});

  Box3 bbox() const override { return box_; }
  Sphere3 bounding_sphere() const override { return sphere_; }
  double accuracy() const override { return options_.relative_accuracy * sphere_.radius; }
  /// One vertex of every component (components 0..k-1 in order), then min_points_per_component
  /// - 1 more per component by farthest-point sampling inside it (a lone seed may have no
  /// restricted facet around it), then farthest-point sampling over all vertices up to `n_hint`.
  /// Every point is an input vertex, hence exactly on the surface; every component gets a point by
  /// construction.
  std::vector<InitialPoint> initial_points(std::size_t n_hint) const override;
  int label(const Point3& p) const override;
  /// label_q plus the signed proper crossings of segment pq (exact; the winding number changes
  /// by the crossed component's orientation at each), or label(p) when pq touches the surface
  /// at an edge, a vertex, an end or along a plane.
  int label_near(const Point3& p, const Point3& q, int label_q) const override;
  /// True: label_near() uses its hint.
  bool label_near_uses_hint() const override { return true; }
  /// True iff the closed segment ab meets a triangle of the surface (exact).
  bool segment_meets_surface(const Point3& a, const Point3& b) const;
  std::optional<Intersection> intersect(const Point3& a, const Point3& b) const override;
  std::optional<Intersection> intersect_from(const Point3& a, const Point3& q, int label_q,
                                             const Point3& b) const override;
  /// Every contact in order of t; a contact through an edge or vertex shared by several
  /// triangles counts once (decided exactly). Beyond 64 distinct contacts the count is an upper
  /// bound (further contacts are not de-duplicated) and only the first 64 can be returned.
  std::size_t intersect_all(const Point3& a, const Point3& b, Intersection* out,
                            std::size_t capacity) const override;

  /// Number of connected components.
  int components() const { return n_components_; }
  /// Component of triangle t.
  int component_of(Index t) const { return component_[t]; }
  /// The validated surface.
  const TriangleSurface& surface() const { return surface_; }
  /// The AABB tree over the triangles.
  const AabbTree& tree() const { return tree_; }

 private:
  void validate_and_index();
  void check_self_intersections() const;
  /// Winding number of p (see label()); never fails (re-shoots on degeneracy).
  int winding(const Point3& p) const;
  // Segment pq, p and q strictly on opposite sides (s1: p's) of triangle t's plane: the change
  // of the winding number from q to p through t (0 when it misses t); a contact at an edge or a
  // vertex sets `degenerate` and returns 0.
  int crossing_weight(const Point3& p, const Point3& q, Index t, Sign s1,
                      bool& degenerate) const;
  // Winding number on side s1 (non-zero) of triangle t minus that on its other side.
  int side_weight(Index t, Sign s1) const;
  // intersect() and intersect_from(): label_a, when given, is label(a).
  std::optional<Intersection> first_hit(const Point3& a, const Point3& b, const int* label_a) const;

  TriangleSurface surface_;
  SurfaceOptions options_;
  AabbTree tree_;
  std::vector<int> component_;    // per triangle
  std::vector<int> orientation_;  // per component: +1 outward, -1 inward
  int n_components_ = 0;
  Box3 box_;
  Sphere3 sphere_;
  double far_ = 0;  // length of the label rays
};

}  // namespace tessera::oracles
