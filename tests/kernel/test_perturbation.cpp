// SPDX-License-Identifier: MIT
// Symbolic perturbation (Devillers-Teillaud, lexicographic order): never ZERO on distinct points,
// alternating under permutations, equal to an explicit numeric perturbation eps^rank with a tiny
// dyadic eps, and coplanar / cohyperplanar versions consistent with the 3D / 4D ones.
#include <doctest/doctest.h>
#include <gmp.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "tessera/kernel/exact.h"
#include "tessera/kernel/predicates.h"
#include "../../kernel/src/exact_coplanar.h"

using namespace tessera;
using namespace tessera::kernel;

namespace {

int env_scale() {
  const char* s = std::getenv("TESSERA_TEST_SCALE");  // < 1 under sanitizers if wanted
  return s ? std::max(1, std::atoi(s)) : 4;
}

// ---- an independent reference: Det(eps) with eps = 2^-K as one big integer determinant ----------

struct Mpz {
  mpz_t v;
  Mpz() { mpz_init(v); }
  ~Mpz() { mpz_clear(v); }
};

// Plain cofactor (Laplace) expansion: slow, simple, independent of the library's Bareiss.
void det_rec(std::vector<Mpz>& m, int n, std::vector<int> rows, std::vector<int> cols, mpz_t out) {
  if (rows.size() == 1) {
    mpz_set(out, m[rows[0] * n + cols[0]].v);
    return;
  }
  mpz_set_ui(out, 0);
  Mpz sub, t;
  for (std::size_t j = 0; j < cols.size(); ++j) {
    std::vector<int> r(rows.begin() + 1, rows.end()), c = cols;
    c.erase(c.begin() + long(j));
    det_rec(m, n, r, c, sub.v);
    mpz_mul(t.v, sub.v, m[rows[0] * n + cols[j]].v);
    if (j % 2 == 0)
      mpz_add(out, out, t.v);
    else
      mpz_sub(out, out, t.v);
  }
}

/// -sign det [1, x_i, 2^(K N) l_i + 2^(K (N - rank_i))] for integer points (rank 1 =
/// lexicographically largest), i.e. the predicate with the lift of the rank-r point raised by
/// eps^r, eps = 2^-K.
template <class P>
int numeric_perturbed(const std::vector<P>& pts, const std::vector<double>& w,
                      const std::vector<bool>& perturbable, int K) {
  const int n = int(pts.size());
  const int d = n - 2;
  std::vector<int> rank(std::size_t(n), 0);
  std::vector<int> idx;
  for (int i = 0; i < n; ++i)
    if (perturbable[std::size_t(i)]) idx.push_back(i);
  std::sort(idx.begin(), idx.end(), [&](int a, int b) {
    return compare_lexicographic(pts[std::size_t(a)], pts[std::size_t(b)]) == Sign::POSITIVE;
  });
  for (std::size_t r = 0; r < idx.size(); ++r) rank[std::size_t(idx[r])] = int(r) + 1;
  std::vector<Mpz> m(std::size_t(n * n));
  for (int i = 0; i < n; ++i) {
    mpz_set_ui(m[std::size_t(i * n)].v, 1);
    double l = -w[std::size_t(i)];
    for (int k = 0; k < d; ++k) {
      const double c = pts[std::size_t(i)][std::size_t(k)];
      REQUIRE(c == double(long(c)));
      mpz_set_si(m[std::size_t(i * n + 1 + k)].v, long(c));
      l += c * c;
    }
    REQUIRE(l == double(long(l)));
    Mpz& L = m[std::size_t(i * n + n - 1)];
    mpz_set_si(L.v, long(l));
    mpz_mul_2exp(L.v, L.v, mp_bitcnt_t(K * n));
    if (rank[std::size_t(i)] > 0) {
      Mpz e;
      mpz_set_ui(e.v, 1);
      mpz_mul_2exp(e.v, e.v, mp_bitcnt_t(K * (n - rank[std::size_t(i)])));
      mpz_add(L.v, L.v, e.v);
    }
  }
  std::vector<int> all(static_cast<std::size_t>(n));
  std::iota(all.begin(), all.end(), 0);
  Mpz det;
  det_rec(m, n, all, all, det.v);
  return -mpz_sgn(det.v);
}

int parity(const std::vector<int>& perm) {
  int inv = 0;
  for (std::size_t i = 0; i < perm.size(); ++i)
    for (std::size_t j = i + 1; j < perm.size(); ++j) inv += perm[i] > perm[j];
  return inv % 2 ? -1 : 1;
}

std::vector<Point3> grid3(int n) {
  std::vector<Point3> g;
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z) g.push_back(Point3{double(x), double(y), double(z)});
  return g;
}

