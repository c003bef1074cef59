// SPDX-License-Identifier: MIT
// Triangulation3: point location by visibility walk (Devillers, Pion, Teillaud, "Walking in a
// triangulation", IJFCS 2002) and nearest-vertex queries. Anatomy: delaunay/anatomy.h.
#include <algorithm>
#include <cstdint>

#include "tessera/common/error.h"
#include "tessera/delaunay/triangulation3.h"
#include "tessera/kernel/predicates.h"
#include "triangulation3_filters.h"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#include <immintrin.h>  // GCC's intrinsics carry their own target attributes
#endif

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

namespace {

#include "triangulation3_walk.h"

/// Sets loc.type (and li, lj) for p in the closed cell loc.cell, from the mask of the facets
/// whose plane holds p (bit k: facet k): none, strictly inside; one, on that facet; else on the
/// edge (2) or the vertex (3) formed by the vertices not opposite such a facet.
void set_location_type(Location& loc, unsigned zero_mask) {
  int rest[4], nr = 0;
  for (int k = 0; k < 4; ++k)
    if (!(zero_mask >> k & 1u)) rest[nr++] = k;
  const int zeros = 4 - nr;
  if (zeros == 0) {
    loc.type = LocateType::in_cell;
  } else if (zeros == 1) {
    loc.type = LocateType::on_facet;
    loc.li = __builtin_ctz(zero_mask);
  } else if (zeros == 2) {
    loc.type = LocateType::on_edge;
    loc.li = rest[0];
    loc.lj = rest[1];
  } else {
    TESSERA_ASSERT_MSG(zeros == 3, "Triangulation3::locate: flat cell");
    loc.type = LocateType::on_vertex;
    loc.li = rest[0];
  }
}

/// orient4 of walk_loop in scalar doubles.
[[gnu::always_inline]] inline unsigned orient4_scalar(const Point3& p, const Point3& a,
                                                      const Point3& b, const Point3& c,
                                                      const Point3& d, double cert_eps,
                                                      bool& above) {
  const double o0 = detail::orient3d_value(p, b, c, d);
  const double o1 = detail::orient3d_value(a, p, c, d);
  const double o2 = detail::orient3d_value(a, b, p, d);
  const double o3 = detail::orient3d_value(a, b, c, p);
  above = o0 > cert_eps && o1 > cert_eps && o2 > cert_eps && o3 > cert_eps;
  return unsigned(o0 < 0) | unsigned(o1 < 0) << 1 | unsigned(o2 < 0) << 2 |
         unsigned(o3 < 0) << 3 | unsigned(o0 > 0) << 4 | unsigned(o1 > 0) << 5 |
         unsigned(o2 > 0) << 6 | unsigned(o3 > 0) << 7;
}

}  // namespace

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define TESSERA_T3_WALK_AVX2 1
// The AVX2 copy of the walk (runtime dispatch in walk_inexact_, the same switch as the conflict
// search's). AVX2 only, no FMA: the four lanes compute orient3d_value's IEEE operations in its
// order, so the values are the scalar ones bit for bit.
#pragma GCC push_options
#pragma GCC target("avx2")
namespace {
namespace avx2 {

#include "triangulation3_walk.h"

/// u*v - w*x, lane by lane.
[[gnu::always_inline]] inline __m256d minor(__m256d u, __m256d v, __m256d w, __m256d x) {
  return _mm256_sub_pd(_mm256_mul_pd(u, v), _mm256_mul_pd(w, x));
}

[[gnu::noinline]] Index walk(const Point3& p, Index c, const Index* cvx, const Index* cnb,
                             const Point3* pts, std::uint64_t& rng, std::uint64_t& steps,
                             double cert_eps, bool& certified, unsigned& signs) {
  const __m256d px = _mm256_set1_pd(p.x), py = _mm256_set1_pd(p.y), pz = _mm256_set1_pd(p.z);
  const __m256d eps4 = _mm256_set1_pd(cert_eps), zero = _mm256_setzero_pd();
  // Lane k: orient3d_value(a, b, c, d) with the k-th point replaced by p.
  auto orient4 = [&](const Point3& a, const Point3& b, const Point3& cc, const Point3& d,
                     double, bool& above) {
    const __m256d ax = _mm256_blend_pd(_mm256_set1_pd(a.x), px, 1);
    const __m256d ay = _mm256_blend_pd(_mm256_set1_pd(a.y), py, 1);
    const __m256d az = _mm256_blend_pd(_mm256_set1_pd(a.z), pz, 1);
    const __m256d bax = _mm256_sub_pd(_mm256_blend_pd(_mm256_set1_pd(b.x), px, 2), ax);
    const __m256d bay = _mm256_sub_pd(_mm256_blend_pd(_mm256_set1_pd(b.y), py, 2), ay);
    const __m256d baz = _mm256_sub_pd(_mm256_blend_pd(_mm256_set1_pd(b.z), pz, 2), az);
    const __m256d cax = _mm256_sub_pd(_mm256_blend_pd(_mm256_set1_pd(cc.x), px, 4), ax);
    const __m256d cay = _mm256_sub_pd(_mm256_blend_pd(_mm256_set1_pd(cc.y), py, 4), ay);
    const __m256d caz = _mm256_sub_pd(_mm256_blend_pd(_mm256_set1_pd(cc.z), pz, 4), az);
    const __m256d dax = _mm256_sub_pd(_mm256_blend_pd(_mm256_set1_pd(d.x), px, 8), ax);
    const __m256d day = _mm256_sub_pd(_mm256_blend_pd(_mm256_set1_pd(d.y), py, 8), ay);
    const __m256d daz = _mm256_sub_pd(_mm256_blend_pd(_mm256_set1_pd(d.z), pz, 8), az);
    const __m256d o = _mm256_add_pd(
        _mm256_add_pd(_mm256_mul_pd(dax, minor(bay, caz, baz, cay)),
                      _mm256_mul_pd(day, minor(baz, cax, bax, caz))),
        _mm256_mul_pd(daz, minor(bax, cay, bay, cax)));
    above = _mm256_movemask_pd(_mm256_cmp_pd(o, eps4, _CMP_GT_OQ)) == 15;
    return unsigned(_mm256_movemask_pd(_mm256_cmp_pd(o, zero, _CMP_LT_OQ))) |
           unsigned(_mm256_movemask_pd(_mm256_cmp_pd(o, zero, _CMP_GT_OQ))) << 4;
  };
  return walk_loop(c, cvx, cnb, pts, rng, steps, cert_eps, certified, signs, orient4);
}

const bool kWalkAvx2 = detail::use_avx2();

}  // namespace avx2
}  // namespace
#pragma GCC pop_options
#endif

