// SPDX-License-Identifier: MIT
#include "tessera/optimize/relocation.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "tessera/optimize/quality.h"

namespace tessera::optimize {

using refine::VertexKind;

ChangeCounters& ChangeCounters::operator+=(const ChangeCounters& o) {
  tried += o.tried;
  accepted += o.accepted;
  refused_surface += o.refused_surface;
  refused_quality += o.refused_quality;
  refused_projection += o.refused_projection;
  refused_lost += o.refused_lost;
  return *this;
}

Relocator::Relocator(refine::MeshComplex& mc) : mc_(mc) {}

namespace {
double min_dihedral(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const auto ang = dihedral_angles_deg(a, b, c, d);
  return *std::min_element(ang.begin(), ang.end());
}
}  // namespace

VertexRole Relocator::role(Index v) const {
  const auto& dt = triangulation();
  const auto& rc = restricted();
  if (!dt.is_vertex(v)) return VertexRole::Fixed;
  const VertexKind kind = rc.vertex_kind(v);
  if (kind == VertexKind::Far) return VertexRole::Fixed;
  // Cells with a far vertex are outside the domain (label 0): they do not count for quality,
  // and the surface rule guards what a move does to them. Only an interior vertex attached to a
  // far point (a domain that nearly touches its bounding sphere) is left alone.
  thread_local std::vector<Index> cells;
  dt.incident_cells(v, cells);
  for (Index c : cells)
    if (dt.is_infinite_cell(c) || (kind == VertexKind::Volume && rc.touches_far(c))) return VertexRole::Fixed;
  const auto& facets = rc.vertex_facets(v);
  if (kind == VertexKind::Volume) return facets.empty() ? VertexRole::Interior : VertexRole::Fixed;
  if (facets.empty()) return VertexRole::Fixed;  // a surface sample without restricted facets
  const refine::FacetKey k0 = mc_.key(facets[0]);
  const int patch0 = rc.facet(facets[0]).patch;
  for (Index id : facets) {
    const refine::FacetKey k = mc_.key(id);
    if (k.label_lo != k0.label_lo || k.label_hi != k0.label_hi || rc.facet(id).patch != patch0)
      return VertexRole::Fixed;
  }
  return rc.vertex_is_manifold(v) ? VertexRole::Surface : VertexRole::Fixed;
}

double Relocator::cell_min_dihedral(Index c) const {
  const auto& dt = triangulation();
  return min_dihedral(dt.point(dt.vertex(c, 0)), dt.point(dt.vertex(c, 1)), dt.point(dt.vertex(c, 2)),
                      dt.point(dt.vertex(c, 3)));
}

double Relocator::star_min_dihedral(Index v) const {
  thread_local std::vector<Index> cells;
  triangulation().incident_cells(v, cells);
  double m = 180;
  for (Index c : cells)
    if (!triangulation().is_infinite_cell(c) && restricted().label(c) != 0)
      m = std::min(m, cell_min_dihedral(c));
  return m;
}

double Relocator::global_min_dihedral() const {
  double m = 180;
  triangulation().for_each_finite_cell([&](Index c) {
    if (restricted().label(c) != 0) m = std::min(m, cell_min_dihedral(c));
  });
  return m;
}

std::optional<Point3> Relocator::surface_normal(Index v) const {
  const auto& dt = triangulation();
  const auto& rc = restricted();
  Point3 n{0, 0, 0};
  for (Index id : rc.vertex_facets(v)) {
    const refine::SurfaceFacet& f = rc.facet(id);
    const bool keep = rc.label(f.cell[0]) > rc.label(f.cell[1]);
    const Point3& a = dt.point(f.v[0]);
    const Point3& b = dt.point(keep ? f.v[1] : f.v[2]);
    const Point3& c = dt.point(keep ? f.v[2] : f.v[1]);
    n = n + cross(b - a, c - a);
  }
  const double len = norm(n);
  if (!(len > 0) || !std::isfinite(len)) return std::nullopt;
  return (1.0 / len) * n;
}

std::optional<Point3> Relocator::project_to_surface(const Point3& q, const Point3& n,
                                                    double reach) const {
  const oracles::Oracle& oracle = mc_.oracle();
  const Point3 a = q + reach * n, b = q - reach * n;
  std::optional<Point3> best;
  double best_d2 = INFINITY;
  for (const Point3& end : {a, b}) {
    if (!oracle.bipolar(q, end)) continue;
    const auto hit = oracle.intersect(q, end);
    if (!hit) continue;
    const double d2 = squared_distance(hit->point, q);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = hit->point;
    }
  }
  return best;
}

double Relocator::shortest_edge(Index v) const {
  thread_local std::vector<Index> adj;
  triangulation().adjacent_vertices(v, adj);
  double m2 = INFINITY;
  for (Index u : adj)
    if (triangulation().is_vertex(u)) m2 = std::min(m2, squared_distance(triangulation().point(u), triangulation().point(v)));
  return std::sqrt(m2);
}

double Relocator::destroyed_min(Index v, const Point3& v_pos) const {
  const auto& dt = triangulation();
  const auto& cells = mc_.destroyed_vertices();
  const auto& labels = mc_.destroyed_labels();
  double m = 180;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (labels[i] == 0) continue;
    Point3 p[4];
    for (int k = 0; k < 4; ++k) p[k] = cells[i][k] == v ? v_pos : dt.point(cells[i][k]);
    m = std::min(m, min_dihedral(p[0], p[1], p[2], p[3]));
  }
  return m;
}

