// SPDX-License-Identifier: MIT
// Per-label cell size (oracles/label_sizing.h plugged into CellCriteria::size_field; Pons et al.
// 2007, "tissue-dependent resolution"): a two-label image where one label gets a 5x smaller cell
// size must be markedly denser in that label, and its cells must honour their own bound.
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <set>

#include "tessera/common/error.h"
#include "tessera/oracles/label_image_oracle.h"
#include "tessera/oracles/label_sizing.h"
#include "tessera/refine/mesher.h"
#include "tessera/refine/restricted_complex.h"
#include "support/label_images.h"

using namespace tessera;

namespace {
// Label 1: the shell 0.4 < r < 0.9; label 2: the ball r < 0.4 (nested, so no curve where
// three labels meet: the restricted surface can be a 2-manifold, which the default manifold
// criterion needs).
LabelImage split_ball(double h) { return test_images::nested_balls(h, 0.4, 0.9); }

struct PerLabel {
  double volume = 0;
  std::size_t cells = 0;
  std::set<Index> vertices;
  double max_circumradius = 0;
};

std::map<int, PerLabel> per_label(const TetMesh& m) {
  std::map<int, PerLabel> out;
  for (std::size_t i = 0; i < m.tets.size(); ++i) {
    const auto& t = m.tets[i];
    const Point3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]], &d = m.vertices[t[3]];
    PerLabel& p = out[m.tet_labels[i]];
    p.volume += dot(b - a, cross(c - a, d - a)) / 6;
    ++p.cells;
    for (Index v : t) p.vertices.insert(v);
  }
  return out;
}

refine::MeshOptions base_options() {
  refine::MeshOptions o;
  o.facet.size = 0.2;
  // No facet distance: the boundary of a label image is a staircase of voxel faces, which a
  // distance bound below the voxel size would chase down to the voxels.
  o.cell.size = 0.2;
  o.budget.max_seconds = 30;
  return o;
}
}  // namespace

TEST_CASE("label_cell_size: the field returns each label's size and the default elsewhere") {
  const oracles::LabelImageOracle oracle(split_ball(0.1));
  const auto f = oracles::label_sizing_field(oracle, {{1, 0.05}}, 0.3);
  CHECK(f({-0.6, 0, 0}) == 0.05);  // label 1
  CHECK(f({0.1, 0, 0}) == 0.3);    // label 2: not listed, default
  CHECK(f({0.95, 0.95, 0.95}) == 0.3);  // outside
  CHECK_THROWS_AS(oracles::label_sizing_field(oracle, {{0, 0.1}}, 0.3), InvalidInput);
  CHECK_THROWS_AS(oracles::label_sizing_field(oracle, {{1, 0.0}}, 0.3), InvalidInput);
  CHECK_THROWS_AS(oracles::label_sizing_field(oracle, {{1, NAN}}, 0.3), InvalidInput);
  CHECK_THROWS_AS(oracles::label_sizing_field(oracle, {{1, 0.1}}, -1), InvalidInput);
}

TEST_CASE("label_cell_size: a 5x smaller cell size makes one label much denser") {
  const double h = 0.025;
  const LabelImage image = split_ball(h);
  std::map<int, double> voxel_volume;
  for (auto l : image.labels)
    if (l) voxel_volume[int(l)] += h * h * h;
  const oracles::LabelImageOracle oracle(image);
  // Uniform size 0.2, then the inner ball (label 2) at 0.04; the shell keeps 0.2.
  const auto uniform = refine::mesh_domain(oracle, base_options());
  auto opt = base_options();
  opt.cell.size_field = oracles::label_sizing_field(oracle, {{2, 0.04}}, opt.cell.size);
  const auto graded = refine::mesh_domain(oracle, opt);
  REQUIRE(uniform.status == refine::MeshStatus::Done);
  REQUIRE(graded.status == refine::MeshStatus::Done);
  const auto u = per_label(uniform.volume), g = per_label(graded.volume);
  REQUIRE(u.size() == 2);
  REQUIRE(g.size() == 2);
  // Density = cells (vertices) per unit volume of the label.
  auto density = [](const PerLabel& p) { return double(p.cells) / p.volume; };
  auto vdensity = [](const PerLabel& p) { return double(p.vertices.size()) / p.volume; };
  const double ratio = density(g.at(2)) / density(g.at(1));
  const double vratio = vdensity(g.at(2)) / vdensity(g.at(1));
  const double uniform_ratio = density(u.at(2)) / density(u.at(1));
  const double growth2 = density(g.at(2)) / density(u.at(2));
  const double growth1 = density(g.at(1)) / density(u.at(1));
  MESSAGE("cells (shell / ball): uniform " << u.at(1).cells << " / " << u.at(2).cells << ", graded "
                                           << g.at(1).cells << " / " << g.at(2).cells
                                           << "; graded density ratio ball/shell " << ratio
                                           << " (uniform " << uniform_ratio << "), vertex density ratio "
                                           << vratio << "; density growth ball " << growth2
                                           << ", shell " << growth1);
  // A 5x smaller circumradius bound gives up to 125x the density in the bulk; the grading across
  // the interface (radius-edge ratio 2) and the small ball dilute it. Demand 10x, in cells and
  // in vertices, against the shell of the same mesh and against the ball of the uniform mesh.
  CHECK(ratio >= 10 * uniform_ratio);
  CHECK(vratio >= 10);
  CHECK(growth2 >= 10);
  // The shell keeps its own size away from the interface: it densifies far less.
  CHECK(growth1 <= growth2 / 4);
  // Every label-2 cell honours 0.04 unless its circumcenter lies in a surface Delaunay ball
  // (then the mesher refines the facet instead, as for any size criterion).
  int bad = 0;
  const auto& m = graded.volume;
  for (std::size_t i = 0; i < m.tets.size(); ++i) {
    if (m.tet_labels[i] != 2) continue;
    const auto& t = m.tets[i];
    const Point3 cc = refine::tetrahedron_circumcenter(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]],
                                                       m.vertices[t[3]]);
    if (distance(cc, m.vertices[t[0]]) <= 0.04 * (1 + 1e-9)) continue;
    bool encroaching = false;
    for (const auto& b : graded.surface_balls)
      if (squared_distance(cc, b.center) < b.radius * b.radius * (1 + 1e-9)) {
        encroaching = true;
        break;
      }
    if (!encroaching) ++bad;
  }
  CHECK(bad == 0);
  // Per-label volumes against the voxel volumes (coarse surface facets of size 0.2: 5%).
  CHECK(g.at(1).volume == doctest::Approx(voxel_volume[1]).epsilon(0.05));
  CHECK(g.at(2).volume == doctest::Approx(voxel_volume[2]).epsilon(0.05));
}
