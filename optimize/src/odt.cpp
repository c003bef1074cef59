// SPDX-License-Identifier: MIT
#include "tessera/optimize/odt.h"

#include <cmath>
#include <vector>

#include "tessera/refine/restricted_complex.h"

namespace tessera::optimize {

std::optional<Point3> odt_target(const Relocator& r, Index v, VertexRole role,
                                 const std::function<double(const Point3&)>& size) {
  const auto& dt = r.triangulation();
  const auto& rc = r.restricted();
  Point3 sum{0, 0, 0};
  double total = 0;
  if (role == VertexRole::Interior) {
    thread_local std::vector<Index> cells;
    dt.incident_cells(v, cells);
    for (Index c : cells) {
      if (dt.is_infinite_cell(c)) return std::nullopt;
      const Point3 &a = dt.point(dt.vertex(c, 0)), &b = dt.point(dt.vertex(c, 1)),
                   &p = dt.point(dt.vertex(c, 2)), &d = dt.point(dt.vertex(c, 3));
      double vol = dot(b - a, cross(p - a, d - a)) / 6.0;
      const Point3& cc = rc.circumcenter(c);
      if (!(vol > 0) || !is_finite(cc)) continue;
      if (size) {
        const double h = size(0.25 * (a + b + p + d));
        if (!(h > 0) || !std::isfinite(h)) return std::nullopt;
        vol /= h * h * h;
      }
      sum = sum + vol * cc;
      total += vol;
    }
  } else if (role == VertexRole::Surface) {
    for (Index id : rc.vertex_facets(v)) {
      const refine::SurfaceFacet& f = rc.facet(id);
      const Point3 &a = dt.point(f.v[0]), &b = dt.point(f.v[1]), &c = dt.point(f.v[2]);
      double area = 0.5 * norm(cross(b - a, c - a));
      const Point3 cc = refine::triangle_circumcenter(a, b, c);
      if (!(area > 0) || !is_finite(cc)) continue;
      if (size) {
        const double h = size((1.0 / 3.0) * (a + b + c));
        if (!(h > 0) || !std::isfinite(h)) return std::nullopt;
        area /= h * h;
      }
      sum = sum + area * cc;
      total += area;
    }
  }
  if (!(total > 0)) return std::nullopt;
  return (1.0 / total) * sum;
}

PassReport odt(Relocator& r, const OdtOptions& options) {
  const auto size = options.size;
  return smooth(
      r, options.sweep,
      [&size](const Relocator& rr, Index v, VertexRole role) { return odt_target(rr, v, role, size); },
      "odt");
}

}  // namespace tessera::optimize
