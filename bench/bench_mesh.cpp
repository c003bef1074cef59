// SPDX-License-Identifier: MIT
// tessera-bench mesh: tessera's Delaunay-refinement mesher vs CGAL on the same implicit surfaces
// (the same f, the same bounding ball of radius 1.6, relative intersection accuracy 1e-6).
// Surface: CGAL::make_surface_mesh with Surface_mesh_default_criteria_3(angle 30, size s,
// distance s/10) and Manifold_tag vs refine::mesh_domain(surface_only). With --volume: CGAL
// make_mesh_3 without optimizers (facet angle 30, size s, distance s/10, radius-edge 2, cell size
// s) vs refine::mesh_domain. Reports CPU time, vertices, topology and min angle; medians of --runs
// (the min-angle columns are those of the median-time run, plus the range over CGAL's runs, and
// the percentage of surface triangles with a smallest angle below 31 degrees: the near-bound tail).
// Labeled image rows (volume only): a synthetic 100^3 image with three nested labels (a ball of
// label 1 holding two disjoint balls of labels 2 and 3, spacing 1), CGAL
// Labeled_mesh_domain_3::create_labeled_image_mesh_domain on a CGAL::Image_3 built from the same
// voxels in memory vs LabelImageOracle, criteria as above with s in voxels (--image-sizes).
// CGAL's labeled-image function interpolates labels trilinearly; rows "image100-tri" use our
// LabelInterpolation::Trilinear (the default), the same function as CGAL's: the comparison of
// like with like. Rows "image100" use our nearest-voxel function (a different domain: the
// staircase of voxel faces, whose steps get refined when the facet distance is below the voxel
// size), kept to measure that label function.
// Polyhedral rows: the shared triangle surfaces (../shared/data/meshes next to the source tree,
// or --data-dir), CGAL Polyhedral_mesh_domain_3 over a Surface_mesh + make_mesh_3 vs
// SurfaceOracle + mesh_domain, s = --mesh-sizes times the bounding-box diagonal. Without
// --volume these rows compare surfaces: CGAL's make_mesh_3 with facet criteria only (no cell
// criterion, so cells are never refined; CGAL 5.5's make_surface_mesh has no polyhedral
// oracle) vs surface_only.
// Flags: --volume, --runs N (default 3), --sizes a,b (default 0.05,0.02),
// --surfaces a,b (default sphere,torus,tangle,genus2), --cases implicit,image,polyhedra (default
// all; image rows need --volume), --image-sizes a,b (voxels, default 4,2), --meshes a,b (default
// spot,rocker-arm,fandisk), --mesh-sizes a,b (fractions of the diagonal, default 0.02,0.01),
// --data-dir DIR, --json FILE, --cell-min-dihedral D (our extra cell criterion, default 5
// degrees: refinement removes slivers below it; 0 compares CGAL's criteria only; the times and
// vertex counts include its cost). `--optimize` anywhere hands the whole command line to
// bench_mesh_optimize (the optimizers' benchmark, in its own file).
#include <CGAL/Complex_2_in_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Image_3.h>
#include <CGAL/Polyhedral_mesh_domain_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/make_surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tessera/oracles/implicit_catalog.h"
#include "tessera/oracles/implicit_oracle.h"
#include "tessera/oracles/label_image_oracle.h"
#include "tessera/oracles/surface_oracle.h"
#include "tessera/io/surface.h"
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
  double setup_seconds = 0;  ///< ours: oracle construction (validation, indexing), part of `seconds`
  double min_dihedral_deg = 180, max_dihedral_deg = 0;  ///< over the output cells (volume runs)
  /// Fraction of the surface triangles whose smallest angle is below 31 degrees: the tail just
  /// above the 30-degree bound, of which the mesh's minimum angle is one extreme sample.
  double below31 = 0;
};

