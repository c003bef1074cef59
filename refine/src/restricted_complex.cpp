// SPDX-License-Identifier: MIT
#include "tessera/refine/restricted_complex.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tessera/common/error.h"
#include "tessera/kernel/constructions.h"
#include "tessera/kernel/predicates.h"
#include "tessera/delaunay/huge_pages.h"
#include "tessera/delaunay/triangulation3.h"

namespace tessera::refine {

// ---- constructions ------------------------------------------------------------------------------

// Cramer's rule on translated coordinates, accepted when the center it gives is equidistant
// from the four vertices to within 1e-6 of the squared radius; otherwise (a nearly flat cell,
// where Cramer loses every digit: common on planar boundaries, e.g. coplanar surface samples
// near an edge of a polyhedron) the kernel's robust construction, correctly rounded. A wrong
// center means a wrong label and a dual segment that misses the surface (found on an
// axis-aligned cube: missed crossings, then runaway manifold refinement). Always using the
// kernel (its certified double stage rejects far more cells than this residual test) doubled
// the meshing time of labeled images, whose grid-aligned samples make many flat-ish cells.
// An accuracy switch between two constructions, not a combinatorial decision.
namespace {
// Triangle circumcenters (the Voronoi lines of facets, hence the surface samples c_f) are
// evaluated in long double (64-bit significands on x86-64, or double where long double is
// double) and rounded once: when the exact center is a double (a facet of an axis-aligned face,
// a right triangle whose center is the midpoint of an edge of the domain), it comes out exactly,
// and the point the refiner inserts lies exactly on the face or the edge. Centers one ulp off a
// planar face or a sharp edge of an axis-aligned cube made its restricted Delaunay triangulation
// collapse into ever smaller facets. Cell circumcenters are evaluated in double, the numerators
// divided by the determinant (not multiplied by its reciprocal): exact whenever the products are
// (short coordinates: the grids and axis-aligned boxes of that failure) and the offset is a
// double. Long double there was 7-10% of a volume meshing run, with the same meshes on the
// cube, box and L-prism fixtures.
using Real = long double;
struct PointR {
  Real x, y, z;
};
PointR sub(const Point3& a, const Point3& b) { return {Real(a.x) - b.x, Real(a.y) - b.y, Real(a.z) - b.z}; }
PointR crs(const PointR& u, const PointR& v) {
  return {u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
}
Real dt3(const PointR& u, const PointR& v) { return u.x * v.x + u.y * v.y + u.z * v.z; }

Point3 cramer_center(const Point3& a, const Point3& b, const Point3& c, const Point3& d, double wa,
                     double wb, double wc, double wd) {
  const Point3 ba = b - a, ca = c - a, da = d - a;
  const double lb = dot(ba, ba) - wb + wa, lc = dot(ca, ca) - wc + wa, ld = dot(da, da) - wd + wa;
  const Point3 cxd = cross(ca, da), dxb = cross(da, ba), bxc = cross(ba, ca);
  const double det2 = 2.0 * dot(ba, cxd);
  return {a.x + (lb * cxd.x + lc * dxb.x + ld * bxc.x) / det2,
          a.y + (lb * cxd.y + lc * dxb.y + ld * bxc.y) / det2,
          a.z + (lb * cxd.z + lc * dxb.z + ld * bxc.z) / det2};
}

bool equidistant(const Point3& x, const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                 double wa, double wb, double wc, double wd) {
  if (!is_finite(x)) return false;
  const double pa = squared_distance(x, a) - wa, pb = squared_distance(x, b) - wb,
               pc = squared_distance(x, c) - wc, pd = squared_distance(x, d) - wd;
  const double scale = std::max({std::abs(pa), squared_distance(x, a), 1e-300});
  const double tol = 1e-6 * scale;
  return std::abs(pb - pa) <= tol && std::abs(pc - pa) <= tol && std::abs(pd - pa) <= tol;
}
}  // namespace

namespace {
// The Voronoi vertex of an exactly flat cell. Under symbolic perturbation a Delaunay (regular)
// triangulation contains a flat cell only when its four vertices are coplanar and cocircular
// (orthocircular): the lifted points span a 2-plane, which only the perturbation makes a simplex.
// The unperturbed Voronoi diagram then has no vertex for it: the cell's four facets all lie in
// one plane and share the circle's center m, and the Voronoi edge dual to the cocircular polygon
// is the segment of the normal line through m between the centers of the cells above and below.
// The flat cell's vertex is put at m, which splits that edge into the duals of the upper and the
// lower facet pairs: a surface through m (a planar face sampled on a lattice) is then crossed by
// exactly one of the two diagonals' facet pairs, and a flat cell inside a region gets the region's
// label; before, it had no center and was labelled outside (a hole in its region). A defensive
// path: the perturbed triangulations of integer grids and of planar samples have not produced
// such a cell in our tests (tests/refine/test_restricted_complex.cpp counts them). The circle is
// the one of the largest face (never a collinear triple), computed robustly.
template <class Face>
Point3 flat_cell_center(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                        Face face) {
  const Point3* p[4] = {&a, &b, &c, &d};
  int best = 0;
  double area = -1;
  for (int k = 0; k < 4; ++k) {
    const Point3 &u = *p[(k + 1) % 4], &v = *p[(k + 2) % 4], &w = *p[(k + 3) % 4];
    const double s = squared_norm(cross(v - u, w - u));
    if (s > area) area = s, best = k;
  }
  return face((best + 1) % 4, (best + 2) % 4, (best + 3) % 4);
}

Point3 no_center() {
  const double inf = std::numeric_limits<double>::infinity();
  return {inf, inf, inf};
}
}  // namespace

Point3 tetrahedron_circumcenter(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const Point3 x = cramer_center(a, b, c, d, 0, 0, 0, 0);
  if (equidistant(x, a, b, c, d, 0, 0, 0, 0)) return x;
  try {
    if (kernel::orient3d(a, b, c, d) == Sign::ZERO) {
      const Point3* p[4] = {&a, &b, &c, &d};
      return flat_cell_center(a, b, c, d, [&](int i, int j, int k) {
        return kernel::circumcenter(*p[i], *p[j], *p[k]);
      });
    }
    return kernel::circumcenter(a, b, c, d);
  } catch (const InvalidInput&) {
    return no_center();  // out of the double range
  }
}

Point3 tetrahedron_orthocenter(const WeightedPoint3& a, const WeightedPoint3& b,
                               const WeightedPoint3& c, const WeightedPoint3& d) {
  const Point3 x = cramer_center(a.p, b.p, c.p, d.p, a.w, b.w, c.w, d.w);
  if (equidistant(x, a.p, b.p, c.p, d.p, a.w, b.w, c.w, d.w)) return x;
  try {
    if (kernel::orient3d(a.p, b.p, c.p, d.p) == Sign::ZERO) {
      const WeightedPoint3* p[4] = {&a, &b, &c, &d};
      return flat_cell_center(a.p, b.p, c.p, d.p, [&](int i, int j, int k) {
        return kernel::orthosphere(*p[i], *p[j], *p[k]).center;
      });
    }
    return kernel::orthocenter(a, b, c, d);
  } catch (const InvalidInput&) {
    return no_center();
  }
}

Point3 triangle_circumcenter(const Point3& a, const Point3& b, const Point3& c) {
  const PointR ba = sub(b, a), ca = sub(c, a);
  const PointR n = crs(ba, ca);
  const Real s = Real(0.5) / dt3(n, n);
  const Real lb = dt3(ba, ba), lc = dt3(ca, ca);
  const PointR u = crs(ca, n), v = crs(n, ba);
  return {double(a.x + s * (lb * u.x + lc * v.x)), double(a.y + s * (lb * u.y + lc * v.y)),
          double(a.z + s * (lb * u.z + lc * v.z))};
}

namespace {
// The center of the facet's circle, for its Voronoi line: triangle_circumcenter when it is
// equidistant from the three vertices to 1e-9 of the squared radius, else the kernel's robust
// construction (a needle triangle).
Point3 facet_circumcenter(const Point3& p, const Point3& q, const Point3& r) {
  const Point3 x = triangle_circumcenter(p, q, r);
  if (is_finite(x)) {
    const double dp = squared_distance(x, p), dq = squared_distance(x, q), dr = squared_distance(x, r);
    const double tol = 1e-9 * dp;
    if (std::abs(dq - dp) <= tol && std::abs(dr - dp) <= tol) return x;
  }
  return kernel::circumcenter(p, q, r);
}
}  // namespace

// ---- the complex ----------------------------------------------------------------------------------

namespace {
// Local vertices of facet k of a cell seen from outside the cell: delaunay::FACET_VERTEX (normal
// into the cell, anatomy.h) reversed.
constexpr int kFacetVertex[4][3] = {
    {delaunay::FACET_VERTEX[0][0], delaunay::FACET_VERTEX[0][2], delaunay::FACET_VERTEX[0][1]},
    {delaunay::FACET_VERTEX[1][0], delaunay::FACET_VERTEX[1][2], delaunay::FACET_VERTEX[1][1]},
    {delaunay::FACET_VERTEX[2][0], delaunay::FACET_VERTEX[2][2], delaunay::FACET_VERTEX[2][1]},
    {delaunay::FACET_VERTEX[3][0], delaunay::FACET_VERTEX[3][2], delaunay::FACET_VERTEX[3][1]}};
}  // namespace

RestrictedComplex::RestrictedComplex(const delaunay::Triangulation3& dt,
                                     const oracles::Oracle& oracle)
    : dt_(dt),
      oracle_(oracle),
      weighted_(dt.is_regular()),
      label_hint_(oracle.label_near_uses_hint()) {}

void RestrictedComplex::set_vertex_kind(Index v, VertexKind kind) {
  grow_vertices(std::size_t(v) + 1);
  kind_[v] = kind;
}

VertexKind RestrictedComplex::vertex_kind(Index v) const {
  return v < kind_.size() ? kind_[v] : VertexKind::Far;
}

void RestrictedComplex::prefetch_vertex(Index v, int stage) const {
  if (v >= vertex_facets_.size()) return;
  const std::vector<Index>& list = vertex_facets_[v];
  if (stage == 0) {
    __builtin_prefetch(&list);
  } else if (stage == 1) {
    if (!list.empty()) __builtin_prefetch(list.data());
  } else {
    for (Index id : list) __builtin_prefetch(&facets_[id]);
  }
}

const std::vector<Index>& RestrictedComplex::vertex_facets(Index v) const {
  static const std::vector<Index> empty;
  return v < vertex_facets_.size() ? vertex_facets_[v] : empty;
}

void RestrictedComplex::grow_cells(std::size_t n) {
  if (n <= label_.size()) return;
  // Exactly n slots (the triangulation grows by chunks), in capacities doubled on huge pages:
  // the fills touch only the slots in use, and a copy faults in huge pages, not 4 KiB ones.
  using delaunay::detail::grow_huge_pages;
  grow_huge_pages(ball_, n);
  grow_huge_pages(label_, n);
  grow_huge_pages(stamp_, n);
  grow_huge_pages(round_, n);
  grow_huge_pages(far_, n);
  grow_huge_pages(facet_of_, 4 * n);
  ball_.resize(n);
  label_.resize(n, 0);
  stamp_.resize(n, 0);
  round_.resize(n, 0);
  far_.resize(n, 1);
  facet_of_.resize(4 * n, NONE);
}

void RestrictedComplex::grow_vertices(std::size_t n) {
  if (n <= kind_.size()) return;
  // Exactly n slots; the lists' headers are moved (not copied) into blocks doubled on huge pages.
  delaunay::detail::grow_huge_pages(vertex_facets_, n);
  vertex_facets_.resize(n);
  kind_.resize(n, VertexKind::Far);  // (std::vector's growth doubles too: 1 byte per vertex)
}

Point3 RestrictedComplex::cell_center(Index c) const {
  const Index v0 = dt_.vertex(c, 0), v1 = dt_.vertex(c, 1), v2 = dt_.vertex(c, 2), v3 = dt_.vertex(c, 3);
  if (weighted_)
    return tetrahedron_orthocenter({dt_.point(v0), dt_.weight(v0)}, {dt_.point(v1), dt_.weight(v1)},
                                   {dt_.point(v2), dt_.weight(v2)}, {dt_.point(v3), dt_.weight(v3)});
  return tetrahedron_circumcenter(dt_.point(v0), dt_.point(v1), dt_.point(v2), dt_.point(v3));
}

void RestrictedComplex::evaluate_cell(Index c) {
  ++stamp_[c];
  round_[c] = round_counter_;
  for (int k = 0; k < 4; ++k) facet_of_[4 * std::size_t(c) + k] = NONE;
  if (dt_.is_infinite_cell(c)) {
    far_[c] = 1;
    label_[c] = 0;
    ball_[c].r2 = -std::numeric_limits<double>::infinity();
    return;
  }
  const Index v0 = dt_.vertex(c, 0), v1 = dt_.vertex(c, 1), v2 = dt_.vertex(c, 2), v3 = dt_.vertex(c, 3);
  const Point3& p0 = dt_.point(v0);
  // Robust construction (see tetrahedron_circumcenter): a wrong center means a wrong label.
  Ball& b = ball_[c];
  b.center = cell_center(c);
  b.r2 = squared_distance(b.center, p0) - dt_.weight(v0);
  const bool far = vertex_kind(v0) == VertexKind::Far || vertex_kind(v1) == VertexKind::Far ||
                   vertex_kind(v2) == VertexKind::Far || vertex_kind(v3) == VertexKind::Far;
  far_[c] = far ? 1 : 0;
  // A circumcenter that is not finite (out of the double range) is treated as outside.
  if (far || !is_finite(b.center)) {
    label_[c] = 0;
    return;
  }
  // The label from a neighbour's dual vertex when the oracle can prove that the dual edge
  // between them does not meet the boundary (label_near: exact, a short segment query instead
  // of a ray across the model). Neighbours created in this round and not yet evaluated carry
  // kUnknownLabel; far and infinite ones carry a conventional 0 and are not used. An oracle
  // whose label_near() ignores the hint gets label() directly: the neighbours' records (cache
  // misses, most of this function's time on a labeled image) are not read.
  for (int k = 0; label_hint_ && k < 4; ++k) {
    const Index n = dt_.neighbor(c, k);
    if (label_[n] == kUnknownLabel || far_[n] || dt_.is_infinite_cell(n) || !is_finite(ball_[n].center))
      continue;
    label_[c] = oracle_.label_near(b.center, ball_[n].center, label_[n]);
    return;
  }
  label_[c] = oracle_.label(b.center);
}

void RestrictedComplex::evaluate_facet(Index c, int k, ComplexChanges& changes) {
  const Index n = dt_.neighbor(c, k);
  if (label_[c] == label_[n]) return;
  // Start the dual segment in the cell of larger label so that the crossing does not depend on
  // which side the facet is evaluated from.
  const bool from_c = label_[c] > label_[n];
  Index fv[3];
  for (int i = 0; i < 3; ++i) fv[i] = dt_.vertex(c, kFacetVertex[k][i]);
  const Point3 &p = dt_.point(fv[0]), &q = dt_.point(fv[1]), &r = dt_.point(fv[2]);
  // The dual edge, projected onto the facet's Voronoi line (robust triangle circumcenter and
  // normal), so that c_f is equidistant from the facet's vertices even when a cell circumcenter
  // is ill-conditioned (slivers, cells reaching the far points).
  const Point3 tc = weighted_ ? kernel::orthosphere({p, dt_.weight(fv[0])}, {q, dt_.weight(fv[1])},
                                                     {r, dt_.weight(fv[2])}).center
                              : facet_circumcenter(p, q, r);
  const Point3 nrm = cross(q - p, r - p);
  const double inv = 1.0 / squared_norm(nrm);
  const Point3& ca = from_c ? ball_[c].center : ball_[n].center;
  const Point3& cb = from_c ? ball_[n].center : ball_[c].center;
  const Point3 a = tc + (dot(ca - tc, nrm) * inv) * nrm;
  const Point3 b = tc + (dot(cb - tc, nrm) * inv) * nrm;
  // Never hand a non-finite segment to the oracle (a circumcenter out of the double range).
  // The label at a follows from the cell's dual vertex ca (a is its projection).
  const auto hit = (is_finite(a) && is_finite(b))
                       ? oracle_.intersect_from(a, ca, from_c ? label_[c] : label_[n], b)
                       : std::nullopt;
  if (!hit) {
    ++missed_;
    return;
  }
  Index id;
  if (!free_facets_.empty()) {
    id = free_facets_.back();
    free_facets_.pop_back();
  } else {
    id = Index(facets_.size());
    delaunay::detail::grow_huge_pages(facets_, facets_.size() + 1);
    facets_.emplace_back();
  }
  SurfaceFacet& f = facets_[id];
  for (int i = 0; i < 3; ++i) f.v[i] = fv[i];
  f.cell = {c, n};
  const int m = delaunay::facet_index(dt_.mirror_facet(delaunay::facet_name(c, k)));
  f.index = {std::uint8_t(k), std::uint8_t(m)};
  f.center = hit->point;
  f.radius2 = squared_distance(f.center, dt_.point(f.v[0])) - dt_.weight(f.v[0]);
  f.patch = hit->patch;
  {
    // A dual edge that crosses several interfaces (near a multi-material junction: label 1 to
    // label 3 through a sliver of label 2) reports the first crossing; with the label-pair patch
    // convention (pair_patch_id), name the interface the facet actually separates.
    const int lo = std::min(label_[c], label_[n]), hi = std::max(label_[c], label_[n]);
    const int hlo = std::min(hit->label_before, hit->label_after),
              hhi = std::max(hit->label_before, hit->label_after);
    if (lo < hi && hlo < hhi && (hlo != lo || hhi != hi) && lo >= 0 && hlo >= 0 && hi <= 46340 && hhi <= 46340 &&
        hit->patch == oracles::pair_patch_id(hlo, hhi))
      f.patch = oracles::pair_patch_id(lo, hi);
  }
  f.alive = true;
  facet_of_[4 * std::size_t(c) + k] = id;
  facet_of_[4 * std::size_t(n) + m] = id;
  for (Index v : f.v) {
    vertex_facets_[v].push_back(id);
    changes.touched_vertices.push_back(v);
  }
  ++live_facets_;
  changes.new_facets.push_back(id);
}

void RestrictedComplex::release_facet(Index id, ComplexChanges& changes) {
  SurfaceFacet& f = facets_[id];
  for (int s = 0; s < 2; ++s) facet_of_[4 * std::size_t(f.cell[s]) + f.index[s]] = NONE;
  for (Index v : f.v) {
    auto& list = vertex_facets_[v];
    auto it = std::find(list.begin(), list.end(), id);
    TESSERA_ASSERT(it != list.end());
    *it = list.back();
    list.pop_back();
    changes.touched_vertices.push_back(v);
  }
  f.alive = false;
  ++f.gen;
  --live_facets_;
  free_facets_.push_back(id);
}

void RestrictedComplex::update(const std::vector<Index>& destroyed,
                               const std::vector<Index>& created, ComplexChanges& changes) {
  changes.clear();
  grow_cells(dt_.cell_capacity());
  grow_vertices(dt_.vertex_capacity());
  // 1. Release the facets of destroyed cells (their slots are still ours, even if recycled).
  for (Index c : destroyed)
    for (int k = 0; k < 4; ++k) {
      const Index id = facet_of_[4 * std::size_t(c) + k];
      if (id != NONE) release_facet(id, changes);
    }
  // 2. Evaluate the created cells.
  ++round_counter_;
  for (Index c : created) label_[c] = kUnknownLabel;
  for (Index c : created) evaluate_cell(c);
  // 3. Evaluate every facet of a created cell once (a facet between two created cells is
  //    evaluated from the one with the smaller id). Most facets have the same label on both
  //    sides and are no surface facet: tested here, without the call.
  for (Index c : created) {
    const int lc = label_[c];
    if (lc != 0) changes.new_cells.push_back(c);
    for (int k = 0; k < 4; ++k) {
      const Index n = dt_.neighbor(c, k);
      if (label_[n] == lc || (round_[n] == round_counter_ && n < c)) continue;
      evaluate_facet(c, k, changes);
    }
  }
}

bool RestrictedComplex::vertex_on_junction(Index v) const {
  const std::vector<Index>& list = vertex_facets(v);
  if (list.empty()) return false;
  auto pair_of = [&](Index id) {
    const SurfaceFacet& f = facets_[id];
    const int a = label_[f.cell[0]], b = label_[f.cell[1]];
    return std::pair{std::min(a, b), std::max(a, b)};
  };
  const auto first = pair_of(list[0]);
  for (Index id : list)
    if (pair_of(id) != first) return true;
  return false;
}

bool RestrictedComplex::vertex_is_manifold(Index v) const {
  const std::vector<Index>& list = vertex_facets(v);
  if (list.empty()) return true;
  // The link of v: one edge (a, b) per incident facet. v is manifold iff the link is one cycle:
  // walk it from the first edge; every vertex reached must lie on exactly two link edges (the
  // one the walk came along and the next), and the walk must close after using every edge.
  // (A vertex off the walk would leave an edge unused.) About n^2 / 2 comparisons for n edges.
  thread_local std::vector<std::array<Index, 2>> link;
  link.clear();
  for (Index id : list) {
    // The two vertices other than v, selected in registers (writing them into a small array at
    // a running index and reading it back as one word stalled store forwarding).
    const std::array<Index, 3>& t = facets_[id].v;
    const Index a = t[0] == v ? t[1] : t[0];
    const Index b = t[2] == v ? t[1] : t[2];
    link.push_back({a, b});
  }
  const std::size_t n = link.size();
  // The edge other than `from` that contains w, or NONE when w is not on exactly two edges.
  auto other_edge = [&](Index w, std::size_t from) {
    std::size_t next = NONE, count = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (link[i][0] == w || link[i][1] == w) {
        ++count;
        if (i != from) next = i;
      }
    return count == 2 ? next : std::size_t(NONE);
  };
  const Index start = link[0][0];
  if (other_edge(start, 0) == NONE) return false;
  Index cur = link[0][1];
  std::size_t cur_edge = 0, steps = 1;
  while (cur != start) {
    const std::size_t next = other_edge(cur, cur_edge);
    if (next == NONE) return false;
    cur = link[next][0] == cur ? link[next][1] : link[next][0];
    cur_edge = next;
    if (++steps > n) return false;
  }
  return steps == n;
}

}  // namespace tessera::refine

namespace tessera::refine {

bool RestrictedComplex::validate(std::string& message) const {
  auto fail = [&](const std::string& m) {
    message = "restricted complex: " + m;
    return false;
  };
  std::size_t live = 0;
  const std::size_t n = dt_.cell_capacity();
  for (std::size_t ci = 0; ci < n; ++ci) {
    const Index c = Index(ci);
    if (!dt_.is_cell_alive(c)) continue;
    if (!dt_.is_infinite_cell(c)) {
      Index v[4];
      bool far = false;
      for (int k = 0; k < 4; ++k) {
        v[k] = dt_.vertex(c, k);
        far = far || vertex_kind(v[k]) == VertexKind::Far;
      }
      const Point3 cc = cell_center(c);
      if (!(cc == ball_[c].center) && is_finite(cc)) return fail("stale circumcenter of cell " + std::to_string(c));
      const int lab = (far || !is_finite(cc)) ? 0 : oracle_.label(cc);
      if (lab != label_[c]) return fail("stale label of cell " + std::to_string(c));
    } else if (label_[c] != 0) {
      return fail("infinite cell " + std::to_string(c) + " has a label");
    }
    for (int k = 0; k < 4; ++k) {
      const Index nb = dt_.neighbor(c, k);
      const Index id = facet_of(c, k);
      const bool restricted = label_[c] != label_[nb];
      if (!restricted) {
        if (id != NONE) return fail("facet record on an unrestricted facet of cell " + std::to_string(c));
        continue;
      }
      if (id == NONE) {
        // Allowed only when the oracle found no crossing (counted in missed_crossings()).
        if (missed_ == 0) return fail("restricted facet without record, cell " + std::to_string(c));
        continue;
      }
      const SurfaceFacet& f = facets_[id];
      if (!f.alive) return fail("dead record on a live facet");
      const int side = f.cell[0] == c && f.index[0] == k ? 0 : (f.cell[1] == c && f.index[1] == k ? 1 : -1);
      if (side < 0) return fail("record does not name its facet, cell " + std::to_string(c));
      if (side == 0) ++live;
      for (Index w : f.v) {
        bool in_cell = false;
        for (int j = 0; j < 4; ++j) in_cell = in_cell || (j != k && dt_.vertex(c, j) == w);
        if (!in_cell) return fail("record vertices differ from the facet's");
        const auto& list = vertex_facets(w);
        if (std::find(list.begin(), list.end(), id) == list.end())
          return fail("vertex facet list misses a facet");
      }
    }
  }
  if (live != live_facets_) return fail("live facet count " + std::to_string(live_facets_) +
                                        " but " + std::to_string(live) + " found");
  return true;
}

}  // namespace tessera::refine
