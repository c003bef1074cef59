// SPDX-License-Identifier: MIT
// LabelImageOracle with LabelInterpolation::Trilinear: CGAL's labellized trilinear label
// function, its segment search (half-voxel samples, then the crossing between two samples) and
// the snapping of initial points onto the interpolated boundary.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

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

}  // namespace

template <class T>
int LabelImageOracle::trilinear_label_in(const T* lab, const Point3& p) const {
  long i0[3];
  double f[3];
  for (std::size_t i = 0; i < 3; ++i) {
    // Voxel centres at integers. A product by the reciprocal spacing and a floor by truncation:
    // the division and libm's floor (no SSE4.1 in the baseline ISA) were the critical path.
    const double u = (p[i] - image_.origin[i]) * inv_spacing_[i];
    if (!(u > -1.0 && u < double(image_.dims[i]))) return 0;  // also rejects NaN
    const long t = long(u);
    i0[i] = t - long(double(t) > u);
    f[i] = u - double(i0[i]);
  }
  const auto& dm = image_.dims;
  int l[8];
  const bool interior = i0[0] >= 0 && i0[1] >= 0 && i0[2] >= 0 && i0[0] + 1 < long(dm[0]) &&
                        i0[1] + 1 < long(dm[1]) && i0[2] + 1 < long(dm[2]);
  if (interior) {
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
      for (int c = 0; c < 8; ++c) l[c] = int((x >> (8 * c)) & 0xff);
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
  double w[8];
  const double gx[2] = {1.0 - f[0], f[0]}, gy[2] = {1.0 - f[1], f[1]}, gz[2] = {1.0 - f[2], f[2]};
  for (int c = 0; c < 8; ++c) w[c] = gx[c & 1] * gy[(c >> 1) & 1] * gz[(c >> 2) & 1];
  return mixed_label(l, w);
}

int LabelImageOracle::trilinear_label(const Point3& p) const {
  return lab8_.empty() ? trilinear_label_in(lab16_.data(), p) : trilinear_label_in(lab8_.data(), p);
}


std::size_t LabelImageOracle::sampled_walk(const Point3& a, const Point3& b, Intersection* out,
                                           std::size_t capacity, bool count_all) const {
  const Point3 d = b - a;
  const double len = norm(d);
  if (!(len > 0)) return 0;
  // Outside the box every label is 0: sample only the part inside (and the end b).
  const auto span = clip_to_box(a, b, box_, 0.0, 1.0);
  if (!span) return 0;
  double voxels = 0;  // length of the clipped part in voxel units (largest axis)
  for (std::size_t i = 0; i < 3; ++i)
    voxels = std::max(voxels, std::abs(d[i]) * (span->second - span->first) / image_.spacing[i]);
  const long steps = std::max(1L, long(std::ceil(2.0 * voxels)));
  const double tol = accuracy() / len;  // bisection stops at this parameter width
  std::size_t found = 0;
  double prev_t = 0.0;
  int prev_l = label(a);
  auto at = [&](double t) { return t == 1.0 ? b : a + t * d; };
  for (long s = 0; s <= steps + 1; ++s) {
    double t;
    if (s == 0) t = span->first;
    else if (s <= steps) t = span->first + (span->second - span->first) * double(s) / double(steps);
    else t = 1.0;
    if (t <= prev_t && s > 0) continue;
    if (t == 0.0) continue;  // a itself (the segment starts inside the box): prev_l
    int l = label(at(t));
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
  for (std::size_t i = 0; i < 3; ++i) {
    const double u = (p[i] - image_.origin[i]) * inv_spacing_[i];
    if (!(u > -1.0 && u < double(dm[i]))) return false;
    const long t = long(u);
    cell.i0[i] = t - long(double(t) > u);
    if (cell.i0[i] < 0 || cell.i0[i] + 1 >= long(dm[i])) return false;  // interior cells only
  }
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
  double f[3];
  for (std::size_t i = 0; i < 3; ++i) {
    const double u = (p[i] - image_.origin[i]) * inv_spacing_[i];
    if (!(u > -1.0 && u < double(image_.dims[i]))) return false;
    const long t = long(u);
    if (t - long(double(t) > u) != cell.i0[i]) return false;
    f[i] = u - double(cell.i0[i]);
  }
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
  double c[4] = {0, 0, 0, 0};  // margin(s) = c0 + c1 s + c2 s^2 + c3 s^3
  for (int k = 0; k < 8; ++k) {
    double q[4] = {cell.l[k] == cell.la ? -1.0 : 1.0, 0, 0, 0};
    for (std::size_t i = 0; i < 3; ++i) {
      const bool bit = (k >> i) & 1;
      const double a0 = bit ? F[i] : 1.0 - F[i], a1 = bit ? D[i] : -D[i];
      for (int m = 3; m >= 1; --m) q[m] = q[m] * a0 + q[m - 1] * a1;
      q[0] *= a0;
    }
    for (int m = 0; m < 4; ++m) c[m] += q[m];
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
  TwoLabelCell cell;
  for (int it = 0; it < 80 && hi - lo > tol; ++it) {
    // Both ends in one interior cell of two labels: the label there is the sign of the margin
    // g = wb - wa (a cubic along the segment), so the crossing is a root of g. Illinois regula
    // falsi on g (with a bisection when three steps do not halve the bracket) replaces the
    // bisection; every tested point's label is still exactly label(at(t)).
    double g_lo, g_hi;
    if (two_label_cell(at(lo), cell) && cell_margin(cell, at(lo), g_lo) &&
        cell_margin(cell, at(hi), g_hi)) {
      auto label_of = [&](double g) {
        return (g > 0 || (g == 0 && cell.lb < cell.la)) ? cell.lb : cell.la;
      };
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
      }
    }
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) return;
    const int lm = label(at(mid));
    if (lm == l_lo) {
      lo = mid;
    } else {
      hi = mid;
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
