// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Oracle of an implicit domain {f < 0} inside a bounding ball (Boissonnat & Oudot, "Provably
/// good sampling and meshing of surfaces", 2005; CGAL's Implicit_mesh_domain_3 /
/// Labeled_mesh_domain_3). Label 1 where f < 0 inside the ball, 0 elsewhere (f == 0 and NaN
/// count as outside). The surface is f = 0; one patch, index pair_patch_id(0, 1) == 0.
///
/// intersect(a, b): the segment is clipped to the bounding ball, f is sampled at steps of at
/// most ImplicitOptions::sampling_step, and the first sample interval whose end signs differ is
/// refined by the Illinois variant of regula falsi with a bisection safeguard (Dowell & Jarratt
/// 1971) until the bracket is shorter than 2 * accuracy(); the bracket midpoint is returned, so
/// it lies within accuracy() of a sign change of f on the segment. If label(a) != label(b) a
/// crossing is always found. Two crossings closer than sampling_step with equal signs outside
/// them are not seen (the segment is then reported as not crossing).
///
/// initial_points(n): see the detailed guarantee on the member.
///
/// The bounding ball is validated at construction: f is sampled on ImplicitOptions::
/// sphere_samples points of the sphere (a Fibonacci lattice); f <= 0 or NaN at any sample throws
/// InvalidInput("surface meets the bounding sphere of radius R ..."). A surface that pokes out
/// of the ball between two samples (spacing ~ 3.5 R / sqrt(sphere_samples)) is not detected.

#include <memory>
#include <string>
#include <string_view>
#include <utility>

#include "tessera/oracles/implicit_catalog.h"
#include "tessera/oracles/oracle.h"

namespace tessera::oracles {

/// Options of ImplicitOracle (all lengths absolute).
struct ImplicitOptions {
  Sphere3 bounding_sphere{{0, 0, 0}, 0.0};  ///< must enclose the surface; radius > 0 required
                                            ///< (from_catalog uses the entry's when 0)
  double relative_accuracy = 1e-6;          ///< intersection accuracy, as a fraction of the radius
  double sampling_step = 0;          ///< max step of the sign search in intersect(); 0 = R / 32
  int grid_resolution = 48;          ///< cells per axis of the initial_points() grid (>= 4)
  bool extremum_search = true;       ///< initial_points(): also descend from grid extrema
  int min_points_per_component = 4;  ///< initial_points(): at least this many per component
                                     ///< when the component offers them (a lone seed may have
                                     ///< no restricted facet around it)
  int sphere_samples = 20000;        ///< samples of the bounding-sphere check (0 = no check)
  double fd_step = 0;                ///< central-difference step; 0 = cbrt(eps) * R
  double reach = 0;                  ///< known lower bound of the lfs (0 = unknown)
};

/// Implicit-surface oracle (see the file comment).
class ImplicitOracle final : public Oracle {
 public:
  /// `f` negative inside; `gradient` optional (central differences otherwise). Throws
  /// InvalidInput when the radius is not > 0 or when the surface meets the bounding sphere.
  ImplicitOracle(ScalarFunction f, const ImplicitOptions& options, GradientFunction gradient = {});

  /// The catalog surface `name` (analytic gradient and reach); a zero bounding radius in
  /// `options` takes the entry's (1.6). Throws InvalidInput for an unknown name.
  static ImplicitOracle from_catalog(std::string_view name, ImplicitOptions options = {});

  /// f given as text (see expression_function.h for the grammar); `options.bounding_sphere`
  /// must be set (`--bounding-radius`). Throws ExpressionError (an InvalidInput) on a parse error.
  static ImplicitOracle from_expression(const std::string& expression,
                                        const ImplicitOptions& options);

  /// f(p).
  double value(const Point3& p) const { return f_(p); }
  /// The options in use (defaults resolved).
  const ImplicitOptions& options() const { return options_; }

  Box3 bbox() const override;
  Sphere3 bounding_sphere() const override { return options_.bounding_sphere; }
  double accuracy() const override { return tolerance_; }