double Relocator::created_min() const {
  const auto& dt = triangulation();
  double m = 180;
  for (Index c : mc_.created_cells())
    if (dt.is_cell_alive(c) && !dt.is_infinite_cell(c) && restricted().label(c) != 0)
      m = std::min(m, cell_min_dihedral(c));
  return m;
}

bool Relocator::surface_ok(Index v, const Point3& v_pos) const {
  // Released and created facets are multisets (an operation in several steps, a move by
  // removal and insertion, releases and recreates the facets of its intermediate cells): what
  // changed is their difference; facets in both that contain v changed shape only.
  const auto& rel = mc_.released_facets();
  const auto& cre = mc_.created_facets();
  thread_local std::vector<refine::FacetKey> gone, added, kept;
  gone.clear();
  added.clear();
  kept.clear();
  std::set_difference(rel.begin(), rel.end(), cre.begin(), cre.end(), std::back_inserter(gone));
  std::set_difference(cre.begin(), cre.end(), rel.begin(), rel.end(), std::back_inserter(added));
  std::set_intersection(rel.begin(), rel.end(), cre.begin(), cre.end(), std::back_inserter(kept));
  const auto& dt = triangulation();
  const auto& rc = restricted();
  auto has_v = [&](const refine::FacetKey& k) { return k.v[0] == v || k.v[1] == v || k.v[2] == v; };
  auto old_pos = [&](Index u) -> const Point3& { return u == v ? v_pos : dt.point(u); };
  auto angle_then = [&](const refine::FacetKey& k) {
    return min_triangle_angle_deg(old_pos(k.v[0]), old_pos(k.v[1]), old_pos(k.v[2]));
  };
  auto angle_now = [&](const refine::FacetKey& k) {
    return min_triangle_angle_deg(dt.point(k.v[0]), dt.point(k.v[1]), dt.point(k.v[2]));
  };
  double old_angle = 180, new_angle = 180;
  for (const refine::FacetKey& k : kept)
    if (has_v(k) && dt.point(v) != v_pos) {
      old_angle = std::min(old_angle, angle_then(k));
      new_angle = std::min(new_angle, angle_now(k));
    }
  if (!gone.empty() || !added.empty()) {
    if (!allow_surface_flips || gone.size() != added.size()) return false;
    for (const refine::FacetKey& k : gone) old_angle = std::min(old_angle, angle_then(k));
    for (const refine::FacetKey& k : added) {
      for (Index u : k.v)
        if (rc.vertex_kind(u) != VertexKind::Surface) return false;
      bool known_pair = false;
      for (const refine::FacetKey& r : gone)
        known_pair = known_pair || (r.label_lo == k.label_lo && r.label_hi == k.label_hi);
      if (!known_pair) return false;
      new_angle = std::min(new_angle, angle_now(k));
    }
    for (Index u : mc_.changes().touched_vertices)
      if (!rc.vertex_is_manifold(u)) return false;
  }
  return new_angle >= std::min(old_angle, min_facet_angle_deg);
}

bool Relocator::rule_holds(const Acceptance& rule, double old_min, double new_min) const {
  if (rule.mode == Acceptance::Mode::improve) return new_min > old_min;
  return new_min >= std::min(old_min, rule.floor_deg);
}

bool Relocator::try_move(Index v, const Point3& p, const Acceptance& rule, double* new_min) {
  ++counters.tried;
  const Point3 old = triangulation().point(v);
  const VertexKind kind = restricted().vertex_kind(v);
  const Index w = mc_.move(v, p);
  if (w != v) {
    // p was an existing vertex, which absorbed v: put the old point back as a vertex.
    mc_.insert(old, triangulation().vertex_cell(w), kind);
    ++counters.refused_lost;
    return false;
  }
  if (!surface_ok(v, old)) {
    mc_.move(v, old);
    ++counters.refused_surface;
    return false;
  }
  const double before = destroyed_min(v, old), after = created_min();
  if (new_min) *new_min = after;
  if (!rule_holds(rule, before, after)) {
    mc_.move(v, old);
    ++counters.refused_quality;
    return false;
  }
  ++counters.accepted;
  return true;
}

bool Relocator::try_weight(Index v, double w, const Acceptance& rule, bool keep, double* new_min) {
  ++counters.tried;
  const auto& dt = triangulation();
  const double old_w = dt.weight(v);
  const std::size_t hidden = dt.number_of_hidden_points();
  mc_.set_weight(v, w);
  if (dt.number_of_hidden_points() != hidden || !dt.is_vertex(v)) {
    mc_.set_weight(v, old_w);
    ++counters.refused_lost;
    return false;
  }
  if (!surface_ok(v, dt.point(v))) {
    mc_.set_weight(v, old_w);
    ++counters.refused_surface;
    return false;
  }
  const double before = destroyed_min(v, dt.point(v)), after = created_min();
  if (new_min) *new_min = after;
  const bool ok = rule_holds(rule, before, after);
  if (!ok) ++counters.refused_quality;
  if (!ok || !keep) {
    mc_.set_weight(v, old_w);
    return ok;
  }
  ++counters.accepted;
  return true;
}

}  // namespace tessera::optimize