std::vector<Point4> grid4(int n) {
  std::vector<Point4> g;
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z)
        for (int t = 0; t < n; ++t)
          g.push_back(Point4{{double(x), double(y), double(z), double(t)}});
  return g;
}

/// k distinct random indices in [0, n).
std::vector<std::size_t> pick(std::mt19937_64& rng, std::size_t n, std::size_t k) {
  std::vector<std::size_t> r;
  while (r.size() < k) {
    const std::size_t i = rng() % n;
    if (std::find(r.begin(), r.end(), i) == r.end()) r.push_back(i);
  }
  return r;
}

Sign ins3(const std::vector<Point3>& p, const std::vector<double>& w, bool weighted) {
  if (!weighted) return insphere_perturbed(p[0], p[1], p[2], p[3], p[4]);
  return power_test3_perturbed({p[0], w[0]}, {p[1], w[1]}, {p[2], w[2]}, {p[3], w[3]},
                               {p[4], w[4]});
}
Sign ins4(const std::vector<Point4>& p, const std::vector<double>& w, bool weighted) {
  if (!weighted) return insphere4_perturbed(p[0], p[1], p[2], p[3], p[4], p[5]);
  return power_test4_perturbed({p[0], w[0]}, {p[1], w[1]}, {p[2], w[2]}, {p[3], w[3]}, {p[4], w[4]},
                               {p[5], w[5]});
}

}  // namespace

TEST_CASE("perturbation: 3D in-sphere and power tests on grids are never ZERO and alternate") {
  std::mt19937_64 rng(1);
  const auto g = grid3(3);  // 27 points: many cospherical and coplanar 5-sets
  const int trials = 150 * env_scale();
  int degenerate = 0;
  for (int weighted = 0; weighted < 2; ++weighted)
    for (int t = 0; t < trials; ++t) {
      const auto id = pick(rng, g.size(), 5);
      std::vector<Point3> p;
      std::vector<double> w;
      for (auto i : id) {
        p.push_back(g[i]);
        w.push_back(weighted ? double(rng() % 3) : 0.0);  // integer weights: degenerate too
      }
      if (orient3d(p[0], p[1], p[2], p[3]) == Sign::ZERO) continue;
      const Sign base = ins3(p, w, weighted);
      REQUIRE(base != Sign::ZERO);
      const Sign raw = weighted ? power_test3({p[0], w[0]}, {p[1], w[1]}, {p[2], w[2]},
                                              {p[3], w[3]}, {p[4], w[4]})
                                : insphere(p[0], p[1], p[2], p[3], p[4]);
      if (raw != Sign::ZERO)
        CHECK(raw == base);
      else
        ++degenerate;
      // reference: explicit perturbation eps^rank with eps = 2^-40; and the GMP stage directly
      // (small-integer input is otherwise decided in double, predicates.cpp)
      CHECK(numeric_perturbed(p, w, std::vector<bool>(5, true), 40) == int(base));
      CHECK((weighted ? exact::power_test3_perturbed({p[0], w[0]}, {p[1], w[1]}, {p[2], w[2]},
                                                     {p[3], w[3]}, {p[4], w[4]})
                      : exact::insphere_perturbed(p[0], p[1], p[2], p[3], p[4])) == base);
      // all 120 permutations: sign(perm) * answer is constant whenever the first four are a cell
      std::vector<int> perm{0, 1, 2, 3, 4};
      do {
        std::vector<Point3> q;
        std::vector<double> qw;
        for (int i : perm) {
          q.push_back(p[std::size_t(i)]);
          qw.push_back(w[std::size_t(i)]);
        }
        if (orient3d(q[0], q[1], q[2], q[3]) == Sign::ZERO) continue;
        const Sign s = ins3(q, qw, weighted);
        CHECK(int(s) * parity(perm) == int(base));
      } while (std::next_permutation(perm.begin(), perm.end()));
    }
  CHECK(degenerate > 10);  // the grid really exercised the perturbation
}