// Smallest angle of triangle abc, degrees (atan2 of |u x v| and u.v at each corner).
double smallest_angle_deg(const tessera::Point3& a, const tessera::Point3& b, const tessera::Point3& c) {
  auto at = [](const tessera::Point3& o, const tessera::Point3& p, const tessera::Point3& q) {
    const tessera::Point3 u = p - o, v = q - o;
    return std::atan2(norm(cross(u, v)), dot(u, v));
  };
  return std::min({at(a, b, c), at(b, c, a), at(c, a, b)}) * 180.0 / M_PI;
}

// Topology and angle statistics of an output surface.
void measure_surface(const tessera::TriangleSurface& s, Run& r) {
  r.stats = tessera::refine::surface_topology(s);
  std::size_t low = 0;
  for (const auto& t : s.triangles)
    low += smallest_angle_deg(s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]]) < 31.0;
  r.below31 = s.triangles.empty() ? 0.0 : double(low) / double(s.triangles.size());
}

// The six dihedral angles of tetrahedron abcd, folded into [min, max] (degrees); the same code
// measures both meshers' cells.
void dihedrals(const tessera::Point3& a, const tessera::Point3& b, const tessera::Point3& c,
               const tessera::Point3& d, double& mn, double& mx) {
  const tessera::Point3 p[4] = {a, b, c, d};
  // Edge (i, j) is opposite edge (k, l): the angle between the faces ijk and ijl.
  static const int e[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2}, {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  for (const auto& q : e) {
    const tessera::Point3 u = p[q[1]] - p[q[0]];
    const tessera::Point3 n1 = cross(u, p[q[2]] - p[q[0]]), n2 = cross(u, p[q[3]] - p[q[0]]);
    const double den = norm(n1) * norm(n2);
    if (!(den > 0)) {
      mn = 0;
      mx = 180;
      continue;
    }
    const double ang = std::acos(std::clamp(dot(n1, n2) / den, -1.0, 1.0)) * 180.0 / M_PI;
    mn = std::min(mn, ang);
    mx = std::max(mx, ang);
  }
}

template <class C3t3>
void cgal_dihedrals(const C3t3& c3t3, Run& r) {
  for (auto it = c3t3.cells_in_complex_begin(); it != c3t3.cells_in_complex_end(); ++it) {
    tessera::Point3 q[4];
    for (int k = 0; k < 4; ++k) {
      const auto& pt = it->vertex(k)->point();
      q[k] = {CGAL::to_double(pt.x()), CGAL::to_double(pt.y()), CGAL::to_double(pt.z())};
    }
    dihedrals(q[0], q[1], q[2], q[3], r.min_dihedral_deg, r.max_dihedral_deg);
  }
}

void our_dihedrals(const tessera::TetMesh& m, Run& r) {
  for (const auto& t : m.tets)
    dihedrals(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], m.vertices[t[3]], r.min_dihedral_deg,
              r.max_dihedral_deg);
}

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
  measure_surface(s, r);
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
  measure_surface(s, r);
  r.vertices = c3t3.triangulation().number_of_vertices();
  r.cells = c3t3.number_of_cells_in_complex();
  cgal_dihedrals(c3t3, r);
  return r;
}

// ---- labeled image (synthetic, three labels) -------------------------------------------------

// A ball of label 1 (radius 45) holding a ball of label 2 (radius 18, centre +15 in x) and a
// ball of label 3 (radius 12, centre (-20, 5, 0)); voxel centres at integer coordinates 0..n-1
// (radii scale with n / 100). Nested, so no curve where three labels meet.
tessera::LabelImage three_label_image(std::size_t n) {
  tessera::LabelImage im;
  im.dims = {n, n, n};
  im.spacing = {1, 1, 1};
  im.origin = {0, 0, 0};
  im.labels.resize(n * n * n);
  const double c = 0.5 * double(n - 1), f = double(n) / 100.0;
  auto sq = [](double v) { return v * v; };
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < n; ++i) {
        const double x = double(i) - c, y = double(j) - c, z = double(k) - c;
        int v = 0;
        if (sq(x - 15 * f) + y * y + z * z < sq(18 * f)) v = 2;
        else if (sq(x + 20 * f) + sq(y - 5 * f) + z * z < sq(12 * f)) v = 3;
        else if (x * x + y * y + z * z < sq(45 * f)) v = 1;
        im.labels[im.index(i, j, k)] = static_cast<std::remove_reference_t<decltype(im.labels[0])>>(v);
      }
  return im;
}

