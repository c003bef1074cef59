// SPDX-License-Identifier: MIT
// Exact stage (GMP integers after exponent alignment) and symbolic perturbation of the
// predicates; see exact.h and predicates.h for the contracts. The 3D predicates try the
// fixed-width integer stage (exact_fixed.cpp) before GMP.
#include "tessera/kernel/exact.h"

#include <gmp.h>

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>
#include <string>

#include "tessera/common/error.h"
#include "exact_fixed.h"

namespace tessera::kernel::exact {
namespace {

// ---- small mpz helpers -------------------------------------------------------------------------

/// RAII mpz_t.
struct Z {
  mpz_t v;
  Z() { mpz_init(v); }
  ~Z() { mpz_clear(v); }
  Z(const Z&) = delete;
  Z& operator=(const Z&) = delete;
  operator mpz_ptr() { return v; }
  operator mpz_srcptr() const { return v; }
};

int sgn(const Z& z) { return mpz_sgn(z.v); }

Sign to_sign(int s) { return s > 0 ? Sign::POSITIVE : (s < 0 ? Sign::NEGATIVE : Sign::ZERO); }

[[noreturn, gnu::cold]] void throw_non_finite(const char* pred, int arg, const char* what,
                                              double v) {
  throw InvalidInput(std::string(pred) + ": argument " + std::to_string(arg + 1) + " has a " +
                     (std::isnan(v) ? "NaN " : "infinite ") + what);
}
void check(const char* pred, int arg, const double* c, int dim) {
  for (int i = 0; i < dim; ++i)
    if (!std::isfinite(c[i])) throw_non_finite(pred, arg, "coordinate", c[i]);
}
void check_w(const char* pred, int arg, double w) {
  if (!std::isfinite(w)) throw_non_finite(pred, arg, "weight", w);
}

/// Exponent of the lowest set bit of a finite non-zero double: |d| = odd * 2^low_exponent(d).
int low_exponent(double d) {
  int e = 0;
  const double f = std::frexp(std::fabs(d), &e);    // |d| = f 2^e, f in [1/2, 1), subnormals too
  const auto m = std::uint64_t(std::ldexp(f, 53));  // exact: 53-bit integer
  return e - 53 + std::countr_zero(m);
}

/// Common scale 2^-emin making every coordinate (and, with 2^-2emin, every weight) an integer.
struct Scale {
  int emin = INT_MAX;
  void coord(double d) {
    if (d != 0) emin = std::min(emin, low_exponent(d));
  }
  void weight(double w) {
    if (w != 0) emin = std::min(emin, floor_half(low_exponent(w)));
  }
  void finish() {
    if (emin == INT_MAX) emin = 0;
  }
  /// out = d * 2^(-mult * emin), exactly (an integer by the choice of emin).
  void set(mpz_ptr out, double d, int mult) const {
    if (d == 0) {
      mpz_set_ui(out, 0);
      return;
    }
    int e = 0;
    const double f = std::frexp(std::fabs(d), &e);
    auto m = std::uint64_t(std::ldexp(f, 53));
    const int tz = std::countr_zero(m);
    m >>= tz;
    static_assert(sizeof(unsigned long) == 8, "mpz_set_ui must take 64 bits");
    mpz_set_ui(out, static_cast<unsigned long>(m));
    const long shift = long(e) - 53 + tz - long(mult) * emin;
    TESSERA_ASSERT(shift >= 0);
    mpz_mul_2exp(out, out, static_cast<mp_bitcnt_t>(shift));
    if (d < 0) mpz_neg(out, out);
  }
};

/// Sign of the determinant of the n x n row-major matrix a (destroyed): fraction-free Bareiss
/// elimination with row pivoting; every division is exact.
int det_sign(Z* a, int n) {
  int s = 1;
  Z prev, t;
  mpz_set_ui(prev, 1);
  for (int k = 0; k < n - 1; ++k) {
    if (sgn(a[k * n + k]) == 0) {
      int p = -1;
      for (int i = k + 1; i < n && p < 0; ++i)
        if (sgn(a[i * n + k]) != 0) p = i;
      if (p < 0) return 0;
      for (int j = 0; j < n; ++j) mpz_swap(a[k * n + j], a[p * n + j]);
      s = -s;
    }
    for (int i = k + 1; i < n; ++i)
      for (int j = k + 1; j < n; ++j) {
        mpz_mul(t, a[i * n + j], a[k * n + k]);
        mpz_submul(t, a[i * n + k], a[k * n + j]);
        mpz_divexact(a[i * n + j], t, prev);
      }
    mpz_set(prev, a[k * n + k]);
  }
  return s * sgn(a[(n - 1) * n + n - 1]);
}

// ---- lifted determinants and their perturbation ------------------------------------------------
//
// All in-sphere / power predicates are signs of one (d+2) x (d+2) determinant
//     Det = det [ 1  x_i  l_i ]_{i = 0..d+1},   l_i = |x_i|^2 - w_i,
// (d = 3 or 4). With the query in the last row, Det > 0 means "outside / not in conflict" for a
// positively oriented simplex (the cofactor of the query's lift is +orient(simplex) and the lift
// grows without bound when the query goes to infinity), so the predicates return -sign(Det).
//
// Perturbation (Devillers & Teillaud, "Perturbations for Delaunay and weighted Delaunay 3D
// triangulations", CGAL's scheme, extended verbatim to 4D): the lift of point i becomes
// l_i + eps^(rank_i) with eps > 0 infinitesimal and rank_i decreasing along the lexicographic order
// of the points, i.e. the lexicographically largest point has the dominant perturbation. For
// weighted points this is the perturbation w_i - eps^(rank_i) of the weights. Det is linear in the
// lift column, so
//     Det(eps) = Det + sum_i eps^(rank_i) C_i,   C_i = (-1)^(i + n) orient(points except i)
// (1-based row i, n = d+2 rows; the minor deleting row i and the lift column is the orientation
// determinant [1 x_j]). When Det = 0 the sign is that of the first non-zero C_i, taken in
// decreasing lexicographic order, i.e. the answer degenerates to lower-dimensional orientations.
// Because ranks are attached to points (not argument positions), Det(eps) is alternating in its
// rows: the perturbed answer flips with the parity of any permutation of the arguments. The
// query's coefficient is +orient(simplex) != 0, so the loop always ends on distinct input.
// Auxiliary rows (the normal point of the coplanar tests) take part in Det but are not perturbed.

constexpr int kMaxRows = 6;
constexpr int kMaxDim = 4;

struct Lifted {
  int n = 0;  // rows (d + 2)
  int d = 0;  // dimension
  Z x[kMaxRows][kMaxDim];
  Z lift[kMaxRows];
  bool perturbable[kMaxRows] = {};
  const double* key[kMaxRows] = {};  // original coordinates (lexicographic key), d of them