TEST_CASE("perturbation: 4D in-sphere and power tests on grids are never ZERO and alternate") {
  std::mt19937_64 rng(2);
  const auto g = grid4(2);  // 16 vertices of the 4-cube: all on one 3-sphere
  const int trials = 40 * env_scale();
  int degenerate = 0;
  for (int weighted = 0; weighted < 2; ++weighted)
    for (int t = 0; t < trials; ++t) {
      const auto id = pick(rng, g.size(), 6);
      std::vector<Point4> p;
      std::vector<double> w;
      for (auto i : id) {
        p.push_back(g[i]);
        w.push_back(weighted ? double(rng() % 2) : 0.0);
      }
      if (orient4d(p[0], p[1], p[2], p[3], p[4]) == Sign::ZERO) continue;
      const Sign base = ins4(p, w, weighted);
      REQUIRE(base != Sign::ZERO);
      const Sign raw = weighted ? power_test4({p[0], w[0]}, {p[1], w[1]}, {p[2], w[2]},
                                              {p[3], w[3]}, {p[4], w[4]}, {p[5], w[5]})
                                : insphere4(p[0], p[1], p[2], p[3], p[4], p[5]);
      if (raw != Sign::ZERO)
        CHECK(raw == base);
      else
        ++degenerate;
      CHECK(numeric_perturbed(p, w, std::vector<bool>(6, true), 40) == int(base));
      CHECK((weighted ? exact::power_test4_perturbed({p[0], w[0]}, {p[1], w[1]}, {p[2], w[2]},
                                                     {p[3], w[3]}, {p[4], w[4]}, {p[5], w[5]})
                      : exact::insphere4_perturbed(p[0], p[1], p[2], p[3], p[4], p[5])) == base);
      // every transposition flips the sign (when the permuted simplex is non-degenerate)
      for (int i = 0; i < 6; ++i)
        for (int j = i + 1; j < 6; ++j) {
          auto q = p;
          auto qw = w;
          std::swap(q[std::size_t(i)], q[std::size_t(j)]);
          std::swap(qw[std::size_t(i)], qw[std::size_t(j)]);
          if (orient4d(q[0], q[1], q[2], q[3], q[4]) == Sign::ZERO) continue;
          CHECK(ins4(q, qw, weighted) == -base);
        }
    }
  CHECK(degenerate > 10);
}

