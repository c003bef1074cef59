// SPDX-License-Identifier: MIT
// LabelImageOracle with LabelInterpolation::Trilinear: CGAL's labellized trilinear label
// function (the mixed cells' weights), the crossing between two samples of the segment search
// (label_image_sampled_walk.cpp) and the snapping of initial points onto the interpolated
// boundary.
#include <algorithm>
#include <bit>
#include <cmath>
#include <optional>

#include "label_image_cell.h"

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

// The total weights wa of the corners in bit set a (bit c: corner c) and wb of the others at
// fractions f: weighted_label's products (gx gy) gz and mixed_label's sums in corner order
// (adding the weight or +0.0), lane by lane in SSE2 (wa in lane 0, wb in lane 1).
inline void two_label_sums(const double f[3], unsigned a, double& wa, double& wb) {
#if defined(__SSE2__)
  const __m128d gx = _mm_set_pd(f[0], 1.0 - f[0]);
  const __m128d gy0 = _mm_set1_pd(1.0 - f[1]), gy1 = _mm_set1_pd(f[1]);
  const __m128d gz0 = _mm_set1_pd(1.0 - f[2]), gz1 = _mm_set1_pd(f[2]);
  const __m128d w01 = _mm_mul_pd(gx, gy0), w23 = _mm_mul_pd(gx, gy1);
  const __m128d w[4] = {_mm_mul_pd(w01, gz0), _mm_mul_pd(w23, gz0), _mm_mul_pd(w01, gz1),
                        _mm_mul_pd(w23, gz1)};  // corners (0 1) (2 3) (4 5) (6 7)
  // The lane masks of a corner not in a (lane 1) and in a (lane 0), loaded by index: a
  // data-dependent branch per corner mispredicts.
  alignas(16) static constexpr std::uint64_t kToSum[2][2] = {{0, ~0ULL}, {~0ULL, 0}};
  __m128d sum = _mm_setzero_pd();
  for (int c = 0; c < 8; ++c) {
    const __m128d wc = c & 1 ? _mm_unpackhi_pd(w[c >> 1], w[c >> 1])
                             : _mm_unpacklo_pd(w[c >> 1], w[c >> 1]);
    const __m128i m = _mm_load_si128(reinterpret_cast<const __m128i*>(kToSum[(a >> c) & 1]));
    sum = _mm_add_pd(sum, _mm_and_pd(wc, _mm_castsi128_pd(m)));
  }
  wa = _mm_cvtsd_f64(sum);
  wb = _mm_cvtsd_f64(_mm_unpackhi_pd(sum, sum));
#else
  const double gx[2] = {1.0 - f[0], f[0]}, gy[2] = {1.0 - f[1], f[1]}, gz[2] = {1.0 - f[2], f[2]};
  wa = wb = 0.0;
  for (int c = 0; c < 8; ++c) {
    const double w = gx[c & 1] * gy[(c >> 1) & 1] * gz[(c >> 2) & 1];
    const bool is_a = (a >> c) & 1;
    wa += is_a ? w : 0.0;
    wb += is_a ? 0.0 : w;
  }
#endif
}

}  // namespace

namespace detail {

// Out of line, so that the uniform cells' path needs no frame.
[[gnu::noinline]] int weighted_label(const int l[8], const double f[3]) {
  double w[8];
  const double gx[2] = {1.0 - f[0], f[0]}, gy[2] = {1.0 - f[1], f[1]}, gz[2] = {1.0 - f[2], f[2]};
  for (int c = 0; c < 8; ++c) w[c] = gx[c & 1] * gy[(c >> 1) & 1] * gz[(c >> 2) & 1];
  return mixed_label(l, w);
}

[[gnu::noinline]] int weighted_label_bytes(std::uint64_t x, const double f[3]) {
  // mixed_label's two-label case on the bytes: la = byte 0, lb the first other byte, and the
  // bit sets of their corners by byte comparisons.
  const int la = int(x & 0xff);
  unsigned a = 0, b = 0;
  int lb = la;
#if defined(__SSE2__)
  const __m128i v = _mm_cvtsi64_si128(std::int64_t(x));
  a = unsigned(_mm_movemask_epi8(_mm_cmpeq_epi8(v, _mm_set1_epi8(char(la))))) & 0xff;
  lb = int((x >> (8 * std::countr_zero(~a & 0xffu))) & 0xff);  // a != 0xff: a mixed cell
  b = unsigned(_mm_movemask_epi8(_mm_cmpeq_epi8(v, _mm_set1_epi8(char(lb))))) & 0xff;
#endif
  if ((a | b) == 0xff) {
    double wa, wb;
    two_label_sums(f, a, wa, wb);
    return (wb > wa || (wb == wa && lb < la)) ? lb : la;
  }
  int l[8];
  for (int c = 0; c < 8; ++c) l[c] = int((x >> (8 * c)) & 0xff);
  return weighted_label(l, f);
}

}  // namespace detail

int LabelImageOracle::border_cell_label(const long i0[3], const double f[3]) const {
  const auto& dm = image_.dims;
  int l[8];
  for (int c = 0; c < 8; ++c) {  // corners outside the image count as label 0
    long idx[3];
    bool in = true;
    for (std::size_t i = 0; i < 3; ++i) {
      idx[i] = i0[i] + ((c >> i) & 1);
      in = in && idx[i] >= 0 && idx[i] < long(dm[i]);
    }
    l[c] = in ? voxel(image_.index(std::size_t(idx[0]), std::size_t(idx[1]), std::size_t(idx[2]))) : 0;
  }
  return detail::weighted_label(l, f);
}

int LabelImageOracle::trilinear_label(const Point3& p) const {
  return lab8_.empty() ? trilinear_label_in(lab16_.data(), p) : trilinear_label_in(lab8_.data(), p);
}

bool LabelImageOracle::two_label_cell(const Point3& p, TwoLabelCell& cell, double& margin) const {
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
  cell.a = 1;
  for (int k = 1; k < 8; ++k) {
    if (cell.l[k] == cell.la) {
      cell.a |= 1u << k;
      continue;
    }
    if (cell.lb == cell.la) cell.lb = cell.l[k];
    if (cell.l[k] != cell.lb) return false;
  }
  if (cell.lb == cell.la) return false;
  double wa, wb;
  two_label_sums(f, cell.a, wa, wb);
  margin = wb - wa;
  return true;
}

bool LabelImageOracle::cell_margin(const TwoLabelCell& cell, const Point3& p, double& margin) const {
  long i0[3];
  double f[3];
  if (!cell_of(p, i0, f) || i0[0] != cell.i0[0] || i0[1] != cell.i0[1] || i0[2] != cell.i0[2])
    return false;
  double wa, wb;
  two_label_sums(f, cell.a, wa, wb);  // the weights and sums of trilinear_label_in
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
      have_cell = two_label_cell(at(lo), cell, g_lo);
      lo_in = have_cell ? 1 : 0;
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