  /// lift[i] = |x_i|^2 (- w_i if given, w already scaled).
  void make_lift(int i, mpz_srcptr w) {
    mpz_set_ui(lift[i], 0);
    for (int k = 0; k < d; ++k) mpz_addmul(lift[i], x[i][k], x[i][k]);
    if (w != nullptr) mpz_sub(lift[i], lift[i], w);
  }
};

int lifted_det_sign(const Lifted& L) {
  const int n = L.n;
  Z m[kMaxRows * kMaxRows];
  for (int i = 0; i < n; ++i) {
    mpz_set_ui(m[i * n], 1);
    for (int k = 0; k < L.d; ++k) mpz_set(m[i * n + 1 + k], L.x[i][k]);
    mpz_set(m[i * n + n - 1], L.lift[i]);
  }
  return det_sign(m, n);
}

/// Orientation of the rows other than `skip` (det [1 x_j], rows in their order).
int orient_without(const Lifted& L, int skip) {
  const int n = L.n - 1;
  Z m[kMaxRows * kMaxRows];
  int r = 0;
  for (int i = 0; i < L.n; ++i) {
    if (i == skip) continue;
    mpz_set_ui(m[r * n], 1);
    for (int k = 0; k < L.d; ++k) mpz_set(m[r * n + 1 + k], L.x[i][k]);
    ++r;
  }
  return det_sign(m, n);
}

bool lex_less(const double* a, const double* b, int d) {
  for (int k = 0; k < d; ++k) {
    if (a[k] < b[k]) return true;
    if (a[k] > b[k]) return false;
  }
  return false;
}

/// Sign of -Det(eps) when Det == 0 (see above); ZERO only if the preconditions are violated.
int perturbed_result(const Lifted& L) {
  int idx[kMaxRows];
  int m = 0;
  for (int i = 0; i < L.n; ++i)
    if (L.perturbable[i]) idx[m++] = i;
  std::stable_sort(idx, idx + m, [&](int a, int b) { return lex_less(L.key[b], L.key[a], L.d); });
  for (int t = 0; t < m; ++t) {
    const int i = idx[t];  // 0-based row; (-1)^(i+1+n) C sign, result is minus that
    const int o = orient_without(L, i);
    if (o != 0) return ((i + L.n) % 2 == 0) ? o : -o;
  }
  return 0;
}

// ---- loading points ----------------------------------------------------------------------------

const double* coords(const Point3& p) { return &p.x; }
const double* coords(const Point4& p) { return p.c.data(); }

template <class P>
constexpr int dim_of() {
  return sizeof(P) / sizeof(double);
}

/// Scales the points (and optional weights) of one call into L.x / L.lift rows 0..k-1.
template <class P>
void load(Lifted& L, Scale& s, const char* pred, const P* const* pts, const double* const* w,
          int k) {
  constexpr int d = dim_of<P>();
  for (int i = 0; i < k; ++i) {
    check(pred, i, coords(*pts[i]), d);
    if (w) check_w(pred, i, *w[i]);
  }
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < d; ++j) s.coord(coords(*pts[i])[j]);
    if (w) s.weight(*w[i]);
  }
  s.finish();
  L.d = d;
  Z wz;
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < d; ++j) s.set(L.x[i][j], coords(*pts[i])[j], 1);
    if (w) s.set(wz, *w[i], 2);
    L.make_lift(i, w ? static_cast<mpz_srcptr>(wz) : nullptr);
    L.key[i] = coords(*pts[i]);
    L.perturbable[i] = true;
  }
}