TEST_CASE(
    "perturbation: coplanar tests are total and match 3D with a lexicographically "
    "smallest apex") {
  std::mt19937_64 rng(3);
  // planes with different normals: generic, vertical (xy projection degenerate), axis-parallel
  const std::array<std::array<int, 3>, 3> planes{{{1, 1, 1}, {1, -1, 0}, {0, 0, 1}}};
  // Never fewer trials than the default scale: the degenerate-case count below needs them
  // (TESSERA_TEST_SCALE=0.1 under ASan gave 2 degenerate cases and failed the count).
  const int trials = 100 * std::max(4, env_scale());
  for (const auto& n : planes) {
    // integer points of the plane n.x = 0 in a small box
    std::vector<Point3> pl;
    for (int x = -2; x <= 2; ++x)
      for (int y = -2; y <= 2; ++y)
        for (int z = -2; z <= 2; ++z)
          if (n[0] * x + n[1] * y + n[2] * z == 0)
            pl.push_back(Point3{double(x), double(y), double(z)});
    int degenerate = 0;
    for (int weighted = 0; weighted < 2; ++weighted)
      for (int t = 0; t < trials; ++t) {
        const auto id = pick(rng, pl.size(), 4);
        const Point3 &a = pl[id[0]], &b = pl[id[1]], &c = pl[id[2]], &p = pl[id[3]];
        if (coplanar_orient(a, b, c) == Sign::ZERO) continue;
        WeightedPoint3 wa{a, weighted ? double(rng() % 3) : 0.0},
            wb{b, weighted ? double(rng() % 3) : 0.0}, wc{c, weighted ? double(rng() % 3) : 0.0},
            wq{p, weighted ? double(rng() % 3) : 0.0};
        const Sign s = weighted ? coplanar_power_test_perturbed(wa, wb, wc, wq)
                                : coplanar_side_of_bounded_circle_perturbed(a, b, c, p);
        REQUIRE(s != Sign::ZERO);
        const Sign raw = weighted ? coplanar_power_test(wa, wb, wc, wq)
                                  : coplanar_side_of_bounded_circle(a, b, c, p);
        if (raw != Sign::ZERO)
          CHECK(raw == s);
        else
          ++degenerate;
        // bounded side: independent of the order of a, b, c
        const Sign s2 = weighted ? coplanar_power_test_perturbed(wb, wa, wc, wq)
                                 : coplanar_side_of_bounded_circle_perturbed(b, a, c, p);
        const Sign s3 = weighted ? coplanar_power_test_perturbed(wc, wb, wa, wq)
                                 : coplanar_side_of_bounded_circle_perturbed(c, b, a, p);
        CHECK(s2 == s);
        CHECK(s3 == s);
        // an apex off the plane, lexicographically smaller than a, b, c, p, on either side
        for (double side : {1.0, -1.0}) {
          const Point3 dd{-10, 3 * side, 7 * side};
          const Sign od = orient3d(a, b, c, dd);
          if (od == Sign::ZERO) continue;
          const Sign s3d = weighted ? power_test3_perturbed(wa, wb, wc, {dd, 5.0}, wq)
                                    : insphere_perturbed(a, b, c, dd, p);
          CHECK(s3d * od == s);
        }
      }
    CHECK(degenerate > 5);
  }
}

TEST_CASE(
    "perturbation: cohyperplanar tests are total and match 4D with a lexicographically "
    "smallest apex") {
  std::mt19937_64 rng(4);
  const std::array<std::array<int, 4>, 3> flats{{{1, 1, 1, 1}, {1, -1, 0, 0}, {0, 0, 0, 1}}};
  const int trials = 60 * env_scale();
  for (const auto& n : flats) {
    std::vector<Point4> fl;
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z)
          for (int t = -1; t <= 1; ++t)
            if (n[0] * x + n[1] * y + n[2] * z + n[3] * t == 0)
              fl.push_back(Point4{{double(x), double(y), double(z), double(t)}});
    int degenerate = 0;
    for (int weighted = 0; weighted < 2; ++weighted)
      for (int t = 0; t < trials; ++t) {
        const auto id = pick(rng, fl.size(), 5);
        const Point4 &a = fl[id[0]], &b = fl[id[1]], &c = fl[id[2]], &d = fl[id[3]], &p = fl[id[4]];
        if (cohyperplanar_orient(a, b, c, d) == Sign::ZERO) continue;
        auto wt = [&] { return weighted ? double(rng() % 2) : 0.0; };
        WeightedPoint4 wa{a, wt()}, wb{b, wt()}, wc{c, wt()}, wd{d, wt()}, wq{p, wt()};
        const Sign s = weighted ? cohyperplanar_power_test_perturbed(wa, wb, wc, wd, wq)
                                : cohyperplanar_side_of_bounded_sphere_perturbed(a, b, c, d, p);
        REQUIRE(s != Sign::ZERO);
        const Sign raw = weighted ? cohyperplanar_power_test(wa, wb, wc, wd, wq)
                                  : cohyperplanar_side_of_bounded_sphere(a, b, c, d, p);
        if (raw != Sign::ZERO)
          CHECK(raw == s);
        else
          ++degenerate;
        const Sign s2 = weighted ? cohyperplanar_power_test_perturbed(wb, wa, wc, wd, wq)
                                 : cohyperplanar_side_of_bounded_sphere_perturbed(b, a, c, d, p);
        CHECK(s2 == s);
        for (double side : {1.0, -1.0}) {
          const Point4 e{{-10, 3 * side, 7 * side, 2 * side}};
          const Sign oe = orient4d(a, b, c, d, e);
          if (oe == Sign::ZERO) continue;
          const Sign s4 = weighted ? power_test4_perturbed(wa, wb, wc, wd, {e, 7.0}, wq)
                                   : insphere4_perturbed(a, b, c, d, e, p);
          CHECK(s4 * oe == s);
        }
      }
    CHECK(degenerate > 5);
  }
}