Run cgal_image(const tessera::LabelImage& li, double size) {
  namespace params = CGAL::parameters;
  Run r;
  const double t0 = cpu_seconds();
  _image* raw = ::_createImage(li.dims[0], li.dims[1], li.dims[2], 1, li.spacing[0], li.spacing[1],
                               li.spacing[2], 1, WK_FIXED, SGN_UNSIGNED);
  if (!raw) throw std::runtime_error("CGAL _createImage failed");
  auto* data = static_cast<unsigned char*>(raw->data);
  for (std::size_t v = 0; v < li.labels.size(); ++v) data[v] = static_cast<unsigned char>(li.labels[v]);
  raw->tx = float(li.origin[0]);
  raw->ty = float(li.origin[1]);
  raw->tz = float(li.origin[2]);
  CGAL::Image_3 image(raw);
  MDomain domain = MDomain::create_labeled_image_mesh_domain(image, params::relative_error_bound = 1e-6);
  MCriteria criteria(params::facet_angle = 30, params::facet_size = size,
                     params::facet_distance = size / 10, params::cell_radius_edge_ratio = 2,
                     params::cell_size = size);
  MC3t3 c3t3 = CGAL::make_mesh_3<MC3t3>(domain, criteria, params::no_perturb(), params::no_exude());
  r.seconds = cpu_seconds() - t0;
  std::vector<MTr::Facet> facets(c3t3.facets_in_complex_begin(), c3t3.facets_in_complex_end());
  measure_surface(to_surface<MTr>(facets), r);
  r.vertices = c3t3.triangulation().number_of_vertices();
  r.cells = c3t3.number_of_cells_in_complex();
  cgal_dihedrals(c3t3, r);
  return r;
}

// ---- polyhedral surfaces ----------------------------------------------------------------------

using SMesh = CGAL::Surface_mesh<K::Point_3>;
using PDomain = CGAL::Polyhedral_mesh_domain_3<SMesh, K>;
using PTr = CGAL::Mesh_triangulation_3<PDomain, CGAL::Default, CGAL::Sequential_tag>::type;
using PC3t3 = CGAL::Mesh_complex_3_in_triangulation_3<PTr>;
using PCriteria = CGAL::Mesh_criteria_3<PTr>;

Run cgal_polyhedron(const tessera::TriangleSurface& ts, double size, bool volume) {
  namespace params = CGAL::parameters;
  Run r;
  const double t0 = cpu_seconds();
  SMesh sm;
  std::vector<SMesh::Vertex_index> vi;
  vi.reserve(ts.vertices.size());
  for (const auto& p : ts.vertices) vi.push_back(sm.add_vertex(K::Point_3(p.x, p.y, p.z)));
  for (const auto& t : ts.triangles) sm.add_face(vi[t[0]], vi[t[1]], vi[t[2]]);
  PDomain domain(sm);
  PC3t3 c3t3;
  if (volume) {
    PCriteria criteria(params::facet_angle = 30, params::facet_size = size,
                       params::facet_distance = size / 10, params::cell_radius_edge_ratio = 2,
                       params::cell_size = size);
    c3t3 = CGAL::make_mesh_3<PC3t3>(domain, criteria, params::no_perturb(), params::no_exude());
  } else {  // facet criteria only: cells are never refined
    PCriteria criteria(params::facet_angle = 30, params::facet_size = size,
                       params::facet_distance = size / 10);
    c3t3 = CGAL::make_mesh_3<PC3t3>(domain, criteria, params::no_perturb(), params::no_exude());
  }
  r.seconds = cpu_seconds() - t0;
  std::vector<PTr::Facet> facets(c3t3.facets_in_complex_begin(), c3t3.facets_in_complex_end());
  measure_surface(to_surface<PTr>(facets), r);
  r.vertices = volume ? c3t3.triangulation().number_of_vertices() : r.stats.vertices;
  r.cells = volume ? c3t3.number_of_cells_in_complex() : 0;
  if (volume) cgal_dihedrals(c3t3, r);
  return r;
}

