// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Element quality measures (the design guide's quality keys) for tetrahedra and triangles.
/// Double precision: these are measurements reported to people and used as optimization
/// objectives, never combinatorial decisions.
///
/// Radius ratio and radius-edge ratio as in Shewchuk, "What is a good linear element?" (2002);
/// the dihedral-angle view of slivers as in Cheng, Dey, Edelsbrunner, Facello, Teng, "Sliver
/// exudation" (J. ACM 2000).

#include <array>
#include <cstddef>
#include <map>
#include <vector>

#include "tessera/common/mesh_data.h"
#include "tessera/kernel/point.h"

namespace tessera::optimize {

/// Quality of one tetrahedron.
struct TetQuality {
  double volume = 0;             ///< signed volume (> 0 for positive orientation)
  double min_dihedral_deg = 0;   ///< smallest of the six dihedral angles
  double max_dihedral_deg = 0;   ///< largest of the six dihedral angles
  double radius_ratio = 0;       ///< 3 * inradius / circumradius, 1 for the regular tetrahedron
  double radius_edge_ratio = 0;  ///< circumradius / shortest edge, sqrt(6)/4 ~ 0.612 at best
};

/// Measures tetrahedron (a, b, c, d). A flat tetrahedron gets volume 0, dihedral angles 0/180,
/// radius ratio 0 and an infinite radius-edge ratio.
TetQuality tet_quality(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

/// The six dihedral angles (degrees) of tetrahedron (a, b, c, d), at edges 01 02 03 12 13 23.
std::array<double, 6> dihedral_angles_deg(const Point3& a, const Point3& b, const Point3& c,
                                          const Point3& d);

/// Smallest angle (degrees) of triangle (a, b, c); 0 when degenerate.
double min_triangle_angle_deg(const Point3& a, const Point3& b, const Point3& c);

/// Per-label totals.
struct LabelQuality {
  std::size_t cells = 0;
  double volume = 0;
};

/// Quality summary of a tetrahedral mesh (the design guide's `--stats-json` quality keys).
struct QualityReport {
  std::size_t cells = 0;
  std::size_t inverted_cells = 0;          ///< cells with volume <= 0
  double min_dihedral_deg = 180, max_dihedral_deg = 0;
  double min_radius_ratio = 1;             ///< worst (smallest) radius ratio
  double max_radius_edge_ratio = 0;        ///< worst (largest) radius-edge ratio
  std::size_t cells_below_5deg = 0, cells_below_10deg = 0, cells_below_15deg = 0;
  std::array<std::size_t, 180> dihedral_histogram{};  ///< all 6 angles of every cell, 1-degree bins
  double volume = 0;                       ///< total signed volume
  std::map<int, LabelQuality> labels;      ///< per subdomain label
  double min_facet_angle_deg = 180;        ///< over the boundary triangles (180 when none)
};

/// Measures every tetrahedron and boundary triangle of `mesh`. Throws InvalidInput when the
/// vertices of its cells reach beyond 2^100 or span less than 2^-100 (the measures would
/// overflow or underflow in double; the mesher's range).
QualityReport mesh_quality(const TetMesh& mesh);

/// Smallest triangle angle over a surface (180 when it has no triangle).
double min_facet_angle_deg(const TriangleSurface& surface);

}  // namespace tessera::optimize
