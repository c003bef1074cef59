// SPDX-License-Identifier: MIT
/// \file
/// tessera-bench delaunay3: Triangulation3 against CGAL's Delaunay_triangulation_3 /
/// Regular_triangulation_3 (Exact_predicates_inexact_constructions_kernel, range insertion, which
/// spatially sorts too) on the same points, in one program run.
///
/// Cases: --n uniform points in [0,1]^3 (default 10^6), --n weighted points (weights uniform in
/// [0, 0.3 n^(-2/3)), about 0.3 x the squared mean spacing, which hides a few percent), a 50^3 integer grid, and 10^7 uniform points (ours only unless --with-cgal-10m).
/// Every run of every case is a fork()ed child: it builds its input, records its resident set
/// (the baseline: input points and the program), builds the triangulation, and reports the
/// wall and user-CPU seconds of the construction (spatial sort included) and its peak RSS
/// minus the baseline, i.e. the memory of the structure being built. Medians over --runs runs;
/// ratios are ours / CGAL's (below 1 is better).
///
/// Optional: --sphere N adds N points on the unit sphere (nearly cospherical: most in-sphere tests
/// leave the filters for the exact stage), ours and CGAL's.
///
/// Flags: --n N, --runs N (default 3), --json FILE, --skip-cgal, --with-cgal-10m, --skip-10m,
/// --sphere N, --only CASE (run just that case: uniform, weighted, grid50, sphere, uniform10m).

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>

#include <nlohmann/json.hpp>
#include <malloc.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "tessera/common/error.h"
#include "tessera/common/resources.h"
#include "tessera/delaunay/point_sets.h"
#include "tessera/delaunay/triangulation3.h"
#include "tessera/kernel/predicate_stats.h"

namespace {

using namespace tessera;
using namespace tessera::delaunay;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

/// What a child reports back through its pipe.
struct ChildReport {
  double seconds = 0;       // wall time of the construction
  double user_seconds = 0;  // user CPU time of the construction
  double cpu_seconds = 0;   // user + system CPU time (page faults are system time)
  double cells = 0;         // finite cells
  double hidden = 0;        // hidden points (regular)
  double delta_bytes = 0;   // peak RSS - RSS before the construction
  double exact_fraction = 0;  // ours: fraction of insphere/orient calls that left the filter
};

struct Sample {
  bool ok = false;
  ChildReport r;
};

/// User and system CPU time of this process, from one getrusage() call.
struct CpuTimes {
  double user = 0, system = 0;
};
CpuTimes cpu_times() {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  auto sec = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
  return {sec(ru.ru_utime), sec(ru.ru_stime)};
}

/// Runs `job` in a fork()ed child (so that its peak RSS is its own); returns its report.
Sample run_child(const std::function<ChildReport()>& job) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) return {};
  if (pid == 0) {
    close(fd[0]);
    ChildReport r;
    try {
      r = job();
    } catch (...) {
      _exit(1);
    }
    const ssize_t w = write(fd[1], &r, sizeof r);
    _exit(w == ssize_t(sizeof r) ? 0 : 1);
  }
  close(fd[1]);
  Sample s;
  const ssize_t got = read(fd[0], &s.r, sizeof s.r);
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  s.ok = got == ssize_t(sizeof s.r) && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return s;
}

/// Times `build` after `prepare` inside the calling (child) process.
ChildReport measure(const std::function<void()>& build, const std::function<void(ChildReport&)>& after) {
  // Free heap pages inherited from the parent would be reused without raising the RSS: give
  // them back first so that the structure's pages are all counted.
  malloc_trim(0);
  const double base = double(current_rss_bytes());
  const Timer timer;
  const CpuTimes t0 = cpu_times();
  build();
  ChildReport r;
  r.seconds = timer.seconds();
  const CpuTimes t1 = cpu_times();
  r.user_seconds = t1.user - t0.user;
  r.cpu_seconds = r.user_seconds + (t1.system - t0.system);
  r.delta_bytes = double(peak_rss_bytes()) - base;
  after(r);
  return r;
}

ChildReport ours(const std::vector<Point3>& pts, const std::vector<double>* w) {
  // The weighted input struct is built before the baseline, like CGAL's input vector.
  std::vector<WeightedPoint3> wp;
  if (w != nullptr) {
    wp.resize(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) wp[i] = {pts[i], (*w)[i]};
  }
  Triangulation3 t(w != nullptr ? Triangulation3::Kind::regular : Triangulation3::Kind::delaunay);
  return measure(
      [&] {
        if (w != nullptr) t.insert(wp);
        else t.insert(pts);
      },
      [&](ChildReport& r) {
        const Triangulation3Stats s = t.stats();
        r.cells = double(s.finite_cells);
        r.hidden = double(s.hidden_points);
        const double calls = double(s.orient_calls + s.insphere_calls + s.power_calls);
        r.exact_fraction = calls > 0 ? double(s.orient_filter_failures + s.insphere_filter_failures +
                                              s.power_filter_failures) / calls
                                     : 0;
      });
}

