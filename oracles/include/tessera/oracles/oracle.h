// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The domain oracle: the only view of a domain the refiners get (design guide, "Oracles"; the
/// seeds: "core mesh generation algorithm independent from the input domain representation",
/// Boissonnat & Oudot 2005, CGAL Mesh_3's MeshDomain_3 concept).
///
/// A domain is a partition of space into labeled subdomains (label 0 = outside, labels > 0 =
/// subdomains). Its boundary is the set where the label changes; it is a union of surface
/// patches, each with an integer patch index.
///
/// Contract shared by every oracle (each implementation documents its specifics):
///
/// - Cost: every query is a virtual call that allocates nothing (initial_points() excepted).
///   Queries are const and may be called concurrently from several threads.
/// - Accuracy of intersect()/intersect_ray(): the returned point lies within accuracy() (an
///   absolute distance, default 1e-6 * bounding_radius()) of a point of the segment where the
///   label changes, measured along the segment. The polyhedral-surface oracle is exact in its
///   decision and only rounds the point (a few ulps, worse for grazing segments).
/// - Several crossings: intersect(a, b) returns the FIRST crossing from `a` that the oracle
///   detects. Guarantee: when label(a) != label(b) (bipolar(a, b) is true), a crossing is always
///   returned, and label_before == label(a). When label(a) == label(b) the segment may still
///   cross the boundary an even number of times; the surface and image oracles detect these
///   exactly, the implicit oracle detects them when two consecutive crossings are farther apart
///   than its sampling step (ImplicitOptions::sampling_step). A refiner that wants the
///   "bipolar oracle" of the seeds (Vor^{+-}_{|S}: Voronoi edges meeting S an odd number of
///   times, decided by the labels at the ends) calls bipolar() first and intersect() only when it
///   is true; one that wants every restricted facet (edges meeting S at all) calls intersect()
///   directly. For the restricted Delaunay facet test: the dual Voronoi segment (or ray) of a
///   facet meets the boundary iff intersect() (intersect_ray()) returns a value, and the returned
///   point is the centre of the surface Delaunay ball nearest to the segment's start `a`.
///   intersect_all() returns every detected crossing in order (same detection rules), for
///   refiners that must know whether a Voronoi edge meets the surface more than once.
/// - A point exactly on the boundary gets one of the labels adjacent to it (which one is
///   specified by each oracle).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "tessera/kernel/point.h"

namespace tessera::oracles {

/// Axis-aligned box [lo, hi] (lo <= hi coordinate-wise).
struct Box3 {
  Point3 lo;  ///< minimum corner
  Point3 hi;  ///< maximum corner
};

/// A ball (centre, radius).
struct Sphere3 {
  Point3 center;      ///< centre
  double radius = 0;  ///< radius (> 0)
};

/// One boundary point found on a segment or ray.
struct Intersection {
  Point3 point;            ///< the boundary point (within accuracy() of the true crossing)
  double t = 0;            ///< its parameter along the query: point ~ a + t * (b - a), t in [0,1]
  int patch = 0;           ///< surface-patch index of the boundary there (>= 0)
  int label_before = 0;    ///< label just before the crossing (on the `a` side)
  int label_after = 0;     ///< label just after the crossing (on the `b` side); can equal
                           ///< label_before only for a tangential contact of a polyhedral surface
  Index primitive = NONE;  ///< triangle index for the polyhedral oracle, NONE otherwise
};

/// One initial point: a point on the boundary and the index of the boundary component it lies on.
struct InitialPoint {
  Point3 point;       ///< on the boundary (within accuracy())
  int component = 0;  ///< index of the detected connected component of the boundary, 0..k-1
};

/// Abstract domain oracle (see the file comment for the shared contract).
class Oracle {
 public:
  virtual ~Oracle() = default;

  /// Axis-aligned box that contains the whole domain (every point with a nonzero label).
  virtual Box3 bbox() const = 0;

  /// A ball that contains the whole domain.
  virtual Sphere3 bounding_sphere() const = 0;

  /// Radius of bounding_sphere(); the unit of the relative accuracy.
  double bounding_radius() const { return bounding_sphere().radius; }

  /// Absolute accuracy of intersect()/intersect_ray() (see the file comment).
  virtual double accuracy() const = 0;

  /// Points on the boundary: at least one on every connected component of the boundary the
  /// oracle can detect (each oracle documents its detection guarantee), then more, well spread,
  /// up to about `n_hint` points in total. Components are numbered 0..k-1 in the result.
  /// May allocate and take time (it is called once). Throws InvalidInput if the domain is empty.
  virtual std::vector<InitialPoint> initial_points(std::size_t n_hint) const = 0;

