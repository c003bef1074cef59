// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// `.xyz` point files (design guide, tool contract of tessera-delaunay): one point a line,
/// `x y z [w]` in 3D and `x y z t [w]` in 4D; `#` starts a comment (whole line or trailing);
/// blank lines are ignored. The weight, when present, is the squared radius.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tessera/kernel/point.h"

namespace tessera::io {

/// Points read from (or to be written to) an `.xyz` file.
/// Exactly one of `points3` (dim == 3) and `points4` (dim == 4) is used; `weights` has one
/// entry per point when `weighted`, else it is empty.
struct PointSet {
  int dim = 3;                    ///< 3 or 4
  bool weighted = false;          ///< the last column is a weight
  std::vector<Point3> points3;    ///< #P points when dim == 3
  std::vector<Point4> points4;    ///< #P points when dim == 4
  std::vector<double> weights;    ///< #P weights when weighted, else empty

  /// Number of points.
  std::size_t size() const { return dim == 4 ? points4.size() : points3.size(); }
  /// The 3D points paired with their weights (0 when not weighted). Precondition: dim == 3.
  std::vector<WeightedPoint3> weighted_points3() const;
  /// The 4D points paired with their weights (0 when not weighted). Precondition: dim == 4.
  std::vector<WeightedPoint4> weighted_points4() const;
};

/// Reads an `.xyz` file.
/// \param path file to read.
/// \param dim 3 or 4: number of coordinate columns.
/// \param weighted whether one more column (the weight) follows the coordinates.
/// \return the points; every line must have exactly dim (+1 if weighted) numbers.
/// \throws InvalidInput "path:line: ..." on a wrong column count, a non-number, a NaN or infinite
///         value, a file without points ("empty file"), a missing file, or dim not in {3, 4}.
PointSet read_xyz(const std::string& path, int dim = 3, bool weighted = false);

/// Parses `.xyz` text held in memory; `name` is used in error messages. Same rules as read_xyz.
PointSet parse_xyz(std::string_view text, int dim, bool weighted, const std::string& name);

/// Writes a point set (shortest round-trip decimal form: reading it back gives the same doubles).
/// \throws InvalidInput when the file cannot be written or the set is inconsistent (weights size).
void write_xyz(const std::string& path, const PointSet& points);
/// Writes 3D points, one `x y z` a line.
void write_xyz(const std::string& path, std::span<const Point3> points);
/// Writes weighted 3D points, one `x y z w` a line.
void write_xyz(const std::string& path, std::span<const WeightedPoint3> points);
/// Writes 4D points, one `x y z t` a line.
void write_xyz(const std::string& path, std::span<const Point4> points);
/// Writes weighted 4D points, one `x y z t w` a line.
void write_xyz(const std::string& path, std::span<const WeightedPoint4> points);

}  // namespace tessera::io