/// Full in-sphere / power predicate on d+2 points; optional perturbation.
template <class P>
Sign lifted_predicate(const char* pred, const P* const* pts, const double* const* w, bool perturb,
                      bool* perturbed) {
  constexpr int d = dim_of<P>();
  Lifted L;
  Scale s;
  load(L, s, pred, pts, w, d + 2);
  L.n = d + 2;
  if (perturbed) *perturbed = false;
  const int det = lifted_det_sign(L);
  if (det != 0 || !perturb) return to_sign(-det);
  if (perturbed) *perturbed = true;
  return to_sign(perturbed_result(L));
}

/// Orientation (d+1 points) of the scaled rows 0..d of L.
int orient_rows(const Lifted& L, int nrows) {
  const int n = nrows;
  Z m[kMaxRows * kMaxRows];
  for (int i = 0; i < n; ++i) {
    mpz_set_ui(m[i * n], 1);
    for (int k = 0; k < L.d; ++k) mpz_set(m[i * n + 1 + k], L.x[i][k]);
  }
  return det_sign(m, n);
}

template <class P>
Sign orientation(const char* pred, const P* const* pts) {
  constexpr int d = dim_of<P>();
  Lifted L;
  Scale s;
  load(L, s, pred, pts, nullptr, d + 1);
  return to_sign(orient_rows(L, d + 1));
}

