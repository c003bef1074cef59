// SPDX-License-Identifier: MIT
// Triangulation3: construction, Bowyer-Watson insertion, star of the conflict region, hidden
// points. Layout and orientation: delaunay/anatomy.h. Location: triangulation3_locate.cpp.
#include "tessera/delaunay/triangulation3.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "tessera/common/error.h"
#include "tessera/delaunay/spatial_sort.h"
#include "tessera/kernel/predicates.h"
#include "triangulation3_filters.h"

namespace tessera::delaunay {

namespace kp = tessera::kernel;

namespace {
/// Cells are appended in chunks so that the arrays grow without a resize per cell.
constexpr Index CELL_CHUNK = 256;
}  // namespace

Triangulation3::Triangulation3(Kind kind) : kind_(kind) {}

// ---- small helpers ---------------------------------------------------------------------------

Index Triangulation3::add_vertex_(const Point3& p, double w, VertexState s) {
  const Index id = Index(points_.size());
  points_.push_back(p);
  if (is_regular()) {
    weights_.push_back(w);
    hidden_next_.push_back(NONE);
  }
  vertex_cell_.push_back(NONE);
  vertex_state_.push_back(s);
  vertex_tag_.push_back(NONE);
  return id;
}

Index Triangulation3::new_cell_() {
  if (!free_cells_.empty()) {
    const Index c = free_cells_.back();
    free_cells_.pop_back();
    return c;
  }
  // Append a chunk of free cells; return the first, keep the others on the free list (popped
  // in increasing order).
  const Index c = Index(cell_mark_.size());
  TESSERA_ASSERT_MSG(c < (NONE >> 2) - CELL_CHUNK, "Triangulation3: too many cells for 32-bit ids");
  cell_vertex_.resize(cell_vertex_.size() + 4 * CELL_CHUNK, NONE);
  cell_neighbor_.resize(cell_neighbor_.size() + 4 * CELL_CHUNK, NONE);
  cell_mark_.resize(cell_mark_.size() + CELL_CHUNK, 0);
  for (Index i = CELL_CHUNK - 1; i > 0; --i) free_cells_.push_back(c + i);
  return c;
}

void Triangulation3::free_cell_(Index c) {
  cell_vertex_[4 * c] = NONE;
  cell_mark_[c] = 0;
  free_cells_.push_back(c);
}

Sign Triangulation3::orient_(const Point3& a, const Point3& b, const Point3& c,
                             const Point3& d) const {
  ++counters_.orient_calls;
  const Sign s = detail::orient3d_filter(a, b, c, d);
  if (s != Sign::ZERO) return s;
  ++counters_.orient_filter_failures;
  bool small = false;
  const Sign x = detail::orient3d_small_integer(a, b, c, d, small);
  return small ? x : kp::orient3d(a, b, c, d);
}

namespace {
/// The determinant of predicates_filter.h's sphere3_det on a..d translated by e, with lifts
/// |x - e|^2 (W false) or |x - e|^2 - (w - w_e) (W true, the power test), bit for bit as the
/// kernel evaluates it (insphere_value / power_test3_value), so that its error bounds apply.
template <bool W>
[[gnu::always_inline]] inline double sphere_det(const Point3& a, const Point3& b, const Point3& c,
                                                const Point3& d, const Point3& e, double wa,
                                                double wb, double wc, double wd, double we) {
#if defined(__GNUC__) && !defined(__clang__) && defined(__SSE2__)
  // The same operations, two at a time (GCC vector extension: IEEE double per lane, same
  // rounding, same evaluation order as sphere3_det; negations are exact, so
  // u + v*w == u - (-v)*w bit for bit). Lane pairs: (a, c) and (b, d).
  typedef double v2 __attribute__((vector_size(16)));
  typedef long long m2 __attribute__((vector_size(16)));
  const v2 ex = {e.x, e.x}, ey = {e.y, e.y}, ez = {e.z, e.z};
  const v2 X_ac = v2{a.x, c.x} - ex, Y_ac = v2{a.y, c.y} - ey, Z_ac = v2{a.z, c.z} - ez;
  const v2 X_bd = v2{b.x, d.x} - ex, Y_bd = v2{b.y, d.y} - ey, Z_bd = v2{b.z, d.z} - ez;
  auto swap = [](v2 x) { return __builtin_shuffle(x, m2{1, 0}); };
  // minors: (ab, cd), (bc, da), (ac, bd)
  const v2 m_ab_cd = X_ac * Y_bd - X_bd * Y_ac;
  const v2 m_bc_da = X_bd * swap(Y_ac) - swap(X_ac) * Y_bd;
  const v2 X_ab = __builtin_shuffle(X_ac, X_bd, m2{0, 2});
  const v2 X_cd = __builtin_shuffle(X_ac, X_bd, m2{1, 3});
  const v2 Y_ab = __builtin_shuffle(Y_ac, Y_bd, m2{0, 2});
  const v2 Y_cd = __builtin_shuffle(Y_ac, Y_bd, m2{1, 3});
  const v2 m_ac_bd = X_ab * Y_cd - X_cd * Y_ab;
  const v2 neg1 = {1.0, -1.0};
  // (abc, cda) = (az*bc - bz*ac) + cz*ab  |  (cz*da - (-dz)*ac) + az*cd
  const v2 ac2 = v2{m_ac_bd[0], m_ac_bd[0]}, bd2 = v2{m_ac_bd[1], m_ac_bd[1]};
  const v2 t_abc_cda = (Z_ac * m_bc_da - (Z_bd * neg1) * ac2) + swap(Z_ac) * m_ab_cd;
  // (bcd, dab) = (bz*cd - cz*bd) + dz*bc  |  (dz*ab - (-az)*bd) + bz*da
  const v2 t_bcd_dab = (Z_bd * swap(m_ab_cd) - (swap(Z_ac) * neg1) * bd2) + swap(Z_bd) * m_bc_da;
  v2 L_ac = (X_ac * X_ac + Y_ac * Y_ac) + Z_ac * Z_ac;
  v2 L_bd = (X_bd * X_bd + Y_bd * Y_bd) + Z_bd * Z_bd;
  if constexpr (W) {
    const v2 w_e = {we, we};
    L_ac = L_ac - (v2{wa, wc} - w_e);
    L_bd = L_bd - (v2{wb, wd} - w_e);
  }
  // det = (dl*abc - cl*dab) + (bl*cda - al*bcd)
  const v2 h = swap(L_bd) * t_abc_cda - swap(L_ac) * swap(t_bcd_dab);
  return h[0] + h[1];
#else
  const double ax = a.x - e.x, ay = a.y - e.y, az = a.z - e.z;
  const double bx = b.x - e.x, by = b.y - e.y, bz = b.z - e.z;
  const double cx = c.x - e.x, cy = c.y - e.y, cz = c.z - e.z;
  const double dx = d.x - e.x, dy = d.y - e.y, dz = d.z - e.z;
  double al = (ax * ax + ay * ay) + az * az;
  double bl = (bx * bx + by * by) + bz * bz;
  double cl = (cx * cx + cy * cy) + cz * cz;
  double dl = (dx * dx + dy * dy) + dz * dz;
  if constexpr (W) {
    al = al - (wa - we);
    bl = bl - (wb - we);
    cl = cl - (wc - we);
    dl = dl - (wd - we);
  }
  return kp::filter::impl::sphere3_det(ax, ay, az, al, bx, by, bz, bl, cx, cy, cz, cl, dx, dy, dz,
                                       dl);
#endif
}

/// insphere(a,b,c,d,e) against a static error bound `eps` (see insert_batch_); 0 undecided.
[[gnu::always_inline]] inline int static_sphere_sign(const Point3& a, const Point3& b,
                                                     const Point3& c, const Point3& d,
                                                     const Point3& e, double eps) {
  const double det = sphere_det<false>(a, b, c, d, e, 0, 0, 0, 0, 0);
  return int(det < -eps) - int(det > eps);  // insphere is -sign(det)
}

/// power_test3 against a static error bound `eps` (see insert_batch_); 0 undecided.
[[gnu::always_inline]] inline int static_power_sign(const Point3& a, double wa, const Point3& b,
                                                    double wb, const Point3& c, double wc,
                                                    const Point3& d, double wd, const Point3& e,
                                                    double we, double eps) {
  const double det = sphere_det<true>(a, b, c, d, e, wa, wb, wc, wd, we);
  return int(det < -eps) - int(det > eps);  // power_test3 is -sign(det)
}

/// The slow part of insphere_ (out of line): the tighter in-line filter with Shewchuk's
/// permanent (nearly cospherical input), the small-integer exact path, the kernel's exact stage.
template <class Orient>
[[gnu::noinline]] Sign insphere_slow(const Point3& a, const Point3& b, const Point3& c,
                                     const Point3& d, const Point3& e, Triangulation3Stats& cnt,
                                     Orient&& orient) {
  // Small integer differences first (integer grids, the common degenerate input: the value is
  // exact in double, zero included, so no filter can help there), then the tighter filter.
  bool small = false;
  const Sign x = detail::insphere_small_integer(a, b, c, d, e, small);
  if (!small) {
    const Sign s = detail::insphere_filter(a, b, c, d, e);
    if (s != Sign::ZERO) return s;
    ++cnt.insphere_filter_failures;
    return kp::insphere_perturbed(a, b, c, d, e);
  }
  ++cnt.insphere_filter_failures;
  if (x != Sign::ZERO) return x;
  ++cnt.insphere_perturbed;
  const Sign y = detail::insphere_perturbation(a, b, c, d, e, orient);
  return y != Sign::ZERO ? y : kp::insphere_perturbed(a, b, c, d, e);
}
}  // namespace

Sign Triangulation3::insphere_(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                               const Point3& e) const {
  ++counters_.insphere_calls;
  // Stage 0 (batch insertion only): the same determinant against a static bound that holds for
  // every five points of the batch's bounding box (set in insert_batch_): no per-call maxima.
  if (static_insphere_eps_ > 0) {
    const int s = static_sphere_sign(a, b, c, d, e, static_insphere_eps_);
    if (s != 0) [[likely]]
      return static_cast<Sign>(s);
  }
  // Stage 1: the kernel's semi-static filter (predicates_filter.h, C = 377u), the cheapest
  // certified test; it decides nearly every call on ordinary input.
  const kp::filter::FilterValue fv = kp::filter::insphere_value(a, b, c, d, e);
  const int s0 = kp::filter::decide(fv.det, fv.eps, fv.ok);
  if (s0 != 0) [[likely]]
    return static_cast<Sign>(-s0);
  return insphere_slow(a, b, c, d, e, counters_,
                       [this](const Point3& p, const Point3& q, const Point3& r, const Point3& t) {
                         return orient_(p, q, r, t);
                       });
}

// ---- conflict test (anatomy.h, "Conflict") ---------------------------------------------------

bool Triangulation3::in_conflict_(Index c, Index v) const {
  const Index* cv = &cell_vertex_[4 * c];
  const Point3& p = points_[v];
  int inf = -1;
  for (int k = 0; k < 4; ++k)
    if (cv[k] == INFINITE_VERTEX) inf = k;
  if (inf < 0) {
    const Point3& a = points_[cv[0]];
    const Point3& b = points_[cv[1]];
    const Point3& cc = points_[cv[2]];
    const Point3& d = points_[cv[3]];
    if (!is_regular()) return insphere_(a, b, cc, d, p) == Sign::POSITIVE;
    ++counters_.power_calls;
    if (static_power_eps_ > 0) {
      const int st = static_power_sign(a, weights_[cv[0]], b, weights_[cv[1]], cc, weights_[cv[2]],
                                       d, weights_[cv[3]], p, weights_[v], static_power_eps_);
      if (st != 0) [[likely]]
        return st > 0;
    }
    {
      // The kernel's semi-static filter (its sign is the predicate's), before the tighter one.
      const int k0 = kp::filter::power_test3({a, weights_[cv[0]]}, {b, weights_[cv[1]]},
                                             {cc, weights_[cv[2]]}, {d, weights_[cv[3]]},
                                             {p, weights_[v]});
      if (k0 != 0) return k0 > 0;
    }
    const Sign f = detail::power_filter(a, weights_[cv[0]], b, weights_[cv[1]], cc, weights_[cv[2]],
                                        d, weights_[cv[3]], p, weights_[v]);
    if (f != Sign::ZERO) return f == Sign::POSITIVE;
    ++counters_.power_filter_failures;
    return kp::power_test3_perturbed({a, weights_[cv[0]]}, {b, weights_[cv[1]]},
                                      {cc, weights_[cv[2]]}, {d, weights_[cv[3]]},
                                      {p, weights_[v]}) == Sign::POSITIVE;
  }
  Point3 q[4];
  for (int k = 0; k < 4; ++k) q[k] = k == inf ? p : points_[cv[k]];
  const Sign o = orient_(q[0], q[1], q[2], q[3]);
  if (o != Sign::ZERO) return o == Sign::POSITIVE;
  const int* fv = FACET_VERTEX[inf];
  if (!is_regular())
    return kp::coplanar_side_of_bounded_circle_perturbed(q[fv[0]], q[fv[1]], q[fv[2]], p) ==
           Sign::POSITIVE;
  const Index a = cv[fv[0]], b = cv[fv[1]], d = cv[fv[2]];
  return kp::coplanar_power_test_perturbed({points_[a], weights_[a]}, {points_[b], weights_[b]},
                                           {points_[d], weights_[d]},
                                           {p, weights_[v]}) == Sign::POSITIVE;
}

// ---- Bowyer-Watson conflict region -----------------------------------------------------------

void Triangulation3::find_conflicts_(Index seed, Index v) {
  if (seed != NONE) {
    conflict_cells_.clear();
    cell_mark_[seed] |= MARK_CONFLICT;
    conflict_cells_.push_back(seed);
  }
  const bool regular = is_regular();
  const Point3 p = points_[v];
  const double static_eps = static_insphere_eps_;
  const double static_peps = static_power_eps_;
  // conflict_cells_ doubles as the work queue (cells are appended as they are found). Both
  // arrays are used as raw buffers during the search (sized with room for the four facets of
  // the next cell) and cut to their real lengths at the end: a tested neighbour is written to
  // both and at most one count advances, so the unpredictable in/out answer costs no branch.
  // The loop is bound by cache misses on the neighbours' vertex and mark slots (and their
  // points): the neighbours of every queued cell are requested at the start of the iteration
  // after it was queued (all of them: a fixed look-ahead of two entries missed the cells
  // queued while the queue was short, i.e. most of a small region). The neighbour links of a
  // queued cell are prefetched when it is queued.
  std::size_t nq = conflict_cells_.size(), nbf = 0;
  const Index* const cnb = cell_neighbor_.data();
  const Index* const cvx = cell_vertex_.data();
  std::uint8_t* const cmk = cell_mark_.data();
  auto prefetch_around = [&](Index c) {
    for (int k = 0; k < 4; ++k) {
      const Index n = cnb[4 * c + Index(k)] >> 2;
      __builtin_prefetch(&cvx[4 * n]);
      __builtin_prefetch(&cmk[n]);
    }
  };
  auto room = [](std::vector<Index>& a, std::size_t need) {
    if (a.size() < need) a.resize(std::max<std::size_t>(2 * a.size(), need + 64));
  };
  std::size_t pf = 0;  // queue entries [0, pf) have had their neighbours prefetched
  // Calls decided by the in-line static stage, counted in registers, added to counters_ below.
  std::uint64_t fast_sphere = 0, fast_power = 0;
  for (std::size_t i = 0; i < nq; ++i) {
    room(conflict_cells_, nq + 4);
    room(boundary_facets_, nbf + 4);
    Index* const cq = conflict_cells_.data();
    Index* const bq = boundary_facets_.data();
    const Index c = cq[i];
    for (; pf < nq; ++pf) prefetch_around(cq[pf]);
    for (int k = 0; k < 4; ++k) {
      const Index f = 4 * c + Index(k);
      const Index n = cnb[f] >> 2;
      const std::uint8_t m = cmk[n];
      // One branch (tested before or not); a neighbour already in the region advances neither
      // count, one rejected before is a boundary facet again.
      bool conflict = false;
      if (!(m & (MARK_CONFLICT | MARK_TESTED))) {
        const Index* nv = &cvx[4 * n];
        if (!regular && nv[0] != INFINITE_VERTEX && nv[1] != INFINITE_VERTEX &&
            nv[2] != INFINITE_VERTEX && nv[3] != INFINITE_VERTEX) [[likely]] {
          const Point3 &qa = points_[nv[0]], &qb = points_[nv[1]], &qc = points_[nv[2]],
                       &qd = points_[nv[3]];
          // The static stage in line (batch insertion); insphere_ for everything else.
          const int st = static_eps > 0 ? static_sphere_sign(qa, qb, qc, qd, p, static_eps) : 0;
          if (st != 0) [[likely]] {
            ++fast_sphere;
            conflict = st > 0;
          } else {
            conflict = insphere_(qa, qb, qc, qd, p) == Sign::POSITIVE;
          }
        } else if (regular && static_peps > 0 && nv[0] != INFINITE_VERTEX &&
                   nv[1] != INFINITE_VERTEX && nv[2] != INFINITE_VERTEX &&
                   nv[3] != INFINITE_VERTEX) {
          const double* wt = weights_.data();
          const int st = static_power_sign(points_[nv[0]], wt[nv[0]], points_[nv[1]], wt[nv[1]],
                                           points_[nv[2]], wt[nv[2]], points_[nv[3]], wt[nv[3]], p,
                                           wt[v], static_peps);
          if (st != 0) [[likely]] {
            ++fast_power;
            conflict = st > 0;
          } else {
            conflict = in_conflict_(n, v);
          }
        } else {
          conflict = in_conflict_(n, v);
        }
        cmk[n] = std::uint8_t(m | (conflict ? MARK_CONFLICT : MARK_TESTED));
        __builtin_prefetch(&cnb[4 * n]);
      }
      cq[nq] = n;
      bq[nbf] = f;
      nq += std::size_t(conflict);
      nbf += std::size_t(!conflict & !(m & MARK_CONFLICT));
    }
  }
  conflict_cells_.resize(nq);
  boundary_facets_.resize(nbf);
  counters_.insphere_calls += fast_sphere;
  counters_.power_calls += fast_power;
}

// ---- star of the conflict region -------------------------------------------------------------

namespace {
inline std::uint64_t edge_key(Index a, Index b) {
  return a < b ? (std::uint64_t(a) << 32) | b : (std::uint64_t(b) << 32) | a;
}
inline std::size_t edge_hash(std::uint64_t key) {
  return std::size_t((key * 0x9E3779B97F4A7C15ull) >> 32);
}
constexpr std::uint64_t EMPTY_KEY = ~std::uint64_t(0);
/// OTHER_TWO[k][j] (k != j): the two local vertices other than k and j (an edge of facet j).
constexpr int OTHER_TWO[4][4][2] = {
    {{-1, -1}, {2, 3}, {1, 3}, {1, 2}},
    {{2, 3}, {-1, -1}, {0, 3}, {0, 2}},
    {{1, 3}, {0, 3}, {-1, -1}, {0, 1}},
    {{1, 2}, {0, 2}, {0, 1}, {-1, -1}}};

}  // namespace

void Triangulation3::star_conflict_region_(Index v) {
  const std::size_t nf = boundary_facets_.size();
  const Index* const bf = boundary_facets_.data();

  // (1) Boundary vertices get small local ids used to link the new cells in (5). The new cell
  // of boundary facet 4c+k is c with v_k := v (same local numbering, hence positive: v is on
  // v_k's side of facet k). It is written to a fresh cell (the free list: mostly the cells the
  // previous insertion destroyed, still in cache), so the destroyed cells stay intact until the
  // end and are read in place: no scratch copy.
  // Occurrence o = 3i+t is vertex FACET_VERTEX[k][t] of boundary facet i (the order (5) reads).
  // Pass A (backwards, stores only) leaves in vertex_tag_ the first occurrence of each vertex;
  // pass B reads it back: o is a vertex's first occurrence iff it reads itself, and takes the
  // next local id, the later ones copy it. No load depends on a store of the same pass, so the
  // passes run at throughput (a read-modify-write of the tags in one pass is a serial chain of
  // store-to-load forwardings, which dominated the star). vertex_tag_ is NONE between operations.
  if (tagged_.size() < 12 * nf + 1) tagged_.resize(12 * nf + 1);
  Index* const vt = vertex_tag_.data();
  Index* const occ = tagged_.data();           // [0, 3nf): vertex of occurrence o
  Index* const lid = occ + 3 * nf;             // [3nf, 6nf): local id of occurrence o
  Index* const cid = occ + 6 * nf;             // [6nf, 9nf): local id given at first occurrence o
  Index* const tg = occ + 9 * nf;              // [9nf, 12nf]: local id -> vertex
  Index inf_tag = NONE;
  Index ntag = 0;
  auto tag_slot = [&](Index u) -> Index& { return u == INFINITE_VERTEX ? inf_tag : vt[u]; };
  {
    const Index* const cvx = cell_vertex_.data();
    for (std::size_t i = 0; i < nf; ++i) {
      const Index* src = cvx + 4 * (bf[i] >> 2);
      const int* fv = FACET_VERTEX[bf[i] & 3u];
      occ[3 * i] = src[fv[0]];
      occ[3 * i + 1] = src[fv[1]];
      occ[3 * i + 2] = src[fv[2]];
    }
    for (std::size_t o = 3 * nf; o-- > 0;) tag_slot(occ[o]) = Index(o);
    for (std::size_t o = 0; o < 3 * nf; ++o) {
      const Index u = occ[o];
      const Index r = tag_slot(u);
      cid[o] = ntag;
      tg[ntag] = u;
      ntag += Index(r == Index(o));
      lid[o] = cid[r];
    }
  }
  const std::size_t nb = ntag;

  // (2) Regular: vertices of the region that are not on its boundary (untagged) disappear:
  // they become hidden. Hidden points of destroyed cells are re-attached after the star.
  newly_hidden_.clear();
  if (is_regular()) {
    constexpr Index SEEN = NONE - 1;
    for (const Index c : conflict_cells_)
      for (int k = 0; k < 4; ++k) {
        const Index u = cell_vertex_[4 * c + Index(k)];
        if (u == v || u == INFINITE_VERTEX || vertex_tag_[u] != NONE) continue;
        vertex_tag_[u] = SEEN;
        newly_hidden_.push_back(u);
      }
    for (const Index u : newly_hidden_) vertex_tag_[u] = NONE;
    for (const Index c : conflict_cells_)
      if (cell_mark_[c] & MARK_HIDDEN) detach_hidden_(c);
  }

  // (3) The destroyed cells are intact (and stay so until (6)).
  if (observer_ != nullptr) observer_->cells_destroyed(conflict_cells_);

  // (4) Allocate the new cells (may grow the cell arrays: pointers are taken after this).
  created_cells_.resize(nf);
  {
    // Popped from the top of the free list in one go (same order as one pop per cell).
    const std::size_t take = std::min(nf, free_cells_.size());
    std::reverse_copy(free_cells_.end() - std::ptrdiff_t(take), free_cells_.end(),
                      created_cells_.begin());
    free_cells_.resize(free_cells_.size() - take);
    for (std::size_t i = take; i < nf; ++i) created_cells_[i] = new_cell_();
  }
  Index* const cvx = cell_vertex_.data();
  Index* const cnb = cell_neighbor_.data();
  std::uint8_t* const cmk = cell_mark_.data();
  const Index* const ids = created_cells_.data();

  // Writes new cell i (vertices, the link across its boundary facet, vertex -> cell).
  auto write_cell = [&](std::size_t i) -> Index* {
    const Index f = bf[i];
    const int k = int(f & 3u);
    const Index id = ids[i];
    const Index* src = cvx + 4 * (f >> 2);
    Index* cv = cvx + 4 * id;
    for (int j = 0; j < 4; ++j) cv[j] = src[j];
    cv[k] = v;
    const Index outside = cnb[f];
    cnb[4 * id + Index(k)] = outside;
    cnb[outside] = 4 * id + Index(k);
    cmk[outside >> 2] &= std::uint8_t(~MARK_TESTED);
    if (!lazy_vertex_cells_) {
      for (int j = 0; j < 4; ++j) {
        const Index u = cv[j];
        if (u == INFINITE_VERTEX) infinite_cell_ = id;
        else vertex_cell_[u] = id;
      }
    }
    return cv;
  };

  // (5) Link the new cells among themselves. Facet j != k of a new cell contains v and rests on
  // the boundary edge formed by its two other vertices; each boundary edge is shared by exactly
  // two new cells. The boundary triangles, ordered as FACET_VERTEX[k] of their new cell, all
  // have v on their positive side: they orient the boundary (a 2-sphere) consistently, so the
  // two triangles of an edge traverse it in opposite directions. Small cavities: every new
  // cell writes its three directed edges (local ids of the boundary vertices) into an nb x nb
  // table, then reads its neighbours at the reversed edges: every entry read was written, no
  // clearing, no search, no branch. Huge cavities: a hash table on the undirected edge.
  if (nb <= 96) {
    if (edge_matrix_.size() < nb * nb) edge_matrix_.resize(nb * nb);
    Index* const em = edge_matrix_.data();
    for (std::size_t i = 0; i < nf; ++i) {
      write_cell(i);
      const int* fv = FACET_VERTEX[bf[i] & 3u];
      const Index t0 = lid[3 * i], t1 = lid[3 * i + 1], t2 = lid[3 * i + 2];
      const Index base = 4 * ids[i];
      // facet fv[0] rests on edge fv[1] -> fv[2], facet fv[1] on fv[2] -> fv[0], ...
      em[t1 * nb + t2] = base + Index(fv[0]);
      em[t2 * nb + t0] = base + Index(fv[1]);
      em[t0 * nb + t1] = base + Index(fv[2]);
    }
    for (std::size_t i = 0; i < nf; ++i) {
      Index* cn = cnb + 4 * ids[i];
      const int* fv = FACET_VERTEX[bf[i] & 3u];
      const Index t0 = lid[3 * i], t1 = lid[3 * i + 1], t2 = lid[3 * i + 2];
      cn[fv[0]] = em[t2 * nb + t1];
      cn[fv[1]] = em[t0 * nb + t2];
      cn[fv[2]] = em[t1 * nb + t0];
    }
  } else {
    std::size_t table = 16;
    while (table < 3 * nf) table <<= 1;
    if (edge_table_.size() < table) edge_table_.resize(table);
    for (std::size_t i = 0; i < table; ++i) edge_table_[i].key = EMPTY_KEY;
    const std::size_t mask = table - 1;
    for (std::size_t i = 0; i < nf; ++i) {
      const Index* cv = write_cell(i);
      const int k = int(bf[i] & 3u);
      const Index id = ids[i];
      Index* cn = cnb + 4 * id;
      for (int j = 0; j < 4; ++j) {
        if (j == k) continue;
        // The two vertices of facet j other than v (at local position k).
        const int la = OTHER_TWO[k][j][0], lb = OTHER_TWO[k][j][1];
        const Index f = 4 * id + Index(j);
        const std::uint64_t key = edge_key(cv[la], cv[lb]);
        std::size_t h = edge_hash(key) & mask;
        while (true) {
          EdgeSlot& sl = edge_table_[h];
          if (sl.key == EMPTY_KEY) {
            sl.key = key;
            sl.facet = f;
            break;
          }
          if (sl.key == key) {
            cn[j] = sl.facet;
            cnb[sl.facet] = f;
            break;
          }
          h = (h + 1) & mask;
        }
      }
    }
  }
  for (std::size_t i = 0; i < nb; ++i)
    if (tg[i] != INFINITE_VERTEX) vt[tg[i]] = NONE;

  // (6) The destroyed cells go to the free list (the next insertion's new cells).
  for (const Index c : conflict_cells_) {  // free_cell_, in line
    cvx[4 * c] = NONE;
    cmk[c] = 0;
  }
  free_cells_.insert(free_cells_.end(), conflict_cells_.begin(), conflict_cells_.end());
  if (nf > 0) last_cell_ = created_cells_[0];
  if (lazy_vertex_cells_) vertex_cell_[v] = last_cell_;

  // (7) Regular: hide the vertices that vanished, re-attach the orphaned hidden points.
  if (is_regular()) {
    for (const Index u : newly_hidden_) {
      vertex_state_[u] = VertexState::hidden;
      --alive_vertices_;
      ++hidden_count_;
      orphan_hidden_.push_back(u);
    }
    for (std::size_t i = 0; i < orphan_hidden_.size(); ++i) attach_hidden_(orphan_hidden_[i], last_cell_);
    orphan_hidden_.clear();
  }

  if (observer_ != nullptr) {
    observer_->cells_created(created_cells_);
    for (const Index u : newly_hidden_) observer_->vertex_hidden(u);
  }
}

// ---- hidden points ---------------------------------------------------------------------------

void Triangulation3::attach_hidden_(Index v, Index hint) {
  const Location loc = locate_(points_[v], hint);
  TESSERA_ASSERT_MSG(loc.type != LocateType::outside_hull && loc.type != LocateType::no_cells,
                     "Triangulation3: a hidden point outside the convex hull");
  const Index c = loc.cell;
  auto [it, fresh] = hidden_head_.try_emplace(c, v);
  hidden_next_[v] = fresh ? NONE : it->second;
  it->second = v;
  cell_mark_[c] |= MARK_HIDDEN;
  vertex_cell_[v] = c;
}

void Triangulation3::detach_hidden_(Index c) {
  auto it = hidden_head_.find(c);
  TESSERA_ASSERT(it != hidden_head_.end());
  for (Index h = it->second; h != NONE; h = hidden_next_[h]) orphan_hidden_.push_back(h);
  hidden_head_.erase(it);
  cell_mark_[c] &= std::uint8_t(~MARK_HIDDEN);
}

void Triangulation3::hidden_points_of_cell(Index c, std::vector<Index>& out) const {
  out.clear();
  const auto it = hidden_head_.find(c);
  if (it == hidden_head_.end()) return;
  for (Index h = it->second; h != NONE; h = hidden_next_[h]) out.push_back(h);
}

void Triangulation3::rebuild_vertex_cells_() {
  const Index n = cell_capacity();
  for (Index c = 0; c < n; ++c) {
    const Index* cv = &cell_vertex_[4 * c];
    if (cv[0] == NONE) continue;
    for (int k = 0; k < 4; ++k) {
      if (cv[k] == INFINITE_VERTEX) infinite_cell_ = c;
      else vertex_cell_[cv[k]] = c;
    }
  }
}

// ---- first tetrahedron -----------------------------------------------------------------------

void Triangulation3::build_first_cell_(Index a, Index b, Index c, Index d) {
  if (orient_(points_[a], points_[b], points_[c], points_[d]) == Sign::NEGATIVE) std::swap(a, b);
  const Index c0 = new_cell_();
  const Index vs[4] = {a, b, c, d};
  for (int k = 0; k < 4; ++k) cell_vertex_[4 * c0 + Index(k)] = vs[k];
  Index cells[5] = {c0, NONE, NONE, NONE, NONE};
  for (int k = 0; k < 4; ++k) {
    const Index ik = new_cell_();
    cells[k + 1] = ik;
    Index* cv = &cell_vertex_[4 * ik];
    for (int j = 0; j < 4; ++j) cv[j] = vs[j];
    cv[k] = INFINITE_VERTEX;
    // c0 with v_k := infinite would induce the same orientation on facet k as c0: swap two
    // finite vertices so that the two cells induce opposite orientations (anatomy.h).
    std::swap(cv[(k + 1) & 3], cv[(k + 2) & 3]);
  }
  // Link the five cells by matching their facets (sorted vertex triples).
  for (int x = 0; x < 5; ++x)
    for (int kx = 0; kx < 4; ++kx) {
      std::array<Index, 3> fx;
      for (int t = 0; t < 3; ++t) fx[t] = cell_vertex_[4 * cells[x] + Index(FACET_VERTEX[kx][t])];
      std::sort(fx.begin(), fx.end());
      for (int y = 0; y < 5; ++y) {
        if (y == x) continue;
        for (int ky = 0; ky < 4; ++ky) {
          std::array<Index, 3> fy;
          for (int t = 0; t < 3; ++t)
            fy[t] = cell_vertex_[4 * cells[y] + Index(FACET_VERTEX[ky][t])];
          std::sort(fy.begin(), fy.end());
          if (fx == fy) cell_neighbor_[4 * cells[x] + Index(kx)] = 4 * cells[y] + Index(ky);
        }
      }
    }
  for (int k = 0; k < 4; ++k) {
    vertex_cell_[vs[k]] = c0;
    vertex_state_[vs[k]] = VertexState::alive;
  }
  infinite_cell_ = cells[1];
  alive_vertices_ += 4;
  last_cell_ = c0;
  built_ = true;
}

// ---- insertion of one vertex slot ------------------------------------------------------------

InsertOutcome Triangulation3::insert_vertex_(Index v, Index hint) {
  const Point3& p = points_[v];
  const Location loc = locate_(p, hint);
  if (loc.type == LocateType::on_vertex) {
    const Index u = cell_vertex_[4 * loc.cell + Index(loc.li)];
    if (!is_regular() || weights_[u] == weights_[v]) {
      vertex_state_[v] = VertexState::dead;
      vertex_cell_[v] = u;  // a dead slot remembers the vertex it was merged into
      ++duplicate_count_;
      return InsertOutcome::duplicate;
    }
    if (weights_[v] < weights_[u]) {
      vertex_state_[v] = VertexState::hidden;
      ++hidden_count_;
      attach_hidden_(v, loc.cell);
      return InsertOutcome::hidden;
    }
    // A heavier point at the place of u: v takes u's place in u's star (all of it is in
    // conflict), the region grows by the cells in conflict with v, and u becomes hidden.
    std::vector<Index> star;
    incident_cells_from_(u, loc.cell, star);
    for (const Index c : star) {
      Index* cv = &cell_vertex_[4 * c];
      for (int k = 0; k < 4; ++k)
        if (cv[k] == u) cv[k] = v;
      cell_mark_[c] |= MARK_CONFLICT;
    }
    conflict_cells_ = star;
    find_conflicts_(NONE, v);  // grows the pre-filled region
    vertex_state_[v] = VertexState::alive;
    ++alive_vertices_;
    star_conflict_region_(v);
    // u is no longer referenced by any cell.
    vertex_state_[u] = VertexState::hidden;
    --alive_vertices_;
    ++hidden_count_;
    attach_hidden_(u, vertex_cell_[v]);
    if (observer_ != nullptr) observer_->vertex_hidden(u);
    return InsertOutcome::inserted;
  }
  Index seed = loc.cell;
  // Delaunay: the closed cell containing p (p not a vertex) is strictly inside its circumsphere,
  // and an infinite cell whose hull facet p sees strictly is in conflict. Regular: test it.
  if (is_regular() && loc.type != LocateType::outside_hull && !in_conflict_(seed, v)) {
    vertex_state_[v] = VertexState::hidden;
    ++hidden_count_;
    attach_hidden_(v, seed);
    return InsertOutcome::hidden;
  }
  find_conflicts_(seed, v);
  if (veto_ != nullptr && (*veto_)(std::span<const Index>(conflict_cells_))) {
    // Refused: unmark the region and its tested neighbours; the caller drops the slot.
    for (const Index c : conflict_cells_) cell_mark_[c] &= std::uint8_t(~MARK_CONFLICT);
    for (const Index f : boundary_facets_) cell_mark_[cell_neighbor_[f] >> 2] &= std::uint8_t(~MARK_TESTED);
    return InsertOutcome::vetoed;
  }
  vertex_state_[v] = VertexState::alive;
  ++alive_vertices_;
  star_conflict_region_(v);
  return InsertOutcome::inserted;
}

// ---- degenerate start ------------------------------------------------------------------------

namespace {
/// Finds four affinely independent points among `ids` (in order); returns false if none.
template <class GetPoint>
bool find_simplex(const std::vector<Index>& ids, GetPoint&& pt, std::array<std::size_t, 4>& out) {
  const std::size_t n = ids.size();
  if (n < 4) return false;
  std::size_t i1 = 1;
  while (i1 < n && pt(ids[i1]) == pt(ids[0])) ++i1;
  if (i1 >= n) return false;
  std::size_t i2 = i1 + 1;
  while (i2 < n && kp::coplanar_orient(pt(ids[0]), pt(ids[i1]), pt(ids[i2])) == Sign::ZERO) ++i2;
  if (i2 >= n) return false;
  std::size_t i3 = i2 + 1;
  while (i3 < n && kp::orient3d(pt(ids[0]), pt(ids[i1]), pt(ids[i2]), pt(ids[i3])) == Sign::ZERO)
    ++i3;
  if (i3 >= n) return false;
  out = {0, i1, i2, i3};
  return true;
}
}  // namespace

void Triangulation3::try_build_() {
  if (built_) return;
  std::array<std::size_t, 4> s;
  if (!find_simplex(pending_, [&](Index v) -> const Point3& { return points_[v]; }, s)) return;
  build_first_cell_(pending_[s[0]], pending_[s[1]], pending_[s[2]], pending_[s[3]]);
  std::vector<Index> rest;
  for (std::size_t i = 0; i < pending_.size(); ++i)
    if (i != s[0] && i != s[1] && i != s[2] && i != s[3]) rest.push_back(pending_[i]);
  pending_.clear();
  for (const Index v : rest) insert_vertex_(v, last_cell_);
}

// ---- public insertion ------------------------------------------------------------------------

namespace {
void check_finite(const Point3& p, double w, std::size_t i) {
  if (!is_finite(p) || !std::isfinite(w))
    throw InvalidInput("Triangulation3::insert: point " + std::to_string(i) +
                       " has a NaN or infinite coordinate or weight");
}
}  // namespace

std::vector<Index> Triangulation3::insert(std::span<const Point3> points) {
  for (std::size_t i = 0; i < points.size(); ++i) check_finite(points[i], 0.0, i);
  return insert_batch_(points, nullptr);
}

std::vector<Index> Triangulation3::insert(std::span<const WeightedPoint3> points) {
  if (!is_regular())
    throw InvalidInput("Triangulation3::insert: weighted points given to a Delaunay triangulation");
  std::vector<Point3> pts(points.size());
  std::vector<double> ws(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    check_finite(points[i].p, points[i].w, i);
    pts[i] = points[i].p;
    ws[i] = points[i].w;
  }
  return insert_batch_(pts, ws.data());
}

std::vector<Index> Triangulation3::insert_batch_(std::span<const Point3> points,
                                                 const double* weights) {
  const std::vector<Index> order = spatial_sort(points);
  const Index base = Index(points_.size());

  std::array<std::size_t, 4> simplex{};
  bool build_now = false;
  if (!built_) {
    // Candidates: pending vertices first, then the new points in insertion order. Checked before
    // anything changes, so that a degenerate input leaves the triangulation as it was.
    std::vector<Index> cand = pending_;
    for (std::size_t r = 0; r < order.size(); ++r) cand.push_back(base + Index(r));
    auto pt = [&](Index v) -> const Point3& {
      return v < base ? points_[v] : points[order[v - base]];
    };
    if (!find_simplex(cand, pt, simplex))
      throw InvalidInput("Triangulation3::insert: all points lie in one plane (fewer than 4 "
                         "affinely independent points)");
    build_now = true;
    for (std::size_t& x : simplex) x = cand[x];  // now vertex ids
  }
  const std::size_t nv = points_.size() + points.size();
  points_.reserve(nv);
  vertex_cell_.reserve(nv);
  vertex_state_.reserve(nv);
  vertex_tag_.reserve(nv);
  if (is_regular()) {
    weights_.reserve(nv);
    hidden_next_.reserve(nv);
  }
  // ~6.7 cells per vertex for uniform points; reserved pages never touched cost no RSS.
  const std::size_t want = std::size_t(7.0 * double(nv)) + 64;
  if (cell_mark_.capacity() < want) {
    cell_vertex_.reserve(4 * want);
    cell_neighbor_.reserve(4 * want);
    cell_mark_.reserve(want);
  }
  // Vertex ids follow the insertion order, so that consecutive insertions touch neighbouring
  // memory (points_, vertex_cell_): input point order[r] becomes vertex base + r.
  // (add_vertex_ in bulk: one resize per array instead of a push_back per array and point)
  const std::size_t nb0 = points_.size(), nadd = order.size();
  points_.resize(nb0 + nadd);
  vertex_cell_.resize(nb0 + nadd, NONE);
  vertex_state_.resize(nb0 + nadd, VertexState::pending);
  vertex_tag_.resize(nb0 + nadd, NONE);
  for (std::size_t r = 0; r < nadd; ++r) points_[nb0 + r] = points[order[r]];
  if (is_regular()) {
    weights_.resize(nb0 + nadd);
    hidden_next_.resize(nb0 + nadd, NONE);
    for (std::size_t r = 0; r < nadd; ++r)
      weights_[nb0 + r] = weights != nullptr ? weights[order[r]] : 0.0;
  }

  // Static in-sphere bound for the batch (Meyer & Pion's static filters, as CGAL's Epick):
  // with W_k >= every |fl(p_k - q_k)| for p, q in the bounding box of all vertex slots
  // (rounding is monotone, so W_k = (hi_k - lo_k) rounded up bounds every computed difference),
  // the kernel's semi-static bound (predicates_filter.h, insphere: C = 377u) evaluated on
  // W_x, W_y, W_z instead of the per-call column maxima is at least as large as the per-call
  // bound (monotone again), hence certified for every call of the batch. Used only when every
  // W_k is in the kernel's safe range [kSphere3Lo, kSphere3Hi] (no overflow; underflowed
  // products are negligible against the bound). All slots are in the box during the batch:
  // nothing moves until it returns.
  {
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (const Point3& q : points_)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], q[std::size_t(k)]);
        hi[k] = std::max(hi[k], q[std::size_t(k)]);
      }
    double w[3];
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      w[k] = (hi[k] - lo[k]) * (1.0 + 0x1p-50);
      ok = ok && w[k] >= kp::filter::kSphere3Lo && w[k] <= kp::filter::kSphere3Hi;
    }
    static_insphere_eps_ =
        ok ? kp::filter::kInsphereC * w[0] * w[1] * w[2] * ((w[0] * w[0] + w[1] * w[1]) + w[2] * w[2])
           : 0.0;
    // Power test: the same with Wt >= every |fl(w_i - w_q)| added to the lift bound
    // (kernel: C = 401u, Wt <= kSphere3Hi^2).
    static_power_eps_ = 0;
    if (ok && is_regular()) {
      double wlo = INFINITY, whi = -INFINITY;
      for (const double x : weights_) {
        wlo = std::min(wlo, x);
        whi = std::max(whi, x);
      }
      const double wt = (whi - wlo) * (1.0 + 0x1p-50);
      if (wt <= kp::filter::kSphere3Hi * kp::filter::kSphere3Hi)
        static_power_eps_ = kp::filter::kPower3C * w[0] * w[1] * w[2] *
                            (((w[0] * w[0] + w[1] * w[1]) + w[2] * w[2]) + wt);
    }
  }
  struct ClearStatic {
    double& a;
    double& b;
    ~ClearStatic() { a = b = 0; }
  } clear_static{static_insphere_eps_, static_power_eps_};
  // During the batch only the new vertex's cell is recorded; all vertex -> cell links are
  // rebuilt in one sequential pass at the end (saves four scattered stores per new cell).
  lazy_vertex_cells_ = true;
  if (build_now) {
    build_first_cell_(Index(simplex[0]), Index(simplex[1]), Index(simplex[2]), Index(simplex[3]));
    std::vector<Index> rest;
    for (const Index v : pending_)
      if (v != simplex[0] && v != simplex[1] && v != simplex[2] && v != simplex[3]) rest.push_back(v);
    pending_.clear();
    for (const Index v : rest) insert_vertex_(v, last_cell_);
  }
  std::vector<Index> result(points.size());
  for (std::size_t r = 0; r < order.size(); ++r) {
    const Index v = base + Index(r);
    if (vertex_state_[v] == VertexState::pending) insert_vertex_(v, last_cell_);
  }
  lazy_vertex_cells_ = false;
  rebuild_vertex_cells_();
  // Second pass: a dead slot's merge target is final only once every point is in.
  for (std::size_t r = 0; r < order.size(); ++r) {
    const Index v = base + Index(r);
    result[order[r]] = vertex_state_[v] == VertexState::dead ? vertex_cell_[v] : v;
  }
  return result;
}