// ---- tessera ------------------------------------------------------------------------------------

// Our cell dihedral bound (CellCriteria::min_dihedral_deg, not a CGAL criterion; our default
// unless --cell-min-dihedral says otherwise, 0 = CGAL's criteria only).
double g_min_dihedral = tessera::refine::CellCriteria{}.min_dihedral_deg;

tessera::refine::MeshOptions our_options(double size, bool volume) {
  tessera::refine::MeshOptions opt;
  opt.facet.angle_deg = 30;
  opt.facet.size = size;
  opt.facet.distance = size / 10;
  opt.cell.radius_edge_ratio = 2;
  opt.cell.size = size;
  opt.cell.min_dihedral_deg = g_min_dihedral;
  opt.surface_only = !volume;
  opt.measure = false;  // measured below, outside the timed region (as for CGAL)
  return opt;
}

Run ours_image(const tessera::LabelImage& li, double size, bool trilinear) {
  Run r;
  const double t0 = cpu_seconds();
  tessera::oracles::LabelImageOptions lo;
  lo.interpolation = trilinear ? tessera::oracles::LabelInterpolation::Trilinear
                               : tessera::oracles::LabelInterpolation::Nearest;
  const tessera::oracles::LabelImageOracle oracle(li, lo);  // copies the voxels, as CGAL does
  r.setup_seconds = cpu_seconds() - t0;
  const auto res = tessera::refine::mesh_domain(oracle, our_options(size, true));
  r.seconds = cpu_seconds() - t0;
  measure_surface(res.surface, r);
  r.vertices = res.volume.vertices.size();
  r.cells = res.volume.tets.size();
  our_dihedrals(res.volume, r);
  return r;
}

Run ours_polyhedron(const tessera::TriangleSurface& ts, double size, bool volume) {
  Run r;
  const double t0 = cpu_seconds();
  // Includes the validation (closed, manifold, oriented, exact self-intersection test), which
  // CGAL's domain does not do.
  const tessera::oracles::SurfaceOracle oracle(ts);
  r.setup_seconds = cpu_seconds() - t0;
  const auto res = tessera::refine::mesh_domain(oracle, our_options(size, volume));
  r.seconds = cpu_seconds() - t0;
  measure_surface(res.surface, r);
  r.vertices = volume ? res.volume.vertices.size() : r.stats.vertices;
  r.cells = res.volume.tets.size();
  our_dihedrals(res.volume, r);
  return r;
}


Run ours(const tessera::oracles::CatalogSurface& cs, double size, bool volume) {
  Run r;
  tessera::oracles::ImplicitOptions io;
  io.bounding_sphere = {{0, 0, 0}, cs.bounding_radius};
  io.relative_accuracy = 1e-6;
  const tessera::refine::MeshOptions opt = our_options(size, volume);
  const double t0 = cpu_seconds();
  // The oracle's construction (bounding-sphere check) and initial points are part of the run,
  // as CGAL's domain construction and initial points are part of its.
  const auto oracle = tessera::oracles::ImplicitOracle::from_catalog(cs.name, io);
  const auto res = tessera::refine::mesh_domain(oracle, opt);
  r.seconds = cpu_seconds() - t0;
  measure_surface(res.surface, r);
  r.vertices = volume ? res.volume.vertices.size() : r.stats.vertices;
  r.cells = res.volume.tets.size();
  our_dihedrals(res.volume, r);
  return r;
}

Run median(std::vector<Run> runs) {
  std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.seconds < b.seconds; });
  return runs[runs.size() / 2];
}