/// Coplanar (3D, d = 3) or cohyperplanar (4D) in-sphere / power test of the last point against
/// the d points before it, which span a (d-1)-flat: an auxiliary point a = x_0 + n, n the
/// normal of the flat with det[x_1 - x_0; ...; n] = |n|^2 > 0, is put in row d (it is not
/// perturbed), the query in row d+1. Every sphere through the first d points has its centre on the
/// normal line through their circumcentre (every orthosphere: on the radical line), so for a query
/// in the flat the side of the sphere through x_0..x_{d-1}, a equals the side of the circle
/// (sphere) within the flat. The answer is normalised by orient(x_0..x_{d-1}, a), hence
/// independent of the orientation of the first d points ("bounded side").
template <class P>
Sign flat_predicate(const char* pred, const P* const* pts, const double* const* w, bool perturb,
                    bool* perturbed) {
  constexpr int d = dim_of<P>();
  Lifted L;
  Scale s;
  load(L, s, pred, pts, w, d + 1);  // rows 0..d-1: flat points, row d: query
  L.n = d + 2;
  // move query to row d+1, build the auxiliary point in row d
  const int q = d + 1;
  for (int k = 0; k < d; ++k) mpz_swap(L.x[q][k], L.x[d][k]);
  mpz_swap(L.lift[q], L.lift[d]);
  L.key[q] = L.key[d];
  L.perturbable[q] = true;
  L.perturbable[d] = false;
  L.key[d] = nullptr;
  // edge vectors e_i = x_i - x_0, i = 1..d-1, then normal = cofactors of a last row
  Z e[kMaxDim][kMaxDim];
  for (int i = 1; i < d; ++i)
    for (int k = 0; k < d; ++k) mpz_sub(e[i - 1][k], L.x[i][k], L.x[0][k]);
  const int m = d - 1;  // rows of e
  for (int j = 0; j < d; ++j) {
    // minor of e deleting column j: m x m
    Z mm[kMaxDim * kMaxDim];
    for (int r = 0; r < m; ++r) {
      int c = 0;
      for (int k = 0; k < d; ++k)
        if (k != j) mpz_set(mm[r * m + c++], e[r][k]);
    }
    // determinant value (not only sign) of a 2x2 or 3x3 minor
    Z val;
    if (m == 2) {
      mpz_mul(val, mm[0], mm[3]);
      mpz_submul(val, mm[1], mm[2]);
    } else {
      Z t;
      mpz_mul(t, mm[4], mm[8]);
      mpz_submul(t, mm[5], mm[7]);
      mpz_mul(val, mm[0], t);
      mpz_mul(t, mm[3], mm[8]);
      mpz_submul(t, mm[5], mm[6]);
      mpz_submul(val, mm[1], t);
      mpz_mul(t, mm[3], mm[7]);
      mpz_submul(t, mm[4], mm[6]);
      mpz_addmul(val, mm[2], t);
    }
    // cofactor sign of entry (last row = m, column j) in a d x d matrix: (-1)^(m + j)
    if ((m + j) % 2 != 0) mpz_neg(val, val);
    mpz_add(L.x[d][j], L.x[0][j], val);
  }
  L.make_lift(d, nullptr);  // auxiliary weight 0 (any weight works, see above)
  if (perturbed) *perturbed = false;
  const int o = orient_rows(L, d + 1);
  if (o == 0) return Sign::ZERO;  // precondition violated: the first d points are degenerate
  const int det = lifted_det_sign(L);
  if (det != 0 || !perturb) return to_sign(-det * o);
  if (perturbed) *perturbed = true;
  return to_sign(perturbed_result(L) * o);
}

