// SPDX-License-Identifier: MIT
/// \file
/// Triangulation4: point location by visibility walks (Devillers, Pion, Teillaud, "Walking in a
/// triangulation", 2002), floating-point first, then exact (it cannot loop in a Delaunay or
/// regular triangulation: Edelsbrunner, "An acyclicity theorem for cell complexes in d
/// dimensions", 1990), and the Bowyer-Watson conflict test of one cell. Cell anatomy and
/// orientation: anatomy4.h.

#include <cmath>
#include <cstdint>

#include "tessera/common/error.h"
#include "tessera/delaunay/triangulation4.h"
#include "tessera/kernel/predicates.h"
#include "triangulation4_lanes.h"

namespace tessera::delaunay {

namespace {

using kernel::orient4d;

/// Floating-point orient4d (no guarantee): the determinant of [b-a; c-a; d-a; e-a] by 2x2 minors.
/// Only steers the first, inexact walk; every decision that matters is taken exactly afterwards.
inline double orient4d_inexact(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                        const Point4& e) {
  double r0[4], r1[4], r2[4], r3[4];
  for (int i = 0; i < 4; ++i) {
    r0[i] = b[i] - a[i];
    r1[i] = c[i] - a[i];
    r2[i] = d[i] - a[i];
    r3[i] = e[i] - a[i];
  }
  const double s0 = r0[0] * r1[1] - r0[1] * r1[0], s1 = r0[0] * r1[2] - r0[2] * r1[0];
  const double s2 = r0[0] * r1[3] - r0[3] * r1[0], s3 = r0[1] * r1[2] - r0[2] * r1[1];
  const double s4 = r0[1] * r1[3] - r0[3] * r1[1], s5 = r0[2] * r1[3] - r0[3] * r1[2];
  const double c5 = r2[2] * r3[3] - r2[3] * r3[2], c4 = r2[1] * r3[3] - r2[3] * r3[1];
  const double c3 = r2[1] * r3[2] - r2[2] * r3[1], c2 = r2[0] * r3[3] - r2[3] * r3[0];
  const double c1 = r2[0] * r3[2] - r2[2] * r3[0], c0 = r2[0] * r3[1] - r2[1] * r3[0];
  return s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
}

inline std::uint64_t next_random(std::uint64_t& s) {
  s ^= s << 13;
  s ^= s >> 7;
  s ^= s << 17;
  return s;
}

/// p[k]: the point of vertex cv[k], q in place of the infinite vertex; returns the infinite
/// vertex's position in the cell, or -1.
int cell_points(const Index* cv, const detail::SentinelArray<Point4>& pts, const Point4& q,
                const Point4* p[5]) {
  int inf = -1;
  for (int k = 0; k < 5; ++k) {
    if (cv[k] == INFINITE_VERTEX4) {
      inf = k;
      p[k] = &q;
    } else {
      p[k] = &pts[cv[k]];
    }
  }
  return inf;
}

}  // namespace

// ---- location -----------------------------------------------------------------------------------

Index Triangulation4::start_cell(Index hint) const {
  if (hint != NONE && std::size_t(hint) < cell_capacity() && !is_free(hint)) return hint;
  if (last_cell_ != NONE && !is_free(last_cell_)) return last_cell_;
  return infinite_cell_;
}

template <class Orient>
Index Triangulation4::visibility_walk(
    const Point4& q, Index c, std::size_t limit, Orient sign,
    unsigned (*negatives)(const double* const*, const double*)) const {
  // Bit of the facet of c through which the walk entered it (none at the start): q is on c's
  // side of it. (Two cells share at most one facet, so this is the facet towards the cell the
  // walk came from.)
  unsigned back = 0;
  for (std::size_t step = 0; step < limit; ++step) {
    const Index* cv = cell_ptr(c);
    const Point4* p[5];
    const int inf = cell_points(cv, pts_, q, p);
    int f = 0;
    if (inf >= 0) {
      if (step > 0) return c;  // crossed a hull facet that q sees: q is (probably) beyond it
      if (sign(p) > 0) return c;
      f = inf;
    } else if (negatives != nullptr) {
      // The same choice without a branch per facet: the first facet from `start` on (cyclic
      // order) that q sees, except the one we came through.
      const int start = int(next_random(rng_) % 5);
      const double* pc[5] = {p[0]->c.data(), p[1]->c.data(), p[2]->c.data(), p[3]->c.data(),
                             p[4]->c.data()};
      const unsigned m = negatives(pc, q.c.data()) & ~back;
      if (m == 0) return c;
      const unsigned rot = ((m >> start) | (m << (5 - start))) & 31u;
      f = (start + __builtin_ctz(rot)) % 5;
    } else {
      const int start = int(next_random(rng_) % 5);
      bool moved = false;
      for (int i = 0; i < 5; ++i) {
        f = (start + i) % 5;
        if ((back >> f) & 1u) continue;
        const Point4* keep = p[f];
        p[f] = &q;
        const int o = sign(p);
        p[f] = keep;
        if (o < 0) {
          moved = true;
          break;
        }
      }
      if (!moved) return c;
    }
    const Index ref = cv[5 + f];
    back = 1u << facet_index4(ref);
    c = facet_cell4(ref);
  }
  return c;
}

Index Triangulation4::walk_inexact(const Point4& q, Index c) const {
  // Bounded: rounding may make a floating-point walk cycle; the exact walk finishes the job.
  const std::size_t limit = 64 + 4 * std::size_t(std::sqrt(double(num_cells_ + 1)));
  static const detail::WalkOrients4 negatives = detail::pick_walk_orients4();
  return visibility_walk(
      q, c, limit,
      [](const Point4* const* p) {
        const double o = orient4d_inexact(*p[0], *p[1], *p[2], *p[3], *p[4]);
        return int(o > 0) - int(o < 0);
      },
      negatives);
}

Index Triangulation4::walk_exact(const Point4& q, Index c) const {
  // Exact orient4d: the walk cannot loop in a Delaunay or regular triangulation (Edelsbrunner's
  // acyclicity theorem), whatever visible facet is chosen, so it needs no bound.
  return visibility_walk(
      q, c, SIZE_MAX,
      [](const Point4* const* p) { return int(orient4d(*p[0], *p[1], *p[2], *p[3], *p[4])); },
      nullptr);
}

Index Triangulation4::locate(const Point4& p, Index hint_cell) const {
  TESSERA_ASSERT_MSG(built_, "Triangulation4::locate: the triangulation is not 4-dimensional yet");
  if (!is_finite(p)) throw InvalidInput("Triangulation4::locate: NaN or infinite coordinate");
  return walk_exact(p, walk_inexact(p, start_cell(hint_cell)));
}

// ---- conflict test --------------------------------------------------------------------------------

bool Triangulation4::in_conflict(Index c, Index qv) const {
  const Index* cv = cell_ptr(c);
  if (replaced_ != NONE)
    for (int k = 0; k < 5; ++k)
      if (cv[k] == replaced_) return true;  // q is replaced_'s point with a larger weight
  const Point4& q = pts_[qv];
  const Point4* p[5];
  const int inf = cell_points(cv, pts_, q, p);
  if (inf < 0) {
    if (!options_.weighted)
      return kernel::insphere4_perturbed(pts_[cv[0]], pts_[cv[1]], pts_[cv[2]],
                                         pts_[cv[3]], pts_[cv[4]], q) == Sign::POSITIVE;
    auto w = [&](Index v) { return WeightedPoint4{pts_[v], wts_[v]}; };
    return kernel::power_test4_perturbed(w(cv[0]), w(cv[1]), w(cv[2]), w(cv[3]), w(cv[4]),
                                         w(qv)) == Sign::POSITIVE;
  }
  const Sign o = orient4d(*p[0], *p[1], *p[2], *p[3], *p[4]);
  if (o != Sign::ZERO) return o == Sign::POSITIVE;
  const Index a = cv[(inf + 1) % 5], b = cv[(inf + 2) % 5], d = cv[(inf + 3) % 5],
              e = cv[(inf + 4) % 5];
  if (!options_.weighted)
    return kernel::cohyperplanar_side_of_bounded_sphere_perturbed(
               pts_[a], pts_[b], pts_[d], pts_[e], q) == Sign::POSITIVE;
  auto w = [&](Index v) { return WeightedPoint4{pts_[v], wts_[v]}; };
  return kernel::cohyperplanar_power_test_perturbed(w(a), w(b), w(d), w(e), w(qv)) ==
         Sign::POSITIVE;
}

}  // namespace tessera::delaunay
