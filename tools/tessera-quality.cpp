// SPDX-License-Identifier: MIT
// tessera-quality FILE: the design guide's quality keys for an existing tetrahedral mesh
// (.mesh, .vtu, .msh).
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "tessera/common/error.h"
#include "tessera/common/resources.h"
#include "tessera/io/tet_mesh.h"
#include "tessera/optimize/quality.h"
#include "tool_support.h"
#include "quality_json.h"

using namespace tessera;

int main(int argc, char** argv) {
  std::string file, stats_json, histogram;
  bool quiet = false;
  CLI::App app{"tessera-quality: quality measures of a tetrahedral mesh"};
  app.add_option("file", file, "mesh file (.mesh, .vtu, .msh)")->required();
  app.add_option("--stats-json", stats_json, "write the quality keys as JSON");
  app.add_option("--histogram", histogram, "write an SVG histogram of the dihedral angles");
  app.add_flag("--quiet", quiet, "print nothing on stdout");
  if (const auto status = tools::parse_command_line(app, argc, argv, "tessera-quality")) return *status;
  return tools::run_tool("tessera-quality", [&] {
    Timer t;
    const TetMesh mesh = io::read_tet_mesh(file);
    const optimize::QualityReport q = optimize::mesh_quality(mesh);
    nlohmann::json j = tools::quality_json(q);
    j["vertices"] = mesh.vertices.size();
    j["surface_facets"] = mesh.triangles.size();
    j["seconds_total"] = t.seconds();
    j["peak_rss_bytes"] = peak_rss_bytes();
    if (!stats_json.empty()) tools::write_json(stats_json, j);
    if (!histogram.empty()) tools::write_histogram_svg(histogram, q, file);
    if (!quiet) tools::print_quality(q, mesh.vertices.size());
    if (q.inverted_cells == 0) return tools::kOk;
    // Exit 3 said nothing (with --quiet, nothing at all): name the failure on stderr.
    std::fprintf(stderr, "tessera-quality: validation failed: %s: %zu of %zu cells are inverted or flat (volume <= 0)\n", file.c_str(),
                 std::size_t(q.inverted_cells), mesh.tets.size());
    return tools::kInvalidResult;
  });
}
