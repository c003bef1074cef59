// SPDX-License-Identifier: MIT
// tessera-delaunay: triangulate points (3D or 4D, Delaunay or regular) and report statistics.
// The flags and JSON keys are the stable contract of the design guide.
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "tessera/common/error.h"
#include "tessera/common/log.h"
#include "tessera/common/resources.h"
#include "tessera/delaunay/point_sets.h"
#include "tessera/delaunay/triangulation3.h"
#include "tessera/delaunay/triangulation4.h"
#include "tessera/io/xyz.h"
#include "tessera/kernel/predicate_stats.h"
#include "tool_support.h"

using namespace tessera;
namespace {

struct Options {
  std::string input, out, stats_json, distribution = "uniform";
  std::optional<std::size_t> random;
  std::uint64_t seed = 1;
  int dim = 3;
  bool weighted = false, validate = false, quiet = false;
  double max_weight = 1e-4;
};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// Writes the finite cells, one line of vertex indices (input order) each, after the vertices.
template <class Cells, class Points>
void write_cells(const std::string& path, const Points& points, const Cells& cells, int dim) {
  std::ofstream out(path);
  if (!out) throw InvalidInput("--out " + path + ": cannot open for writing");
  out.precision(17);
  out << "# tessera-delaunay cells: " << points.size() << " vertices (dim " << dim << "), "
      << cells.size() << " cells; vertex lines 'v x y z[ t]', cell lines 'c i j k l[ m]'\n";
  for (const auto& p : points) {
    out << "v";
    for (int k = 0; k < dim; ++k) out << ' ' << p[k];
    out << '\n';
  }
  for (const auto& c : cells) {
    out << "c";
    for (auto v : c) out << ' ' << v;
    out << '\n';
  }
  if (!out) throw InvalidInput("--out " + path + ": write failed");
}

// Refuses a point count whose triangulation cannot fit in memory, before allocating anything:
// bytes per point measured with --stats-json peak RSS at 10^6 points (3D: 265 B uniform, 306 B
// weighted; 4D: 1.3 KB), with margin.
void check_memory(std::size_t n, int dim, const std::string& what) {
  const double per_point = dim == 3 ? 400.0 : 1600.0;
  const double need = per_point * double(n), have = double(usable_memory_bytes());
  if (have > 0 && need > have) {
    char msg[160];
    std::snprintf(msg, sizeof msg, ": %zu points need about %.1f GiB for a %dD triangulation, usable memory is %.1f GiB",
                  n, need / 1073741824.0, dim, have / 1073741824.0);
    throw tools::UsageError(what + msg);
  }
}

// Runs `insert`, prefixing the triangulation's InvalidInput (all points coplanar, a NaN
// weight) with the input it came from.
template <class F>
auto named(const std::string& source, F&& insert) {
  try {
    return insert();
  } catch (const InvalidInput& e) {
    throw InvalidInput(source + ": " + e.what());
  }
}

int run(const Options& o) {
  tools::configure_logging(o.quiet);
  if (o.dim != 3 && o.dim != 4) throw tools::UsageError("--dim " + std::to_string(o.dim) + ": expected 3 or 4");
  if (o.input.empty() == !o.random.has_value())
    throw tools::UsageError("give exactly one of --input FILE and --random N");
  if (!o.out.empty() && !ends_with(o.out, ".txt") && !ends_with(o.out, ".cells"))
    throw tools::UsageError("--out " + o.out + ": supported extensions are .cells and .txt");
  Timer total;
  io::PointSet ps;
  if (!o.input.empty()) {
    ps = io::read_xyz(o.input, o.dim, o.weighted);
    check_memory(ps.size(), o.dim, o.input);
  } else {
    check_memory(*o.random, o.dim, "--random " + std::to_string(*o.random));
    const auto dist = delaunay::parse_distribution(o.distribution);
    ps.dim = o.dim;
    ps.weighted = o.weighted;
    if (o.dim == 3) ps.points3 = delaunay::random_points3(*o.random, dist, o.seed);
    else ps.points4 = delaunay::random_points4(*o.random, dist, o.seed);
    if (o.weighted) ps.weights = delaunay::random_weights(*o.random, o.max_weight, o.seed);
  }
  log::progress("tessera-delaunay: ", ps.size(), " points, dim ", o.dim, o.weighted ? ", weighted" : "");
  const std::string source = o.input.empty() ? "--random " + std::to_string(*o.random) : o.input;
  kernel::reset_predicate_stats();

  nlohmann::json j;
  j["dim"] = o.dim;
  j["input_points"] = ps.size();
  j["weighted"] = o.weighted;
  bool valid = true;
  std::string why;
  double seconds_insert = 0;
  if (o.dim == 3) {
    delaunay::Triangulation3 t(o.weighted ? delaunay::Triangulation3::Kind::regular
                                          : delaunay::Triangulation3::Kind::delaunay);
    Timer ti;
    // ids[i] is the vertex of input point i (the batch numbers vertices in insertion order).
    const std::vector<Index> ids = named(source, [&] {
      return o.weighted ? t.insert(std::span<const WeightedPoint3>(ps.weighted_points3()))
                        : t.insert(std::span<const Point3>(ps.points3));
    });
    seconds_insert = ti.seconds();
    const auto s = t.stats();
    if (s.pending > 0 || s.finite_cells == 0)
      throw InvalidInput(source + ": all points lie in one plane (no tetrahedron can be formed)");
    j["vertices"] = s.vertices;
    j["hidden_points"] = s.hidden_points;
    j["duplicates"] = s.duplicates;
    j["finite_cells"] = s.finite_cells;
    j["memory_bytes"] = s.memory_bytes;
    // Triangulation3 runs its own in-line filters for orient3d / insphere / power_test3 on the
    // hot path and calls the kernel only when they fail; those in-line counts are reported
    // separately (the kernel's own counters are in "predicates").
    j["triangulation_filters"] = {
        {"orient3d", {{"calls", s.orient_calls}, {"filter_failures", s.orient_filter_failures}}},
        {"insphere",
         {{"calls", s.insphere_calls},
          {"filter_failures", s.insphere_filter_failures},
          {"perturbed", s.insphere_perturbed}}},
        {"power_test3", {{"calls", s.power_calls}, {"filter_failures", s.power_filter_failures}}},
        {"walk_steps", s.walk_steps}};
    if (o.validate) {
      delaunay::Triangulation3Report rep;
      valid = t.validate(&rep);
      why = rep.message;
    }
    if (!o.out.empty()) {
      // Cells are written with input indices: the first input point of each vertex.
      std::vector<Index> input_of(t.vertex_capacity(), NONE);
      for (std::size_t i = 0; i < ids.size(); ++i)
        if (ids[i] < input_of.size() && input_of[ids[i]] == NONE) input_of[ids[i]] = Index(i);
      std::vector<std::array<Index, 4>> cells;
      for (Index c : t.finite_cells())
        cells.push_back({input_of[t.vertex(c, 0)], input_of[t.vertex(c, 1)], input_of[t.vertex(c, 2)], input_of[t.vertex(c, 3)]});
      write_cells(o.out, ps.points3, cells, 3);
    }
  } else {
    delaunay::Triangulation4Options to;
    to.weighted = o.weighted;
    to.seed = o.seed;
    delaunay::Triangulation4 t(to);
    Timer ti;
    named(source, [&] {
      t.insert(std::span<const Point4>(ps.points4), std::span<const double>(ps.weights));
      return 0;
    });
    seconds_insert = ti.seconds();
    const auto s = t.stats();
    if (s.pending > 0 || s.finite_cells == 0)
      throw InvalidInput(source + ": all points lie in one 3-flat (no 4-simplex can be formed)");
    j["vertices"] = s.vertices;
    j["hidden_points"] = s.hidden_points;
    j["duplicates"] = s.duplicates;
    j["finite_cells"] = s.finite_cells;
    if (o.validate) {
      const auto v = t.validate();
      valid = v.valid;
      why = v.message;
    }
    if (!o.out.empty()) write_cells(o.out, ps.points4, t.finite_cells(), 4);
  }
  j["seconds_insert"] = seconds_insert;
  j["seconds_total"] = total.seconds();
  j["peak_rss_bytes"] = peak_rss_bytes();
  j["validated"] = o.validate;
  j["valid"] = valid;
  j["predicates"] = tools::predicate_stats_json();
  if (!o.stats_json.empty()) tools::write_json(o.stats_json, j);
  std::printf("dim %d, %zu input points: %zu vertices, %zu hidden, %zu duplicates, %zu finite cells\n",
              o.dim, std::size_t(j["input_points"]), std::size_t(j["vertices"]),
              std::size_t(j["hidden_points"]), std::size_t(j["duplicates"]),
              std::size_t(j["finite_cells"]));
  std::printf("insert %.3f s, total %.3f s, peak RSS %.1f MiB%s\n", seconds_insert,
              double(j["seconds_total"]), double(peak_rss_bytes()) / (1 << 20),
              o.validate ? (valid ? ", valid" : ", INVALID") : "");
  if (!valid) {
    std::fprintf(stderr, "tessera-delaunay: validation failed: %s\n", why.c_str());
    return tools::kInvalidResult;
  }
  return tools::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"tessera-delaunay: 3D/4D Delaunay and regular triangulation of points"};
  app.add_option("--input", o.input, ".xyz file: 'x y z [w]' (3D) or 'x y z t [w]' (4D) per line");
  app.add_option("--random", o.random, "triangulate N random points instead of a file")->check(tools::positive_integer);
  app.add_option("--seed", o.seed, "seed of --random (default 1)")->check(tools::nonnegative_integer);
  app.add_option("--distribution", o.distribution, "uniform|gaussian|sphere|grid (default uniform)");
  app.add_option("--dim", o.dim, "3 or 4 (default 3)");
  app.add_flag("--weighted", o.weighted, "regular triangulation: the last column is the weight (squared radius)");
  app.add_option("--max-weight", o.max_weight, "weights of --random --weighted are uniform in [0, W) (default 1e-4)");
  app.add_flag("--validate", o.validate, "full validity check; exit 3 if invalid");
  app.add_option("--out", o.out, "write vertices and cells (.cells or .txt)");
  app.add_option("--stats-json", o.stats_json, "write statistics as JSON");
  app.add_flag("--quiet", o.quiet, "no progress messages");
  if (const auto status = tools::parse_command_line(app, argc, argv, "tessera-delaunay")) return *status;
  return tools::run_tool("tessera-delaunay", [&] { return run(o); });
}
