// SPDX-License-Identifier: MIT
// tessera-bench mesh --optimize LIST: mesh optimization vs CGAL Mesh_3's optimizers on the same
// implicit domains and criteria (facet angle 30, facet size s, facet distance s/10, radius-edge
// 2, cell size s). Both sides first refine without optimizers, then run the optimizers in the
// order odt, lloyd, perturb, exude (CGAL: odt_optimize_mesh_3, lloyd_optimize_mesh_3,
// perturb_mesh_3, exude_mesh_3 with their default parameters, i.e. what
// make_mesh_3(..., odt(), perturb(), exude()) runs). Reports CPU time of the optimizers and of
// the whole run, and the dihedral angles of the cells of the complex; medians of --runs.
// Flags: --optimize LIST (required), --runs N (default 3), --sizes a,b (default 0.05),
// --surfaces a,b (default sphere,torus,tangle), --json FILE.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/exude_mesh_3.h>
#include <CGAL/lloyd_optimize_mesh_3.h>
#include <CGAL/odt_optimize_mesh_3.h>
#include <CGAL/perturb_mesh_3.h>

#include <algorithm>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tessera/oracles/implicit_catalog.h"
#include "tessera/oracles/implicit_oracle.h"
#include "tessera/optimize/optimizer.h"
#include "tessera/optimize/quality.h"
#include "tessera/refine/mesh_complex.h"
#include "tessera/refine/mesher.h"

namespace {

double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

struct Run {
  double seconds_total = 0, seconds_optimize = 0;
  std::size_t vertices = 0, cells = 0;
  double min_before = 180;  // minimum dihedral angle before the optimizers
  tessera::optimize::QualityReport q;
};

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using MDomain = CGAL::Labeled_mesh_domain_3<K>;
using MTr = CGAL::Mesh_triangulation_3<MDomain, CGAL::Default, CGAL::Sequential_tag>::type;
using MC3t3 = CGAL::Mesh_complex_3_in_triangulation_3<MTr>;
using MCriteria = CGAL::Mesh_criteria_3<MTr>;

tessera::TetMesh to_tets(const MC3t3& c3t3) {
  tessera::TetMesh m;
  std::map<MTr::Vertex_handle, tessera::Index> ids;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    std::array<tessera::Index, 4> t;
    for (int k = 0; k < 4; ++k) {
      auto v = c->vertex(k);
      auto [it, fresh] = ids.emplace(v, tessera::Index(m.vertices.size()));
      if (fresh) {
        const auto p = v->point().point();
        m.vertices.push_back({p.x(), p.y(), p.z()});
      }
      t[k] = it->second;
    }
    m.tets.push_back(t);
    m.tet_labels.push_back(int(c3t3.subdomain_index(c)));
  }
  return m;
}

Run cgal_run(const tessera::oracles::CatalogSurface& cs, double size,
             const std::vector<tessera::optimize::Optimizer>& seq) {
  namespace params = CGAL::parameters;
  using tessera::optimize::Optimizer;
  Run r;
  const double t0 = cpu_seconds();
  const tessera::oracles::ScalarFunction* f = &cs.f;
  auto fn = [f](const K::Point_3& p) { return K::FT((*f)(tessera::Point3{p.x(), p.y(), p.z()})); };
  const double R = cs.bounding_radius;
  MDomain domain = MDomain::create_implicit_mesh_domain(
      fn, K::Sphere_3(CGAL::ORIGIN, R * R), params::relative_error_bound = 1e-6);
  MCriteria criteria(params::facet_angle = 30, params::facet_size = size,
                     params::facet_distance = size / 10, params::cell_radius_edge_ratio = 2,
                     params::cell_size = size);
  MC3t3 c3t3 = CGAL::make_mesh_3<MC3t3>(domain, criteria, params::no_perturb(), params::no_exude());
  const double t1 = cpu_seconds();
  r.min_before = tessera::optimize::mesh_quality(to_tets(c3t3)).min_dihedral_deg;
  const double t2 = cpu_seconds();
  for (Optimizer o : seq) {
    if (o == Optimizer::odt) CGAL::odt_optimize_mesh_3(c3t3, domain);
    if (o == Optimizer::lloyd) CGAL::lloyd_optimize_mesh_3(c3t3, domain);
    if (o == Optimizer::perturb) CGAL::perturb_mesh_3(c3t3, domain);
    if (o == Optimizer::exude) CGAL::exude_mesh_3(c3t3);
  }
  const double t3 = cpu_seconds();
  r.seconds_optimize = t3 - t2;
  r.seconds_total = (t1 - t0) + r.seconds_optimize;
  const auto tets = to_tets(c3t3);
  r.q = tessera::optimize::mesh_quality(tets);
  r.vertices = tets.vertices.size();
  r.cells = tets.tets.size();
  return r;
}

