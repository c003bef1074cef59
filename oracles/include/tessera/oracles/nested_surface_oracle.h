// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Oracle of several closed triangle surfaces, nested or side by side, as several labels (the
/// multi-material case of CGAL's Polyhedral_mesh_domain_3 with several polyhedra; issue #7,
/// "several nested closed surfaces as several labels").
///
/// Input: surfaces S_0 .. S_{k-1} (1 <= k <= 64), each validated on its own as a SurfaceOracle
/// (closed, manifold, consistently oriented, no self-intersection). The solid of S_i is the set of
/// points with an odd winding number with respect to S_i (for a one-component surface: its
/// inside; a surface with an inner cavity component gives a hollow solid).
///
/// Cross checks at construction, all exact, each throwing InvalidInput naming both surfaces:
/// - two surfaces meet (a triangle of one meets a triangle of the other: crossing, touching or a
///   shared vertex position), found with the AABB tree of one and exact triangle tests; this is
///   O((n_i + n_j) log n) per pair whose boxes overlap;
/// - two surfaces interleave: the components of S_i are not all inside, or all outside, the solid
///   of S_j (tested with one vertex per component; only possible with multi-component surfaces,
///   since disjoint connected closed surfaces are nested or apart).
/// With no surfaces meeting, solids are nested or disjoint: the surfaces form a forest, parent(i)
/// being the innermost surface whose solid contains S_i.
///
/// label(p) = 1 + i for the innermost S_i whose solid contains p, 0 outside every solid. For a
/// chain given from the outside in (S_0 encloses S_1 encloses S_2 ...) this is the number of
/// surfaces enclosing p. Cost: one exact ray-parity test (SurfaceOracle::label) per surface along
/// the forest walk from the roots to p's innermost surface (siblings tried in turn).
///
/// intersect(a, b): the first crossing of any surface on the closed segment (each surface's
/// SurfaceOracle::intersect, smallest t, ties to the lower surface index); patch = the index i of
/// the surface crossed; label_before = label(a); label_after = the label with S_i's side switched
/// to the one just past the hit (a tangential touch keeps it). primitive = the triangle index in
/// S_i.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tessera/common/mesh_data.h"
#include "tessera/oracles/oracle.h"
#include "tessera/oracles/surface_oracle.h"

namespace tessera::oracles {

/// Options of NestedSurfaceOracle.
struct NestedSurfaceOptions {
  SurfaceOptions surface;      ///< options of each surface's oracle (self-intersection check...)
  bool check_crossings = true; ///< exact test that no two surfaces meet (see the file comment)
  double relative_accuracy = 1e-6;  ///< the accuracy() reported
  /// Names of the surfaces in error messages (e.g. file names); "surface i" when empty.
  std::vector<std::string> names;
};

/// Several closed surfaces as several labels (see the file comment).
class NestedSurfaceOracle final : public Oracle {
 public:
  /// Validates every surface and their arrangement; throws InvalidInput (see the file comment),
  /// also for no surface or more than 64.
  explicit NestedSurfaceOracle(std::vector<TriangleSurface> surfaces,
                               const NestedSurfaceOptions& options = {});

  Box3 bbox() const override { return box_; }
  Sphere3 bounding_sphere() const override { return sphere_; }
  double accuracy() const override { return options_.relative_accuracy * sphere_.radius; }
  /// Every surface's SurfaceOracle::initial_points, with about n_hint / k points each (every
  /// component of every surface gets its points); components renumbered consecutively.
  std::vector<InitialPoint> initial_points(std::size_t n_hint) const override;
  int label(const Point3& p) const override;
  /// label_q when the closed segment pq meets none of the surfaces (exact), else label(p).
  int label_near(const Point3& p, const Point3& q, int label_q) const override;
  /// True: label_near() uses its hint.
  bool label_near_uses_hint() const override { return true; }
  std::optional<Intersection> intersect(const Point3& a, const Point3& b) const override;
  /// Every contact with any surface, in order of t (at most 64 per surface are seen); labels
  /// updated crossing by crossing as in intersect().
  std::size_t intersect_all(const Point3& a, const Point3& b, Intersection* out,
                            std::size_t capacity) const override;

  /// Number of surfaces.
  int surfaces() const { return int(s_.size()); }
  /// The oracle of surface i.
  const SurfaceOracle& surface(int i) const { return s_[std::size_t(i)]; }
  /// Innermost surface whose solid contains surface i, or -1.
  int parent(int i) const { return parent_[std::size_t(i)]; }
  /// Number of surfaces whose solids contain surface i.
  int depth(int i) const { return depth_[std::size_t(i)]; }

 private:
  /// The label for a containment predicate in(j) (bit j of `inside`, valid for the bits set in
  /// `known`; unknown bits are computed at p and added).
  int label_walk(const Point3& p, std::uint64_t& inside, std::uint64_t& known) const;
  bool contains(int j, const Point3& p) const;
  std::string name(int i) const;

  std::vector<SurfaceOracle> s_;
  NestedSurfaceOptions options_;
  std::vector<int> parent_, depth_;
  std::vector<std::vector<int>> children_;  // children_[0] = roots, children_[1 + i] = of i
  Box3 box_;
  Sphere3 sphere_;
};

}  // namespace tessera::oracles
