// SPDX-License-Identifier: MIT
#include "tessera/refine/criteria.h"

#include <cmath>
#include <string>

#include "tessera/common/error.h"

namespace tessera::refine {
namespace {
void require(bool ok, const char* name, double v, const char* why) {
  if (!ok) throw InvalidInput(std::string(name) + " = " + std::to_string(v) + ": " + why);
}
}  // namespace

void validate(const FacetCriteria& c) {
  require(std::isfinite(c.angle_deg) && c.angle_deg >= 0 && c.angle_deg < 60, "facet angle",
          c.angle_deg, "must be in [0, 60) degrees (<= 30 guarantees termination)");
  require(std::isfinite(c.size) && c.size >= 0, "facet size", c.size, "must be finite and >= 0");
  require(std::isfinite(c.distance) && c.distance >= 0, "facet distance", c.distance,
          "must be finite and >= 0");
}

void validate(const CellCriteria& c) {
  // No tetrahedron has a radius-edge ratio below the regular one's, sqrt(6)/4 = 0.6124: a smaller
  // bound would make every cell bad, forever.
  require(std::isfinite(c.radius_edge_ratio) &&
              (c.radius_edge_ratio == 0 || c.radius_edge_ratio >= kMinRadiusEdgeRatio),
          "cell radius-edge ratio", c.radius_edge_ratio,
          "must be 0 (no bound) or >= 0.6124 (sqrt(6)/4, the regular tetrahedron's; no "
          "tetrahedron has less); >= 2 guarantees termination");
  require(std::isfinite(c.size) && c.size >= 0, "cell size", c.size, "must be finite and >= 0");
  require(std::isfinite(c.min_dihedral_deg) && c.min_dihedral_deg >= 0 && c.min_dihedral_deg <= 30,
          "cell min dihedral", c.min_dihedral_deg,
          "must be in [0, 30] degrees (no tetrahedron can be kept above ~70.5; values above ~10 "
          "refine much more)");
}

void validate(const Budget& b) {
  require(b.max_vertices > 0, "vertex budget", double(b.max_vertices), "must be > 0");
  require(std::isfinite(b.max_seconds) && b.max_seconds >= 0, "time budget", b.max_seconds,
          "must be finite and >= 0 seconds (0 = no limit)");
}

double facet_size_at(const FacetCriteria& c, const Point3& p) { return c.size_field ? c.size_field(p) : c.size; }
double cell_size_at(const CellCriteria& c, const Point3& p) { return c.size_field ? c.size_field(p) : c.size; }

}  // namespace tessera::refine
