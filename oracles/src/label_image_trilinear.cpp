// SPDX-License-Identifier: MIT
// LabelImageOracle with LabelInterpolation::Trilinear: CGAL's labellized trilinear label
// function, its segment search (half-voxel samples, then the crossing between two samples) and
// the snapping of initial points onto the interpolated boundary.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "tessera/oracles/label_image_oracle.h"

namespace tessera::oracles {

namespace {

// The label of largest total weight among 8 corners (ties: the smaller label).
inline int max_weight_label(const int l[8], const double w[8]) {
  int labs[8];
  double wsum[8];
  int n = 0;
  for (int c = 0; c < 8; ++c) {
    int k = 0;
    while (k < n && labs[k] != l[c]) ++k;
    if (k == n) {
      labs[n] = l[c];
      wsum[n++] = 0.0;
    }
    wsum[k] += w[c];
  }
  int best = 0;
  for (int k = 1; k < n; ++k)
    if (wsum[k] > wsum[best] || (wsum[k] == wsum[best] && labs[k] < labs[best])) best = k;
  return labs[best];
}

// The label of a mixed cell from its 8 corner labels and weights: two labels by sums in corner
// order (the same sums and tie rule as max_weight_label), else max_weight_label.
inline int mixed_label(const int l[8], const double w[8]) {
  int lb = l[0];
  bool two = true;
  for (int c = 1; c < 8; ++c) {
    if (l[c] == l[0]) continue;
    if (lb == l[0]) lb = l[c];
    two = two && l[c] == lb;
  }
  if (!two) return max_weight_label(l, w);
  double wa = 0.0, wb = 0.0;
  for (int c = 0; c < 8; ++c) {
    const bool is_a = l[c] == l[0];
    wa += is_a ? w[c] : 0.0;
    wb += is_a ? 0.0 : w[c];
  }
  return (wb > wa || (wb == wa && lb < l[0])) ? lb : l[0];
}

// The label at fractions f of a cell whose 8 corner labels are not all one (or that is not
// interior): out of line, so that the uniform cells' path needs no frame.
[[gnu::noinline]] int weighted_label(const int l[8], const double f[3]) {
  double w[8];
  const double gx[2] = {1.0 - f[0], f[0]}, gy[2] = {1.0 - f[1], f[1]}, gz[2] = {1.0 - f[2], f[2]};
  for (int c = 0; c < 8; ++c) w[c] = gx[c & 1] * gy[(c >> 1) & 1] * gz[(c >> 2) & 1];
  return mixed_label(l, w);
}

// weighted_label() of the corner labels packed one byte each in x (corner c in byte c).
[[gnu::noinline]] int weighted_label_bytes(std::uint64_t x, const double f[3]) {
  int l[8];
  for (int c = 0; c < 8; ++c) l[c] = int((x >> (8 * c)) & 0xff);
  return weighted_label(l, f);
}

}  // namespace

[[gnu::always_inline]] inline bool LabelImageOracle::cell_of(const Point3& p, long i0[3],
                                                             double f[3]) const {
  // Voxel centres at integers: u = (p - origin) / spacing as a product by the reciprocal, and a
  // floor by truncation (libm's floor, no SSE4.1 in the baseline ISA, and the division were the
  // critical path). x and y in one SSE2 register: the same correctly rounded operations as the
  // scalar z, lane by lane (u in (-1, kMaxVoxelsPerAxis], so truncation to 32 bits is exact).
#if defined(__SSE2__)
  static_assert(kMaxVoxelsPerAxis < (std::size_t(1) << 31));
  const __m128d uxy = _mm_mul_pd(_mm_sub_pd(_mm_loadu_pd(&p.x), _mm_loadu_pd(image_.origin.data())),
                                 _mm_loadu_pd(inv_spacing_));
  const double uz = (p.z - image_.origin[2]) * inv_spacing_[2];
  const __m128d in = _mm_and_pd(_mm_cmpgt_pd(uxy, _mm_set1_pd(-1.0)),
                                _mm_cmplt_pd(uxy, _mm_loadu_pd(dims_d_)));
  if (_mm_movemask_pd(in) != 3 || !(uz > -1.0 && uz < dims_d_[2])) return false;  // and NaN
  const __m128d txy = _mm_cvtepi32_pd(_mm_cvttpd_epi32(uxy));
  const __m128d ixy = _mm_sub_pd(txy, _mm_and_pd(_mm_cmpgt_pd(txy, uxy), _mm_set1_pd(1.0)));
  _mm_storeu_pd(f, _mm_sub_pd(uxy, ixy));
  const __m128i ij = _mm_cvttpd_epi32(ixy);
  i0[0] = _mm_cvtsi128_si32(ij);
  i0[1] = _mm_cvtsi128_si32(_mm_shuffle_epi32(ij, 1));
  const long tz = long(uz);
  i0[2] = tz - long(double(tz) > uz);
  f[2] = uz - double(i0[2]);
#else
  for (std::size_t i = 0; i < 3; ++i) {
    const double u = (p[i] - image_.origin[i]) * inv_spacing_[i];
    if (!(u > -1.0 && u < dims_d_[i])) return false;  // also rejects NaN
    const long t = long(u);
    i0[i] = t - long(double(t) > u);
    f[i] = u - double(i0[i]);
  }
#endif
  return true;
}

template <class T>
int LabelImageOracle::cell_label(const T* lab, const long i0[3], const double f[3]) const {
  const auto& dm = image_.dims;
  int l[8];
  if (interior_cell(i0)) {
    // Interior cells (the common case): the eight corner labels by strides.
    const std::size_t sy = dm[0], sz = dm[0] * dm[1];
    const T* v = lab + image_.index(std::size_t(i0[0]), std::size_t(i0[1]), std::size_t(i0[2]));
    if constexpr (sizeof(T) == 1) {
      // The eight bytes in one word (corner c in byte c): the uniform test is one comparison,
      // and no array is stored and reloaded on the way.
      std::uint16_t r[4];
      std::memcpy(&r[0], v, 2);
      std::memcpy(&r[1], v + sy, 2);
      std::memcpy(&r[2], v + sz, 2);
      std::memcpy(&r[3], v + sz + sy, 2);
      const std::uint64_t x = std::uint64_t(r[0]) | std::uint64_t(r[1]) << 16 |
                              std::uint64_t(r[2]) << 32 | std::uint64_t(r[3]) << 48;
      const std::uint64_t l0 = x & 0xff;
      if (x == l0 * 0x0101010101010101ULL) return int(l0);  // one label, no weights
      return weighted_label_bytes(x, f);
    } else {
      l[0] = v[0], l[1] = v[1], l[2] = v[sy], l[3] = v[sy + 1];
      l[4] = v[sz], l[5] = v[sz + 1], l[6] = v[sz + sy], l[7] = v[sz + sy + 1];
      if (l[0] == l[1] && l[0] == l[2] && l[0] == l[3] && l[0] == l[4] && l[0] == l[5] &&
          l[0] == l[6] && l[0] == l[7])
        return l[0];
    }
  } else {
    for (int c = 0; c < 8; ++c) {  // corners outside the image count as label 0
      long idx[3];
      bool in = true;
      for (std::size_t i = 0; i < 3; ++i) {
        idx[i] = i0[i] + ((c >> i) & 1);
        in = in && idx[i] >= 0 && idx[i] < long(dm[i]);
      }
      l[c] = in ? int(lab[image_.index(std::size_t(idx[0]), std::size_t(idx[1]), std::size_t(idx[2]))]) : 0;
    }
  }
  return weighted_label(l, f);
}

// (Always inlined: it is the sampled walk's per-sample label, where a call cost 0.4% of an
// image run's instructions.)
template <class T>
[[gnu::always_inline]] inline int LabelImageOracle::trilinear_label_in(const T* lab,
                                                                      const Point3& p) const {
  long i0[3];
  double f[3];
  return cell_of(p, i0, f) ? cell_label(lab, i0, f) : 0;
}

int LabelImageOracle::trilinear_label(const Point3& p) const {
  return lab8_.empty() ? trilinear_label_in(lab16_.data(), p) : trilinear_label_in(lab8_.data(), p);
}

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
  // Sample s: t0, steps - 1 points evenly between, t1, then b.
  auto sample_t = [&](long s) {
    return s == 0 ? t0 : s <= steps ? t0 + (t1 - t0) * double(s) / double(steps) : 1.0;
  };
  for (long s = 0; s <= steps + 1; ++s) {
    const double t = sample_t(s);
    if (t <= prev_t && s > 0) continue;
    if (t == 0.0) continue;  // a itself (the segment starts inside the box): prev_l
    const int l = trilinear_label_in(lab, at(t));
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


bool LabelImageOracle::two_label_cell(const Point3& p, TwoLabelCell& cell) const {
  const auto& dm = image_.dims;
  double f[3];
  if (!cell_of(p, cell.i0, f) || !interior_cell(cell.i0)) return false;  // interior cells only
  const std::size_t sy = dm[0], sz = dm[0] * dm[1];
  const std::size_t v =
      image_.index(std::size_t(cell.i0[0]), std::size_t(cell.i0[1]), std::size_t(cell.i0[2]));
  const std::size_t off[8] = {0, 1, sy, sy + 1, sz, sz + 1, sz + sy, sz + sy + 1};
  for (int k = 0; k < 8; ++k) cell.l[k] = voxel(v + off[k]);
  // mixed_label's two-label test: la = l[0], lb the first other label, nothing else.
  cell.la = cell.l[0];
  cell.lb = cell.la;
  for (int k = 1; k < 8; ++k) {
    if (cell.l[k] == cell.la) continue;
    if (cell.lb == cell.la) cell.lb = cell.l[k];
    if (cell.l[k] != cell.lb) return false;
  }
  return cell.lb != cell.la;
}

bool LabelImageOracle::cell_margin(const TwoLabelCell& cell, const Point3& p, double& margin) const {
  long i0[3];
  double f[3];
  if (!cell_of(p, i0, f) || i0[0] != cell.i0[0] || i0[1] != cell.i0[1] || i0[2] != cell.i0[2])
    return false;
  // The weights and sums of trilinear_label_in / mixed_label, in the same order.
  const double gx[2] = {1.0 - f[0], f[0]}, gy[2] = {1.0 - f[1], f[1]}, gz[2] = {1.0 - f[2], f[2]};
  double wa = 0.0, wb = 0.0;
  for (int k = 0; k < 8; ++k) {
    const double w = gx[k & 1] * gy[(k >> 1) & 1] * gz[(k >> 2) & 1];
    const bool is_a = cell.l[k] == cell.la;
    wa += is_a ? w : 0.0;
    wb += is_a ? 0.0 : w;
  }
  margin = wb - wa;  // exact sign: zero iff wb == wa
  return true;
}

std::optional<double> LabelImageOracle::margin_root(const TwoLabelCell& cell, const Point3& p,
                                                   const Point3& d, double span, double g0,
                                                   double width) const {
  // f_i(s) = F_i + s D_i: p + s d in the cell's coordinates; corner weight = product over the
  // axes of f_i (corner bit set) or 1 - f_i; margin = sum of lb's weights - sum of la's.
  double F[3], D[3];
  for (std::size_t i = 0; i < 3; ++i) {
    F[i] = (p[i] - image_.origin[i]) * inv_spacing_[i] - double(cell.i0[i]);
    D[i] = d[i] * inv_spacing_[i];
  }
  // The factor a0 + a1 s of axis i for a corner whose bit i is 0 or 1.
  const double A0[3][2] = {{1.0 - F[0], F[0]}, {1.0 - F[1], F[1]}, {1.0 - F[2], F[2]}};
  const double A1[3][2] = {{-D[0], D[0]}, {-D[1], D[1]}, {-D[2], D[2]}};
  // q *= a0 + a1 s (q of degree <= 3).
  auto times = [](double q[4], double a0, double a1) {
    for (int m = 3; m >= 1; --m) q[m] = q[m] * a0 + q[m - 1] * a1;
    q[0] *= a0;
  };
  // Corner k's weight polynomial (-1 for la's corners) is the product of its axis factors in
  // axis order; corners that agree in bits 0 (and 1) share the product so far, taken once from
  // +1 and signed at the end. Negation commutes with every rounding, so each term is the one of
  // the corner-by-corner product, up to the sign of an exact zero (which nothing below tells).
  double q0[2][4] = {{1, 0, 0, 0}, {1, 0, 0, 0}}, q01[4][4];
  for (int b = 0; b < 2; ++b) times(q0[b], A0[0][b], A1[0][b]);
  for (int j = 0; j < 4; ++j) {
    std::copy(q0[j & 1], q0[j & 1] + 4, q01[j]);
    times(q01[j], A0[1][j >> 1], A1[1][j >> 1]);
  }
  double c[4] = {0, 0, 0, 0};  // margin(s) = c0 + c1 s + c2 s^2 + c3 s^3
  for (int k = 0; k < 8; ++k) {
    double q[4];
    std::copy(q01[k & 3], q01[k & 3] + 4, q);
    times(q, A0[2][k >> 2], A1[2][k >> 2]);
    const bool a_corner = cell.l[k] == cell.la;
    for (int m = 0; m < 4; ++m) c[m] += a_corner ? -q[m] : q[m];
  }
  auto poly = [&](double x) { return ((c[3] * x + c[2]) * x + c[1]) * x + c[0]; };
  auto slope = [&](double x) { return (3.0 * c[3] * x + 2.0 * c[2]) * x + c[1]; };
  // Newton's method kept inside a sign bracket of the polynomial (a bisection step whenever
  // Newton would leave it), until the bracket or the step is below width / 8.
  const bool neg0 = g0 <= 0;
  double lo = 0, hi = span;
  const double p_lo = poly(lo), p_hi = poly(hi);
  if ((p_lo <= 0) != neg0 || (p_hi <= 0) == neg0) return std::nullopt;
  double x = p_hi != p_lo ? lo - p_lo * (hi - lo) / (p_hi - p_lo) : 0.5 * (lo + hi);
  if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
  for (int it = 0; it < 40 && hi - lo > 0.125 * width; ++it) {
    const double px = poly(x);
    ((px <= 0) == neg0 ? lo : hi) = x;
    const double dx = slope(x);
    double next = dx != 0 ? x - px / dx : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) < 0.0625 * width) return next;
    x = next;
  }
  return x;
}

