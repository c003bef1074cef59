// SPDX-License-Identifier: MIT
// The shared triangle surfaces (../shared/data/meshes) meshed as volumes: the volume mesh's
// boundary keeps the input's topology, the result validates, and the meshed volume is close to
// the input polyhedron's (its signed volume, computed from the triangles).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tessera/io/obj.h"
#include "tessera/oracles/surface_oracle.h"
#include "tessera/refine/mesher.h"

using namespace tessera;

namespace {
double polyhedron_volume(const TriangleSurface& s) {
  double v = 0;
  for (const auto& t : s.triangles)
    v += dot(s.vertices[t[0]], cross(s.vertices[t[1]], s.vertices[t[2]])) / 6;
  return std::abs(v);
}
double area(const TriangleSurface& s) {
  double a = 0;
  for (const auto& t : s.triangles)
    a += 0.5 * norm(cross(s.vertices[t[1]] - s.vertices[t[0]], s.vertices[t[2]] - s.vertices[t[0]]));
  return a;
}
double diagonal(const TriangleSurface& s) {
  Point3 lo = s.vertices[0], hi = s.vertices[0];
  for (const auto& p : s.vertices)
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], p[i]);
      hi[i] = std::max(hi[i], p[i]);
    }
  return norm(hi - lo);
}
}  // namespace

TEST_CASE("shared surfaces: spot, rocker-arm and fandisk as volumes keep their genus") {
  const char* sc = std::getenv("TESSERA_TEST_SCALE");
  const bool small = sc && std::atof(sc) < 1;
  struct Case {
    const char* file;
    long chi;
    double size;  // fraction of the bounding-box diagonal
  };
  for (const Case& c : {Case{"spot.obj", 2, 0.06}, Case{"rocker-arm.obj", 0, 0.03}, Case{"fandisk.obj", 2, 0.08}}) {
    INFO(c.file);
    const TriangleSurface input = io::read_obj(TESSERA_SHARED_DATA_DIR "/meshes/" + std::string(c.file));
    const oracles::SurfaceOracle oracle(input);
    const double h = (small ? 1.5 : 1.0) * c.size * diagonal(input);
    refine::MeshOptions opt;
    opt.facet.size = h;
    opt.facet.distance = h / 10;
    opt.cell.size = h;
    opt.validate = true;
    opt.budget.max_seconds = 120;
    const auto r = refine::mesh_domain(oracle, opt);
    const double exact = polyhedron_volume(input);
    std::printf("%-15s h %.4g: %zu vertices, %zu cells, chi %ld, volume %.6g vs %.6g (%.2f%%)\n", c.file, h,
                r.volume.vertices.size(), r.volume.tets.size(), r.surface_stats.euler_characteristic,
                r.volume_measure, exact, 100 * (r.volume_measure - exact) / exact);
    CHECK(r.status == refine::MeshStatus::Done);
    CHECK(r.triangulation_valid);
    CHECK(r.complex_valid);
    CHECK(r.surface_stats.components == 1);
    CHECK(r.surface_stats.euler_characteristic == c.chi);
    CHECK(r.surface_stats.manifold);
    CHECK(r.surface_stats.watertight);
    CHECK(r.surface_stats.min_facet_angle_deg >= 30.0 - 1e-9);
    // Every boundary facet has its vertices on the input and its circumcenter within the facet
    // distance of it: the volume between the two is about area x distance / 2 at most.
    const double bound = 0.5 * area(input) * opt.facet.distance;
    std::printf("   |error| %.3g, area x distance / 2 %.3g\n", std::abs(r.volume_measure - exact), bound);
    CHECK(std::abs(r.volume_measure - exact) < bound);
  }
}
