// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>

#include "tessera/common/error.h"
#include "tessera/oracles/label_image_oracle.h"

using namespace tessera;
using namespace tessera::oracles;

namespace {

constexpr double kS = 0.05;  // voxel size

/// 40^3 voxels over [-1, 1]^3: a ball of radius 0.8 split by the plane z = 0.1 into label 1
/// (below) and 2 (above), an inner ball of label 3 inside the label-1 half, and a label-0 cavity
/// inside the label-2 half.
int truth(const Point3& p) {
  if (distance(p, {0.3, 0, -0.3}) < 0.2) return 3;
  if (distance(p, {-0.3, 0.05, 0.45}) < 0.15) return 0;
  if (norm(p) >= 0.8) return 0;
  return p.z < 0.1 ? 1 : 2;
}

LabelImage make_image() {
  LabelImage im;
  im.dims = {40, 40, 40};
  im.spacing = {kS, kS, kS};
  im.origin = {-1 + kS / 2, -1 + kS / 2, -1 + kS / 2};
  im.labels.resize(40 * 40 * 40);
  for (std::size_t k = 0; k < 40; ++k)
    for (std::size_t j = 0; j < 40; ++j)
      for (std::size_t i = 0; i < 40; ++i)
        im.labels[im.index(i, j, k)] =
            truth({im.origin[0] + double(i) * kS, im.origin[1] + double(j) * kS,
                   im.origin[2] + double(k) * kS});
  return im;
}

/// The nearest-voxel label function (the default is Trilinear): the tests below that check voxel
/// labels and face crossings are about this one.
LabelImageOptions nearest() {
  LabelImageOptions o;
  o.interpolation = LabelInterpolation::Nearest;
  return o;
}

std::string error_of(const LabelImage& im) {
  try {
    LabelImageOracle o(im);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("label_image_oracle: labels are the voxel labels, 0 outside the image") {
  const LabelImage im = make_image();
  const LabelImageOracle o(im, nearest());
  CHECK(o.labels() == std::vector<int>{1, 2, 3});
  CHECK(o.bbox().lo.x == doctest::Approx(-1.0));
  CHECK(o.bbox().hi.z == doctest::Approx(1.0));
  for (std::size_t k = 0; k < 40; k += 3)
    for (std::size_t j = 0; j < 40; j += 3)
      for (std::size_t i = 0; i < 40; i += 3) {
        const Point3 c{im.origin[0] + double(i) * kS, im.origin[1] + double(j) * kS,
                       im.origin[2] + double(k) * kS};
        CHECK(o.label(c) == im.at(i, j, k));
        CHECK(o.label(c + Point3{0.024, -0.024, 0.02}) == im.at(i, j, k));  // same voxel
      }
  CHECK(o.label({1.2, 0, 0}) == 0);
  CHECK(o.label({0, 0, -1.0001}) == 0);
  CHECK(o.bipolar({0, 0, -0.5}, {0, 0, 0.5}));
  CHECK_FALSE(o.bipolar({0, 0, -0.5}, {0, 0.1, -0.5}));
}

TEST_CASE("label_image_oracle: intersect returns the first label change, on a voxel face") {
  const LabelImageOracle o(make_image(), nearest());
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.1, 1.1);
  int hits = 0;
  for (int n = 0; n < 3000; ++n) {
    const Point3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
    const auto x = o.intersect(a, b);
    const Point3 d = b - a;
    const double len = norm(d);
    // Brute force: fine sampling of the labels along the segment.
    const int m = int(len / (kS / 40)) + 1;
    double t_sampled = -1;
    for (int s = 1; s <= m; ++s)
      if (o.label(a + (double(s) / m) * d) != o.label(a)) {
        t_sampled = double(s) / m;
        break;
      }
    if (t_sampled >= 0) REQUIRE(x.has_value());  // a detected change is never missed
    if (!x) continue;
    ++hits;
    CHECK(x->label_before == o.label(a));
    CHECK(x->label_before != x->label_after);
    CHECK(x->patch == pair_patch_id(x->label_before, x->label_after));
    // Exactly at a label change: the labels just before and after the point.
    const double eps = 1e-9 / len;
    CHECK(o.label(a + (x->t - eps) * d) == x->label_before);
    CHECK(o.label(a + (x->t + eps) * d) == x->label_after);
    // Not later than the sampled first change (it may be earlier: a corner clipped between
    // two samples).
    if (t_sampled >= 0) CHECK(x->t <= t_sampled + 1e-12);
  }
  CHECK(hits > 1000);
}

TEST_CASE("label_image_oracle: segments through voxel edges and corners") {
  const LabelImageOracle o(make_image(), nearest());
  // Along a line of voxel corners, from outside the image into the ball.
  const auto x = o.intersect({-1.5, -1.5, -1.5}, {0, 0, 0});
  REQUIRE(x.has_value());
  CHECK(x->label_before == 0);
  CHECK(x->label_after == 1);
  CHECK(norm(x->point) == doctest::Approx(0.8).epsilon(0.1));
  // A segment entirely outside the image, and one that stays in one label.
  CHECK_FALSE(o.intersect({1.5, 0, 0}, {2, 0, 0}).has_value());
  CHECK_FALSE(o.intersect({0, 0, -0.4}, {0, 0.1, -0.4}).has_value());
  // Leaving the image from a nonzero voxel: a full image.
  LabelImage full;
  full.dims = {3, 3, 3};
  full.labels.assign(27, 5);
  const LabelImageOracle f(full, nearest());
  const auto y = f.intersect({1, 1, 1}, {4, 1, 1});
  REQUIRE(y.has_value());
  CHECK(y->point.x == doctest::Approx(2.5));
  CHECK(y->label_before == 5);
  CHECK(y->label_after == 0);
  const auto r = f.intersect_ray({1, 1, 1}, {0, 0, -1});
  REQUIRE(r.has_value());
  CHECK(r->point.z == doctest::Approx(-0.5));
}

TEST_CASE("label_image_oracle: initial points cover every component of every label") {
  const LabelImageOracle o(make_image(), nearest());
  const auto pts = o.initial_points(1);
  // label 1, label 2, label 3 and the label-0 cavity; the first point of each component is the
  // lower-z face of its first voxel, then 3 more on its boundary.
  std::map<int, int> per_comp;
  bool cavity = false;
  for (std::size_t m = 0; m < pts.size(); ++m) {
    const auto& p = pts[m];
    const bool first = per_comp[p.component]++ == 0;
    bool on = false;
    for (int ax = 0; ax < 3; ++ax) {
      Point3 e{0, 0, 0};
      e[std::size_t(ax)] = 1e-9;
      if (o.label(p.point + e) != o.label(p.point - e)) on = true;
    }
    CHECK(on);
    if (first) {
      const int above = o.label(p.point + Point3{0, 0, 1e-9}),
                below = o.label(p.point - Point3{0, 0, 1e-9});
      CHECK(above != below);
      if (above == 0 && distance(p.point, {-0.3, 0.05, 0.45}) < 0.15 + kS) cavity = true;
    }
  }
  CHECK(per_comp.size() == 4);
  for (const auto& [c, n] : per_comp) CHECK(n == 4);
  CHECK(cavity);
  // Extras are spread on the boundary.
  const auto more = o.initial_points(30);
  CHECK(more.size() == 30);
  for (const auto& p : more) {
    bool on = false;
    for (int ax = 0; ax < 3; ++ax) {
      Point3 e{0, 0, 0};
      e[std::size_t(ax)] = 1e-9;
      if (o.label(p.point + e) != o.label(p.point - e)) on = true;
    }
    CHECK(on);
    CHECK(p.component >= 0);
    CHECK(p.component < 4);
  }
  // Two blobs of the same label are two components.
  LabelImage two;
  two.dims = {10, 4, 4};
  two.labels.assign(160, 0);
  two.labels[two.index(2, 1, 1)] = 7;
  two.labels[two.index(7, 2, 2)] = 7;
  std::set<int> tc;
  for (const auto& p : LabelImageOracle(two, nearest()).initial_points(1)) tc.insert(p.component);
  CHECK(tc.size() == 2);
}

TEST_CASE("label_image_oracle: invalid images are rejected") {
  LabelImage zero;
  zero.dims = {4, 4, 4};
  zero.labels.assign(64, 0);
  CHECK(error_of(zero) == "nothing to mesh: image has no nonzero label");
  LabelImage wrong = zero;
  wrong.labels.resize(63);
  CHECK(error_of(wrong).find("63 labels for 4x4x4 voxels") != std::string::npos);
  LabelImage negative = zero;
  negative.labels[negative.index(1, 2, 3)] = -4;
  CHECK(error_of(negative).find("label -4 at voxel (1, 2, 3) is negative") != std::string::npos);
  LabelImage spacing = zero;
  spacing.labels[0] = 1;
  spacing.spacing = {1, 0, 1};
  CHECK(error_of(spacing).find("spacing") != std::string::npos);
  LabelImage empty;
  CHECK(!error_of(empty).empty());
}

TEST_CASE("oracle: pair patch ids are stable and invertible") {
  CHECK(pair_patch_id(0, 1) == 0);
  CHECK(pair_patch_id(2, 0) == 1);
  CHECK(pair_patch_id(1, 2) == 2);
  std::set<int> ids;
  for (int hi = 1; hi < 60; ++hi)
    for (int lo = 0; lo < hi; ++lo) {
      const int id = pair_patch_id(lo, hi);
      CHECK(pair_patch_id(hi, lo) == id);
      CHECK(patch_labels(id) == std::make_pair(lo, hi));
      ids.insert(id);
    }
  CHECK(ids.size() == 59 * 60 / 2);
  CHECK(patch_labels(pair_patch_id(46339, 46340)) == std::make_pair(46339, 46340));
}

TEST_CASE("label_image_oracle: intersect_all matches the label changes along a voxel row") {
  const LabelImage im = make_image();
  const LabelImageOracle o(im, nearest());
  Intersection x[32];
  for (std::size_t j = 0; j < 40; j += 3)
    for (std::size_t k = 0; k < 40; k += 3) {
      const double y = im.origin[1] + double(j) * kS, z = im.origin[2] + double(k) * kS;
      // Changes along the row, the image border included.
      std::size_t expect = 0;
      int prev = 0;
      for (std::size_t i = 0; i < 40; ++i) {
        if (im.at(i, j, k) != prev) ++expect;
        prev = im.at(i, j, k);
      }
      if (prev != 0) ++expect;
      const std::size_t n = o.intersect_all({-1.5, y, z}, {1.5, y, z}, x, 32);
      CHECK(n == expect);
      for (std::size_t m = 0; m < std::min<std::size_t>(n, 32); ++m) {
        // On a voxel face: (x - origin) / s + 1/2 is an integer.
        const double u = (x[m].point.x - im.origin[0]) / kS + 0.5;
        CHECK(std::abs(u - std::round(u)) < 1e-9);
        if (m > 0) CHECK(x[m].label_before == x[m - 1].label_after);
      }
    }
}

// ---- LabelInterpolation::Trilinear (CGAL's labellized trilinear interpolation) ----------------

TEST_CASE("label_image_oracle: trilinear labels at voxel centres, between them and outside") {
  LabelImage im;
  im.dims = {4, 1, 1};
  im.spacing = {1, 1, 1};
  im.origin = {0, 0, 0};
  im.labels = {1, 1, 2, 2};
  LabelImageOptions o;
  o.interpolation = LabelInterpolation::Trilinear;
  const LabelImageOracle t(im, o);
  for (int i = 0; i < 4; ++i) CHECK(t.label({double(i), 0, 0}) == im.labels[std::size_t(i)]);
  CHECK(t.label({1.5, 0, 0}) == 1);  // tie: the smaller label
  CHECK(t.label({1.6, 0, 0}) == 2);
  CHECK(t.label({1.4, 0, 0}) == 1);
  // Off the single row of voxels the outside (label 0) gains weight: more than half a voxel
  // away it wins, as for the nearest-voxel function.
  CHECK(t.label({1, 0.4, 0}) == 1);
  CHECK(t.label({1, 0.6, 0}) == 0);
  CHECK(t.label({-0.6, 0, 0}) == 0);
  CHECK(t.label({NAN, 0, 0}) == 0);
  // The crossing 1 -> 2 is bisected to the tie plane x = 1.5.
  const auto h = t.intersect({0.2, 0.1, 0}, {2.9, 0.1, 0});
  REQUIRE(h);
  CHECK(h->label_before == 1);
  CHECK(h->label_after == 2);
  CHECK(h->patch == pair_patch_id(1, 2));
  CHECK(h->point.x == doctest::Approx(1.5).epsilon(1e-5));
}

TEST_CASE("label_image_oracle: trilinear crossings are bipolar-safe and initial points lie on the boundary") {
  LabelImageOptions o;
  o.interpolation = LabelInterpolation::Trilinear;
  const LabelImageOracle t(make_image(), o);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1.1, 1.1);
  int bipolar = 0, missing = 0, wrong_before = 0, same_after = 0, off = 0;
  for (int n = 0; n < 3000; ++n) {
    const Point3 a{U(rng), U(rng), U(rng)}, b{U(rng), U(rng), U(rng)};
    const int la = t.label(a), lb = t.label(b);
    const auto h = t.intersect(a, b);
    if (la != lb) {
      ++bipolar;
      if (!h) {
        ++missing;
        continue;
      }
    }
    if (!h) continue;
    if (h->label_before != la) ++wrong_before;
    if (h->label_after == h->label_before) ++same_after;
    // The labels just before and just after the point along the segment are the reported ones.
    const Point3 d = (1.0 / norm(b - a)) * (b - a);
    const double eps = 10 * t.accuracy();
    if (t.label(h->point - eps * d) != h->label_before || t.label(h->point + eps * d) != h->label_after) ++off;
  }
  CHECK(bipolar > 500);
  CHECK(missing == 0);
  CHECK(wrong_before == 0);
  CHECK(same_after == 0);
  CHECK(off <= 3);  // a second crossing within 10 accuracy() of the first is possible, rarely
  // Initial points: within accuracy() of a label change.
  const auto pts = t.initial_points(200);
  CHECK(pts.size() >= 4);
  int not_on = 0;
  for (const auto& ip : pts) {
    std::set<int> seen;
    const double e = 2 * t.accuracy();
    for (std::size_t ax = 0; ax < 3; ++ax)
      for (double sgn : {-1.0, 1.0}) {
        Point3 q = ip.point;
        q[ax] += sgn * e;
        seen.insert(t.label(q));
      }
    if (seen.size() < 2) ++not_on;
  }
  CHECK(not_on == 0);
}

// Caught with the axis-aligned cube of the surface oracle (same defect): a + t (b - a) puts a
// crossing one ulp off the voxel face; the face's coordinate must come out exactly.
TEST_CASE("label_image_oracle: a nearest-label crossing lies exactly on the voxel face") {
  LabelImage im;
  im.dims = {16, 16, 16};
  im.spacing = {0.125, 0.125, 0.125};  // voxel faces at multiples of 1/8: doubles
  im.origin = {-1 + 0.0625, -1 + 0.0625, -1 + 0.0625};
  im.labels.resize(16 * 16 * 16);
  for (std::size_t k = 0; k < 16; ++k)
    for (std::size_t j = 0; j < 16; ++j)
      for (std::size_t i = 0; i < 16; ++i) {
        const Point3 c{im.origin[0] + double(i) * 0.125, im.origin[1] + double(j) * 0.125,
                       im.origin[2] + double(k) * 0.125};
        im.labels[i + 16 * (j + 16 * k)] = norm(c) < 0.7 ? 1 : 0;
      }
  const LabelImageOracle o(im, nearest());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  int hits = 0;
  for (int n = 0; n < 2000; ++n) {
    const Point3 a{0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)};
    Point3 d{u(rng), u(rng), u(rng)};
    if (norm(d) < 0.1) continue;
    const Point3 b = a + (1.2 / norm(d)) * d;
    const auto x = o.intersect(a, b);
    REQUIRE(x.has_value());
    int on_face = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      const double s = x->point[i] * 8.0;
      on_face += s == std::floor(s);
    }
    CHECK(on_face >= 1);
    ++hits;
  }
  CHECK(hits > 1900);
}