/// perturbed_result (above) for the 3D in-sphere / power tests on five points, with every
/// coefficient orientation decided by the fixed-width stage: the coefficient of row i is
/// orient_without(L, i) = det[1 x_j]_{j != i} = orient3d of the other four points in their order
/// (translation and the positive common scale do not change its sign), so the answer is the GMP
/// path's whenever every orientation it needs is in the fixed range. Weights never enter. False
/// (result unspecified) when an orientation is out of range: then the GMP path runs.
bool perturbed_fixed3(const Point3* const* p, int& result) {
  int idx[5] = {0, 1, 2, 3, 4};
  // stable sort, lexicographically decreasing (perturbed_result's std::stable_sort order)
  for (int i = 1; i < 5; ++i)
    for (int j = i; j > 0 && lex_less(coords(*p[idx[j - 1]]), coords(*p[idx[j]]), 3); --j)
      std::swap(idx[j], idx[j - 1]);
  for (const int i : idx) {
    const Point3* r[4];
    int m = 0;
    for (int j = 0; j < 5; ++j)
      if (j != i) r[m++] = p[j];
    int o = 0;
    if (!fixed::orient3d(*r[0], *r[1], *r[2], *r[3], o)) return false;
    if (o != 0) {
      result = ((i + 5) % 2 == 0) ? o : -o;
      return true;
    }
  }
  result = 0;
  return true;
}

/// The fixed-width stage of insphere_perturbed / power_test3_perturbed (w null: in-sphere): true
/// with `out` set when it decides, the perturbation included (weights never enter it).
bool fixed_perturbed3(const Point3* const* p, const double* const* w, bool* perturbed,
                      Sign& out) {
  int sg = 0;
  if (!fixed::sphere3(p, w, sg)) return false;
  if (sg != 0) {
    if (perturbed) *perturbed = false;
    out = to_sign(-sg);
    return true;
  }
  // exact zero (cospherical): the perturbation on fixed-width orientations when in range
  int r = 0;
  if (!perturbed_fixed3(p, r)) return false;
  if (perturbed) *perturbed = true;
  out = to_sign(r);
  return true;
}

}  // namespace

// ---- 3D
// ------------------------------------------------------------------------------------------

Sign orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  if (int sg = 0; fixed::orient3d(a, b, c, d, sg)) return to_sign(sg);
  const Point3* p[] = {&a, &b, &c, &d};
  return orientation("orient3d", p);
}

Sign insphere(const Point3& a, const Point3& b, const Point3& c, const Point3& d, const Point3& e) {
  const Point3* p[] = {&a, &b, &c, &d, &e};
  if (int sg = 0; fixed::sphere3(p, nullptr, sg)) return to_sign(-sg);
  return lifted_predicate("insphere", p, nullptr, false, nullptr);
}

Sign insphere_perturbed(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                        const Point3& e, bool* perturbed) {
  const Point3* p[] = {&a, &b, &c, &d, &e};
  if (Sign out; fixed_perturbed3(p, nullptr, perturbed, out)) return out;
  return lifted_predicate("insphere_perturbed", p, nullptr, true, perturbed);
}

Sign power_test3(const WeightedPoint3& a, const WeightedPoint3& b, const WeightedPoint3& c,
                 const WeightedPoint3& d, const WeightedPoint3& e) {
  const Point3* p[] = {&a.p, &b.p, &c.p, &d.p, &e.p};
  const double* w[] = {&a.w, &b.w, &c.w, &d.w, &e.w};
  if (int sg = 0; fixed::sphere3(p, w, sg)) return to_sign(-sg);
  return lifted_predicate("power_test3", p, w, false, nullptr);
}

Sign power_test3_perturbed(const WeightedPoint3& a, const WeightedPoint3& b,
                           const WeightedPoint3& c, const WeightedPoint3& d,
                           const WeightedPoint3& e, bool* perturbed) {
  const Point3* p[] = {&a.p, &b.p, &c.p, &d.p, &e.p};
  const double* w[] = {&a.w, &b.w, &c.w, &d.w, &e.w};
  if (Sign out; fixed_perturbed3(p, w, perturbed, out)) return out;
  return lifted_predicate("power_test3_perturbed", p, w, true, perturbed);
}

