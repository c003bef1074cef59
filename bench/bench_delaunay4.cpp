// SPDX-License-Identifier: MIT
/// \file
/// tessera-bench delaunay4: Triangulation4 against CGAL's d-dimensional Delaunay_triangulation /
/// Regular_triangulation (Epick_d<Dimension_tag<4>>) on the same points, in one program run.
///
/// Cases: 10^5 and 10^6 uniform points in [0,1]^4, 10^5 weighted ones (weights uniform in
/// [0, 0.001)). Every run of every case is a fork()ed child, so the peak RSS that wait4()
/// reports is that run's alone (it includes the input points, the same for both libraries).
/// Times cover the insertion only (point generation excluded). Medians over --runs runs.
/// CGAL on 10^6 points is slow and large: it runs only with --with-cgal-1m.
///
/// Flags: --runs N (default 3), --json FILE, --skip-cgal, --with-cgal-1m, --skip-1m (no 10^6
/// case at all), --small (10x smaller sizes, for a smoke test).

// CGAL's d-dimensional kernel needs Eigen (its include path comes with tessera's Eigen users).
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED 1
#endif
#include <CGAL/Delaunay_triangulation.h>
#include <CGAL/Epick_d.h>
#include <CGAL/Regular_triangulation.h>

#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "tessera/common/resources.h"
#include "tessera/delaunay/point_sets.h"
#include "tessera/delaunay/triangulation4.h"

