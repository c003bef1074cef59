// SPDX-License-Identifier: MIT
// Multi-label meshing (Pons et al. 2007; seeds: "label of a tetrahedron: label of its
// circumcenter; boundary facet: dual to a Voronoi edge whose endpoints have two different
// labels"): two nested balls in a labeled image, meshed at once.
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <set>

#include "tessera/oracles/label_image_oracle.h"
#include "tessera/refine/mesher.h"
#include "support/label_images.h"

using namespace tessera;

namespace {
// Label 2 inside radius 0.4, label 1 up to radius 0.8, 0 outside; voxel size h.
LabelImage nested_balls(double h) { return test_images::nested_balls(h, 0.4, 0.8); }
}  // namespace

TEST_CASE("multilabel: nested balls of a label image give two consistent interfaces") {
  // Both label functions: the default (Trilinear) and the voxel faces (Nearest), whose crossings
  // are exact and where the bugs of these fixtures were caught.
  oracles::LabelImageOptions lo;
  SUBCASE("nearest") { lo.interpolation = oracles::LabelInterpolation::Nearest; }
  SUBCASE("trilinear") { lo.interpolation = oracles::LabelInterpolation::Trilinear; }
  const oracles::LabelImageOracle oracle(nested_balls(0.05), lo);
  refine::MeshOptions opt;
  opt.facet.size = 0.15;
  opt.cell.size = 0.15;
  opt.validate = true;
  opt.budget.max_seconds = 120;
  const auto r = refine::mesh_domain(oracle, opt);
  INFO(r.validation_message);
  CHECK(r.status == refine::MeshStatus::Done);
  CHECK(r.triangulation_valid);
  CHECK(r.complex_valid);
  // Two closed, oriented spheres: the outer boundary (patch (0,1) = 0) and the interface
  // (patch (1,2) = 2).
  CHECK(r.surface_stats.components == 2);
  CHECK(r.surface_stats.euler_characteristic == 4);
  CHECK(r.surface_stats.manifold);
  CHECK(r.surface_stats.oriented);
  std::set<int> patches(r.volume.triangle_patches.begin(), r.volume.triangle_patches.end());
  CHECK(patches == std::set<int>{oracles::pair_patch_id(0, 1), oracles::pair_patch_id(1, 2)});
  // Per-label volumes (voxelized balls, coarse mesh: within 10%).
  std::map<int, double> vol;
  const auto& v = r.volume.vertices;
  for (std::size_t i = 0; i < r.volume.tets.size(); ++i) {
    const auto& t = r.volume.tets[i];
    vol[r.volume.tet_labels[i]] += dot(v[t[1]] - v[t[0]], cross(v[t[2]] - v[t[0]], v[t[3]] - v[t[0]])) / 6;
  }
  REQUIRE(vol.size() == 2);
  const double v2 = 4.0 / 3.0 * M_PI * 0.4 * 0.4 * 0.4, v1 = 4.0 / 3.0 * M_PI * 0.8 * 0.8 * 0.8 - v2;
  CHECK(vol[1] == doctest::Approx(v1).epsilon(0.10));
  CHECK(vol[2] == doctest::Approx(v2).epsilon(0.10));
  // Each interface triangle separates the labels of its patch: every facet of patch (1,2) is
  // shared by a label-1 and a label-2 tet; every facet of patch (0,1) by one label-1 tet only.
  std::map<std::array<Index, 3>, std::vector<int>> sides;
  for (std::size_t i = 0; i < r.volume.tets.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      std::array<Index, 3> f;
      int j = 0;
      for (int l = 0; l < 4; ++l)
        if (l != k) f[j++] = r.volume.tets[i][l];
      std::sort(f.begin(), f.end());
      sides[f].push_back(r.volume.tet_labels[i]);
    }
  int wrong = 0;
  for (std::size_t i = 0; i < r.volume.triangles.size(); ++i) {
    auto f = r.volume.triangles[i];
    std::sort(f.begin(), f.end());
    auto labels = sides[f];
    std::sort(labels.begin(), labels.end());
    const auto pl = oracles::patch_labels(r.volume.triangle_patches[i]);
    const std::vector<int> expect = pl.first == 0 ? std::vector<int>{pl.second}
                                                  : std::vector<int>{pl.first, pl.second};
    if (labels != expect) ++wrong;
  }
  CHECK(wrong == 0);
}

