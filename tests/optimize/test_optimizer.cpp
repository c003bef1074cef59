// SPDX-License-Identifier: MIT
// The optimizer sequence (optimize/optimizer.h): parsing, and odt,perturb,exude on sphere,
// torus and tangle at cell size 0.05 reaching the bounds (no dihedral angle below 15 or
// above 165 degrees, volume within 0.1%, surface topology kept), and on a two-label image under both label functions.
#include "optimize_test_support.h"

#include <map>

#include "tessera/common/error.h"
#include "tessera/oracles/label_image_oracle.h"
#include "support/label_images.h"

using namespace optimize_test;

TEST_CASE("optimizer: parse_optimizers keeps the canonical order and rejects bad names") {
  const auto s = optimize::parse_optimizers("exude,odt");
  REQUIRE(s.size() == 2);
  CHECK(s[0] == optimize::Optimizer::odt);
  CHECK(s[1] == optimize::Optimizer::exude);
  CHECK(optimize::needs_regular(s));
  CHECK(!optimize::needs_regular(optimize::parse_optimizers("lloyd,perturb")));
  CHECK_THROWS_AS(optimize::parse_optimizers("odt,smooth"), InvalidInput);
  CHECK_THROWS_AS(optimize::parse_optimizers("odt,odt"), InvalidInput);
  CHECK_THROWS_AS(optimize::parse_optimizers(""), InvalidInput);
}

TEST_CASE("optimizer: exude on a Delaunay complex is refused before anything changes") {
  Fixture f("sphere", 0.2, false);
  optimize::OptimizeOptions oo;
  oo.sequence = optimize::parse_optimizers("odt,exude");
  CHECK_THROWS_AS(optimize::optimize_mesh(*f.mc, oo), InvalidInput);
}

// Under TESSERA_TEST_SCALE < 1 (the sanitizer stage) only the sphere at a coarser size runs,
// with the safety checks.
TEST_CASE("optimizer: odt,perturb,exude on sphere, torus and tangle reach 15..165 degrees") {
  for (const char* name : {"sphere", "torus", "tangle"}) {
    if (small_scale() && std::string(name) != "sphere") continue;
    Fixture f(name, small_scale() ? 0.12 : 0.05, true);
    optimize::OptimizeReport rep;
    const Outcome o = run_pass(f, [&](refine::MeshComplex& mc) {
      optimize::OptimizeOptions oo;
      oo.sequence = optimize::parse_optimizers("odt,perturb,exude");
      rep = optimize::optimize_mesh(mc, oo);
    });
    print((std::string("odt,perturb,exude ") + name).c_str(), o);
    check_safe(o);
    REQUIRE(rep.passes.size() == 3);
    CHECK(rep.passes[0].name == "odt");
    CHECK(rep.passes[2].name == "exude");
    for (std::size_t i = 1; i < rep.passes.size(); ++i)
      CHECK(rep.passes[i].min_dihedral_before == doctest::Approx(rep.passes[i - 1].min_dihedral_after));
    if (small_scale()) continue;
    CHECK(o.after.min_dihedral_deg >= 15.0);
    CHECK(o.after.max_dihedral_deg <= 165.0);
    CHECK(o.after.cells_below_15deg == 0);
  }
}

TEST_CASE("optimizer: a two-label image keeps its interface and per-label volumes") {
  for (const auto interp :
       {oracles::LabelInterpolation::Nearest, oracles::LabelInterpolation::Trilinear}) {
    const bool tri = interp == oracles::LabelInterpolation::Trilinear;
    CAPTURE(tri);
    // Label 2 inside radius 0.4, label 1 up to 0.8 (voxels of 0.05).
    const LabelImage im = test_images::nested_balls(0.05, 0.4, 0.8);
    oracles::LabelImageOptions lo;
    lo.interpolation = interp;
    const oracles::LabelImageOracle oracle(im, lo);
    refine::MeshComplex mc(oracle, delaunay::Triangulation3::Kind::regular);
    refine::MeshOptions mo = options(small_scale() ? 0.2 : 0.1);
    auto res = refine::mesh_domain(mc, mo);
    REQUIRE(res.status == refine::MeshStatus::Done);
    auto per_label = [](const optimize::QualityReport& q) {
      std::map<int, double> v;
      for (const auto& [l, lq] : q.labels) v[l] = lq.volume;
      return v;
    };
    const auto q0 = optimize::mesh_quality(res.volume);
    const auto s0 = res.surface_stats;
    optimize::OptimizeOptions oo;
    oo.sequence = optimize::parse_optimizers("odt,perturb,exude");
    const auto rep = optimize::optimize_mesh(mc, oo);
    mo.validate = true;
    refine::extract_result(mc, mo, res);
    const auto q1 = optimize::mesh_quality(res.volume);
    std::printf("two-label image (%s): min dihedral %.2f -> %.2f, max %.2f -> %.2f\n",
                tri ? "trilinear" : "nearest", q0.min_dihedral_deg, q1.min_dihedral_deg,
                q0.max_dihedral_deg, q1.max_dihedral_deg);
    INFO(res.validation_message);
    CHECK(res.triangulation_valid);
    CHECK(res.complex_valid);
    CHECK(q1.min_dihedral_deg >= q0.min_dihedral_deg);
    CHECK(q1.inverted_cells == 0);
    CHECK(res.surface_stats.components == s0.components);
    CHECK(res.surface_stats.euler_characteristic == s0.euler_characteristic);
    CHECK(res.surface_stats.manifold);
    CHECK(res.surface_stats.facets == s0.facets);
    const auto v0 = per_label(q0), v1 = per_label(q1);
    REQUIRE(v0.size() == 2);
    REQUIRE(v1.size() == 2);
    // The interface moves with its vertices and local re-triangulations. Measured changes of the
    // inner ball over five sizes 0.09..0.11: on voxel faces (nearest) 0.12-0.27%,
    // with the trilinear interface, curved inside the voxels, 0.34-0.48% (0.11% at size 0.05: it
    // shrinks like h^2, a discretization effect); the outer shell moves by < 0.1%. The
    // tolerances are ~1.3-1.5x the largest of these. The sanitizer stage's size 0.2 leaves the
    // inner ball (radius 0.4) two elements across, where one flip moves 1-2% of it.
    const double tol = small_scale() ? 3e-2 : (tri ? 6e-3 : 4e-3);
    for (const auto& [l, vol] : v0) CHECK(std::abs(v1.at(l) - vol) < tol * vol);
    CHECK(rep.min_dihedral_after > rep.min_dihedral_before);
  }
}
