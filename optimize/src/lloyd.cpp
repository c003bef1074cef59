// SPDX-License-Identifier: MIT
#include "tessera/optimize/lloyd.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "tessera/refine/restricted_complex.h"

namespace tessera::optimize {
namespace {

double signed_volume(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  return dot(b - a, cross(c - a, d - a)) / 6.0;
}

// Centroid of the Voronoi cell of interior vertex v (see lloyd.h).
std::optional<Point3> voronoi_centroid(const Relocator& r, Index v) {
  const auto& dt = r.triangulation();
  const auto& rc = r.restricted();
  const Point3& pv = dt.point(v);
  thread_local std::vector<Index> cells, done;
  thread_local std::vector<Point3> poly;
  dt.incident_cells(v, cells);
  done.clear();
  Point3 moment{0, 0, 0};
  double volume = 0;
  for (Index c0 : cells) {
    if (dt.is_infinite_cell(c0)) return std::nullopt;
    const int iv = dt.index_in_cell(c0, v);
    for (int iu = 0; iu < 4; ++iu) {
      if (iu == iv) continue;
      const Index u = dt.vertex(c0, iu);
      if (std::find(done.begin(), done.end(), u) != done.end()) continue;
      done.push_back(u);
      // Circulate around edge (v, u): cross the facet opposite x, x <- the other vertex.
      Index x = NONE;
      for (int k = 0; k < 4; ++k)
        if (k != iv && k != iu) {
          x = dt.vertex(c0, k);
          break;
        }
      poly.clear();
      Index cur = c0;
      for (int guard = 0; guard < 1000; ++guard) {
        if (dt.is_infinite_cell(cur)) return std::nullopt;
        const Point3& cc = rc.circumcenter(cur);
        if (!is_finite(cc)) return std::nullopt;
        poly.push_back(cc);
        const int ix = dt.index_in_cell(cur, x);
        Index y = NONE;
        for (int k = 0; k < 4; ++k) {
          const Index w = dt.vertex(cur, k);
          if (w != v && w != u && w != x) y = w;
        }
        cur = dt.neighbor(cur, ix);
        x = y;
        if (cur == c0) break;
      }
      if (poly.size() < 3) continue;
      Point3 m{0, 0, 0};
      double vol = 0;
      for (std::size_t i = 1; i + 1 < poly.size(); ++i) {
        const double t = signed_volume(pv, poly[0], poly[i], poly[i + 1]);
        vol += t;
        m = m + (t * 0.25) * (pv + poly[0] + poly[i] + poly[i + 1]);
      }
      // Each cone from v (inside its convex cell) has positive volume once oriented outward.
      if (vol < 0) {
        vol = -vol;
        m = -1.0 * m;
      }
      volume += vol;
      moment = moment + m;
    }
  }
  if (!(volume > 0)) return std::nullopt;
  return (1.0 / volume) * moment;
}

// Centroid of the barycentric dual region of surface vertex v on its restricted facets.
std::optional<Point3> surface_centroid(const Relocator& r, Index v) {
  const auto& dt = r.triangulation();
  const auto& rc = r.restricted();
  const Point3& pv = dt.point(v);
  Point3 moment{0, 0, 0};
  double area = 0;
  for (Index id : rc.vertex_facets(v)) {
    const refine::SurfaceFacet& f = rc.facet(id);
    Index o[2];
    int j = 0;
    for (Index w : f.v)
      if (w != v) o[j++] = w;
    const Point3 &a = dt.point(o[0]), &b = dt.point(o[1]);
    const Point3 ma = 0.5 * (pv + a), mb = 0.5 * (pv + b), g = (1.0 / 3.0) * (pv + a + b);
    for (const auto& [p, q] : {std::pair{ma, g}, std::pair{g, mb}}) {
      const double t = 0.5 * norm(cross(p - pv, q - pv));
      area += t;
      moment = moment + (t / 3.0) * (pv + p + q);
    }
  }
  if (!(area > 0)) return std::nullopt;
  return (1.0 / area) * moment;
}

}  // namespace

std::optional<Point3> lloyd_target(const Relocator& r, Index v, VertexRole role) {
  if (role == VertexRole::Interior) return voronoi_centroid(r, v);
  if (role == VertexRole::Surface) return surface_centroid(r, v);
  return std::nullopt;
}

PassReport lloyd(Relocator& r, const LloydOptions& options) {
  return smooth(r, options.sweep, lloyd_target, "lloyd");
}

}  // namespace tessera::optimize