// Caught a bug: initial points were placed at `voxel centre - spacing / 2`, which rounds
// differently from the walk's `origin + (i - 1/2) spacing` for spacings like 0.04: a point
// 1.7e-17 off the face plane of every other boundary sample made the refinement run away at the
// split ball's triple-junction curve (time budget at 200K vertices instead of 4K).
TEST_CASE("label_image_oracle: initial points and crossings share each voxel face's coordinate") {
  LabelImage im;
  const double h = 0.04;  // 1 - 25 h + 12.5 h: the two formulas round apart
  const std::size_t n = 51;
  im.dims = {n, n, n};
  im.spacing = {h, h, h};
  im.origin = {-1, -1, -1};
  im.labels.resize(n * n * n);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < n; ++i) {
        const Point3 p{-1 + double(i) * h, -1 + double(j) * h, -1 + double(k) * h};
        im.labels[im.index(i, j, k)] = norm(p) < 0.35 ? 3 : (norm(p) < 0.8 ? (p.x < 0.02 ? 1 : 2) : 0);
      }
  const LabelImageOracle o(im, nearest());
  const auto pts = o.initial_points(200);
  REQUIRE(pts.size() >= 40);
  int checked = 0;
  for (const auto& ip : pts) {
    // The axis along which ip lies on a voxel face: its coordinate is half-integral in voxels.
    int on = 0;
    for (std::size_t ax = 0; ax < 3; ++ax) {
      const double u = (ip.point[ax] - im.origin[ax]) / h;
      const double face = std::round(u + 0.5);
      if (std::abs(u + 0.5 - face) > 1e-9) continue;
      ++on;
      // A segment across that face, through ip, crosses it at exactly ip's coordinate.
      Point3 a = ip.point, b = ip.point;
      a[ax] -= 0.5 * h;
      b[ax] += 0.5 * h;
      const auto x = o.intersect(a, b);
      if (!x) continue;  // the two voxels share a label here (ip is on another face's axis)
      CHECK(x->point[ax] == ip.point[ax]);
      ++checked;
    }
    CHECK(on >= 1);
  }
  CHECK(checked >= int(pts.size()) / 2);
}

