// SPDX-License-Identifier: MIT
// LabelImageOracle's segment search with LabelInterpolation::Trilinear: labels at half-voxel
// samples (two per SSE2 register), each label change narrowed by refine_change
// (label_image_trilinear.cpp).
#include <algorithm>
#include <cmath>

#include "label_image_cell.h"

namespace tessera::oracles {

// Samples s and s + 1 of a walk (t = t0 + (t1 - t0) s / steps, the point a + t d) and their
// trilinear labels, lane k of each SSE2 register holding sample s + k: every lane goes through
// the same correctly rounded operations, in the same order, as the scalar formula and
// cell_of / cell_label, so the samples and labels are the scalar ones bit for bit.
template <class T>
struct LabelImageOracle::SamplePairs {
  const LabelImageOracle& o;
  const T* lab;
  const Point3 &a, &b, &d;
  double t[2];  ///< the samples' parameters
  int l[2];     ///< their labels
#if defined(__SSE2__)
  __m128d av[3], dv[3], origin[3], inv[3], dims[3], dims1[3], t0, dt, steps, k;

  SamplePairs(const LabelImageOracle& o_, const T* lab_, const Point3& a_, const Point3& b_,
              const Point3& d_, double t0_, double t1_, long steps_)
      : o(o_), lab(lab_), a(a_), b(b_), d(d_) {
    for (std::size_t ax = 0; ax < 3; ++ax) {
      av[ax] = _mm_set1_pd(a[ax]);
      dv[ax] = _mm_set1_pd(d[ax]);
      origin[ax] = _mm_set1_pd(o.image_.origin[ax]);
      inv[ax] = _mm_set1_pd(o.inv_spacing_[ax]);
      dims[ax] = _mm_set1_pd(o.dims_d_[ax]);
      dims1[ax] = _mm_set1_pd(o.dims_d_[ax] - 1.0);
    }
    t0 = _mm_set1_pd(t0_);
    dt = _mm_set1_pd(t1_ - t0_);
    steps = _mm_set1_pd(double(steps_));
  }