nlohmann::json to_json(const Run& r) {
  return {{"seconds", r.seconds},
          {"setup_seconds", r.setup_seconds},
          {"vertices", r.vertices},
          {"cells", r.cells},
          {"surface_facets", r.stats.facets},
          {"components", r.stats.components},
          {"euler_characteristic", r.stats.euler_characteristic},
          {"manifold", r.stats.manifold},
          {"min_facet_angle_deg", r.stats.min_facet_angle_deg},
          {"facets_below_31_deg_fraction", r.below31},
          {"min_dihedral_deg", r.min_dihedral_deg},
          {"max_dihedral_deg", r.max_dihedral_deg}};
}

}  // namespace

// The optimizers' benchmark (another file); weak so that this file links without it.
int bench_mesh_optimize(int argc, char** argv) __attribute__((weak));

namespace {
// One table row and one JSON case: runs both `runs` times, prints medians and ratios.
template <class Ours, class Cgal>
void row(const std::string& kind, const std::string& name, double size, int runs, Ours ours_fn, Cgal cgal_fn,
         nlohmann::json& cases) {
  std::vector<Run> a, b;
  for (int k = 0; k < runs; ++k) {
    a.push_back(ours_fn());
    b.push_back(cgal_fn());
  }
  // CGAL's make_surface_mesh seeds its initial points from the clock (CGAL::Random()), so its
  // vertex count and minimum angle change from run to run: every run's minimum angle is kept, and
  // the comparison is also made against the median over CGAL's runs.
  std::vector<double> ang_us, ang_cg;
  for (const Run& r : a) ang_us.push_back(r.stats.min_facet_angle_deg);
  for (const Run& r : b) ang_cg.push_back(r.stats.min_facet_angle_deg);
  std::vector<double> sorted_cg = ang_cg;
  std::sort(sorted_cg.begin(), sorted_cg.end());
  const double cg_median = sorted_cg[sorted_cg.size() / 2];
  const Run us = median(a), them = median(b);
  const double tr = us.seconds / them.seconds, vr = double(us.vertices) / double(them.vertices);
  std::printf("%-12s %7.4g | %8.3f %8.3f %6.2f | %8zu %8zu %6.2f | %9zu %9zu | %2d/%-6ld %2d/%-6ld | %7.2f %7.2f %5.2f-%5.2f %6.3f %6.3f | %6.2f %6.2f\n",
              name.c_str(), size, us.seconds, them.seconds, tr, us.vertices, them.vertices, vr, us.cells,
              them.cells, us.stats.components, us.stats.euler_characteristic, them.stats.components,
              them.stats.euler_characteristic, us.stats.min_facet_angle_deg, them.stats.min_facet_angle_deg,
              sorted_cg.front(), sorted_cg.back(), 100 * us.below31, 100 * them.below31, us.cells ? us.min_dihedral_deg : 0.0,
              them.cells ? them.min_dihedral_deg : 0.0);
  std::fflush(stdout);
  cases.push_back({{"kind", kind},
                   {"surface", name},
                   {"size", size},
                   {"tessera", to_json(us)},
                   {"cgal", to_json(them)},
                   {"time_ratio", tr},
                   {"vertex_ratio", vr},
                   {"same_topology", us.stats.components == them.stats.components &&
                                         us.stats.euler_characteristic == them.stats.euler_characteristic},
                   {"min_angle_not_worse", us.stats.min_facet_angle_deg >= them.stats.min_facet_angle_deg},
                   {"tessera_min_facet_angle_deg_runs", ang_us},
                   {"cgal_min_facet_angle_deg_runs", ang_cg},
                   {"min_angle_not_worse_than_cgal_median", us.stats.min_facet_angle_deg >= cg_median},
                   {"min_dihedral_not_worse", us.min_dihedral_deg >= them.min_dihedral_deg}});
}

/// The targets over all rows of this run, printed and returned for the JSON "summary": how many
/// rows meet each one, and the mean margin of the minimum facet angle above the 30-degree bound
/// both meshers were given. A mesh's minimum angle is one extreme sample of the angles just above
/// the bound, so the per-row comparison is close to a coin flip between two good meshes; the mean
/// margin over many rows (e.g. a sweep of --sizes) says which mesher is better at it.
nlohmann::json summarize(const nlohmann::json& cases, bool volume) {
  std::size_t n = 0, time_ok = 0, vert_ok = 0, topo_ok = 0, ang_ok = 0, ang_med_ok = 0, dih_ok = 0;
  double margin_us = 0, margin_cg = 0;
  for (const auto& c : cases) {
    ++n;
    time_ok += c["time_ratio"].get<double>() <= 0.5;
    const double vr = c["vertex_ratio"].get<double>();
    vert_ok += vr >= 0.75 && vr <= 1.25;
    topo_ok += c["same_topology"].get<bool>();
    ang_ok += c["min_angle_not_worse"].get<bool>();
    ang_med_ok += c["min_angle_not_worse_than_cgal_median"].get<bool>();
    dih_ok += c["min_dihedral_not_worse"].get<bool>();
    margin_us += c["tessera"]["min_facet_angle_deg"].get<double>() - 30;
    margin_cg += c["cgal"]["min_facet_angle_deg"].get<double>() - 30;
  }
  if (n == 0) return nlohmann::json::object();
  margin_us /= double(n);
  margin_cg /= double(n);
  std::printf("summary over %zu rows: time ratio <= 0.5 on %zu, vertex ratio in [0.75, 1.25] on %zu, same topology on %zu, "
              "min angle >= CGAL's on %zu (>= CGAL's median on %zu)",
              n, time_ok, vert_ok, topo_ok, ang_ok, ang_med_ok);
  if (volume) std::printf(", min dihedral >= CGAL's on %zu", dih_ok);
  std::printf("; mean min angle above the 30-degree bound: tessera %.3f, CGAL %.3f degrees\n", margin_us, margin_cg);
  nlohmann::json s = {{"rows", n},
                      {"time_ratio_le_0_5", time_ok},
                      {"vertex_ratio_within_25_percent", vert_ok},
                      {"same_topology", topo_ok},
                      {"min_angle_not_worse", ang_ok},
                      {"min_angle_not_worse_than_cgal_median", ang_med_ok},
                      {"tessera_mean_min_angle_margin_deg", margin_us},
                      {"cgal_mean_min_angle_margin_deg", margin_cg}};
  if (volume) s["min_dihedral_not_worse"] = dih_ok;
  return s;
}

std::string default_data_dir() {
  // The source tree's sibling ../shared/data (this file is <source>/bench/bench_mesh.cpp).
  return (std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "shared" / "data").string();
}
}  // namespace