TEST_CASE("label_image_oracle: labels above 255 (16-bit lookups) give the same label function") {
  // An order-preserving relabeling keeps every label decision (weights and the smaller-label
  // tie rule): image b is image a with 1 -> 300, 2 -> 301, 3 -> 4000.
  const LabelImage a = make_image();
  LabelImage b = a;
  const std::map<int, int> to = {{0, 0}, {1, 300}, {2, 301}, {3, 4000}};
  for (auto& l : b.labels) l = to.at(l);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.05, 1.05);
  for (const auto interp : {LabelInterpolation::Nearest, LabelInterpolation::Trilinear}) {
    LabelImageOptions lo;
    lo.interpolation = interp;
    const LabelImageOracle oa(a, lo), ob(b, lo);
    int mismatches = 0, nonzero = 0;
    for (int n = 0; n < 20000; ++n) {
      const Point3 p{u(rng), u(rng), u(rng)};
      const int la = oa.label(p);
      mismatches += to.at(la) != ob.label(p);
      nonzero += la != 0;
    }
    CHECK(mismatches == 0);
    CHECK(nonzero > 1000);
  }
}

TEST_CASE("label_image_oracle: labels above 255 give the same sampled walk crossings") {
  // The 8-bit and 16-bit label copies take separate paths through the sampled walk (two samples
  // per register): relabeled as in the test above, every crossing has the same parameter bits
  // and the mapped labels.
  const LabelImage a = make_image();
  LabelImage b = a;
  const std::map<int, int> to = {{0, 0}, {1, 300}, {2, 301}, {3, 4000}};
  for (auto& l : b.labels) l = to.at(l);
  const LabelImageOracle oa(a), ob(b);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  int crossings = 0;
  for (int n = 0; n < 3000; ++n) {
    const Point3 p{u(rng), u(rng), u(rng)}, q{u(rng), u(rng), u(rng)};
    Intersection xa[16], xb[16];
    const std::size_t na = oa.intersect_all(p, q, xa, 16), nb = ob.intersect_all(p, q, xb, 16);
    REQUIRE(na == nb);
    for (std::size_t i = 0; i < std::min<std::size_t>(na, 16); ++i) {
      CHECK(xa[i].t == xb[i].t);
      CHECK(to.at(xa[i].label_before) == xb[i].label_before);
      CHECK(to.at(xa[i].label_after) == xb[i].label_after);
    }
    crossings += int(na);
  }
  CHECK(crossings > 1000);
}