ChildReport cgal(const std::vector<Point3>& pts, const std::vector<double>* w) {
  if (w == nullptr) {
    std::vector<K::Point_3> in;
    in.reserve(pts.size());
    for (const auto& p : pts) in.emplace_back(p.x, p.y, p.z);
    std::size_t cells = 0;
    // Never deleted: the child _exit()s, and destruction is not timed for ours either.
    static CGAL::Delaunay_triangulation_3<K>* keep = nullptr;
    ChildReport r = measure(
        [&] {
          keep = new CGAL::Delaunay_triangulation_3<K>(in.begin(), in.end());
          cells = keep->number_of_finite_cells();
        },
        [&](ChildReport& rr) { rr.cells = double(cells); });
    return r;
  }
  std::vector<K::Weighted_point_3> in;
  in.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
    in.emplace_back(K::Point_3(pts[i].x, pts[i].y, pts[i].z), (*w)[i]);
  std::size_t cells = 0, vertices = 0;
  static CGAL::Regular_triangulation_3<K>* keep = nullptr;
  ChildReport r = measure(
      [&] {
        keep = new CGAL::Regular_triangulation_3<K>(in.begin(), in.end());
        cells = keep->number_of_finite_cells();
        vertices = keep->number_of_vertices();
      },
      [&](ChildReport& rr) {
        rr.cells = double(cells);
        rr.hidden = double(pts.size() - vertices);
      });
  return r;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct CaseResult {
  std::string name;
  std::size_t n = 0;
  bool have_cgal = false;
  ChildReport ours, cgal;  // medians per field
};

ChildReport median_of(const std::vector<Sample>& s) {
  std::vector<double> a, b, c, d, e, f, g;
  for (const auto& x : s) {
    if (!x.ok) continue;
    a.push_back(x.r.seconds);
    b.push_back(x.r.user_seconds);
    g.push_back(x.r.cpu_seconds);
    c.push_back(x.r.cells);
    d.push_back(x.r.hidden);
    e.push_back(x.r.delta_bytes);
    f.push_back(x.r.exact_fraction);
  }
  ChildReport r;
  r.seconds = median(a);
  r.user_seconds = median(b);
  r.cpu_seconds = median(g);
  r.cells = median(c);
  r.hidden = median(d);
  r.delta_bytes = median(e);
  r.exact_fraction = median(f);
  return r;
}

}  // namespace