// Caught a bug: where three labels meet along a curve no vertex star can be a disk, and the
// manifold criterion refined there forever (time budget at 290K vertices on a split ball). The
// issue's image: a ball split by a plane into labels 1 and 2, with an inner ball of label 3
// across the plane, so junction curves and points are everywhere on the interfaces.
TEST_CASE("multilabel: triple junctions (a split ball with an inner ball) terminate, closed per label") {
  const double h = 0.04;
  LabelImage im;
  const int n = int(2.0 / h) + 1;
  im.dims = {std::size_t(n), std::size_t(n), std::size_t(n)};
  im.spacing = {h, h, h};
  im.origin = {-1, -1, -1};
  im.labels.resize(std::size_t(n) * n * n);
  std::map<int, double> voxel_volume;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Point3 p{-1 + i * h, -1 + j * h, -1 + k * h};
        const int l = norm(p) < 0.35 ? 3 : (norm(p) < 0.8 ? (p.x < 0.02 ? 1 : 2) : 0);
        im.labels[im.index(i, j, k)] = std::uint16_t(l);
        if (l) voxel_volume[l] += h * h * h;
      }
  // Both label functions, as above.
  oracles::LabelImageOptions lo;
  SUBCASE("nearest") { lo.interpolation = oracles::LabelInterpolation::Nearest; }
  SUBCASE("trilinear") { lo.interpolation = oracles::LabelInterpolation::Trilinear; }
  const oracles::LabelImageOracle oracle(im, lo);
  refine::MeshOptions opt;
  opt.facet.size = 0.1;
  opt.facet.distance = 0.02;
  opt.cell.size = 0.1;
  opt.validate = true;
  opt.budget.max_seconds = 60;
  const auto r = refine::mesh_domain(oracle, opt);
  INFO(r.validation_message);
  CHECK(r.status == refine::MeshStatus::Done);
  CHECK(r.triangulation_valid);
  CHECK(r.complex_valid);
  CHECK(r.surface_stats.watertight);
  // Each label's boundary is closed: the boundary triangles next to a tet of that label (the
  // labels of a triangle are those of the one or two tets that share it) use every edge an even
  // number of times (exactly twice away from junctions).
  std::map<std::array<Index, 3>, std::vector<int>> sides;
  for (std::size_t i = 0; i < r.volume.tets.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      std::array<Index, 3> f;
      int j = 0;
      for (int l = 0; l < 4; ++l)
        if (l != k) f[j++] = r.volume.tets[i][l];
      std::sort(f.begin(), f.end());
      sides[f].push_back(r.volume.tet_labels[i]);
    }
  std::map<int, std::map<std::pair<Index, Index>, int>> edges;
  for (const auto& t0 : r.volume.triangles) {
    auto t = t0;
    std::sort(t.begin(), t.end());
    const auto& ls = sides[t];
    REQUIRE((ls.size() == 1 || (ls.size() == 2 && ls[0] != ls[1])));
    for (int l : ls)
      for (int e = 0; e < 3; ++e) {
        Index a = t[e], b = t[(e + 1) % 3];
        if (a > b) std::swap(a, b);
        ++edges[l][{a, b}];
      }
  }
  // Every boundary triangle's patch names the two labels it separates (a facet whose dual edge
  // crosses two interfaces near a junction once named the first one).
  int wrong_patch = 0;
  for (std::size_t i = 0; i < r.volume.triangles.size(); ++i) {
    auto t = r.volume.triangles[i];
    std::sort(t.begin(), t.end());
    auto ls = sides[t];
    if (ls.size() == 1) ls.push_back(0);
    std::sort(ls.begin(), ls.end());
    const auto pl = oracles::patch_labels(r.volume.triangle_patches[i]);
    wrong_patch += (pl.first != ls[0] || pl.second != ls[1]);
  }
  CHECK(wrong_patch == 0);
  REQUIRE(edges.size() == 3);
  for (const auto& [l, m] : edges) {
    int odd = 0;
    for (const auto& [e, c] : m) odd += c % 2;
    CHECK_MESSAGE(odd == 0, "label ", l);
  }
  // Per-label volumes within a few voxels' worth of the voxel volumes: 2% of each label, which
  // is about a layer of 0.3 voxel over its boundary at this resolution.
  std::map<int, double> vol;
  const auto& v = r.volume.vertices;
  for (std::size_t i = 0; i < r.volume.tets.size(); ++i) {
    const auto& t = r.volume.tets[i];
    vol[r.volume.tet_labels[i]] += dot(v[t[1]] - v[t[0]], cross(v[t[2]] - v[t[0]], v[t[3]] - v[t[0]])) / 6;
  }
  REQUIRE(vol.size() == 3);
  for (const auto& [l, V] : voxel_volume) CHECK_MESSAGE(std::abs(vol[l] - V) < 0.02 * V, "label ", l);
}