Index Triangulation3::insert(const Point3& p, Index hint, InsertOutcome* outcome) {
  return insert(WeightedPoint3{p, 0.0}, hint, outcome);
}

Index Triangulation3::insert(const WeightedPoint3& wp, Index hint, InsertOutcome* outcome) {
  check_finite(wp.p, wp.w, 0);
  InsertOutcome out;
  Index result;
  if (!built_) {
    // Exact duplicates of pending points are merged right away (their answer must not change).
    for (const Index u : pending_)
      if (points_[u] == wp.p && weight(u) == (is_regular() ? wp.w : 0.0)) {
        ++duplicate_count_;
        if (outcome) *outcome = InsertOutcome::duplicate;
        return u;
      }
    const Index v = add_vertex_(wp.p, wp.w, VertexState::pending);
    pending_.push_back(v);
    try_build_();
    out = built_ ? (vertex_state_[v] == VertexState::hidden ? InsertOutcome::hidden
                                                            : InsertOutcome::inserted)
                 : InsertOutcome::pending;
    result = v;
    if (vertex_state_[v] == VertexState::dead) {
      out = InsertOutcome::duplicate;
      result = vertex_cell_[v];
    }
  } else {
    const Index v = add_vertex_(wp.p, wp.w, VertexState::pending);
    out = insert_vertex_(v, hint);
    result = out == InsertOutcome::duplicate ? vertex_cell_[v] : v;
  }
  if (outcome) *outcome = out;
  return result;
}

Index Triangulation3::insert_unless(const Point3& p, Index hint, const ConflictVeto& veto,
                                    InsertOutcome* outcome) {
  // Before the first cell insert() may run several pending insertions: no veto there.
  if (!built_) return insert(p, hint, outcome);
  struct Reset {
    const ConflictVeto*& slot;
    ~Reset() { slot = nullptr; }
  } reset{veto_};
  veto_ = &veto;
  InsertOutcome out = InsertOutcome::inserted;
  const Index v = insert(p, hint, &out);
  if (outcome) *outcome = out;
  if (out != InsertOutcome::vetoed) return v;
  // v is the last slot and nothing refers to it: drop it.
  TESSERA_ASSERT(Index(points_.size()) == v + 1);
  points_.pop_back();
  if (is_regular()) {
    weights_.pop_back();
    hidden_next_.pop_back();
  }
  vertex_cell_.pop_back();
  vertex_state_.pop_back();
  vertex_tag_.pop_back();
  return NONE;
}

}  // namespace tessera::delaunay