int bench_delaunay3(int argc, char** argv) {
  // glibc's mmap threshold is dynamic: freeing a large block raises it. The parent builds and
  // frees every case's input, so without this the children inherited a raised threshold and a
  // heap of freed blocks, and a freed temporary of a few MiB (the spatial sort's) stayed resident,
  // counted in the peak as if live (grid50: 34.7 MiB for ours in the full bench, 29.4 MiB with
  // --only grid50). Fixed at glibc's initial 128 KiB for the whole run, for both libraries: blocks
  // above it are mapped and leave the RSS when freed.
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
  std::size_t n = 1000000;
  int runs = 3;
  std::string json;
  bool skip_cgal = false, cgal_10m = false, skip_10m = false;
  std::size_t sphere_n = 0;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw InvalidInput("bench delaunay3: " + a + " needs a value");
      return argv[++i];
    };
    if (a == "--n") n = std::size_t(std::stod(next()));
    else if (a == "--runs") runs = std::max(1, std::stoi(next()));
    else if (a == "--json") json = next();
    else if (a == "--skip-cgal") skip_cgal = true;
    else if (a == "--with-cgal-10m") cgal_10m = true;
    else if (a == "--skip-10m") skip_10m = true;
    else if (a == "--sphere") sphere_n = std::size_t(std::stod(next()));
    else if (a == "--only") only = next();
    else if (a == "--help" || a == "-h") {
      std::printf("tessera-bench delaunay3 [--n N] [--runs N] [--json FILE] [--skip-cgal] "
                  "[--with-cgal-10m] [--skip-10m] [--sphere N] [--only CASE]\n");
      return 0;
    } else {
      throw InvalidInput("bench delaunay3: unknown flag " + a);
    }
  }

  struct Case {
    std::string name;
    std::vector<Point3> pts;
    std::vector<double> w;
    bool weighted;
    bool with_cgal;
  };
  std::vector<Case> cases;
  auto want = [&](const char* name) { return only.empty() || only == name; };
  if (want("uniform"))
    cases.push_back({"uniform", random_points3(n, Distribution::uniform, 1), {}, false, !skip_cgal});
  // Weights up to 0.3 x the squared mean spacing n^(-2/3): a few percent of the points hidden.
  if (want("weighted"))
    cases.push_back({"weighted", random_points3(n, Distribution::uniform, 2),
                     random_weights(n, 0.3 * std::pow(double(n), -2.0 / 3.0), 3), true,
                     !skip_cgal});
  if (want("grid50"))
    cases.push_back({"grid50", random_points3(125000, Distribution::grid, 0), {}, false, !skip_cgal});
  if (sphere_n > 0 && want("sphere"))
    cases.push_back({"sphere", random_points3(sphere_n, Distribution::sphere, 5), {}, false,
                     !skip_cgal});
  if (!skip_10m && want("uniform10m"))
    cases.push_back({"uniform10m", {}, {}, false, !skip_cgal && cgal_10m});

  std::vector<CaseResult> results;
  std::printf("delaunay3: medians of %d runs; construction incl. spatial sort; memory = peak RSS "
              "- RSS before construction, in a forked child per run\n", runs);
  std::printf("%-11s %9s | %8s %8s %8s %9s | %8s %8s %8s %9s | %6s %6s %6s %6s\n", "case", "n",
              "ours s", "user s", "cpu s", "MiB", "cgal s", "user s", "cpu s", "MiB", "t/cg", "u/cg",
              "c/cg", "m/cg");
  for (Case& c : cases) {
    if (c.name == "uniform10m") c.pts = random_points3(10000000, Distribution::uniform, 4);
    CaseResult res;
    res.name = c.name;
    res.n = c.pts.size();
    const std::vector<double>* w = c.weighted ? &c.w : nullptr;
    std::vector<Sample> so, sc;
    for (int r = 0; r < runs; ++r) {
      so.push_back(run_child([&] { return ours(c.pts, w); }));
      if (c.with_cgal) sc.push_back(run_child([&] { return cgal(c.pts, w); }));
    }
    res.ours = median_of(so);
    res.have_cgal = c.with_cgal;
    if (c.with_cgal) res.cgal = median_of(sc);
    const double mib = 1024.0 * 1024.0;
    if (res.have_cgal)
      std::printf("%-11s %9zu | %8.3f %8.3f %8.3f %9.1f | %8.3f %8.3f %8.3f %9.1f | %6.3f %6.3f %6.3f %6.3f\n",
                  res.name.c_str(), res.n, res.ours.seconds, res.ours.user_seconds,
                  res.ours.cpu_seconds, res.ours.delta_bytes / mib, res.cgal.seconds,
                  res.cgal.user_seconds, res.cgal.cpu_seconds, res.cgal.delta_bytes / mib,
                  res.ours.seconds / res.cgal.seconds, res.ours.user_seconds / res.cgal.user_seconds,
                  res.ours.cpu_seconds / res.cgal.cpu_seconds,
                  res.ours.delta_bytes / res.cgal.delta_bytes);
    else
      std::printf("%-11s %9zu | %8.3f %8.3f %8.3f %9.1f | %8s %8s %8s %9s |\n", res.name.c_str(),
                  res.n, res.ours.seconds, res.ours.user_seconds, res.ours.cpu_seconds,
                  res.ours.delta_bytes / mib, "-", "-", "-", "-");
    if (res.have_cgal && res.ours.cells != res.cgal.cells)
      std::printf("  note: finite cells differ: ours %.0f, CGAL %.0f\n", res.ours.cells,
                  res.cgal.cells);
    std::fflush(stdout);
    results.push_back(res);
    c.pts.clear();
    c.pts.shrink_to_fit();
  }

  if (!json.empty()) {
    nlohmann::json j;
    j["benchmark"] = "delaunay3";
    j["runs"] = runs;
    j["time_note"] = "construction incl. spatial sort, medians; memory = peak RSS delta of a forked child";
    for (const auto& r : results) {
      nlohmann::json c;
      c["n"] = r.n;
      auto side = [](const ChildReport& x) {
        return nlohmann::json{{"seconds", x.seconds},        {"user_seconds", x.user_seconds},
                              {"cpu_seconds", x.cpu_seconds},
                              {"peak_bytes", x.delta_bytes}, {"finite_cells", x.cells},
                              {"hidden_points", x.hidden}};
      };
      c["ours"] = side(r.ours);
      c["ours"]["filter_failure_fraction"] = r.ours.exact_fraction;
      if (r.have_cgal) {
        c["cgal"] = side(r.cgal);
        c["ratio_seconds"] = r.ours.seconds / r.cgal.seconds;
        c["ratio_user_seconds"] = r.ours.user_seconds / r.cgal.user_seconds;
        c["ratio_cpu_seconds"] = r.ours.cpu_seconds / r.cgal.cpu_seconds;
        c["ratio_memory"] = r.ours.delta_bytes / r.cgal.delta_bytes;
      }
      j["cases"][r.name] = c;
    }
    std::ofstream(json) << j.dump(2) << "\n";
  }
  return 0;
}
