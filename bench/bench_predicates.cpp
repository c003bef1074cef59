// SPDX-License-Identifier: MIT
// tessera-bench predicates: ns/call of our exact predicates against the naive double determinant
// (no filter, not exact) and CGAL's filtered predicates (Epick; Epick_d<Dimension_tag<4>> in 4D)
// on the same random input, plus the exact-fallback rate on random and near-degenerate input.
//
// Flags: --calls N (default 1e7 per predicate and method), --repeat R (default 3; the median is
// reported), --degenerate-calls M (default 1e5), --json FILE.
#include <CGAL/Epick_d.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "tessera/kernel/predicate_stats.h"
#include "tessera/kernel/predicates.h"

namespace {

using tessera::Point3;
using tessera::Point4;
using tessera::Sign;
using tessera::WeightedPoint3;
using tessera::WeightedPoint4;
namespace tk = tessera::kernel;

using K3 = CGAL::Exact_predicates_inexact_constructions_kernel;
using K4 = CGAL::Epick_d<CGAL::Dimension_tag<4>>;

constexpr std::size_t kPool = 1 << 16;  // points per pool (fits in L2)
constexpr std::size_t kMask = kPool - 1;
constexpr std::size_t kStride = 7;  // call i reads points (7i + k) & mask, k = 0..5

// ---- naive double determinants (no filter, no exactness): the speed floor -----------------------

inline int naive_orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const double bax = b.x - a.x, bay = b.y - a.y, baz = b.z - a.z;
  const double cax = c.x - a.x, cay = c.y - a.y, caz = c.z - a.z;
  const double dax = d.x - a.x, day = d.y - a.y, daz = d.z - a.z;
  const double det = (bax * (cay * daz - caz * day) - cax * (bay * daz - baz * day)) +
                     dax * (bay * caz - baz * cay);
  return (det > 0) - (det < 0);
}

inline int naive_sphere3(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                         const Point3& e, const double* w) {
  const double ax = a.x - e.x, ay = a.y - e.y, az = a.z - e.z;
  const double bx = b.x - e.x, by = b.y - e.y, bz = b.z - e.z;
  const double cx = c.x - e.x, cy = c.y - e.y, cz = c.z - e.z;
  const double dx = d.x - e.x, dy = d.y - e.y, dz = d.z - e.z;
  double al = (ax * ax + ay * ay) + az * az, bl = (bx * bx + by * by) + bz * bz;
  double cl = (cx * cx + cy * cy) + cz * cz, dl = (dx * dx + dy * dy) + dz * dz;
  if (w) al -= w[0] - w[4], bl -= w[1] - w[4], cl -= w[2] - w[4], dl -= w[3] - w[4];
  const double det =
      tk::filter::impl::sphere3_det(ax, ay, az, al, bx, by, bz, bl, cx, cy, cz, cl, dx, dy, dz, dl);
  return (det < 0) - (det > 0);
}

inline int naive_orient4d(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                          const Point4& e) {
  double r[4][4];
  const Point4* p[4] = {&b, &c, &d, &e};
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) r[i][k] = (*p[i])[k] - a[k];
  const double det = tk::filter::impl::det4(r);
  return (det > 0) - (det < 0);
}

inline int naive_sphere4(const Point4* const* p, const Point4& f, const double* w) {
  double r[5][4], l[5];
  for (int i = 0; i < 5; ++i) {
    for (int k = 0; k < 4; ++k) r[i][k] = (*p[i])[k] - f[k];
    l[i] = ((r[i][0] * r[i][0] + r[i][1] * r[i][1]) + r[i][2] * r[i][2]) + r[i][3] * r[i][3];
    if (w) l[i] -= w[i] - w[5];
  }
  const double det = tk::filter::impl::det5_lift(r, l);
  return (det > 0) - (det < 0);
}

// ---- timing ----

struct Timing {
  double ns = 0;
  long long checksum = 0;
};

/// CPU time of the calling thread in ns: the machine may be shared, wall time would count the
/// time this process spends descheduled.
double thread_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e9 + double(t.tv_nsec);
}

template <class F>
Timing time_loop(std::size_t calls, int repeat, F&& body) {
  std::vector<double> t;
  long long acc = 0;
  for (int r = 0; r < repeat; ++r) {
    const double t0 = thread_cpu_ns();
    long long s = 0;
    for (std::size_t i = 0; i < calls; ++i) s += body((i * kStride) & kMask);
    const double t1 = thread_cpu_ns();
    t.push_back((t1 - t0) / double(calls));
    acc = s;
  }
  std::sort(t.begin(), t.end());
  return {t[t.size() / 2], acc};
}

