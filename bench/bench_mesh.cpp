// SPDX-License-Identifier: MIT
// tessera-bench mesh: tessera's Delaunay-refinement mesher vs CGAL on the same implicit surfaces
// (the same f, the same bounding ball of radius 1.6, relative intersection accuracy 1e-6).
// Surface: CGAL::make_surface_mesh with Surface_mesh_default_criteria_3(angle 30, size s,
// distance s/10) and Manifold_tag vs refine::mesh_domain(surface_only). With --volume: CGAL
// make_mesh_3 without optimizers (facet angle 30, size s, distance s/10, radius-edge 2, cell size
// s) vs refine::mesh_domain. Reports CPU time, vertices, topology and min angle; medians of --runs.
// Flags: --volume, --runs N (default 3), --sizes a,b (default 0.05,0.02),
// --surfaces a,b (default sphere,torus,tangle,genus2), --json FILE.
#include <CGAL/Complex_2_in_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/make_surface_mesh.h>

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
#include "tessera/refine/mesher.h"

namespace {

// CPU time of the process: both meshers are single-threaded, and CPU time is far less
// sensitive than wall time to other jobs on a shared machine.
double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct Run {
  double seconds = 0;
  std::size_t vertices = 0;
  tessera::refine::SurfaceStats stats;
  std::size_t cells = 0;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// ---- CGAL surface mesher ----------------------------------------------------------------------

using SmTr = CGAL::Surface_mesh_default_triangulation_3;
using SmC2t3 = CGAL::Complex_2_in_triangulation_3<SmTr>;
using SmGT = SmTr::Geom_traits;

struct SmFunction {
  const tessera::oracles::ScalarFunction* f;
  SmGT::FT operator()(const SmGT::Point_3& p) const { return (*f)(tessera::Point3{p.x(), p.y(), p.z()}); }
};

template <class Tr, class FacetRange>
tessera::TriangleSurface to_surface(const FacetRange& facets) {
  tessera::TriangleSurface s;
  std::map<typename Tr::Vertex_handle, tessera::Index> ids;
  auto id = [&](typename Tr::Vertex_handle v) {
    auto [it, fresh] = ids.emplace(v, tessera::Index(s.vertices.size()));
    if (fresh) s.vertices.push_back({v->point().x(), v->point().y(), v->point().z()});
    return it->second;
  };
  for (const auto& f : facets) {
    std::array<tessera::Index, 3> t;
    int j = 0;
    for (int k = 0; k < 4; ++k)
      if (k != f.second) t[j++] = id(f.first->vertex(k));
    s.triangles.push_back(t);
  }
  return s;
}

Run cgal_surface(const tessera::oracles::CatalogSurface& cs, double size) {
  Run r;
  const double t0 = cpu_seconds();
  SmTr tr;
  SmC2t3 c2t3(tr);
  const double R = cs.bounding_radius;
  CGAL::Implicit_surface_3<SmGT, SmFunction> surface(SmFunction{&cs.f}, SmGT::Sphere_3(CGAL::ORIGIN, R * R), 1e-6);
  CGAL::Surface_mesh_default_criteria_3<SmTr> criteria(30.0, size, size / 10);
  CGAL::make_surface_mesh(c2t3, surface, criteria, CGAL::Manifold_tag());
  r.seconds = cpu_seconds() - t0;
  std::vector<SmTr::Facet> facets(c2t3.facets_begin(), c2t3.facets_end());
  const auto s = to_surface<SmTr>(facets);
  r.stats = tessera::refine::surface_topology(s);
  r.vertices = tr.number_of_vertices();
  return r;
}

// ---- CGAL Mesh_3 --------------------------------------------------------------------------------

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using MDomain = CGAL::Labeled_mesh_domain_3<K>;
using MTr = CGAL::Mesh_triangulation_3<MDomain, CGAL::Default, CGAL::Sequential_tag>::type;
using MC3t3 = CGAL::Mesh_complex_3_in_triangulation_3<MTr>;
using MCriteria = CGAL::Mesh_criteria_3<MTr>;

Run cgal_volume(const tessera::oracles::CatalogSurface& cs, double size) {
  namespace params = CGAL::parameters;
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
  r.seconds = cpu_seconds() - t0;
  std::vector<MTr::Facet> facets(c3t3.facets_in_complex_begin(), c3t3.facets_in_complex_end());
  const auto s = to_surface<MTr>(facets);
  r.stats = tessera::refine::surface_topology(s);
  r.vertices = c3t3.triangulation().number_of_vertices();
  r.cells = c3t3.number_of_cells_in_complex();
  return r;
}

// ---- tessera ------------------------------------------------------------------------------------

Run ours(const tessera::oracles::CatalogSurface& cs, double size, bool volume) {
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
  opt.surface_only = !volume;
  opt.measure = false;  // measured below, outside the timed region (as for CGAL)
  const double t0 = cpu_seconds();
  // The oracle's construction (bounding-sphere check) and initial points are part of the run,
  // as CGAL's domain construction and initial points are part of its.
  const auto oracle = tessera::oracles::ImplicitOracle::from_catalog(cs.name, io);
  const auto res = tessera::refine::mesh_domain(oracle, opt);
  r.seconds = cpu_seconds() - t0;
  r.stats = tessera::refine::surface_topology(res.surface);
  r.vertices = volume ? res.volume.vertices.size() : r.stats.vertices;
  r.cells = res.volume.tets.size();
  return r;
}

Run median(std::vector<Run> runs) {
  std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.seconds < b.seconds; });
  return runs[runs.size() / 2];
}