Sign orient2d_projected(const Point3& p, const Point3& q, const Point3& r, int i, int j) {
  const Point3* pts[] = {&p, &q, &r};
  Lifted L;
  Scale s;
  load(L, s, "coplanar_orient", pts, nullptr, 3);
  Z m[4];
  mpz_sub(m[0], L.x[1][i], L.x[0][i]);
  mpz_sub(m[1], L.x[1][j], L.x[0][j]);
  mpz_sub(m[2], L.x[2][i], L.x[0][i]);
  mpz_sub(m[3], L.x[2][j], L.x[0][j]);
  return to_sign(det_sign(m, 2));
}

// Projections tried in CGAL's order (xy, yz, xz): the first one in which the triangle is not
// degenerate is the same for every non-degenerate triangle of a given plane (it depends only on
// which components of the plane's normal vanish), hence the orientations are coherent.
constexpr int kProj2[3][2] = {{0, 1}, {1, 2}, {0, 2}};

Sign coplanar_orient(const Point3& p, const Point3& q, const Point3& r) {
  for (const auto& pr : kProj2) {
    const Sign o = orient2d_projected(p, q, r, pr[0], pr[1]);
    if (o != Sign::ZERO) return o;
  }
  return Sign::ZERO;
}

Sign coplanar_orient(const Point3& p, const Point3& q, const Point3& r, const Point3& s) {
  for (const auto& pr : kProj2) {
    const Sign o = orient2d_projected(p, q, r, pr[0], pr[1]);
    if (o != Sign::ZERO) return o * orient2d_projected(p, q, s, pr[0], pr[1]);
  }
  return Sign::ZERO;
}

Sign coplanar_side_of_bounded_circle(const Point3& p, const Point3& q, const Point3& r,
                                     const Point3& s) {
  const Point3* pts[] = {&p, &q, &r, &s};
  return flat_predicate("coplanar_side_of_bounded_circle", pts, nullptr, false, nullptr);
}

Sign coplanar_side_of_bounded_circle_perturbed(const Point3& p, const Point3& q, const Point3& r,
                                               const Point3& s, bool* perturbed) {
  const Point3* pts[] = {&p, &q, &r, &s};
  return flat_predicate("coplanar_side_of_bounded_circle_perturbed", pts, nullptr, true, perturbed);
}

Sign coplanar_power_test(const WeightedPoint3& p, const WeightedPoint3& q, const WeightedPoint3& r,
                         const WeightedPoint3& s) {
  const Point3* pts[] = {&p.p, &q.p, &r.p, &s.p};
  const double* w[] = {&p.w, &q.w, &r.w, &s.w};
  return flat_predicate("coplanar_power_test", pts, w, false, nullptr);
}

Sign coplanar_power_test_perturbed(const WeightedPoint3& p, const WeightedPoint3& q,
                                   const WeightedPoint3& r, const WeightedPoint3& s,
                                   bool* perturbed) {
  const Point3* pts[] = {&p.p, &q.p, &r.p, &s.p};
  const double* w[] = {&p.w, &q.w, &r.w, &s.w};
  return flat_predicate("coplanar_power_test_perturbed", pts, w, true, perturbed);
}

Sign compare_squared_distance(const Point3& p, const Point3& q, const Point3& r) {
  const Point3* pts[] = {&p, &q, &r};
  Lifted L;
  Scale s;
  load(L, s, "compare_squared_distance", pts, nullptr, 3);
  Z acc, t;
  for (int k = 0; k < 3; ++k) {
    mpz_sub(t, L.x[1][k], L.x[0][k]);
    mpz_addmul(acc, t, t);
    mpz_sub(t, L.x[2][k], L.x[0][k]);
    mpz_submul(acc, t, t);
  }
  return to_sign(sgn(acc));
}

