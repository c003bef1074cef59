// SPDX-License-Identifier: MIT
// Triangulation3: point location by visibility walk (Devillers, Pion, Teillaud, "Walking in a
// triangulation", IJFCS 2002) and nearest-vertex queries. Anatomy: delaunay/anatomy.h.
#include <algorithm>

#include "tessera/common/error.h"
#include "tessera/delaunay/triangulation3.h"
#include "tessera/kernel/predicates.h"
#include "triangulation3_filters.h"

namespace tessera::delaunay {

namespace kp = tessera::kernel;

namespace {
/// Bound on the plain-double walk; past it the exact walk takes over from where it stopped.
constexpr int INEXACT_WALK_STEPS = 2500;

inline std::uint64_t xorshift(std::uint64_t& s) {
  s ^= s << 13;
  s ^= s >> 7;
  s ^= s << 17;
  return s;
}
}  // namespace

Index Triangulation3::random_cell_hint_() const {
  if (last_cell_ != NONE && last_cell_ < cell_capacity() && is_cell_alive(last_cell_))
    return last_cell_;
  for (Index c = 0; c < cell_capacity(); ++c)
    if (is_cell_alive(c)) return c;
  return NONE;
}

Index Triangulation3::walk_inexact_(const Point3& p, Index c, double cert_eps,
                                    bool* certified) const {
  // Plain doubles, no guarantee: may stop early or wander; the exact walk checks and finishes.
  // A step evaluates the four orientations (no branch on them) and crosses the first facet, in
  // the order start, start + 1, ... (start random), that p sees from outside, the facet back to
  // the previous cell excepted: the walk of one test per facet until the first negative, with
  // the same steps and the same random draws, without its unpredictable branches.
  if (certified != nullptr) *certified = false;
  Index prev = NONE;
  std::uint64_t steps = 0;
  const Index* const cvx = cell_vertex_.data();
  const Index* const cnb = cell_neighbor_.data();
  const Point3* const pts = points_.data();
  for (int step = 0; step < INEXACT_WALK_STEPS; ++step) {
    const Index* cv = cvx + 4 * std::size_t(c);
    // INFINITE_VERTEX has the top bit set (so would a slot >= 2^31: the test below is exact)
    if ((cv[0] | cv[1] | cv[2] | cv[3]) >> 31) [[unlikely]] {
      int inf = -1;
      for (int k = 0; k < 4; ++k)
        if (cv[k] == INFINITE_VERTEX) inf = k;
      if (inf >= 0) {
        if (prev != NONE) break;  // stepped out of the hull: let the exact walk confirm
        prev = c;
        c = cnb[4 * std::size_t(c) + Index(inf)] >> 2;
        continue;
      }
    }
    const Point3& a = pts[cv[0]];
    const Point3& b = pts[cv[1]];
    const Point3& d2 = pts[cv[2]];
    const Point3& d3 = pts[cv[3]];
    const Index* cn = cnb + 4 * std::size_t(c);
    const Index n0 = cn[0] >> 2, n1 = cn[1] >> 2, n2 = cn[2] >> 2, n3 = cn[3] >> 2;
    const double o0 = detail::orient3d_value(p, b, d2, d3);
    const double o1 = detail::orient3d_value(a, p, d2, d3);
    const double o2 = detail::orient3d_value(a, b, p, d3);
    const double o3 = detail::orient3d_value(a, b, d2, p);
    const unsigned neg =
        unsigned((o0 < 0) & (n0 != prev)) | unsigned((o1 < 0) & (n1 != prev)) << 1 |
        unsigned((o2 < 0) & (n2 != prev)) << 2 | unsigned((o3 < 0) & (n3 != prev)) << 3;
    const unsigned start = unsigned(xorshift(rng_) & 3u);
    ++steps;
    if (neg == 0) {
      // orient3d_value is orient3d_filter's determinant: beyond the static bound its sign is
      // exact, so p is strictly inside c (cert_eps is 0 unless the bound holds for p).
      if (certified != nullptr)
        *certified =
            cert_eps > 0 && o0 > cert_eps && o1 > cert_eps && o2 > cert_eps && o3 > cert_eps;
      break;
    }
    const unsigned k = (start + unsigned(__builtin_ctz(((neg | neg << 4) >> start) & 15u))) & 3u;
    prev = c;
    c = cn[k] >> 2;
  }
  if (steps >= std::uint64_t(INEXACT_WALK_STEPS)) ++counters_.exact_walk_restarts;
  counters_.walk_steps += steps;
  return c;
}

Location Triangulation3::locate_(const Point3& p, Index hint, bool slot_point) const {
  Location loc;
  if (!built_) return loc;
  Index c = (hint != NONE && hint < cell_capacity() && is_cell_alive(hint)) ? hint
                                                                            : random_cell_hint_();
  // During a batch, the static orient3d bound holds for the points of vertex slots (all in the
  // batch's box): a certified last cell of the plain walk is the exact walk's answer, which
  // would test its four facets (one random draw, one step) and find p strictly inside.
  bool certified = false;
  c = walk_inexact_(p, c, slot_point ? static_orient_eps_ : 0.0, &certified);
  if (certified) {
    xorshift(rng_);  // the exact walk's draw: the same random sequence as without this shortcut
    ++counters_.walk_steps;
    for (int k = 0; k < 4; ++k) {  // the conflict search starts here (see below)
      const Index n = cell_neighbor_[4 * c + Index(k)] >> 2;
      __builtin_prefetch(&cell_vertex_[4 * n]);
      __builtin_prefetch(&cell_mark_[n]);
    }
    loc.cell = c;
    loc.type = LocateType::in_cell;
    return loc;
  }
  Index prev = NONE;
  for (std::uint64_t step = 0;; ++step) {
    ++counters_.walk_steps;
    const Index* cv = &cell_vertex_[4 * c];
    int inf = -1;
    for (int k = 0; k < 4; ++k)
      if (cv[k] == INFINITE_VERTEX) inf = k;
    if (inf >= 0) {
      Point3 q[4];
      for (int k = 0; k < 4; ++k) q[k] = k == inf ? p : points_[cv[k]];
      if (orient_(q[0], q[1], q[2], q[3]) == Sign::POSITIVE) {
        loc.cell = c;
        loc.type = LocateType::outside_hull;
        return loc;
      }
      prev = NONE;  // the finite side may have p on this facet's plane: test it there
      c = cell_neighbor_[4 * c + Index(inf)] >> 2;
      continue;
    }
    const Point3* q[4] = {&points_[cv[0]], &points_[cv[1]], &points_[cv[2]], &points_[cv[3]]};
    // This is usually the last cell of the walk and the seed of the conflict search, which
    // reads the neighbours' vertices and marks first: ask for them now.
    for (int k = 0; k < 4; ++k) {
      const Index n = cell_neighbor_[4 * c + Index(k)] >> 2;
      __builtin_prefetch(&cell_vertex_[4 * n]);
      __builtin_prefetch(&cell_mark_[n]);
    }
    const int start = int(xorshift(rng_) & 3u);
    int zeros = 0, zk[4] = {-1, -1, -1, -1};
    bool moved = false;
    for (int i = 0; i < 4; ++i) {
      const int k = (start + i) & 3;
      const Index n = cell_neighbor_[4 * c + Index(k)] >> 2;
      if (n == prev) continue;  // we crossed it strictly: p is on this side
      const Point3* save = q[k];
      q[k] = &p;
      const Sign o = orient_(*q[0], *q[1], *q[2], *q[3]);
      q[k] = save;
      if (o == Sign::NEGATIVE) {
        if (is_infinite_cell(n)) {
          loc.cell = n;
          loc.type = LocateType::outside_hull;
          return loc;
        }
        prev = c;
        c = n;
        moved = true;
        break;
      }
      if (o == Sign::ZERO) zk[zeros++] = k;
    }
    if (moved) continue;
    loc.cell = c;
    if (zeros == 0) {
      loc.type = LocateType::in_cell;
    } else if (zeros == 1) {
      loc.type = LocateType::on_facet;
      loc.li = zk[0];
    } else {
      // The vertices not opposite a zero facet are those of the edge (2 zeros) or the vertex (3).
      int rest[4], nr = 0;
      for (int k = 0; k < 4; ++k)
        if (k != zk[0] && k != zk[1] && k != zk[2]) rest[nr++] = k;
      if (zeros == 2) {
        loc.type = LocateType::on_edge;
        loc.li = rest[0];
        loc.lj = rest[1];
      } else {
        TESSERA_ASSERT_MSG(zeros == 3, "Triangulation3::locate: flat cell");
        loc.type = LocateType::on_vertex;
        loc.li = rest[0];
      }
    }
    return loc;
  }
}

Location Triangulation3::locate(const Point3& p, Index hint) const { return locate_(p, hint); }

Index Triangulation3::nearest_vertex(const Point3& p, Index hint) const {
  if (!built_) return NONE;
  const Location loc = locate_(p, hint);
  // Start from the nearest finite vertex of the located cell, then descend greedily: in a
  // Delaunay triangulation a vertex that is nearer to p than all its neighbours is the nearest
  // vertex (its Voronoi cell contains p). For a regular triangulation this is the nearest vertex
  // among the local minima reached, which is still exact for Delaunay inputs.
  Index best = NONE;
  for (int k = 0; k < 4; ++k) {
    const Index u = cell_vertex_[4 * loc.cell + Index(k)];
    if (u == INFINITE_VERTEX) continue;
    if (best == NONE || kp::compare_squared_distance(p, points_[u], points_[best]) == Sign::NEGATIVE)
      best = u;
  }
  std::vector<Index> nb;
  bool improved = true;
  while (improved) {
    improved = false;
    adjacent_vertices(best, nb);
    for (const Index u : nb) {
      if (u == INFINITE_VERTEX) continue;
      if (kp::compare_squared_distance(p, points_[u], points_[best]) == Sign::NEGATIVE) {
        best = u;
        improved = true;
      }
    }
  }
  return best;
}

}  // namespace tessera::delaunay
