// SPDX-License-Identifier: MIT
// The smoothing sweep (optimize/smoothing.h): limits, freezing and convergence.
#include "optimize_test_support.h"

#include "tessera/optimize/odt.h"

using namespace optimize_test;

TEST_CASE("smoothing: zero iterations change nothing; a tiny time limit stops the sweep") {
  Fixture f("sphere", 0.15, false);
  optimize::Relocator r(*f.mc);
  optimize::OdtOptions none;
  none.sweep.max_iterations = 0;
  const auto a = optimize::odt(r, none);
  CHECK(a.iterations == 0);
  CHECK(a.counters.tried == 0);
  optimize::OdtOptions quick;
  quick.sweep.max_seconds = 1e-9;
  const auto b = optimize::odt(r, quick);
  CHECK(b.stop == "time limit");
  CHECK(b.iterations <= 1);
}

TEST_CASE("smoothing: a second run after convergence does little and freezes vertices") {
  Fixture f("sphere", 0.15, false);
  optimize::Relocator r(*f.mc);
  optimize::OdtOptions opt;
  opt.sweep.max_iterations = 50;
  opt.sweep.convergence = 0.05;
  const auto a = optimize::odt(r, opt);
  CHECK(a.stop == "converged");
  const auto b = optimize::odt(r, opt);
  CHECK(b.iterations <= a.iterations);
  CHECK(b.counters.accepted < a.counters.accepted);
  // Keeping surface vertices fixed leaves them where they were.
  const auto& dt = f.mc->triangulation();
  std::vector<std::pair<Index, Point3>> surf;
  for (Index v = 0; v < dt.vertex_capacity(); ++v)
    if (dt.is_vertex(v) && f.mc->complex().vertex_kind(v) == refine::VertexKind::Surface)
      surf.push_back({v, dt.point(v)});
  optimize::OdtOptions fixed;
  fixed.sweep.move_surface = false;
  optimize::odt(r, fixed);
  for (const auto& [v, p] : surf) CHECK(dt.point(v) == p);
}