struct Row {
  std::string name;
  Timing naive, ours, cgal;
  bool has_cgal = true;
  std::string cgal_name;
  double fallback_random = 0;      // filter failures / calls on random input
  double exact_random = 0;         // exact evaluations / calls on random input
  double fallback_degenerate = 0;  // on near-degenerate input
  std::string degenerate_kind;
  long long mismatches = 0;  // ours vs CGAL sign disagreements on the random input
};

double rate(tk::PredicateId id, double what(const tk::PredicateCounters&)) {
  const auto s = tk::predicate_stats(id);
  return s.calls ? what(s) / double(s.calls) : 0.0;
}
double ff_of(const tk::PredicateCounters& s) { return double(s.filter_failures); }
double ex_of(const tk::PredicateCounters& s) { return double(s.exact); }

}  // namespace

int bench_predicates(int argc, char** argv) {
  std::size_t calls = 10000000, degenerate_calls = 100000;
  int repeat = 3;
  std::string json_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument("missing value after " + a);
      return argv[++i];
    };
    if (a == "--calls")
      calls = std::size_t(std::stod(next()));
    else if (a == "--repeat")
      repeat = std::max(1, std::stoi(next()));
    else if (a == "--degenerate-calls")
      degenerate_calls = std::size_t(std::stod(next()));
    else if (a == "--json")
      json_path = next();
    else if (a == "--help" || a == "-h") {
      std::printf(
          "tessera-bench predicates [--calls N] [--repeat R] [--degenerate-calls M] [--json "
          "FILE]\n");
      return 0;
    } else {
      std::fprintf(stderr, "tessera-bench predicates: unknown flag '%s'\n", a.c_str());
      return 2;
    }
  }

  // ---- input: random points in [-1, 1]^d, weights in [0, 0.01) ----
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> u(-1, 1), uw(0, 0.01);
  const std::size_t n = kPool + 8;
  std::vector<Point3> p3(n);
  std::vector<WeightedPoint3> w3(n);
  std::vector<Point4> p4(n);
  std::vector<WeightedPoint4> w4(n);
  for (std::size_t i = 0; i < n; ++i) {
    p3[i] = {u(rng), u(rng), u(rng)};
    w3[i] = {p3[i], uw(rng)};
    p4[i] = Point4{{u(rng), u(rng), u(rng), u(rng)}};
    w4[i] = {p4[i], uw(rng)};
  }
  std::vector<K3::Point_3> c3(n);
  std::vector<K3::Weighted_point_3> cw3(n);
  std::vector<K4::Point_d> c4;
  std::vector<K4::Weighted_point_d> cw4;
  for (std::size_t i = 0; i < n; ++i) {
    c3[i] = K3::Point_3(p3[i].x, p3[i].y, p3[i].z);
    cw3[i] = K3::Weighted_point_3(c3[i], w3[i].w);
    c4.emplace_back(p4[i][0], p4[i][1], p4[i][2], p4[i][3]);
    cw4.emplace_back(c4.back(), w4[i].w);
  }
  // near-degenerate input: integer grid (exact zeros) and points rounded onto a sphere
  std::vector<Point3> g3, s3;
  std::vector<Point4> g4, s4;
  {
    std::uniform_int_distribution<int> gi(0, 4);
    std::normal_distribution<double> nd(0, 1);
    for (std::size_t i = 0; i < n; ++i) {
      g3.push_back({double(gi(rng)), double(gi(rng)), double(gi(rng))});
      g4.push_back(Point4{{double(gi(rng)), double(gi(rng)), double(gi(rng)), double(gi(rng))}});
      Point3 d{nd(rng), nd(rng), nd(rng)};
      s3.push_back((1 / tessera::norm(d)) * d);
      Point4 e{{nd(rng), nd(rng), nd(rng), nd(rng)}};
      double l = 0;
      for (double c : e.c) l += c * c;
      for (double& c : e.c) c /= std::sqrt(l);
      s4.push_back(e);
    }
  }

  const K3 k3;
  const auto cg_orient3 = k3.orientation_3_object();
  const auto cg_sphere3 = k3.side_of_oriented_sphere_3_object();
  const auto cg_power3 = k3.power_side_of_oriented_power_sphere_3_object();
  const K4 k4;
  const auto cg_orient4 = k4.orientation_d_object();
  const auto cg_sphere4 = k4.side_of_oriented_sphere_d_object();
  const auto cg_power4 = k4.power_side_of_power_sphere_d_object();

  std::vector<Row> rows;
  auto degenerate_rate = [&](tk::PredicateId id, auto&& call) {
    tk::reset_predicate_stats();
    long long s = 0;
    for (std::size_t i = 0; i < degenerate_calls; ++i) s += call((i * kStride) & kMask);
    (void)s;
    return rate(id, ff_of);
  };

  // orient3d
  {
    Row r;
    r.name = "orient3d";
    r.cgal_name = "Epick Orientation_3";
    const Point3* P = p3.data();
    r.naive = time_loop(calls, repeat, [&](std::size_t j) {
      return naive_orient3d(P[j], P[j + 1], P[j + 2], P[j + 3]);
    });
    tk::reset_predicate_stats();
    r.ours = time_loop(calls, repeat, [&](std::size_t j) {
      return int(tk::orient3d(P[j], P[j + 1], P[j + 2], P[j + 3]));
    });
    r.fallback_random = rate(tk::PredicateId::orient3d, ff_of);
    r.exact_random = rate(tk::PredicateId::orient3d, ex_of);
    const K3::Point_3* C = c3.data();
    r.cgal = time_loop(calls, repeat, [&](std::size_t j) {
      return int(cg_orient3(C[j], C[j + 1], C[j + 2], C[j + 3]));
    });
    const Point3* G = g3.data();
    r.degenerate_kind = "integer grid {0..4}^3";
    r.fallback_degenerate = degenerate_rate(tk::PredicateId::orient3d, [&](std::size_t j) {
      return int(tk::orient3d(G[j], G[j + 1], G[j + 2], G[j + 3]));
    });
    for (std::size_t j = 0; j < kPool; ++j)
      r.mismatches += int(tk::orient3d(P[j], P[j + 1], P[j + 2], P[j + 3])) !=
                      int(cg_orient3(C[j], C[j + 1], C[j + 2], C[j + 3]));
    rows.push_back(r);
  }
  // insphere
  {
    Row r;
    r.name = "insphere";
    r.cgal_name = "Epick Side_of_oriented_sphere_3";
    const Point3* P = p3.data();
    r.naive = time_loop(calls, repeat, [&](std::size_t j) {
      return naive_sphere3(P[j], P[j + 1], P[j + 2], P[j + 3], P[j + 4], nullptr);
    });
    tk::reset_predicate_stats();
    r.ours = time_loop(calls, repeat, [&](std::size_t j) {
      return int(tk::insphere(P[j], P[j + 1], P[j + 2], P[j + 3], P[j + 4]));
    });
    r.fallback_random = rate(tk::PredicateId::insphere, ff_of);
    r.exact_random = rate(tk::PredicateId::insphere, ex_of);
    const K3::Point_3* C = c3.data();
    r.cgal = time_loop(calls, repeat, [&](std::size_t j) {
      return int(cg_sphere3(C[j], C[j + 1], C[j + 2], C[j + 3], C[j + 4]));
    });
    const Point3* S = s3.data();
    r.degenerate_kind = "points rounded onto the unit sphere";
    r.fallback_degenerate = degenerate_rate(tk::PredicateId::insphere, [&](std::size_t j) {
      return int(tk::insphere(S[j], S[j + 1], S[j + 2], S[j + 3], S[j + 4]));
    });
    for (std::size_t j = 0; j < kPool; ++j)
      r.mismatches += int(tk::insphere(P[j], P[j + 1], P[j + 2], P[j + 3], P[j + 4])) !=
                      int(cg_sphere3(C[j], C[j + 1], C[j + 2], C[j + 3], C[j + 4]));
    rows.push_back(r);
  }
  // power_test3
  {
    Row r;
    r.name = "power_test3";
    r.cgal_name = "Epick Power_side_of_oriented_power_sphere_3";
    const WeightedPoint3* W = w3.data();
    r.naive = time_loop(calls, repeat, [&](std::size_t j) {
      const double w[5] = {W[j].w, W[j + 1].w, W[j + 2].w, W[j + 3].w, W[j + 4].w};
      return naive_sphere3(W[j].p, W[j + 1].p, W[j + 2].p, W[j + 3].p, W[j + 4].p, w);
    });
    tk::reset_predicate_stats();
    r.ours = time_loop(calls, repeat, [&](std::size_t j) {
      return int(tk::power_test3(W[j], W[j + 1], W[j + 2], W[j + 3], W[j + 4]));
    });
    r.fallback_random = rate(tk::PredicateId::power_test3, ff_of);
    r.exact_random = rate(tk::PredicateId::power_test3, ex_of);
    const K3::Weighted_point_3* C = cw3.data();
    r.cgal = time_loop(calls, repeat, [&](std::size_t j) {
      return int(cg_power3(C[j], C[j + 1], C[j + 2], C[j + 3], C[j + 4]));
    });
    const Point3* S = s3.data();
    r.degenerate_kind = "points rounded onto the unit sphere, equal weights";
    r.fallback_degenerate = degenerate_rate(tk::PredicateId::power_test3, [&](std::size_t j) {
      return int(tk::power_test3({S[j], 0.25}, {S[j + 1], 0.25}, {S[j + 2], 0.25}, {S[j + 3], 0.25},
                                 {S[j + 4], 0.25}));
    });
    for (std::size_t j = 0; j < kPool; ++j)
      r.mismatches += int(tk::power_test3(W[j], W[j + 1], W[j + 2], W[j + 3], W[j + 4])) !=
                      int(cg_power3(C[j], C[j + 1], C[j + 2], C[j + 3], C[j + 4]));
    rows.push_back(r);
  }
  // orient4d
  {
    Row r;
    r.name = "orient4d";
    r.cgal_name = "Epick_d<4> Orientation_d";
    const Point4* P = p4.data();
    r.naive = time_loop(calls, repeat, [&](std::size_t j) {
      return naive_orient4d(P[j], P[j + 1], P[j + 2], P[j + 3], P[j + 4]);
    });
    tk::reset_predicate_stats();
    r.ours = time_loop(calls, repeat, [&](std::size_t j) {
      return int(tk::orient4d(P[j], P[j + 1], P[j + 2], P[j + 3], P[j + 4]));
    });
    r.fallback_random = rate(tk::PredicateId::orient4d, ff_of);
    r.exact_random = rate(tk::PredicateId::orient4d, ex_of);
    const K4::Point_d* C = c4.data();
    r.cgal =
        time_loop(calls, repeat, [&](std::size_t j) { return int(cg_orient4(C + j, C + j + 5)); });
    const Point4* G = g4.data();
    r.degenerate_kind = "integer grid {0..4}^4";
    r.fallback_degenerate = degenerate_rate(tk::PredicateId::orient4d, [&](std::size_t j) {
      return int(tk::orient4d(G[j], G[j + 1], G[j + 2], G[j + 3], G[j + 4]));
    });
    for (std::size_t j = 0; j < kPool; ++j)
      r.mismatches += int(tk::orient4d(P[j], P[j + 1], P[j + 2], P[j + 3], P[j + 4])) !=
                      int(cg_orient4(C + j, C + j + 5));
    rows.push_back(r);
  }
  // insphere4
  {
    Row r;
    r.name = "insphere4";
    r.cgal_name = "Epick_d<4> Side_of_oriented_sphere_d";
    const Point4* P = p4.data();
    r.naive = time_loop(calls, repeat, [&](std::size_t j) {
      const Point4* q[5] = {P + j, P + j + 1, P + j + 2, P + j + 3, P + j + 4};
      return naive_sphere4(q, P[j + 5], nullptr);
    });
    tk::reset_predicate_stats();
    r.ours = time_loop(calls, repeat, [&](std::size_t j) {
      return int(tk::insphere4(P[j], P[j + 1], P[j + 2], P[j + 3], P[j + 4], P[j + 5]));
    });
    r.fallback_random = rate(tk::PredicateId::insphere4, ff_of);
    r.exact_random = rate(tk::PredicateId::insphere4, ex_of);
    const K4::Point_d* C = c4.data();
    r.cgal = time_loop(calls, repeat,
                       [&](std::size_t j) { return int(cg_sphere4(C + j, C + j + 5, C[j + 5])); });
    const Point4* S = s4.data();
    r.degenerate_kind = "points rounded onto the unit 3-sphere";
    r.fallback_degenerate = degenerate_rate(tk::PredicateId::insphere4, [&](std::size_t j) {
      return int(tk::insphere4(S[j], S[j + 1], S[j + 2], S[j + 3], S[j + 4], S[j + 5]));
    });
    for (std::size_t j = 0; j < kPool; ++j)
      r.mismatches += int(tk::insphere4(P[j], P[j + 1], P[j + 2], P[j + 3], P[j + 4], P[j + 5])) !=
                      int(cg_sphere4(C + j, C + j + 5, C[j + 5]));
    rows.push_back(r);
  }
  // power_test4
  {
    Row r;
    r.name = "power_test4";
    r.cgal_name = "Epick_d<4> Power_side_of_power_sphere_d";
    const WeightedPoint4* W = w4.data();
    r.naive = time_loop(calls, repeat, [&](std::size_t j) {
      const Point4* q[5] = {&W[j].p, &W[j + 1].p, &W[j + 2].p, &W[j + 3].p, &W[j + 4].p};
      const double w[6] = {W[j].w, W[j + 1].w, W[j + 2].w, W[j + 3].w, W[j + 4].w, W[j + 5].w};
      return naive_sphere4(q, W[j + 5].p, w);
    });
    tk::reset_predicate_stats();
    r.ours = time_loop(calls, repeat, [&](std::size_t j) {
      return int(tk::power_test4(W[j], W[j + 1], W[j + 2], W[j + 3], W[j + 4], W[j + 5]));
    });
    r.fallback_random = rate(tk::PredicateId::power_test4, ff_of);
    r.exact_random = rate(tk::PredicateId::power_test4, ex_of);
    const K4::Weighted_point_d* C = cw4.data();
    r.cgal = time_loop(calls, repeat,
                       [&](std::size_t j) { return int(cg_power4(C + j, C + j + 5, C[j + 5])); });
    const Point4* S = s4.data();
    r.degenerate_kind = "points rounded onto the unit 3-sphere, equal weights";
    r.fallback_degenerate = degenerate_rate(tk::PredicateId::power_test4, [&](std::size_t j) {
      return int(tk::power_test4({S[j], 0.5}, {S[j + 1], 0.5}, {S[j + 2], 0.5}, {S[j + 3], 0.5},
                                 {S[j + 4], 0.5}, {S[j + 5], 0.5}));
    });
    for (std::size_t j = 0; j < kPool; ++j)
      r.mismatches += int(tk::power_test4(W[j], W[j + 1], W[j + 2], W[j + 3], W[j + 4],
                                          W[j + 5])) != int(cg_power4(C + j, C + j + 5, C[j + 5]));
    rows.push_back(r);
  }

  // ---- report ----
  std::printf("predicates: %zu random calls per predicate and method, median of %d runs "
              "(thread CPU ns/call)\n",
              calls, repeat);
  std::printf("%-12s %8s %8s %8s %10s %10s %12s %12s %9s\n", "predicate", "naive", "ours", "cgal",
              "ours/naive", "ours/cgal", "fallback_rnd", "fallback_deg", "mismatch");
  nlohmann::json j;
  j["benchmark"] = "predicates";
  j["calls"] = calls;
  j["repeat"] = repeat;
  j["degenerate_calls"] = degenerate_calls;
  for (const Row& r : rows) {
    std::printf("%-12s %8.2f %8.2f %8.2f %10.3f %10.3f %12.2e %12.2e %9lld\n", r.name.c_str(),
                r.naive.ns, r.ours.ns, r.cgal.ns, r.ours.ns / r.naive.ns, r.ours.ns / r.cgal.ns,
                r.fallback_random, r.fallback_degenerate, r.mismatches);
    nlohmann::json e;
    e["naive_ns"] = r.naive.ns;
    e["ours_ns"] = r.ours.ns;
    e["cgal_ns"] = r.cgal.ns;
    e["cgal"] = r.cgal_name;
    e["ratio_ours_vs_naive"] = r.ours.ns / r.naive.ns;
    e["ratio_ours_vs_cgal"] = r.ours.ns / r.cgal.ns;
    e["fallback_rate_random"] = r.fallback_random;
    e["exact_rate_random"] = r.exact_random;
    e["fallback_rate_degenerate"] = r.fallback_degenerate;
    e["degenerate_input"] = r.degenerate_kind;
    e["sign_mismatches_vs_cgal"] = r.mismatches;
    e["checksum"] = {r.naive.checksum, r.ours.checksum, r.cgal.checksum};
    j["predicates"][r.name] = e;
  }
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    if (!out) throw std::runtime_error("cannot write --json file " + json_path);
    out << j.dump(2) << "\n";
  }
  return 0;
}