Sign compare_power_distance(const Point3& p, const WeightedPoint3& q, const WeightedPoint3& r) {
  const Point3* pts[] = {&p, &q.p, &r.p};
  const double zero = 0;
  const double* w[] = {&zero, &q.w, &r.w};
  Lifted L;
  Scale s;
  load(L, s, "compare_power_distance", pts, w, 3);
  Z acc, t;
  for (int k = 0; k < 3; ++k) {
    mpz_sub(t, L.x[1][k], L.x[0][k]);
    mpz_addmul(acc, t, t);
    mpz_sub(t, L.x[2][k], L.x[0][k]);
    mpz_submul(acc, t, t);
  }
  // lift_i = |x_i|^2 - w_i: recover the scaled weights as |x_i|^2 - lift_i
  Z wq, wr;
  mpz_set_ui(wq, 0);
  for (int k = 0; k < 3; ++k) mpz_addmul(wq, L.x[1][k], L.x[1][k]);
  mpz_sub(wq, wq, L.lift[1]);
  mpz_set_ui(wr, 0);
  for (int k = 0; k < 3; ++k) mpz_addmul(wr, L.x[2][k], L.x[2][k]);
  mpz_sub(wr, wr, L.lift[2]);
  mpz_sub(acc, acc, wq);
  mpz_add(acc, acc, wr);
  return to_sign(sgn(acc));
}

Sign side_of_diametric_sphere(const Point3& p, const Point3& q, const Point3& r, const Point3& t) {
  // With u = q - p, v = r - p, w = u x v, the circumcentre of pqr is
  //   c = p + N / (2|w|^2),  N = |u|^2 (v x w) + |v|^2 (w x u),
  // and t' = t - p is inside the sphere of centre c through p iff |t' - (c-p)|^2 < |c-p|^2, i.e.
  //   |t'|^2 |w|^2 - t'.N < 0.  The side is sign(t'.N - |t'|^2 |w|^2).
  const Point3* pts[] = {&p, &q, &r, &t};
  Lifted L;
  Scale s;
  load(L, s, "side_of_diametric_sphere", pts, nullptr, 4);
  Z u[3], v[3], w[3], tp[3], vw[3], wu[3], uu, vv, ww, tt, tn, tmp;
  for (int k = 0; k < 3; ++k) {
    mpz_sub(u[k], L.x[1][k], L.x[0][k]);
    mpz_sub(v[k], L.x[2][k], L.x[0][k]);
    mpz_sub(tp[k], L.x[3][k], L.x[0][k]);
  }
  auto crossz = [&](Z* out, Z* a, Z* b) {
    for (int k = 0; k < 3; ++k) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      mpz_mul(out[k], a[i], b[j]);
      mpz_submul(out[k], a[j], b[i]);
    }
  };
  crossz(w, u, v);
  crossz(vw, v, w);
  crossz(wu, w, u);
  for (int k = 0; k < 3; ++k) {
    mpz_addmul(uu, u[k], u[k]);
    mpz_addmul(vv, v[k], v[k]);
    mpz_addmul(ww, w[k], w[k]);
    mpz_addmul(tt, tp[k], tp[k]);
  }
  for (int k = 0; k < 3; ++k) {
    mpz_mul(tmp, uu, vw[k]);
    mpz_addmul(tmp, vv, wu[k]);
    mpz_addmul(tn, tp[k], tmp);
  }
  mpz_submul(tn, tt, ww);
  return to_sign(sgn(tn));
}

// ---- 4D
// ------------------------------------------------------------------------------------------

Sign orient4d(const Point4& a, const Point4& b, const Point4& c, const Point4& d, const Point4& e) {
  const Point4* p[] = {&a, &b, &c, &d, &e};
  return orientation("orient4d", p);
}

Sign insphere4(const Point4& a, const Point4& b, const Point4& c, const Point4& d, const Point4& e,
               const Point4& f) {
  const Point4* p[] = {&a, &b, &c, &d, &e, &f};
  return lifted_predicate("insphere4", p, nullptr, false, nullptr);
}

Sign insphere4_perturbed(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                         const Point4& e, const Point4& f, bool* perturbed) {
  const Point4* p[] = {&a, &b, &c, &d, &e, &f};
  return lifted_predicate("insphere4_perturbed", p, nullptr, true, perturbed);
}