// The small-integer stage of the coplanar tests (kernel/src/exact_coplanar.cpp: closed forms in
// 64/128-bit integers) against the GMP stage (exact::, which never takes it): same sign and same
// perturbation flag on every input it accepts, and it must accept the grid-like cases.
TEST_CASE("perturbation: small-integer coplanar tests equal the GMP stage") {
  std::mt19937_64 rng(11);
  // lattice planes p0 + a u + b v: axis-parallel, diagonal, generic and steep ones
  const std::array<std::array<int, 6>, 6> planes{{{1, 0, 0, 0, 1, 0},
                                                  {0, 1, 0, 0, 0, 1},
                                                  {1, 1, 0, 0, 0, 1},
                                                  {1, -1, 0, 1, 1, 1},
                                                  {1, 2, 3, -2, 0, 1},
                                                  {3, 0, -1, 1, 5, 2}}};
  const int trials = 25000 * env_scale();  // >= 1e5 cases at the default scale
  // span of the lattice coefficients: tiny boxes (cocircular almost always), medium, and near
  // the stage's bound 2^19 (with u, v of norm <= 5 the differences reach ~2^20: some calls fall
  // back, which must give the GMP answer through kernel:: too)
  // (duplicate points occur in the tiny boxes: a violated precondition, still the GMP answer)
  const std::array<std::int64_t, 8> spans{{1, 1, 1, 2, 2, 6, 1000, std::int64_t(1) << 17}};
  long accepted = 0, perturbed_cases = 0, weighted_cases = 0, off_plane = 0;
  for (int t = 0; t < trials; ++t) {
    const auto& pl = planes[std::size_t(t) % planes.size()];
    const std::int64_t span = spans[std::size_t(rng() % spans.size())];
    auto coef = [&] { return std::int64_t(rng() % std::uint64_t(2 * span + 1)) - span; };
    const double base[3] = {double(std::int64_t(rng() % 2001) - 1000),
                            double(std::int64_t(rng() % 2001) - 1000),
                            double(std::int64_t(rng() % 2001) - 1000)};
    Point3 x[4];
    for (auto& pt : x) {
      const std::int64_t a = coef(), b = coef();
      pt = Point3{base[0] + double(a * pl[0] + b * pl[3]), base[1] + double(a * pl[1] + b * pl[4]),
                  base[2] + double(a * pl[2] + b * pl[5])};
    }
    if (rng() % 16 == 0) x[3].z += 1;  // s off the plane (unless the plane contains z)
    const bool weighted = rng() % 2 != 0;
    double w[4] = {0, 0, 0, 0};
    if (weighted) {
      ++weighted_cases;
      const std::uint64_t wr = rng() % 4 == 0 ? (std::uint64_t(1) << 38) : 2;  // up to B^2
      for (double& wi : w) wi = double(rng() % wr);
    }
    if (rng() % 4 == 0) {  // dyadic, non-integer: the stage scales by 2^3 (weights by 2^6)
      for (auto& pt : x) pt = Point3{std::ldexp(pt.x, -3), std::ldexp(pt.y, -3), std::ldexp(pt.z, -3)};
      for (double& wi : w) wi = std::ldexp(wi, -6);
    }
    const Point3 &p = x[0], &q = x[1], &r = x[2], &s = x[3];
    const WeightedPoint3 wp{p, w[0]}, wq{q, w[1]}, wr{r, w[2]}, ws{s, w[3]};
    for (int perturb = 0; perturb < 2; ++perturb) {
      Sign fast = Sign::ZERO;
      bool used = false;
      const bool ok =
          exact::small::coplanar_circle(p, q, r, s, weighted ? w : nullptr, perturb != 0, fast, used);
      bool gmp_used = false;
      Sign gmp;
      if (weighted)
        gmp = perturb ? exact::coplanar_power_test_perturbed(wp, wq, wr, ws, &gmp_used)
                      : exact::coplanar_power_test(wp, wq, wr, ws);
      else
        gmp = perturb ? exact::coplanar_side_of_bounded_circle_perturbed(p, q, r, s, &gmp_used)
                      : exact::coplanar_side_of_bounded_circle(p, q, r, s);
      // the public predicates (filter, then this stage or GMP) agree as well
      const Sign pub = weighted ? (perturb ? coplanar_power_test_perturbed(wp, wq, wr, ws)
                                           : coplanar_power_test(wp, wq, wr, ws))
                                : (perturb ? coplanar_side_of_bounded_circle_perturbed(p, q, r, s)
                                           : coplanar_side_of_bounded_circle(p, q, r, s));
      // off the plane the answer is unspecified: the stage must leave it to GMP
      if (orient3d(p, q, r, s) != Sign::ZERO && coplanar_orient(p, q, r) != Sign::ZERO) {
        CHECK_FALSE(ok);
        ++off_plane;
      }
      if (!ok) continue;
      ++accepted;
      REQUIRE(fast == gmp);
      REQUIRE(used == gmp_used);
      if (perturb && used) ++perturbed_cases;
      if (perturb) CHECK(pub == gmp);
    }
  }
  const long total = 2L * trials;
  MESSAGE("accepted ", accepted, " of ", total, ", perturbed ", perturbed_cases);
  CHECK(accepted > total / 2);
  CHECK(perturbed_cases > trials / 20);
  CHECK(weighted_cases > trials / 4);
  CHECK(off_plane > 0);
}