void LabelImageOracle::refine_change(const Point3& a, const Point3& d, const Point3& b, int l_lo,
                                     double tol, double& lo, double& hi, int& l_hi) const {
  auto at = [&](double t) { return t == 1.0 ? b : a + t * d; };
  // `cell` is the two-label cell of the last lo looked at, when have_cell: two_label_cell and the
  // label there are functions of the cell alone, so a point in it needs only cell_margin. What is
  // known of lo and hi against it: -1 nothing, 0 outside it, 1 inside with margin g_lo / g_hi.
  TwoLabelCell cell;
  bool have_cell = false;
  int lo_in = -1, hi_in = -1;
  double g_lo = 0, g_hi = 0;
  auto label_of = [&](double g) {
    return (g > 0 || (g == 0 && cell.lb < cell.la)) ? cell.lb : cell.la;
  };
  auto locate = [&](double t, int& in, double& g) {
    in = have_cell && cell_margin(cell, at(t), g) ? 1 : 0;
  };
  for (int it = 0; it < 80 && hi - lo > tol; ++it) {
    // Both ends in one interior cell of two labels: the label there is the sign of the margin
    // g = wb - wa (a cubic along the segment), so the crossing is a root of g. Illinois regula
    // falsi on g (with a bisection when three steps do not halve the bracket) replaces the
    // bisection; every tested point's label is still exactly label(at(t)).
    if (lo_in < 0) locate(lo, lo_in, g_lo);
    if (lo_in == 0) {  // the cell of lo, anew
      have_cell = two_label_cell(at(lo), cell);
      locate(lo, lo_in, g_lo);
      hi_in = -1;
    }
    if (lo_in == 1 && hi_in < 0) locate(hi, hi_in, g_hi);
    if (lo_in == 1 && hi_in == 1) {
      if (label_of(g_lo) == l_lo && label_of(g_hi) == l_hi) {
        // First the margin's cubic along the segment (cell coordinates linear in t): its root
        // by bisection on the polynomial, then the bracket of width tol / 2 around it checked
        // with the label function itself. Only a proposal: when the check fails (a tangency,
        // or the polynomial's rounding) the regula falsi below runs as if it had not been tried.
        if (const auto root = margin_root(cell, at(lo), d, hi - lo, g_lo, tol)) {
          const double tl = std::max(lo, lo + *root - 0.25 * tol);
          const double th = std::min(hi, lo + *root + 0.25 * tol);
          double gl, gh;
          const bool okl = tl == lo ? (gl = g_lo, true) : cell_margin(cell, at(tl), gl);
          const bool okh = th == hi ? (gh = g_hi, true) : cell_margin(cell, at(th), gh);
          if (okl && okh && label_of(gl) == l_lo && label_of(gh) != l_lo) {
            lo = tl;
            hi = th;
            l_hi = label_of(gh);
            return;
          }
        }
        int retained = 0;  // +1: lo kept last time, -1: hi kept
        double width_before = hi - lo;
        int since_check = 0;
        bool bisect = false;
        for (; it < 80 && hi - lo > tol; ++it) {
          double t = 0.5 * (lo + hi);
          if (!bisect && g_hi != g_lo) {
            const double s = hi - g_hi * (hi - lo) / (g_hi - g_lo);
            if (s > lo && s < hi) t = s;
          }
          bisect = false;
          if (!(t > lo && t < hi)) return;  // the bracket cannot shrink further in double
          double g;
          if (!cell_margin(cell, at(t), g)) break;  // rounded out of the cell: bisect instead
          if (label_of(g) == l_lo) {
            lo = t;
            g_lo = g;
            if (retained == -1) g_hi *= 0.5;
            retained = -1;
          } else {
            hi = t;
            g_hi = g;
            l_hi = label_of(g);
            if (retained == +1) g_lo *= 0.5;
            retained = +1;
          }
          if (++since_check == 3) {
            if (hi - lo > 0.5 * width_before) bisect = true;
            width_before = hi - lo;
            since_check = 0;
          }
        }
        if (!(hi - lo > tol) || it >= 80) return;
        lo_in = hi_in = -1;  // g_lo / g_hi were scaled (Illinois): margins to compute again
      }
    }
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) return;
    // The label at mid: from the margin when mid is in the two-label cell (the same value).
    int mid_in;
    double g_mid = 0;
    locate(mid, mid_in, g_mid);
    const int lm = mid_in ? label_of(g_mid) : trilinear_label(at(mid));
    if (lm == l_lo) {
      lo = mid;
      lo_in = mid_in;
      g_lo = g_mid;
    } else {
      hi = mid;
      hi_in = mid_in;
      g_hi = g_mid;
      l_hi = lm;
    }
  }
}

void LabelImageOracle::snap_to_boundary(std::vector<InitialPoint>& points) const {
  // Each point is the centre of a voxel face: bisect between the two voxel centres across it
  // (whose interpolated labels are their own voxels' labels) along the first axis where the
  // labels there differ.
  for (auto& ip : points) {
    for (std::size_t ax = 0; ax < 3; ++ax) {
      Point3 lo = ip.point, hi = ip.point;
      lo[ax] -= 0.5 * image_.spacing[ax];
      hi[ax] += 0.5 * image_.spacing[ax];
      const int llo = label(lo);
      if (llo == label(hi)) continue;
      for (int it = 0; it < 80 && distance(lo, hi) > accuracy(); ++it) {
        const Point3 mid = 0.5 * (lo + hi);
        if (label(mid) == llo) lo = mid; else hi = mid;
      }
      ip.point = 0.5 * (lo + hi);
      break;
    }
  }
}


}  // namespace tessera::oracles
