// SPDX-License-Identifier: MIT
#pragma once
// Shared by the optimize/ tests: mesh a catalog domain into a MeshComplex, run optimizer passes,
// and check what every optimizer must keep (relocation.h): a valid triangulation and restricted
// complex, no inverted cell, a minimum dihedral angle that did not decrease, the surface's
// topology, triangle and vertex counts, the facet-angle criterion, and the volume to 0.1%.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>

#include "tessera/oracles/implicit_oracle.h"
#include "tessera/optimize/optimizer.h"
#include "tessera/optimize/quality.h"
#include "tessera/refine/mesh_complex.h"
#include "tessera/refine/mesher.h"

namespace optimize_test {

using namespace tessera;

/// True under TESSERA_TEST_SCALE < 1 (the sanitizer stage): coarser meshes.
inline bool small_scale() {
  const char* s = std::getenv("TESSERA_TEST_SCALE");
  return s && std::atof(s) < 1;
}

inline refine::MeshOptions options(double size) {
  refine::MeshOptions o;
  o.facet.angle_deg = 30;
  o.facet.size = size;
  o.facet.distance = size / 10;
  o.cell.radius_edge_ratio = 2;
  o.cell.size = size;
  // CGAL's criteria only: the optimizers are tested on what refinement alone leaves (slivers
  // included), not on a mesh the dihedral bound already cleaned.
  o.cell.min_dihedral_deg = 0;
  o.budget.max_seconds = 120;
  return o;
}

/// A refined mesh of a catalog domain kept as a MeshComplex.
struct Fixture {
  oracles::ImplicitOracle oracle;
  refine::MeshOptions mesh_options;
  std::unique_ptr<refine::MeshComplex> mc;
  refine::MeshResult result;
  Fixture(const char* name, double size, bool regular)
      : oracle(oracles::ImplicitOracle::from_catalog(name)), mesh_options(options(size)) {
    mc = std::make_unique<refine::MeshComplex>(
        oracle, regular ? delaunay::Triangulation3::Kind::regular : delaunay::Triangulation3::Kind::delaunay);
    result = refine::mesh_domain(*mc, mesh_options);
    REQUIRE(result.status == refine::MeshStatus::Done);
  }
};

struct Outcome {
  optimize::QualityReport before, after;
  refine::SurfaceStats surface_before, surface_after;
  bool valid = false, complex_valid = false;
  std::string message;
};

/// Runs `pass` on the fixture and measures before and after.
inline Outcome run_pass(Fixture& f, const std::function<void(refine::MeshComplex&)>& pass) {
  Outcome o;
  o.before = optimize::mesh_quality(f.result.volume);
  o.surface_before = f.result.surface_stats;
  pass(*f.mc);
  refine::MeshOptions check = f.mesh_options;
  check.validate = true;
  refine::extract_result(*f.mc, check, f.result);
  o.valid = f.result.triangulation_valid;
  o.complex_valid = f.result.complex_valid;
  o.message = f.result.validation_message;
  o.after = optimize::mesh_quality(f.result.volume);
  o.surface_after = f.result.surface_stats;
  return o;
}

inline void print(const char* what, const Outcome& o) {
  std::printf("%-28s min dihedral %6.2f -> %6.2f, max %6.2f -> %6.2f, cells <15deg %zu -> %zu, volume %.6f -> %.6f\n",
              what, o.before.min_dihedral_deg, o.after.min_dihedral_deg, o.before.max_dihedral_deg,
              o.after.max_dihedral_deg, o.before.cells_below_15deg, o.after.cells_below_15deg,
              o.before.volume, o.after.volume);
}

/// What every optimizer keeps (see the file comment). The volume moves only with the surface
/// (tangential moves and local re-triangulations of an inscribed polyhedron): `volume_tolerance`
/// is relative; 0.1% is the bound at cell size 0.05, coarser meshes get more.
inline void check_safe(const Outcome& o, double volume_tolerance = 1e-3) {
  INFO(o.message);
  CHECK(o.valid);
  CHECK(o.complex_valid);
  CHECK(o.after.inverted_cells == 0);
  CHECK(o.after.min_dihedral_deg >= o.before.min_dihedral_deg);
  CHECK(o.surface_after.euler_characteristic == o.surface_before.euler_characteristic);
  CHECK(o.surface_after.components == o.surface_before.components);
  CHECK(o.surface_after.manifold);
  CHECK(o.surface_after.watertight);
  CHECK(o.surface_after.oriented);
  CHECK(o.surface_after.facets == o.surface_before.facets);
  CHECK(o.surface_after.vertices == o.surface_before.vertices);
  CHECK(o.surface_after.min_facet_angle_deg >= std::min(o.surface_before.min_facet_angle_deg, 30.0));
  CHECK(std::abs(o.after.volume - o.before.volume) < volume_tolerance * o.before.volume);
}

}  // namespace optimize_test