TEST_CASE("perturbation: small-integer coplanar stage limits") {
  // collinear: ZERO as the GMP stage; the bound 2^19 accepted, 2^19 + 1 refused; non-integers and
  // non-finite values refused (the GMP stage then throws or decides).
  const Point3 o{0, 0, 0}, a{1, 0, 0}, b{2, 0, 0}, c{0, 1, 0};
  Sign out = Sign::POSITIVE;
  bool used = true;
  REQUIRE(exact::small::coplanar_circle(o, a, b, c, nullptr, true, out, used));
  CHECK(out == Sign::ZERO);
  CHECK(out == exact::coplanar_side_of_bounded_circle_perturbed(o, a, b, c));
  CHECK_FALSE(used);
  const double B = exact::small::kFlatBound;
  const Point3 e1{B, 0, 0}, e2{0, B, 0}, s{B, B, 0}, far{B + 1, 0, 0}, half{0.5, 0, 0};
  REQUIRE(exact::small::coplanar_circle(o, e1, e2, s, nullptr, true, out, used));
  CHECK(out == exact::coplanar_side_of_bounded_circle_perturbed(o, e1, e2, s));
  CHECK(used);
  CHECK_FALSE(exact::small::coplanar_circle(o, far, e2, s, nullptr, true, out, used));
  // (0.5, 0, 0) scales to (1, 0, 0) but e2, s then reach 2^20: refused
  CHECK_FALSE(exact::small::coplanar_circle(o, half, e2, s, nullptr, true, out, used));
  // dyadic points (a grid of spacing 1/2, cocircular): scaled by 2, accepted
  const Point3 h1{0.5, 0, 0}, h2{0, 0.5, 0}, h3{0.5, 0.5, 0};
  REQUIRE(exact::small::coplanar_circle(o, h1, h2, h3, nullptr, true, out, used));
  CHECK(used);
  CHECK(out == exact::coplanar_side_of_bounded_circle_perturbed(o, h1, h2, h3));
  const double wq[4] = {0.25, 0, 0.5, 0};  // weights scale by 4: integers
  REQUIRE(exact::small::coplanar_circle(o, h1, h2, h3, wq, true, out, used));
  CHECK(out == exact::coplanar_power_test_perturbed({o, 0.25}, {h1, 0}, {h2, 0.5}, {h3, 0}));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(exact::small::coplanar_circle(o, Point3{nan, 0, 0}, e2, s, nullptr, true, out, used));
  const double wbig[4] = {0, B * B + 1, 0, 0}, wok[4] = {0, B * B, 0, 0};
  CHECK_FALSE(exact::small::coplanar_circle(o, e1, e2, s, wbig, true, out, used));
  REQUIRE(exact::small::coplanar_circle(o, e1, e2, s, wok, true, out, used));
  CHECK(out == exact::coplanar_power_test_perturbed({o, 0}, {e1, B * B}, {e2, 0}, {s, 0}));
}