  /// Initial points: at least one (and up to min_points_per_component) per detected surface
  /// component, then well-spread extra ones up to `n_hint` in total. Method:
  /// 1. f is sampled on a regular grid of grid_resolution^3 cells (spacing h = 2R/resolution)
  ///    over the bounding cube; grid edges whose end signs differ are "crossing edges". Cells
  ///    sharing a crossing edge are merged (union-find); each merged group is taken as one
  ///    surface component and gets the root of one of its crossing edges; farthest-point
  ///    sampling over all crossing edges adds the extra points; groups with fewer than
  ///    min_points_per_component points get more by farthest-point sampling inside the group.
  /// 2. (extremum_search) From every grid node where f > 0 is a discrete local minimum over its
  ///    26 neighbours (resp. f < 0 a local maximum) a steepest descent of f (resp. ascent) with
  ///    backtracking is run; if it reaches the other sign, the root between the last two iterates
  ///    is a surface point. Points found this way that are not in a grid-detected cell become new
  ///    components (duplicates closer than h/2 are merged); each gets up to
  ///    min_points_per_component - 1 more points: the first crossings of 14 rays (axes and
  ///    diagonals, length 2h) shot from the descent's first point of the other sign.
  /// Guarantee (honest): a component is found whenever some grid edge has a sign change across
  /// it, in particular whenever the region it bounds contains a ball of radius sqrt(3)/2 * h
  /// with no other surface inside it. Smaller components (or thin shells between grid nodes) are
  /// found by step 2 only when the grid node nearest to them is a discrete extremum whose
  /// descent path enters them - true for small near-spherical blobs and bubbles of a smooth f
  /// (e.g. a sphere of radius 0.05 with h = 0.067 in the tests), not in general. Two components
  /// closer than about h can be merged into one group and then only one of them is guaranteed a
  /// point (the farthest-point extras usually cover the other).
  /// In terms of a Lipschitz constant L of f: B(x, |f(x)| / L) holds no zero of f for every node
  /// x, so a component the grid misses lies entirely in cells with a corner where
  /// |f| <= L * sqrt(3) / 2 * h; if |f| > L * sqrt(3) / 2 * h at every node away from the detected
  /// crossings, nothing was missed. (No certified subdivision based on L is implemented.)
  /// Throws InvalidInput("nothing to mesh: ...") when no surface point is found.
  std::vector<InitialPoint> initial_points(std::size_t n_hint) const override;

  int label(const Point3& p) const override;
  std::optional<Intersection> intersect(const Point3& a, const Point3& b) const override;
  /// Every sign change seen at the sampling step, in order (each refined to accuracy()).
  std::size_t intersect_all(const Point3& a, const Point3& b, Intersection* out,
                            std::size_t capacity) const override;
  /// The analytic gradient if one was given, else central differences with step fd_step.
  std::optional<Point3> gradient(const Point3& p) const override;
  double lfs_lower_bound(const Point3&) const override { return options_.reach; }

 private:
  bool in_ball(const Point3& p) const;
  void check_bounding_sphere() const;
  /// First sign change of f on [a, b] restricted to the ball (see the file comment).
  std::optional<Intersection> find_crossing(const Point3& a, const Point3& b) const;
  /// Sign changes at the sampling step on [a, b] within the ball: the first `capacity` are
  /// refined into out[]; counts all of them when count_all, else stops after `capacity`.
  std::size_t scan(const Point3& a, const Point3& b, Intersection* out, std::size_t capacity,
                   bool count_all) const;
  /// Illinois / bisection refinement of a bracket [lo, hi] (parameters on a -> b, |b - a| = len).
  Intersection refine(const Point3& a, const Point3& b, double len, double lo, double g_lo,
                      double hi, double g_hi) const;
  /// Descent (sign +1) or ascent (sign -1) of f from x0; a surface point if the sign flips.
  /// Returns (surface point, the first iterate of the other sign).
  std::optional<std::pair<Point3, Point3>> descend(const Point3& x0, double sign, double h) const;

  ScalarFunction f_;
  GradientFunction grad_;
  ImplicitOptions options_;
  double tolerance_ = 0;
};

}  // namespace tessera::oracles