Sign power_test4(const WeightedPoint4& a, const WeightedPoint4& b, const WeightedPoint4& c,
                 const WeightedPoint4& d, const WeightedPoint4& e, const WeightedPoint4& f) {
  const Point4* p[] = {&a.p, &b.p, &c.p, &d.p, &e.p, &f.p};
  const double* w[] = {&a.w, &b.w, &c.w, &d.w, &e.w, &f.w};
  return lifted_predicate("power_test4", p, w, false, nullptr);
}

Sign power_test4_perturbed(const WeightedPoint4& a, const WeightedPoint4& b,
                           const WeightedPoint4& c, const WeightedPoint4& d,
                           const WeightedPoint4& e, const WeightedPoint4& f, bool* perturbed) {
  const Point4* p[] = {&a.p, &b.p, &c.p, &d.p, &e.p, &f.p};
  const double* w[] = {&a.w, &b.w, &c.w, &d.w, &e.w, &f.w};
  return lifted_predicate("power_test4_perturbed", p, w, true, perturbed);
}

Sign orient3d_projected(const Point4& p, const Point4& q, const Point4& r, const Point4& s,
                        int drop) {
  Point3 a[4];
  const Point4* in[] = {&p, &q, &r, &s};
  for (int i = 0; i < 4; ++i) {
    int c = 0;
    for (int k = 0; k < 4; ++k)
      if (k != drop) a[i][c++] = (*in[i])[k];
  }
  const Point3* pts[] = {&a[0], &a[1], &a[2], &a[3]};
  for (int i = 0; i < 4; ++i) check("cohyperplanar_orient", i, in[i]->c.data(), 4);
  return orientation("cohyperplanar_orient", pts);
}

// Same argument as kProj2: drop t, then z, then y, then x.
constexpr int kDrop3[4] = {3, 2, 1, 0};

Sign cohyperplanar_orient(const Point4& p, const Point4& q, const Point4& r, const Point4& s) {
  for (int drop : kDrop3) {
    const Sign o = orient3d_projected(p, q, r, s, drop);
    if (o != Sign::ZERO) return o;
  }
  return Sign::ZERO;
}

Sign cohyperplanar_side_of_bounded_sphere(const Point4& p, const Point4& q, const Point4& r,
                                          const Point4& s, const Point4& t) {
  const Point4* pts[] = {&p, &q, &r, &s, &t};
  return flat_predicate("cohyperplanar_side_of_bounded_sphere", pts, nullptr, false, nullptr);
}

Sign cohyperplanar_side_of_bounded_sphere_perturbed(const Point4& p, const Point4& q,
                                                    const Point4& r, const Point4& s,
                                                    const Point4& t, bool* perturbed) {
  const Point4* pts[] = {&p, &q, &r, &s, &t};
  return flat_predicate("cohyperplanar_side_of_bounded_sphere_perturbed", pts, nullptr, true,
                        perturbed);
}

Sign cohyperplanar_power_test(const WeightedPoint4& p, const WeightedPoint4& q,
                              const WeightedPoint4& r, const WeightedPoint4& s,
                              const WeightedPoint4& t) {
  const Point4* pts[] = {&p.p, &q.p, &r.p, &s.p, &t.p};
  const double* w[] = {&p.w, &q.w, &r.w, &s.w, &t.w};
  return flat_predicate("cohyperplanar_power_test", pts, w, false, nullptr);
}

Sign cohyperplanar_power_test_perturbed(const WeightedPoint4& p, const WeightedPoint4& q,
                                        const WeightedPoint4& r, const WeightedPoint4& s,
                                        const WeightedPoint4& t, bool* perturbed) {
  const Point4* pts[] = {&p.p, &q.p, &r.p, &s.p, &t.p};
  const double* w[] = {&p.w, &q.w, &r.w, &s.w, &t.w};
  return flat_predicate("cohyperplanar_power_test_perturbed", pts, w, true, perturbed);
}

}  // namespace tessera::kernel::exact
