// SPDX-License-Identifier: MIT
// tessera-bench remove3: removal of a fraction of the vertices of a 3D Delaunay triangulation of
// random points, ours (Triangulation3::remove, delaunay/src/triangulation3_remove.cpp) against
// CGAL's Delaunay_triangulation_3<Epick>::remove (both build an auxiliary triangulation of the
// link, Devillers 2002 / Devillers-Teillaud 2011). Same points, same vertices, same order; only the
// removals are timed, in process CPU time (each run rebuilds both triangulations untimed).
// Medians over the runs.
//
// Flags: --n N (default 1e6), --fraction F (default 0.1), --runs R (default 3),
//        --distribution uniform|gaussian|sphere|grid (default uniform), --seed S (default 1),
//        --validate (run validate() on ours after the last run), --json FILE.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "tessera/delaunay/point_sets.h"
#include "tessera/delaunay/triangulation3.h"

namespace {

using tessera::Index;
using tessera::Point3;
namespace td = tessera::delaunay;

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<std::size_t, K>;
using Tds = CGAL::Triangulation_data_structure_3<Vb>;
using CgalDt = CGAL::Delaunay_triangulation_3<K, Tds>;

/// Process CPU seconds: the machines this runs on are shared, so wall time would measure the
/// neighbours; removal is single-threaded, so CPU time is its running time.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int bench_remove3(int argc, char** argv) {
  std::size_t n = 1000000;
  double fraction = 0.1;
  int runs = 3;
  std::uint64_t seed = 1;
  std::string dist_name = "uniform", json_path;
  bool validate = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument("missing value after " + a);
      return argv[++i];
    };
    if (a == "--n") n = std::size_t(std::stod(next()));
    else if (a == "--fraction") fraction = std::stod(next());
    else if (a == "--runs") runs = std::max(1, std::stoi(next()));
    else if (a == "--seed") seed = std::stoull(next());
    else if (a == "--distribution") dist_name = next();
    else if (a == "--validate") validate = true;
    else if (a == "--json") json_path = next();
    else if (a == "--help" || a == "-h") {
      std::printf("tessera-bench remove3 [--n N] [--fraction F] [--runs R] [--distribution D] "
                  "[--seed S] [--validate] [--json FILE]\n");
      return 0;
    } else {
      std::fprintf(stderr, "tessera-bench remove3: unknown flag %s\n", a.c_str());
      return 2;
    }
  }
  if (!(fraction > 0 && fraction < 1)) {
    std::fprintf(stderr, "tessera-bench remove3: --fraction must be in (0, 1)\n");
    return 2;
  }
  const td::Distribution dist = td::parse_distribution(dist_name);
  const std::vector<Point3> pts = td::random_points3(n, dist, seed);

  // The input indices to remove, in removal order (same for both).
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::mt19937_64 rng(seed + 12345);
  std::shuffle(order.begin(), order.end(), rng);
  order.resize(std::size_t(double(n) * fraction));

  std::vector<double> ours_s, cgal_s;
  std::size_t ours_cells = 0, cgal_cells = 0, ours_removed = 0, cgal_removed = 0;
  bool valid = true;
  for (int r = 0; r < runs; ++r) {
    {
      td::Triangulation3 t;
      const std::vector<Index> ids = t.insert(pts);
      // Duplicates (grids never have them; random doubles practically never) map to one vertex:
      // remove each vertex once.
      std::vector<Index> victims;
      std::vector<char> seen(t.vertex_capacity(), 0);
      for (const std::size_t i : order)
        if (!seen[ids[i]]) {
          seen[ids[i]] = 1;
          victims.push_back(ids[i]);
        }
      const double t0 = cpu_seconds();
      for (const Index v : victims) t.remove(v);
      ours_s.push_back(cpu_seconds() - t0);
      ours_cells = t.number_of_finite_cells();
      ours_removed = victims.size();
      if (validate && r == runs - 1) valid = t.validate();
    }
    {
      std::vector<std::pair<K::Point_3, std::size_t>> in(n);
      for (std::size_t i = 0; i < n; ++i) in[i] = {K::Point_3(pts[i].x, pts[i].y, pts[i].z), i};
      CgalDt dt(in.begin(), in.end());
      std::vector<CgalDt::Vertex_handle> handle(n);
      for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
        handle[v->info()] = v;
      std::vector<CgalDt::Vertex_handle> victims;
      std::vector<char> seen(n, 0);
      for (const std::size_t i : order) {
        // A duplicate input point has no vertex of its own in CGAL: its handle stays null.
        if (handle[i] == CgalDt::Vertex_handle() || seen[handle[i]->info()]) continue;
        seen[handle[i]->info()] = 1;
        victims.push_back(handle[i]);
      }
      const double t0 = cpu_seconds();
      for (const auto& v : victims) dt.remove(v);
      cgal_s.push_back(cpu_seconds() - t0);
      cgal_cells = dt.number_of_finite_cells();
      cgal_removed = victims.size();
    }
  }
  const double ours = median(ours_s), cgal = median(cgal_s);
  const double ratio = cgal > 0 ? ours / cgal : 0.0;
  std::printf("remove3: n=%zu %s, %zu removals, %d runs (median)\n", n, dist_name.c_str(),
              ours_removed, runs);
  std::printf("  %-8s %12s %14s %14s\n", "", "seconds", "us/removal", "finite cells");
  std::printf("  %-8s %12.3f %14.2f %14zu\n", "tessera", ours, 1e6 * ours / double(ours_removed),
              ours_cells);
  std::printf("  %-8s %12.3f %14.2f %14zu\n", "CGAL", cgal, 1e6 * cgal / double(cgal_removed),
              cgal_cells);
  std::printf("  ratio tessera/CGAL = %.3f (target <= 0.5)%s%s\n", ratio,
              ours_cells == cgal_cells ? "" : "  [cell counts differ]",
              validate ? (valid ? "  [validate ok]" : "  [VALIDATE FAILED]") : "");
  if (!json_path.empty()) {
    nlohmann::json j;
    j["benchmark"] = "remove3";
    j["n"] = n;
    j["distribution"] = dist_name;
    j["fraction"] = fraction;
    j["removals"] = ours_removed;
    j["runs"] = runs;
    j["ours_seconds"] = ours_s;
    j["cgal_seconds"] = cgal_s;
    j["ours_seconds_median"] = ours;
    j["cgal_seconds_median"] = cgal;
    j["ours_us_per_removal"] = 1e6 * ours / double(ours_removed);
    j["cgal_us_per_removal"] = 1e6 * cgal / double(cgal_removed);
    j["ratio"] = ratio;
    j["finite_cells_ours"] = ours_cells;
    j["finite_cells_cgal"] = cgal_cells;
    j["same_cell_count"] = ours_cells == cgal_cells;
    if (validate) j["valid"] = valid;
    std::ofstream(json_path) << j.dump(2) << "\n";
  }
  return validate && !valid ? 3 : 0;
}