Index Triangulation3::walk_inexact_(const Point3& p, Index c, double cert_eps, bool* certified,
                                    unsigned* signs) const {
  std::uint64_t steps = 0;
  bool cert = false;
  unsigned sg = 0;
#ifdef TESSERA_T3_WALK_AVX2
  if (avx2::kWalkAvx2)
    c = avx2::walk(p, c, cell_vertex_.data(), cell_neighbor_.data(), points_.data(), rng_, steps,
                   cert_eps, cert, sg);
  else
#endif
    c = walk_loop(c, cell_vertex_.data(), cell_neighbor_.data(), points_.data(), rng_, steps,
                  cert_eps, cert, sg,
                  [&p](const Point3& a, const Point3& b, const Point3& cc, const Point3& d,
                       double eps, bool& above) {
                    return orient4_scalar(p, a, b, cc, d, eps, above);
                  });
  if (certified != nullptr) *certified = cert;
  if (signs != nullptr) *signs = sg;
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
  // would test its four facets (one random draw, one step) and find p strictly inside. In a
  // small-integer batch the plain orientations are exact (orient3d_small_batch): a last cell
  // with none negative holds p (closed), and the exact walk would stop there too, with the
  // same zeros (p on a facet, an edge or a vertex: the common case on integer grids).
  bool certified = false;
  unsigned signs = 0;
  c = walk_inexact_(p, c, slot_point ? static_orient_eps_ : 0.0, &certified, &signs);
  const bool closed = slot_point && static_exact_insphere_ && signs != 0 && (signs & 15u) == 0;
  if (certified || closed) {
    xorshift(rng_);  // the exact walk's draw: the same random sequence as without this shortcut
    ++counters_.walk_steps;
    if (!certified) counters_.orient_calls += 4;  // the exact walk's four tests
    for (int k = 0; k < 4; ++k) {  // the conflict search starts here (see below)
      const Index n = cell_neighbor_[4 * c + Index(k)] >> 2;
      __builtin_prefetch(&cell_vertex_[4 * n]);
      __builtin_prefetch(&cell_mark_[n]);
    }
    loc.cell = c;
    set_location_type(loc, certified ? 0u : ~(signs >> 4) & 15u);
    return loc;
  }
  // Slot points are in the batch's box: orient_slots_ may use its exact small-integer path.
  auto orient = [&](const Point3& a, const Point3& b, const Point3& cc, const Point3& d) {
    return slot_point ? orient_slots_(a, b, cc, d) : orient_(a, b, cc, d);
  };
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
      if (orient(q[0], q[1], q[2], q[3]) == Sign::POSITIVE) {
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
    int zero_mask = 0;  // bit k: the orientation with vertex k replaced by p is zero
    bool moved = false;
    for (int i = 0; i < 4; ++i) {
      const int k = (start + i) & 3;
      const Index n = cell_neighbor_[4 * c + Index(k)] >> 2;
      if (n == prev) continue;  // we crossed it strictly: p is on this side
      const Point3* save = q[k];
      q[k] = &p;
      const Sign o = orient(*q[0], *q[1], *q[2], *q[3]);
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
      if (o == Sign::ZERO) zero_mask |= 1 << k;
    }
    if (moved) continue;
    loc.cell = c;
    set_location_type(loc, unsigned(zero_mask));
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