int bench_mesh(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--optimize") {
      if (!bench_mesh_optimize) {
        std::fprintf(stderr, "tessera-bench mesh --optimize: the optimizer benchmark (bench_mesh_optimize) is not built in this version\n");
        return 2;
      }
      return bench_mesh_optimize(argc, argv);
    }
  bool volume = false;
  int runs = 3;
  std::vector<double> sizes = {0.05, 0.02}, image_sizes = {4, 2}, mesh_sizes = {0.02, 0.01};
  std::vector<std::string> surfaces = {"sphere", "torus", "tangle", "genus2"};
  std::vector<std::string> cases = {"implicit", "image", "polyhedra"};
  std::vector<std::string> meshes = {"spot", "rocker-arm", "fandisk"};
  std::string json_path, data_dir = default_data_dir();
  auto numbers = [](const std::string& v) {
    std::vector<double> out;
    for (const auto& s : split(v)) out.push_back(std::stod(s));
    return out;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error("missing value after " + a);
      return argv[++i];
    };
    if (a == "--volume") volume = true;
    else if (a == "--runs") runs = std::max(1, std::stoi(next()));
    else if (a == "--sizes") sizes = numbers(next());
    else if (a == "--surfaces") surfaces = split(next());
    else if (a == "--cases") cases = split(next());
    else if (a == "--image-sizes") image_sizes = numbers(next());
    else if (a == "--meshes") meshes = split(next());
    else if (a == "--mesh-sizes") mesh_sizes = numbers(next());
    else if (a == "--data-dir") data_dir = next();
    else if (a == "--json") json_path = next();
    else if (a == "--cell-min-dihedral") g_min_dihedral = std::stod(next());
    else if (a == "--help" || a == "-h") {
      std::printf("tessera-bench mesh [--volume] [--runs N] [--sizes a,b] [--surfaces a,b] [--cases implicit,image,polyhedra]\n"
                  "                   [--image-sizes a,b] [--meshes a,b] [--mesh-sizes a,b] [--data-dir DIR] [--json FILE]\n"
                  "                   [--cell-min-dihedral D]   (ours; default 5, 0 = CGAL's criteria only)\n"
                  "tessera-bench mesh --optimize ...   (the optimizers' benchmark)\n");
      return 0;
    } else {
      std::fprintf(stderr, "tessera-bench mesh: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  auto wants = [&](const char* c) { return std::find(cases.begin(), cases.end(), c) != cases.end(); };
  for (const auto& c : cases)
    if (c != "implicit" && c != "image" && c != "polyhedra") {
      std::fprintf(stderr, "tessera-bench mesh: unknown case '%s' (implicit, image, polyhedra)\n", c.c_str());
      return 2;
    }
  std::printf("mesh (%s): median of %d runs, CPU seconds; time ratio = tessera / CGAL (target <= 0.5)\n",
              volume ? "volume, CGAL make_mesh_3 without optimizers" : "surface, CGAL make_surface_mesh (implicit) / make_mesh_3 facets only (polyhedra)",
              runs);
  std::printf("%-12s %7s | %8s %8s %6s | %8s %8s %6s | %9s %9s | %9s %9s | %7s %7s %11s %6s %6s | %6s %6s\n", "case", "size",
              "t_ours", "t_cgal", "ratio", "V_ours", "V_cgal", "ratio", "C_ours", "C_cgal", "chi ours", "chi cgal",
              "ang_us", "ang_cg", "cg_runs_range", "<31%us", "<31%cg", "dih_us", "dih_cg");
  nlohmann::json j;
  j["benchmark"] = "mesh";
  j["mode"] = volume ? "volume" : "surface";
  j["runs"] = runs;
  j["ours_cell_min_dihedral_deg"] = g_min_dihedral;
  j["cases"] = nlohmann::json::array();
  if (wants("implicit"))
    for (const std::string& name : surfaces) {
      const auto& cs = tessera::oracles::find_implicit(name);
      for (double size : sizes)
        row("implicit", name, size, runs, [&] { return ours(cs, size, volume); },
            [&] { return volume ? cgal_volume(cs, size) : cgal_surface(cs, size); }, j["cases"]);
    }
  if (wants("image") && volume) {
    const tessera::LabelImage image = three_label_image(100);
    // "image100": our nearest-voxel label function; "image100-tri": trilinear (default), as CGAL's.
    for (double size : image_sizes)
      for (bool tri : {false, true})
        row("image", tri ? "image100-tri" : "image100", size, runs, [&] { return ours_image(image, size, tri); },
            [&] { return cgal_image(image, size); }, j["cases"]);
  }
  if (wants("polyhedra"))
    for (const std::string& name : meshes) {
      const std::string path = data_dir + "/meshes/" + name + ".obj";
      const tessera::TriangleSurface ts = tessera::io::read_surface(path);
      tessera::oracles::Box3 box{ts.vertices[0], ts.vertices[0]};
      for (const auto& p : ts.vertices)
        for (std::size_t k = 0; k < 3; ++k) {
          box.lo[k] = std::min(box.lo[k], p[k]);
          box.hi[k] = std::max(box.hi[k], p[k]);
        }
      const double diag = distance(box.lo, box.hi);
      for (double f : mesh_sizes) {
        const double size = f * diag;
        row("polyhedron", name, size, runs, [&] { return ours_polyhedron(ts, size, volume); },
            [&] { return cgal_polyhedron(ts, size, volume); }, j["cases"]);
      }
    }
  j["summary"] = summarize(j["cases"], volume);
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    if (!out) throw std::runtime_error("cannot write --json file " + json_path);
    out << j.dump(2) << "\n";
  }
  return 0;
}