nlohmann::json to_json(const Run& r) {
  return {{"seconds", r.seconds},
          {"vertices", r.vertices},
          {"cells", r.cells},
          {"surface_facets", r.stats.facets},
          {"components", r.stats.components},
          {"euler_characteristic", r.stats.euler_characteristic},
          {"manifold", r.stats.manifold},
          {"min_facet_angle_deg", r.stats.min_facet_angle_deg}};
}

}  // namespace

int bench_mesh(int argc, char** argv) {
  bool volume = false;
  int runs = 3;
  std::vector<double> sizes = {0.05, 0.02};
  std::vector<std::string> surfaces = {"sphere", "torus", "tangle", "genus2"};
  std::string json_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error("missing value after " + a);
      return argv[++i];
    };
    if (a == "--volume") volume = true;
    else if (a == "--runs") runs = std::max(1, std::stoi(next()));
    else if (a == "--sizes") {
      sizes.clear();
      for (const auto& s : split(next())) sizes.push_back(std::stod(s));
    } else if (a == "--surfaces") surfaces = split(next());
    else if (a == "--json") json_path = next();
    else if (a == "--help" || a == "-h") {
      std::printf("tessera-bench mesh [--volume] [--runs N] [--sizes a,b] [--surfaces a,b] [--json FILE]\n");
      return 0;
    } else {
      std::fprintf(stderr, "tessera-bench mesh: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  std::printf("mesh (%s): median of %d runs; time ratio = tessera / CGAL (target <= 0.5)\n",
              volume ? "volume, CGAL make_mesh_3 without optimizers" : "surface, CGAL make_surface_mesh",
              runs);
  std::printf("%-8s %5s | %8s %8s %6s | %8s %8s %6s | %9s %9s | %7s %7s\n", "surface", "size", "t_ours",
              "t_cgal", "ratio", "V_ours", "V_cgal", "ratio", "chi ours", "chi cgal", "ang_us", "ang_cg");
  nlohmann::json j;
  j["benchmark"] = "mesh";
  j["mode"] = volume ? "volume" : "surface";
  j["runs"] = runs;
  j["cases"] = nlohmann::json::array();
  for (const std::string& name : surfaces) {
    const auto& cs = tessera::oracles::find_implicit(name);
    for (double size : sizes) {
      std::vector<Run> a, b;
      for (int k = 0; k < runs; ++k) {
        a.push_back(ours(cs, size, volume));
        b.push_back(volume ? cgal_volume(cs, size) : cgal_surface(cs, size));
      }
      const Run us = median(a), them = median(b);
      const double tr = us.seconds / them.seconds, vr = double(us.vertices) / double(them.vertices);
      std::printf("%-8s %5.3f | %8.3f %8.3f %6.2f | %8zu %8zu %6.2f | %2d/%-6ld %2d/%-6ld | %7.2f %7.2f\n",
                  name.c_str(), size, us.seconds, them.seconds, tr, us.vertices, them.vertices, vr,
                  us.stats.components, us.stats.euler_characteristic, them.stats.components,
                  them.stats.euler_characteristic, us.stats.min_facet_angle_deg,
                  them.stats.min_facet_angle_deg);
      std::fflush(stdout);
      j["cases"].push_back({{"surface", name},
                            {"size", size},
                            {"tessera", to_json(us)},
                            {"cgal", to_json(them)},
                            {"time_ratio", tr},
                            {"vertex_ratio", vr},
                            {"same_topology", us.stats.components == them.stats.components &&
                                                  us.stats.euler_characteristic == them.stats.euler_characteristic},
                            {"min_angle_not_worse", us.stats.min_facet_angle_deg >= them.stats.min_facet_angle_deg}});
    }
  }
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    if (!out) throw std::runtime_error("cannot write --json file " + json_path);
    out << j.dump(2) << "\n";
  }
  return 0;
}