// exact.cpp decides the perturbation of a cospherical 3D in-sphere / power test with fixed-width
// orientations (exact_fixed.cpp) after the fixed-width determinant found the zero. Dyadic,
// non-integer grid points (2n + 1) 2^-4 take that path (no small-integer stage applies); their
// answer must be that of the integer points 2n + 1 (same order, same signs: positive scale),
// decided by predicates.cpp's small-integer stage, and of the explicit numeric perturbation.
TEST_CASE("perturbation: fixed-width perturbation on dyadic grids equals the integer answer") {
  std::mt19937_64 rng(23);
  const int trials = 25000 * env_scale();  // >= 1e5 cases at the default scale
  int perturbed_cases = 0;
  for (int t = 0; t < trials; ++t) {
    const bool weighted = t % 2 != 0;
    std::vector<Point3> q(5), p(5);
    std::vector<double> qw(5, 0.0), pw(5, 0.0);
    for (int i = 0; i < 5; ++i) {
      for (int k = 0; k < 3; ++k) {
        const double v = double(2 * std::int64_t(rng() % 3) + 1);  // 3x3x3 grid of odd integers
        q[std::size_t(i)][std::size_t(k)] = v;
        p[std::size_t(i)][std::size_t(k)] = std::ldexp(v, -4);
      }
      if (weighted) {
        qw[std::size_t(i)] = double(4 * (rng() % 2));  // integer weights, degenerate too
        pw[std::size_t(i)] = std::ldexp(qw[std::size_t(i)], -8);
      }
    }
    if (orient3d(q[0], q[1], q[2], q[3]) == Sign::ZERO) continue;
    bool distinct = true;
    for (int i = 0; i < 5; ++i)
      for (int j = i + 1; j < 5; ++j) distinct &= !(q[std::size_t(i)] == q[std::size_t(j)]);
    if (!distinct) continue;
    bool used = false;
    const Sign fast =
        weighted ? exact::power_test3_perturbed({p[0], pw[0]}, {p[1], pw[1]}, {p[2], pw[2]},
                                                {p[3], pw[3]}, {p[4], pw[4]}, &used)
                 : exact::insphere_perturbed(p[0], p[1], p[2], p[3], p[4], &used);
    const Sign ref = ins3(q, qw, weighted);  // predicates.cpp's small-integer stage
    REQUIRE(fast == ref);
    CHECK(ins3(p, pw, weighted) == ref);  // the public predicate on the dyadic points
    if (used) {
      ++perturbed_cases;
      if (perturbed_cases % 50 == 0)
        CHECK(numeric_perturbed(q, qw, std::vector<bool>(5, true), 40) == int(ref));
    }
  }
  MESSAGE("perturbed ", perturbed_cases, " of ", trials);
  CHECK(perturbed_cases > trials / 20);
}
