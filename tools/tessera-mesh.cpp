// SPDX-License-Identifier: MIT
// tessera-mesh: mesh a domain (implicit surface, closed triangle surface, labeled image) by
// Delaunay refinement. Flags and JSON keys: the design guide's stable contract.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "tessera/common/error.h"
#include "tessera/common/log.h"
#include "tessera/common/resources.h"
#include "tessera/io/image.h"
#include "tessera/io/io_util.h"
#include "tessera/io/surface.h"
#include "tessera/io/tet_mesh.h"
#include "tessera/kernel/predicate_stats.h"
#include "tessera/optimize/optimizer.h"
#include "tessera/optimize/quality.h"
#include "tessera/oracles/implicit_oracle.h"
#include "tessera/oracles/label_image_oracle.h"
#include "tessera/oracles/label_sizing.h"
#include "tessera/oracles/nested_surface_oracle.h"
#include "tessera/oracles/surface_oracle.h"
#include "tessera/refine/mesh_complex.h"
#include "tessera/refine/mesher.h"
#include "quality_json.h"
#include "tool_support.h"

using namespace tessera;

namespace {

struct Options {
  std::string implicit, implicit_expr, image, out, stats_json, optimize;
  double optimize_seconds = 0;
  std::vector<std::string> surfaces;     // --surface, repeatable: several give nested labels
  std::vector<std::string> label_sizes;  // --label-cell-size L:S, repeatable
  std::string label_size_file;           // --label-cell-size-file F, lines "L S"
  std::string image_interpolation = "trilinear";  // --image-interpolation nearest|trilinear
  double bounding_radius = 0;
  refine::MeshOptions mesh;
  bool list_implicit = false, quiet = false;
  bool bounding_radius_given = false;  // --bounding-radius on the command line (0 or NaN is an error, not "unset")
  bool auto_vertex_budget = false;  // no --max-vertices: the budget was derived from memory
};

// Without --max-vertices, the vertex budget is what fits in memory, so that a domain far larger
// than the sizes asked for (say a stray vertex 10^10 away in an OBJ file) stops with status
// "vertex budget" instead of being killed when memory runs out. 2 KiB per vertex covers the
// measured peaks (volume meshing with every optimizer: ~1.8 KB per vertex at 10^5 vertices,
// 1.4 KB at 1.8 x 10^6; surface only ~1.4 KB). Returns true when the memory bound was lower than
// the library's default and replaced it.
bool memory_vertex_budget(std::size_t& max_vertices) {
  const std::uint64_t mem = usable_memory_bytes();
  if (mem == 0) return false;
  const std::uint64_t fits = mem / 10 * 8 / 2048;
  if (fits >= max_vertices) return false;
  max_vertices = std::size_t(fits);
  return true;
}

std::unique_ptr<oracles::Oracle> make_oracle(const Options& o) {
  const int given = int(!o.implicit.empty()) + int(!o.implicit_expr.empty()) + int(!o.surfaces.empty()) +
                    int(!o.image.empty());
  if (given != 1)
    throw tools::UsageError("give exactly one domain: --implicit NAME, --implicit-expr EXPR, --surface FILE (repeatable) or --image FILE");
  if (o.bounding_radius_given && !(o.bounding_radius > 0 && std::isfinite(o.bounding_radius)))
    throw tools::UsageError("--bounding-radius " + std::to_string(o.bounding_radius) + ": must be finite and > 0");
  if (!o.implicit.empty()) {
    oracles::ImplicitOptions io;
    if (o.bounding_radius > 0) io.bounding_sphere = {{0, 0, 0}, o.bounding_radius};
    return std::make_unique<oracles::ImplicitOracle>(oracles::ImplicitOracle::from_catalog(o.implicit, io));
  }
  if (!o.implicit_expr.empty()) {
    if (!(o.bounding_radius > 0))
      throw tools::UsageError("--implicit-expr needs --bounding-radius R > 0 (an origin-centred ball enclosing the surface)");
    oracles::ImplicitOptions io;
    io.bounding_sphere = {{0, 0, 0}, o.bounding_radius};
    return std::make_unique<oracles::ImplicitOracle>(oracles::ImplicitOracle::from_expression(o.implicit_expr, io));
  }
  if (o.surfaces.size() == 1) {
    TriangleSurface s = io::read_surface(o.surfaces[0]);
    try {  // the oracle's checks (closed, manifold, ...) do not know the file: name it
      return std::make_unique<oracles::SurfaceOracle>(std::move(s));
    } catch (const InvalidInput& e) {
      throw InvalidInput("--surface " + o.surfaces[0] + ": " + e.what());
    }
  }
  if (!o.surfaces.empty()) {  // several closed surfaces: label 1 + index of the innermost one
    std::vector<TriangleSurface> list;
    oracles::NestedSurfaceOptions no;
    for (const auto& f : o.surfaces) {
      list.push_back(io::read_surface(f));
      no.names.push_back("--surface " + f);
    }
    return std::make_unique<oracles::NestedSurfaceOracle>(std::move(list), no);
  }
  oracles::LabelImageOptions lo;
  if (o.image_interpolation == "trilinear") lo.interpolation = oracles::LabelInterpolation::Trilinear;
  else if (o.image_interpolation == "nearest") lo.interpolation = oracles::LabelInterpolation::Nearest;
  else
    throw tools::UsageError("--image-interpolation " + o.image_interpolation +
                            ": expected trilinear or nearest");
  return std::make_unique<oracles::LabelImageOracle>(io::read_image(o.image), lo);
}

// One "L:S" (flag) or "L S" (file line) entry: an integer label >= 1 and a size > 0.
bool parse_label_size(const std::string& text, char sep, int& label, double& size) {
  const auto pos = sep == ':' ? text.find(':') : text.find_first_of(" \t");
  if (pos == std::string::npos) return false;
  const std::string l = text.substr(0, pos);
  std::string s = text.substr(pos + 1);
  if (sep != ':') {
    const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t\r");
    if (b == std::string::npos) return false;
    s = s.substr(b, e - b + 1);
  }
  if (l.empty() || s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long lv = std::strtol(l.c_str(), &end, 10);
  if (*end != '\0' || errno != 0 || lv < 1 || lv > 46340) return false;
  const double sv = std::strtod(s.c_str(), &end);
  if (*end != '\0' || !std::isfinite(sv) || !(sv > 0)) return false;
  label = int(lv);
  size = sv;
  return true;
}

oracles::LabelSizes label_sizes(const Options& o) {
  oracles::LabelSizes out;
  auto add = [&](int l, double s, const std::string& where) {
    if (!out.emplace(l, s).second)
      throw tools::UsageError(where + ": label " + std::to_string(l) + " is given a cell size twice");
  };
  for (const auto& t : o.label_sizes) {
    int l;
    double s;
    if (!parse_label_size(t, ':', l, s))
      throw tools::UsageError("--label-cell-size '" + t + "': expected L:S with an integer label L >= 1 and a size S > 0");
    add(l, s, "--label-cell-size " + t);
  }
  if (!o.label_size_file.empty()) {
    std::ifstream in(o.label_size_file);
    std::error_code ec;
    if (!in || std::filesystem::is_directory(o.label_size_file, ec))  // a directory opens, reads as empty
      throw tools::UsageError("--label-cell-size-file " + o.label_size_file + ": cannot open");
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      const auto b = line.find_first_not_of(" \t\r");
      if (b == std::string::npos) continue;  // blank or comment
      line = line.substr(b, line.find_last_not_of(" \t\r") - b + 1);
      int l;
      double s;
      const std::string where = o.label_size_file + ":" + std::to_string(n);
      if (!parse_label_size(line, ' ', l, s))
        throw tools::UsageError(where + ": expected 'L S' with an integer label L >= 1 and a size S > 0, got '" + io::detail::printable(line) + "'");
      add(l, s, where);
    }
  }
  return out;
}

int run(Options& o) {
  tools::configure_logging(o.quiet);
  if (o.list_implicit) {
    for (const auto& s : oracles::implicit_catalog())
      std::printf("%-12s %s   (%s)\n", s.name.c_str(), s.formula.c_str(), s.description.c_str());
    return tools::kOk;
  }
  std::vector<optimize::Optimizer> optimizers;
  if (!o.optimize.empty()) {
    optimizers = optimize::parse_optimizers(o.optimize);  // InvalidInput names the bad entry
    if (o.mesh.surface_only)
      throw tools::UsageError("--optimize " + o.optimize + ": the optimizers work on volume meshes (drop --surface-only)");
  }
  if (!o.out.empty()) {
    const bool ok = io::is_tet_mesh_file(o.out) || (o.mesh.surface_only && io::is_surface_file(o.out));
    if (!ok)
      throw tools::UsageError("--out " + o.out + ": unsupported extension (" +
                              (o.mesh.surface_only ? ".mesh .vtu .msh .off .obj .ply .stl" : ".mesh .vtu .msh") + ")");
  }
  Timer total;
  const oracles::LabelSizes sizes = label_sizes(o);  // parse before the (possibly slow) oracle
  const auto oracle = make_oracle(o);
  refine::check_domain_scale(*oracle);  // before a default size derived from it is announced
  // Per-label cell size: the field gives sizes[label at the circumcenter], --cell-size elsewhere.
  if (!sizes.empty()) o.mesh.cell.size_field = oracles::label_sizing_field(*oracle, sizes, o.mesh.cell.size);
  // Without a size or distance bound the angle and manifold criteria alone can stop on a mesh of
  // the wrong topology (the tangle came out as 3 spheres); never hand that to a user silently.
  if (o.mesh.facet.size == 0 && o.mesh.facet.distance == 0 && !o.mesh.facet.size_field) {
    o.mesh.facet.size = oracle->bounding_sphere().radius / 20;
    o.mesh.facet.distance = o.mesh.facet.size / 10;
    log::warning("tessera-mesh: no --facet-size or --facet-distance given: using --facet-size ",
                 o.mesh.facet.size, " --facet-distance ", o.mesh.facet.distance,
                 " (bounding radius / 20 and a tenth of it)");
  }
  // Admissible but outside the termination guarantees (Shewchuk; Oudot-Rineau-Yvinec): say so
  // before a run that only a budget may end.
  if (o.mesh.facet.angle_deg > 30 && o.mesh.facet.angle_deg < 60)
    log::warning("tessera-mesh: --facet-angle ", o.mesh.facet.angle_deg,
                 " > 30: refinement may not terminate (the vertex or time budget then stops it)");
  const double rho = o.mesh.cell.radius_edge_ratio;
  if (!o.mesh.surface_only && rho >= refine::kMinRadiusEdgeRatio && rho < 2)
    log::warning("tessera-mesh: --cell-radius-edge-ratio ", rho,
                 " < 2: refinement may not terminate (the vertex or time budget then stops it)");
  if (!o.quiet) {
    o.mesh.progress = [](const refine::MeshProgress& p) {
      log::progress("tessera-mesh: ", p.phase, ": ", p.vertices, " vertices, ", p.surface_facets,
                    " surface facets, queues ", p.bad_facets, "/", p.bad_cells, ", ", p.seconds, " s");
    };
  }
  kernel::reset_predicate_stats();
  // Exudation changes vertex weights: it needs the regular triangulation from the start.
  refine::MeshComplex complex(*oracle, optimize::needs_regular(optimizers)
                                           ? delaunay::Triangulation3::Kind::regular
                                           : delaunay::Triangulation3::Kind::delaunay);
  refine::MeshResult r = refine::mesh_domain(complex, o.mesh);
  if (r.status == refine::MeshStatus::VertexBudget && o.auto_vertex_budget)
    log::warning("tessera-mesh: stopped at ", o.mesh.budget.max_vertices,
                 " vertices, the default budget (what fits in memory): the sizes asked for are small "
                 "for this domain's extent; --max-vertices raises the budget");
  nlohmann::json passes = nlohmann::json::array();
  double seconds_optimize = 0, min_dihedral_refined = 0;
  if (!optimizers.empty()) {
    Timer topt;
    min_dihedral_refined = optimize::mesh_quality(r.volume).min_dihedral_deg;
    optimize::OptimizeOptions oo;
    oo.sequence = optimizers;
    oo.facet_angle_deg = o.mesh.facet.angle_deg;
    oo.max_seconds = o.optimize_seconds;
    oo.perturb.seed = o.mesh.seed + 1;
    const optimize::OptimizeReport rep = optimize::optimize_mesh(complex, oo);
    for (const auto& p : rep.passes) {
      passes.push_back({{"name", p.name},
                        {"iterations", p.iterations},
                        {"seconds", p.seconds},
                        {"min_dihedral_before_deg", p.min_dihedral_before},
                        {"min_dihedral_after_deg", p.min_dihedral_after},
                        {"changes_tried", p.counters.tried},
                        {"changes_kept", p.counters.accepted},
                        {"stop", p.stop}});
      if (!o.quiet)
        log::progress("tessera-mesh: ", p.name, ": min dihedral ", p.min_dihedral_before, " -> ",
                  p.min_dihedral_after, " deg, ", p.counters.accepted, "/", p.counters.tried,
                  " changes kept, ", p.seconds, " s (", p.stop, ")");
    }
    refine::extract_result(complex, o.mesh, r);
    seconds_optimize = topt.seconds();
  }

  nlohmann::json j;
  const auto& s = r.surface_stats;
  if (!o.mesh.surface_only) {
    const optimize::QualityReport q = optimize::mesh_quality(r.volume);
    j = tools::quality_json(q);
    j["vertices"] = r.volume.vertices.size();
  } else {
    j["vertices"] = r.surface.vertices.size();
    j["cells"] = 0;
    j["min_facet_angle_deg"] = s.min_facet_angle_deg;
  }
  j["surface_facets"] = r.surface.triangles.size();
  j["surface_vertices"] = s.vertices;
  j["components"] = s.components;
  j["euler_characteristic"] = s.euler_characteristic;
  j["manifold"] = s.manifold;
  j["watertight"] = s.watertight;
  j["oriented"] = s.oriented;
  j["min_facet_angle_deg"] = s.min_facet_angle_deg;
  j["max_surface_distance"] = s.max_surface_distance;
  j["max_center_distance"] = s.max_center_distance;
  j["status"] = refine::to_string(r.status);
  j["max_vertices"] = o.mesh.budget.max_vertices;  // the vertex budget in force
  if (!o.image.empty()) j["image_interpolation"] = o.image_interpolation;  // the label function used
  j["encroachments"] = r.encroachments;
  j["sliver_steps"] = r.sliver_steps;
  j["sliver_budget_reached"] = r.sliver_budget_reached;
  j["missed_crossings"] = r.missed_crossings;
  j["triangulation_valid"] = r.triangulation_valid;
  j["complex_valid"] = r.complex_valid;
  j["seconds_refine"] = r.seconds_refine;
  j["seconds_optimize"] = seconds_optimize;
  if (!optimizers.empty()) {
    j["optimize"] = passes;
    j["min_dihedral_refined_deg"] = min_dihedral_refined;
  }
  if (!o.out.empty()) {
    if (!o.mesh.surface_only) {
      io::write_tet_mesh(o.out, r.volume);
    } else if (io::is_surface_file(o.out)) {
      io::write_surface(o.out, r.surface);
    } else {  // a surface in a volume-mesh format: triangles with patch refs, no cells
      TetMesh m;
      m.vertices = r.surface.vertices;
      m.triangles = r.surface.triangles;
      m.triangle_patches = r.surface.patches;
      if (m.triangle_patches.size() != m.triangles.size()) m.triangle_patches.assign(m.triangles.size(), 1);
      io::write_tet_mesh(o.out, m);
    }
  }
  j["seconds_total"] = total.seconds();
  j["peak_rss_bytes"] = peak_rss_bytes();
  j["predicates"] = tools::predicate_stats_json();
  if (!o.stats_json.empty()) tools::write_json(o.stats_json, j);

  std::printf("status %s: %zu vertices, %zu surface facets, %zu cells; %d component(s), chi %ld, %s, %s\n",
              refine::to_string(r.status), std::size_t(j["vertices"]), r.surface.triangles.size(),
              r.volume.tets.size(), s.components, s.euler_characteristic,
              s.manifold ? "manifold" : "NOT manifold", s.watertight ? "watertight" : "NOT watertight");
  std::printf("min facet angle %.2f deg, max surface distance %.3g; refine %.3f s, optimize %.3f s, total %.3f s, peak RSS %.1f MiB\n",
              s.min_facet_angle_deg, s.max_surface_distance, r.seconds_refine, seconds_optimize,
              double(j["seconds_total"]), double(peak_rss_bytes()) / (1 << 20));
  if (!o.mesh.surface_only)
    std::printf("dihedral min %.2f max %.2f deg, %zu cells below 10 deg, max radius-edge %.3f, volume %.6g\n",
                double(j["min_dihedral_deg"]), double(j["max_dihedral_deg"]), std::size_t(j["cells_below_10deg"]),
                j["max_radius_edge_ratio"].is_number() ? double(j["max_radius_edge_ratio"]) : -1.0,
                double(j["volume"]));
  if (o.mesh.validate && !(r.triangulation_valid && r.complex_valid)) {
    std::fprintf(stderr, "tessera-mesh: validation failed: %s\n", r.validation_message.c_str());
    return tools::kInvalidResult;
  }
  return tools::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  auto& fc = o.mesh.facet;
  auto& cc = o.mesh.cell;
  CLI::App app{"tessera-mesh: surface and volume meshing by Delaunay refinement"};
  app.add_option("--implicit", o.implicit, "built-in implicit surface (see --list-implicit)");
  app.add_option("--implicit-expr", o.implicit_expr, "implicit function f(x,y,z), negative inside");
  app.add_option("--bounding-radius", o.bounding_radius, "radius of an origin-centred ball enclosing the surface");
  app.add_option("--surface", o.surfaces,
                 "closed triangle surface (.off .obj .stl .ply); repeat for several disjoint or nested surfaces "
                 "(label 1 + index of the innermost surface enclosing a point)")
      ->allow_extra_args(false);
  app.add_option("--image", o.image, "labeled image (.nrrd .inr), label 0 outside");
  app.add_option("--image-interpolation", o.image_interpolation,
                 "label function of --image: trilinear (default, CGAL's: a smooth boundary) or nearest (voxel faces: the staircase, "
                 "exact crossings, no structure missed)");
  app.add_flag("--list-implicit", o.list_implicit, "list the built-in implicit surfaces");
  app.add_option("--facet-angle", fc.angle_deg, "lower bound on facet angles, degrees (default 30)");
  app.add_option("--facet-size", fc.size, "upper bound on surface Delaunay ball radii");
  app.add_option("--facet-distance", fc.distance, "upper bound on facet circumcenter to surface distance");
  app.add_option("--cell-radius-edge-ratio", cc.radius_edge_ratio, "upper bound on cell radius-edge ratio (default 2)");
  app.add_option("--cell-size", cc.size, "upper bound on cell circumradii");
  app.add_option("--cell-min-dihedral", cc.min_dihedral_deg,
                 "lower bound on cell dihedral angles, degrees (default 5; 0 = off, CGAL's criteria only)");
  app.add_option("--label-cell-size", o.label_sizes, "cell size S for subdomain label L (L:S, repeatable; "
                 "other labels use --cell-size)")->allow_extra_args(false);
  app.add_option("--label-cell-size-file", o.label_size_file, "per-label cell sizes: lines 'L S' (# comments)");
  app.add_flag("--surface-only", o.mesh.surface_only, "mesh the surface only");
  app.add_option("--optimize", o.optimize, "optimizers, comma-separated: odt,lloyd,perturb,exude (run in that order)");
  app.add_option("--optimize-max-seconds", o.optimize_seconds, "time limit of the optimizers together (default: none)");
  app.add_option("--seed", o.mesh.seed, "seed of randomized choices")->check(tools::nonnegative_integer);
  app.add_option("--max-vertices", o.mesh.budget.max_vertices,
                 "vertex budget (status 'vertex budget' when reached; default: what fits in 80% of the "
                 "usable memory at 2 KiB per vertex, at most 50 million)")
      ->check(tools::positive_integer);
  app.add_option("--max-seconds", o.mesh.budget.max_seconds, "time budget in seconds (status 'time budget')");
  app.add_flag("--validate", o.mesh.validate, "validate the triangulation at the end; exit 3 if invalid");
  app.add_option("--out", o.out, "output mesh (.mesh .vtu .msh; surfaces also .off .obj .ply .stl)");
  app.add_option("--stats-json", o.stats_json, "write statistics as JSON");
  app.add_flag("--quiet", o.quiet, "no progress on stderr");
  if (const auto status = tools::parse_command_line(app, argc, argv, "tessera-mesh")) return *status;
  o.bounding_radius_given = app.count("--bounding-radius") > 0;
  if (app.count("--max-vertices") == 0) o.auto_vertex_budget = memory_vertex_budget(o.mesh.budget.max_vertices);
  return tools::run_tool("tessera-mesh", [&] { return run(o); });
}