  /// Fills t and l for samples s and s + 1.
  [[gnu::always_inline]] void load(long s) {
    k = _mm_set_pd(double(s + 1), double(s));
    const __m128d tt = _mm_add_pd(t0, _mm_div_pd(_mm_mul_pd(dt, k), steps));
    _mm_storeu_pd(t, tt);
    if (_mm_movemask_pd(_mm_cmpeq_pd(tt, _mm_set1_pd(1.0))) != 0) {  // at(1.0) is b itself
      for (int j = 0; j < 2; ++j) l[j] = o.trilinear_label_in(lab, t[j] == 1.0 ? b : a + t[j] * d);
      return;
    }
    // cell_of lane by lane; interior cells (0 <= u < dims - 1 on every axis) first.
    __m128d u[3], fl[3], interior = _mm_castsi128_pd(_mm_set1_epi32(-1));
    for (int ax = 0; ax < 3; ++ax) {
      u[ax] = _mm_mul_pd(_mm_sub_pd(_mm_add_pd(av[ax], _mm_mul_pd(tt, dv[ax])), origin[ax]), inv[ax]);
      interior = _mm_and_pd(interior, _mm_and_pd(_mm_cmple_pd(_mm_setzero_pd(), u[ax]),
                                                 _mm_cmplt_pd(u[ax], dims1[ax])));
      const __m128d tr = _mm_cvtepi32_pd(_mm_cvttpd_epi32(u[ax]));
      fl[ax] = _mm_sub_pd(tr, _mm_and_pd(_mm_cmpgt_pd(tr, u[ax]), _mm_set1_pd(1.0)));
    }
    // f per sample (x, y, z), for a mixed cell's weights.
    alignas(16) double f[2][4];
    const __m128d fx = _mm_sub_pd(u[0], fl[0]), fy = _mm_sub_pd(u[1], fl[1]);
    const __m128d fz = _mm_sub_pd(u[2], fl[2]);
    _mm_store_pd(f[0], _mm_unpacklo_pd(fx, fy));
    _mm_store_pd(f[1], _mm_unpackhi_pd(fx, fy));
    _mm_store_pd(f[0] + 2, fz);
    f[1][2] = f[0][3];
    const int in = _mm_movemask_pd(interior);
    if (in == 3) {
      // The lowest corner's index i + dx (j + dy k), exact in doubles (fewer than 2^53 voxels).
      const __m128d idx = _mm_add_pd(
          fl[0], _mm_mul_pd(_mm_set1_pd(o.dims_d_[0]),
                            _mm_add_pd(fl[1], _mm_mul_pd(_mm_set1_pd(o.dims_d_[1]), fl[2]))));
      const std::size_t i0 = std::size_t(_mm_cvttsd_si64(idx));
      const std::size_t i1 = std::size_t(_mm_cvttsd_si64(_mm_unpackhi_pd(idx, idx)));
      l[0] = o.interior_label(lab + i0, f[0]);
      l[1] = o.interior_label(lab + i1, f[1]);
      return;
    }
    // Some sample off the interior cells: the range test and cell_label, lane by lane.
    __m128d range = _mm_castsi128_pd(_mm_set1_epi32(-1));
    for (int ax = 0; ax < 3; ++ax)
      range = _mm_and_pd(range, _mm_and_pd(_mm_cmpgt_pd(u[ax], _mm_set1_pd(-1.0)),
                                           _mm_cmplt_pd(u[ax], dims[ax])));
    const int inr = _mm_movemask_pd(range);
    alignas(16) double g[3][2];
    for (int ax = 0; ax < 3; ++ax) _mm_store_pd(g[ax], fl[ax]);
    for (int j = 0; j < 2; ++j) {
      const long i0[3] = {long(g[0][j]), long(g[1][j]), long(g[2][j])};
      l[j] = (inr >> j) & 1 ? o.cell_label(lab, i0, f[j]) : 0;
    }
  }
#else
  double t0, dt, steps;
  SamplePairs(const LabelImageOracle& o_, const T* lab_, const Point3& a_, const Point3& b_,
              const Point3& d_, double t0_, double t1_, long steps_)
      : o(o_), lab(lab_), a(a_), b(b_), d(d_), t0(t0_), dt(t1_ - t0_), steps(double(steps_)) {}
  void load(long s) {
    for (int j = 0; j < 2; ++j) {
      t[j] = t0 + dt * double(s + j) / steps;
      l[j] = o.trilinear_label_in(lab, t[j] == 1.0 ? b : a + t[j] * d);
    }
  }
#endif
};

std::size_t LabelImageOracle::sampled_walk(const Point3& a, const Point3& b, Intersection* out,
                                           std::size_t capacity, bool count_all) const {
  return lab8_.empty() ? sampled_walk_in(lab16_.data(), a, b, out, capacity, count_all)
                       : sampled_walk_in(lab8_.data(), a, b, out, capacity, count_all);
}

template <class T>
std::size_t LabelImageOracle::sampled_walk_in(const T* lab, const Point3& a, const Point3& b,
                                              Intersection* out, std::size_t capacity,
                                              bool count_all) const {
  const Point3 d = b - a;
  const double len = norm(d);
  if (!(len > 0)) return 0;
  // Outside the box every label is 0: sample only the part inside (and the end b).
  const auto span = clip_to_box(a, b, box_, 0.0, 1.0);
  if (!span) return 0;
  const double t0 = span->first, t1 = span->second;
  double voxels = 0;  // length of the clipped part in voxel units (largest axis)
  for (std::size_t i = 0; i < 3; ++i)
    voxels = std::max(voxels, std::abs(d[i]) * (t1 - t0) / image_.spacing[i]);
  const long steps = std::max(1L, long(std::ceil(2.0 * voxels)));
  const double tol = accuracy() / len;  // bisection stops at this parameter width
  std::size_t found = 0;
  double prev_t = 0.0;
  int prev_l = trilinear_label_in(lab, a);
  auto at = [&](double t) { return t == 1.0 ? b : a + t * d; };
  // Sample s: t0, steps - 1 points evenly between, t1, then b. Samples 1..steps (the formula)
  // come in pairs: pairs.t / pairs.l hold samples pair_s and pair_s + 1 (the second may be past
  // steps, then unused).
  SamplePairs<T> pairs(*this, lab, a, b, d, t0, t1, steps);
  long pair_s = -2;
  for (long s = 0; s <= steps + 1; ++s) {
    const bool paired = s >= 1 && s <= steps;
    if (paired && s - pair_s >= 2) pairs.load(pair_s = s);
    const double t = paired ? pairs.t[s - pair_s] : s == 0 ? t0 : 1.0;
    if (t <= prev_t && s > 0) continue;
    if (t == 0.0) continue;  // a itself (the segment starts inside the box): prev_l
    const int l = paired ? pairs.l[s - pair_s] : trilinear_label_in(lab, at(t));
    while (l != prev_l) {
      // label(lo) == prev_l, label(hi) != prev_l.
      double lo = prev_t, hi = t;
      int lhi = l;
      refine_change(a, d, b, prev_l, tol, lo, hi, lhi);
      if (found < capacity) {
        Intersection& r = out[found];
        r.t = 0.5 * (lo + hi);
        r.point = at(r.t);
        r.patch = pair_patch_id(prev_l, lhi);
        r.label_before = prev_l;
        r.label_after = lhi;
      }
      ++found;
      if (!count_all && found >= capacity) return found;
      prev_t = hi;
      prev_l = lhi;
    }
    prev_t = t;
  }
  return found;
}

}  // namespace tessera::oracles