Run ours_run(const tessera::oracles::CatalogSurface& cs, double size,
             const std::vector<tessera::optimize::Optimizer>& seq) {
  Run r;
  tessera::oracles::ImplicitOptions io;
  io.bounding_sphere = {{0, 0, 0}, cs.bounding_radius};
  io.relative_accuracy = 1e-6;
  tessera::refine::MeshOptions opt;
  opt.facet.angle_deg = 30;
  opt.facet.size = size;
  opt.facet.distance = size / 10;
  opt.cell.radius_edge_ratio = 2;
  opt.cell.size = size;
  opt.cell.min_dihedral_deg = 0;  // CGAL's refinement criteria: the optimizers do the rest, as CGAL's
  opt.measure = false;
  const double t0 = cpu_seconds();
  const auto oracle = tessera::oracles::ImplicitOracle::from_catalog(cs.name, io);
  tessera::refine::MeshComplex mc(oracle, tessera::optimize::needs_regular(seq)
                                              ? tessera::delaunay::Triangulation3::Kind::regular
                                              : tessera::delaunay::Triangulation3::Kind::delaunay);
  auto res = tessera::refine::mesh_domain(mc, opt);
  const double t1 = cpu_seconds();
  r.min_before = tessera::optimize::mesh_quality(res.volume).min_dihedral_deg;
  const double t2 = cpu_seconds();
  tessera::optimize::OptimizeOptions oo;
  oo.sequence = seq;
  tessera::optimize::optimize_mesh(mc, oo);
  tessera::refine::extract_result(mc, opt, res);
  const double t3 = cpu_seconds();
  r.seconds_optimize = t3 - t2;
  r.seconds_total = (t1 - t0) + r.seconds_optimize;
  r.q = tessera::optimize::mesh_quality(res.volume);
  r.vertices = res.volume.vertices.size();
  r.cells = res.volume.tets.size();
  return r;
}

Run median(std::vector<Run> runs) {
  std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.seconds_total < b.seconds_total; });
  return runs[runs.size() / 2];
}

nlohmann::json to_json(const Run& r) {
  return {{"seconds_total", r.seconds_total},       {"seconds_optimize", r.seconds_optimize},
          {"vertices", r.vertices},                 {"cells", r.cells},
          {"min_dihedral_before_deg", r.min_before}, {"min_dihedral_deg", r.q.min_dihedral_deg},
          {"max_dihedral_deg", r.q.max_dihedral_deg}, {"cells_below_15deg", r.q.cells_below_15deg},
          {"cells_below_10deg", r.q.cells_below_10deg}, {"volume", r.q.volume}};
}

}  // namespace

int bench_mesh_optimize(int argc, char** argv) {
  int runs = 3;
  std::vector<double> sizes = {0.05};
  std::vector<std::string> surfaces = {"sphere", "torus", "tangle"};
  std::string json_path, list;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error("missing value after " + a);
      return argv[++i];
    };
    if (a == "--optimize") list = next();
    else if (a == "--volume") continue;  // optimization is always of a volume mesh
    else if (a == "--runs") runs = std::max(1, std::stoi(next()));
    else if (a == "--sizes") {
      sizes.clear();
      for (const auto& s : split(next())) sizes.push_back(std::stod(s));
    } else if (a == "--surfaces") surfaces = split(next());
    else if (a == "--json") json_path = next();
    else if (a == "--help" || a == "-h") {
      std::printf("tessera-bench mesh --optimize LIST [--runs N] [--sizes a,b] [--surfaces a,b] [--json FILE]\n");
      return 0;
    } else {
      std::fprintf(stderr, "tessera-bench mesh --optimize: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  const auto seq = tessera::optimize::parse_optimizers(list);
  std::printf("mesh --optimize %s: median of %d runs (CPU s); targets: min dihedral >= 15 deg, "
              "total time <= CGAL's\n", list.c_str(), runs);
  std::printf("%-7s %5s | %7s %7s %5s | %7s %7s %5s | %6s %6s | %6s %6s | %5s %5s | %7s %7s\n", "surface",
              "size", "opt_us", "opt_cg", "ratio", "tot_us", "tot_cg", "ratio", "min_us", "min_cg",
              "max_us", "max_cg", "<15us", "<15cg", "V_us", "V_cg");
  nlohmann::json j;
  j["benchmark"] = "mesh_optimize";
  j["optimize"] = list;
  j["runs"] = runs;
  j["cases"] = nlohmann::json::array();
  for (const std::string& name : surfaces) {
    const auto& cs = tessera::oracles::find_implicit(name);
    for (double size : sizes) {
      std::vector<Run> a, b;
      for (int k = 0; k < runs; ++k) {
        a.push_back(ours_run(cs, size, seq));
        b.push_back(cgal_run(cs, size, seq));
      }
      const Run us = median(a), them = median(b);
      const double ro = us.seconds_optimize / them.seconds_optimize, rt = us.seconds_total / them.seconds_total;
      std::printf("%-7s %5.3f | %7.2f %7.2f %5.2f | %7.2f %7.2f %5.2f | %6.2f %6.2f | %6.1f %6.1f | %5zu %5zu | %7zu %7zu\n",
                  name.c_str(), size, us.seconds_optimize, them.seconds_optimize, ro, us.seconds_total,
                  them.seconds_total, rt, us.q.min_dihedral_deg, them.q.min_dihedral_deg,
                  us.q.max_dihedral_deg, them.q.max_dihedral_deg, us.q.cells_below_15deg,
                  them.q.cells_below_15deg, us.vertices, them.vertices);
      std::fflush(stdout);
      j["cases"].push_back({{"surface", name},
                            {"size", size},
                            {"tessera", to_json(us)},
                            {"cgal", to_json(them)},
                            {"optimize_time_ratio", ro},
                            {"total_time_ratio", rt},
                            {"min_dihedral_target_met", us.q.min_dihedral_deg >= 15.0}});
    }
  }
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    if (!out) throw std::runtime_error("cannot write --json file " + json_path);
    out << j.dump(2) << "\n";
  }
  return 0;
}