namespace {

using namespace tessera;
using namespace tessera::delaunay;
using K = CGAL::Epick_d<CGAL::Dimension_tag<4>>;

/// What a child reports back through its pipe.
struct ChildReport {
  double seconds = 0;  // insertion time (wall clock)
  double cpu = 0;      // insertion time (user + system CPU of the child)
  double cells = 0;    // finite cells
  double hidden = 0;   // hidden points
};

struct Sample {
  bool ok = false;
  double seconds = 0, cpu = 0, cells = 0, hidden = 0;
  double peak_bytes = 0;
};

/// Runs `job` in a fork()ed child; returns its report and its peak RSS (wait4 / ru_maxrss).
Sample run_child(const std::function<ChildReport()>& job) {
  Sample s;
  int fd[2];
  if (pipe(fd) != 0) return s;
  std::cout.flush();
  const pid_t pid = fork();
  if (pid < 0) return s;
  if (pid == 0) {
    close(fd[0]);
    ChildReport r;
    try {
      r = job();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_delaunay4: %s\n", e.what());
      _exit(1);
    }
    const ssize_t w = write(fd[1], &r, sizeof r);
    _exit(w == ssize_t(sizeof r) ? 0 : 1);
  }
  close(fd[1]);
  ChildReport r;
  const ssize_t got = read(fd[0], &r, sizeof r);
  close(fd[0]);
  int status = 0;
  struct rusage ru;
  std::memset(&ru, 0, sizeof ru);
  wait4(pid, &status, 0, &ru);
  s.ok = got == ssize_t(sizeof r) && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  s.seconds = r.seconds;
  s.cpu = r.cpu;
  s.cells = r.cells;
  s.hidden = r.hidden;
  s.peak_bytes = double(ru.ru_maxrss) * 1024.0;  // Linux: kilobytes
  return s;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

struct Case {
  std::string name;
  std::size_t n;
  bool weighted;
  bool run_cgal;
};

struct Summary {
  bool ok = false;
  double seconds = 0, cpu = 0, peak = 0, cells = 0, hidden = 0;
};

/// CPU seconds (user + system) used by this process so far.
double cpu_seconds() {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

Summary summarize(const std::vector<Sample>& s) {
  Summary r;
  std::vector<double> t, u, m;
  for (const auto& x : s) {
    if (!x.ok) return r;
    t.push_back(x.seconds);
    u.push_back(x.cpu);
    m.push_back(x.peak_bytes);
    r.cells = x.cells;
    r.hidden = x.hidden;
  }
  r.ok = !s.empty();
  r.seconds = median(t);
  r.cpu = median(u);
  r.peak = median(m);
  return r;
}

constexpr double kMaxWeight = 0.001;

ChildReport ours(const Case& c, std::uint64_t seed) {
  const auto pts = random_points4(c.n, Distribution::uniform, seed);
  const auto w = c.weighted ? random_weights(c.n, kMaxWeight, seed + 1) : std::vector<double>{};
  Triangulation4Options o;
  o.weighted = c.weighted;
  Triangulation4 t(o);
  const double c0 = cpu_seconds();
  Timer timer;
  t.insert(pts, w);
  ChildReport r;
  r.seconds = timer.seconds();
  r.cpu = cpu_seconds() - c0;
  r.cells = double(t.stats().finite_cells);
  r.hidden = double(t.stats().hidden_points);
  return r;
}

ChildReport cgal(const Case& c, std::uint64_t seed) {
  const auto pts = random_points4(c.n, Distribution::uniform, seed);
  ChildReport r;
  if (!c.weighted) {
    std::vector<K::Point_d> cp;
    cp.reserve(pts.size());
    for (const auto& p : pts) cp.emplace_back(p.c.begin(), p.c.end());
    CGAL::Delaunay_triangulation<K> dt(4);
    const double c0 = cpu_seconds();
    Timer timer;
    dt.insert(cp.begin(), cp.end());
    r.seconds = timer.seconds();
    r.cpu = cpu_seconds() - c0;
    r.cells = double(dt.number_of_finite_full_cells());
  } else {
    using RT = CGAL::Regular_triangulation<K>;
    const auto w = random_weights(c.n, kMaxWeight, seed + 1);
    std::vector<RT::Weighted_point> cp;
    cp.reserve(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i)
      cp.emplace_back(K::Point_d(pts[i].c.begin(), pts[i].c.end()), w[i]);
    RT rt(4);
    const double c0 = cpu_seconds();
    Timer timer;
    rt.insert(cp.begin(), cp.end());
    r.seconds = timer.seconds();
    r.cpu = cpu_seconds() - c0;
    r.cells = double(rt.number_of_finite_full_cells());
    r.hidden = double(rt.number_of_hidden_vertices());
  }
  return r;
}

}  // namespace

int bench_delaunay4(int argc, char** argv) {
  int runs = 3;
  std::string json;
  bool skip_cgal = false, cgal_1m = false, small = false, skip_1m = false;
  // argv[0] is the benchmark's name (tessera-bench passes argc - 1, argv + 1).
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("tessera-bench delaunay4 [--runs N] [--json FILE] [--skip-cgal] [--with-cgal-1m] "
                  "[--skip-1m] [--small]\n");
      return 0;
    }
    if (a == "--runs" && i + 1 < argc) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--json" && i + 1 < argc) {
      json = argv[++i];
    } else if (a == "--skip-cgal") {
      skip_cgal = true;
    } else if (a == "--with-cgal-1m") {
      cgal_1m = true;
    } else if (a == "--small") {
      small = true;
    } else if (a == "--skip-1m") {
      skip_1m = true;
    } else {
      std::cerr << "bench_delaunay4: unknown flag " << a
                << " (flags: --runs N --json FILE --skip-cgal --with-cgal-1m --skip-1m --small)\n";
      return 2;
    }
  }
  const std::size_t div = small ? 10 : 1;
  const std::vector<Case> cases = {
      {"uniform_1e5", 100000 / div, false, !skip_cgal},
      {"uniform_1e6", 1000000 / div, false, !skip_cgal && cgal_1m},
      {"weighted_1e5", 100000 / div, true, !skip_cgal},
  };

  std::printf("delaunay4: medians of %d runs, insertion time; peak RSS of a forked child per run\n",
              runs);
  std::printf("%-13s %8s %8s %8s %7s %8s %8s %7s %8s %8s %6s %9s %7s\n", "case", "n", "ours_s",
              "cgal_s", "t_ratio", "ours_cpu", "cgal_cpu", "c_ratio", "ours_MB", "cgal_MB",
              "m_rat", "cells", "hidden");
  std::string out = "{\n  \"benchmark\": \"delaunay4\",\n  \"runs\": " + std::to_string(runs) +
                    ",\n  \"cases\": [";
  bool first = true, all_ok = true;
  for (const Case& c : cases) {
    if (skip_1m && c.n >= 1000000 / div) continue;
    std::vector<Sample> so, sc;
    for (int r = 0; r < runs; ++r) {
      const std::uint64_t seed = 1000 + std::uint64_t(r);
      so.push_back(run_child([&] { return ours(c, seed); }));
      if (c.run_cgal) sc.push_back(run_child([&] { return cgal(c, seed); }));
    }
    const Summary o = summarize(so), g = summarize(sc);
    all_ok = all_ok && o.ok && (!c.run_cgal || g.ok);
    const double tr = g.ok && g.seconds > 0 ? o.seconds / g.seconds : 0;
    const double cr = g.ok && g.cpu > 0 ? o.cpu / g.cpu : 0;
    const double mr = g.ok && g.peak > 0 ? o.peak / g.peak : 0;
    std::printf("%-13s %8zu %8.3f %8.3f %7.3f %8.3f %8.3f %7.3f %8.1f %8.1f %6.3f %9.0f %7.0f\n",
                c.name.c_str(), c.n, o.seconds, g.ok ? g.seconds : 0.0, tr, o.cpu,
                g.ok ? g.cpu : 0.0, cr, o.peak / 1048576.0, g.ok ? g.peak / 1048576.0 : 0.0, mr,
                o.cells, o.hidden);
    if (g.ok && (g.cells != o.cells || g.hidden != o.hidden))
      std::printf("  warning: cell/hidden counts differ from CGAL (%.0f/%.0f)\n", g.cells, g.hidden);
    std::fflush(stdout);
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "%s\n    {\"case\": \"%s\", \"n\": %zu, \"weighted\": %s, \"ok\": %s,\n"
                  "     \"ours\": {\"seconds_median\": %.6f, \"cpu_seconds_median\": %.6f, "
                  "\"peak_rss_bytes_median\": %.0f, "
                  "\"finite_cells\": %.0f, \"hidden_points\": %.0f},\n"
                  "     \"cgal\": %s%s",
                  first ? "" : ",", c.name.c_str(), c.n, c.weighted ? "true" : "false",
                  (o.ok && (!c.run_cgal || g.ok)) ? "true" : "false", o.seconds, o.cpu, o.peak, o.cells,
                  o.hidden, g.ok ? "{" : "null", g.ok ? "" : "");
    out += buf;
    if (g.ok) {
      std::snprintf(buf, sizeof buf,
                    "\"seconds_median\": %.6f, \"cpu_seconds_median\": %.6f, "
                    "\"peak_rss_bytes_median\": %.0f, "
                    "\"finite_cells\": %.0f, \"hidden_points\": %.0f},\n"
                    "     \"time_ratio\": %.6f, \"cpu_time_ratio\": %.6f, \"memory_ratio\": %.6f",
                    g.seconds, g.cpu, g.peak, g.cells, g.hidden, tr, cr, mr);
      out += buf;
    }
    out += "}";
    first = false;
  }
  out += "\n  ]\n}\n";
  if (!json.empty()) {
    std::ofstream f(json);
    f << out;
    if (!f) {
      std::cerr << "bench_delaunay4: cannot write " << json << "\n";
      return 1;
    }
  }
  return all_ok ? 0 : 1;
}
