// SPDX-License-Identifier: MIT
// Sliver perturbation (optimize/perturb.h) alone, on a Delaunay and on a regular complex.
#include "optimize_test_support.h"

#include "tessera/optimize/perturb.h"
#include "tessera/optimize/slivers.h"

using namespace optimize_test;

TEST_CASE("perturb: alone it is safe and removes most slivers") {
  for (bool regular : {false, true}) {
    Fixture f("torus", small_scale() ? 0.15 : 0.08, regular);
    optimize::PassReport rep;
    std::size_t slivers_before = 0, slivers_after = 0;
    const Outcome o = run_pass(f, [&](refine::MeshComplex& mc) {
      optimize::Relocator r(mc);
      optimize::PerturbOptions opt;
      slivers_before = optimize::collect_slivers(r, opt.bound_deg).size();
      rep = optimize::perturb(r, opt);
      slivers_after = optimize::collect_slivers(r, opt.bound_deg).size();
    });
    print(regular ? "perturb torus (regular)" : "perturb torus", o);
    check_safe(o, 3e-3);
    CHECK(rep.counters.accepted > 0);
    CHECK(slivers_after * 2 < slivers_before);
    CHECK(o.after.min_dihedral_deg > o.before.min_dihedral_deg);
  }
}