  /// Subdomain index at p: 0 outside, > 0 inside a subdomain.
  virtual int label(const Point3& p) const = 0;

  /// label(p), given a point q of known label label_q (e.g. the dual Voronoi vertex next door):
  /// an oracle may answer label_q when it can prove that the segment pq does not meet the
  /// boundary (a short segment query instead of a ray across the model). Always equal to
  /// label(p). Default: label(p).
  virtual int label_near(const Point3& p, const Point3& /*q*/, int /*label_q*/) const {
    return label(p);
  }

  /// True when label_near() may use its hint (q, label_q); false when it is label(p) whatever
  /// the hint, so that a caller can skip finding one (the restricted complex then saves a read
  /// of the neighbour cells' dual vertices). Default: false; an oracle that overrides
  /// label_near() returns true.
  virtual bool label_near_uses_hint() const { return false; }

  /// The cheap test: true iff label(a) != label(b) (then a crossing exists on [a, b]).
  virtual bool bipolar(const Point3& a, const Point3& b) const { return label(a) != label(b); }

  /// First detected boundary crossing on the segment a -> b, or nothing (see the file comment
  /// for accuracy and several crossings).
  virtual std::optional<Intersection> intersect(const Point3& a, const Point3& b) const = 0;

  /// intersect(a, b) for a caller that knows the label label_q of a point q near a (the
  /// restricted complex: the cell's dual vertex, of which a is the projection onto the facet's
  /// Voronoi line), so that an oracle whose labels are expensive may derive label(a) from it
  /// (label_near). Same result as intersect(a, b). Default: intersect(a, b).
  virtual std::optional<Intersection> intersect_from(const Point3& a, const Point3& /*q*/,
                                                     int /*label_q*/, const Point3& b) const {
    return intersect(a, b);
  }

  /// All detected boundary crossings on a -> b in increasing t (the topological-ball refiner's
  /// "does this Voronoi edge meet the surface more than once", Cheng, Dey, Ramos & Ray 2004).
  /// Writes the first min(count, capacity) of them to out[0..] and returns the count (which can
  /// exceed `capacity`; `out` may be null when capacity is 0). No allocation. Default: the
  /// result of intersect() only (0 or 1).
  virtual std::size_t intersect_all(const Point3& a, const Point3& b, Intersection* out,
                                    std::size_t capacity) const;

  /// First detected boundary crossing on the ray from `a` in direction `dir` (dir != 0, any
  /// length). The ray is cut where it leaves bbox() (slightly enlarged); `t` of the result refers
  /// to that cut segment. Default: intersect(a, exit point).
  virtual std::optional<Intersection> intersect_ray(const Point3& a, const Point3& dir) const;

  /// Gradient of a defining function at p (implicit oracles), nothing if unavailable.
  virtual std::optional<Point3> gradient(const Point3& /*p*/) const { return std::nullopt; }

  /// Unit outward normal of the boundary near p (from gradient() by default), nothing if
  /// unavailable or if the gradient vanishes.
  virtual std::optional<Point3> normal(const Point3& p) const;

  /// A lower bound of the local feature size at p (or of the reach, the same for every p);
  /// 0 when unknown. Refiners may use it to choose a safe sizing (Boissonnat & Oudot 2005).
  virtual double lfs_lower_bound(const Point3& /*p*/) const { return 0.0; }
};

/// Stable patch index of the interface between labels `a` and `b` (order does not matter):
/// with lo = min(a, b), hi = max(a, b) >= 1, id = hi * (hi - 1) / 2 + lo. So (0,1) -> 0,
/// (0,2) -> 1, (1,2) -> 2, (0,3) -> 3, ... Precondition: 0 <= lo < hi <= 46340.
int pair_patch_id(int a, int b);

/// Inverse of pair_patch_id: the (lo, hi) label pair of a patch id >= 0.
std::pair<int, int> patch_labels(int patch);

/// Part of the line a + t (b - a) inside box `box`: [t0, t1] clipped to [tmin, tmax]; nothing
/// when it misses the box. Double precision slab test (Kay & Kajiya 1986).
std::optional<std::pair<double, double>> clip_to_box(const Point3& a, const Point3& b,
                                                     const Box3& box, double tmin, double tmax);

/// Part of the line a + t (b - a) inside the closed ball `s`: [t0, t1] clipped to [tmin, tmax];
/// nothing when it misses the ball.
std::optional<std::pair<double, double>> clip_to_ball(const Point3& a, const Point3& b,
                                                      const Sphere3& s, double tmin, double tmax);

}  // namespace tessera::oracles
