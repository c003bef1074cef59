// SPDX-License-Identifier: MIT
#include "tessera/oracles/label_image_oracle.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "tessera/common/error.h"
#include "tessera/oracles/label_components.h"

namespace tessera::oracles {

namespace {

std::string voxel_name(std::size_t i, std::size_t j, std::size_t k) {
  std::string s = "(";
  s += std::to_string(i);
  s += ", ";
  s += std::to_string(j);
  s += ", ";
  s += std::to_string(k);
  s += ")";
  return s;
}

}  // namespace

LabelImageOracle::LabelImageOracle(LabelImage image, const LabelImageOptions& options)
    : image_(std::move(image)), options_(options) {
  const auto& d = image_.dims;
  if (d[0] == 0 || d[1] == 0 || d[2] == 0) throw InvalidInput("image: empty (a dimension is 0)");
  for (std::size_t i = 0; i < 3; ++i)
    if (d[i] >= (std::size_t(1) << 21))
      throw InvalidInput("image: dimension " + std::to_string(i) + " has " + std::to_string(d[i]) +
                         " voxels (at most 2097151 per axis)");
  if (image_.labels.size() != d[0] * d[1] * d[2])
    throw InvalidInput("image: " + std::to_string(image_.labels.size()) + " labels for " +
                       std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" +
                       std::to_string(d[2]) + " voxels");
  for (int i = 0; i < 3; ++i) {
    if (!(image_.spacing[std::size_t(i)] > 0) || !std::isfinite(image_.spacing[std::size_t(i)]))
      throw InvalidInput("image: voxel spacing must be finite and > 0");
    if (!std::isfinite(image_.origin[std::size_t(i)]))
      throw InvalidInput("image: origin is not finite");
  }
  std::vector<char> seen(46341, 0);
  for (std::size_t n = 0; n < image_.labels.size(); ++n) {
    const std::int32_t l = image_.labels[n];
    if (l < 0 || l > 46340) {
      const std::size_t i = n % d[0], j = (n / d[0]) % d[1], k = n / (d[0] * d[1]);
      throw InvalidInput("image: label " + std::to_string(l) + " at voxel " + voxel_name(i, j, k) +
                         (l < 0 ? " is negative" : " exceeds 46340 (patch ids)"));
    }
    seen[std::size_t(l)] = 1;
  }
  for (int l = 1; l <= 46340; ++l)
    if (seen[std::size_t(l)]) labels_.push_back(l);
  if (labels_.empty()) throw InvalidInput("nothing to mesh: image has no nonzero label");
  // Compact copy for the lookups (a quarter or half of the memory traffic of int32 labels).
  if (labels_.back() < 256) lab8_.assign(image_.labels.begin(), image_.labels.end());
  else lab16_.assign(image_.labels.begin(), image_.labels.end());
  for (std::size_t i = 0; i < 3; ++i) inv_spacing_[i] = 1.0 / image_.spacing[i];
  for (std::size_t i = 0; i < 3; ++i) {
    box_.lo[i] = face_coord(i, 0.0);
    box_.hi[i] = face_coord(i, double(d[i]));
  }
  sphere_ = {0.5 * (box_.lo + box_.hi), 0.5 * distance(box_.lo, box_.hi) * (1 + 1e-12)};
}

int LabelImageOracle::label(const Point3& p) const {
  return options_.interpolation == LabelInterpolation::Trilinear ? trilinear_label(p) : nearest_label(p);
}

int LabelImageOracle::nearest_label(const Point3& p) const {
  std::size_t idx[3];
  for (std::size_t i = 0; i < 3; ++i) {
    const double u = std::floor((p[i] - image_.origin[i]) / image_.spacing[i] + 0.5);
    if (!(u >= 0) || !(u < double(image_.dims[i]))) return 0;
    idx[i] = std::size_t(u);
  }
  return voxel(image_.index(idx[0], idx[1], idx[2]));
}

std::optional<Intersection> LabelImageOracle::intersect(const Point3& a, const Point3& b) const {
  Intersection r;
  const bool tri = options_.interpolation == LabelInterpolation::Trilinear;
  if ((tri ? sampled_walk(a, b, &r, 1, false) : walk(a, b, &r, 1, false)) == 0) return std::nullopt;
  return r;
}

std::size_t LabelImageOracle::intersect_all(const Point3& a, const Point3& b, Intersection* out,
                                            std::size_t capacity) const {
  if (options_.interpolation == LabelInterpolation::Trilinear)
    return sampled_walk(a, b, out, capacity, true);
  return walk(a, b, out, capacity, true);
}

std::size_t LabelImageOracle::walk(const Point3& a, const Point3& b, Intersection* out,
                                   std::size_t capacity, bool count_all) const {
  // Voxel space: u = (p - origin) / spacing + 1/2, voxel i covers [i, i + 1).
  Point3 ua, du;
  for (std::size_t i = 0; i < 3; ++i) {
    ua[i] = (a[i] - image_.origin[i]) / image_.spacing[i] + 0.5;
    du[i] = (b[i] - a[i]) / image_.spacing[i];
  }
  const Box3 vbox{{0, 0, 0},
                  {double(image_.dims[0]), double(image_.dims[1]), double(image_.dims[2])}};
  const auto span = clip_to_box(ua, ua + du, vbox, 0.0, 1.0);
  if (!span) return 0;
  const double t0 = span->first, t1 = span->second;
  long v[3];
  int step[3];
  double tmax[3], tdelta[3];
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < 3; ++i) {
    const double u = ua[i] + t0 * du[i];
    long c = long(std::floor(u));
    c = std::clamp(c, 0L, long(image_.dims[i]) - 1);
    v[i] = c;
    if (du[i] > 0) {
      step[i] = 1;
      tmax[i] = (double(c + 1) - ua[i]) / du[i];
      tdelta[i] = 1.0 / du[i];
    } else if (du[i] < 0) {
      step[i] = -1;
      tmax[i] = (double(c) - ua[i]) / du[i];
      tdelta[i] = -1.0 / du[i];
    } else {
      step[i] = 0;
      tmax[i] = inf;
      tdelta[i] = inf;
    }
  }
  auto voxel_label = [&]() {
    return voxel(image_.index(std::size_t(v[0]), std::size_t(v[1]), std::size_t(v[2])));
  };
  std::size_t found = 0;
  // The voxel faces crossed at the current step: axis i crossed at voxel coordinate face_u[i].
  bool crossed[3] = {false, false, false};
  double face_u[3] = {0, 0, 0};
  // Records a crossing; true when the walk must stop. Coordinates known exactly are taken
  // exactly (rounded once): the one of each voxel face crossed, and those the segment keeps
  // constant. a + t (b - a) alone puts boundary samples one ulp off the voxel faces, whose planar
  // patches then refine into ever smaller facets (see SurfaceOracle's crossing_point).
  auto record = [&](double t, int before, int after) {
    if (found < capacity) {
      Intersection& r = out[found];
      r.t = t;
      r.point = t == 1.0 ? b : a + t * (b - a);
      if (t > 0.0 && t < 1.0)
        for (std::size_t k = 0; k < 3; ++k) {
          if (a[k] == b[k])
            r.point[k] = a[k];
          else if (crossed[k])
            r.point[k] = std::clamp(face_coord(k, face_u[k]),
                                    std::min(a[k], b[k]), std::max(a[k], b[k]));
        }
      r.patch = pair_patch_id(before, after);
      r.label_before = before;
      r.label_after = after;
    }
    ++found;
    return !count_all && found >= capacity;
  };
  int current = t0 > 0 ? 0 : label(a);
  const int first = voxel_label();
  if (first != current) {
    if (t0 > 0) {
      if (record(t0, current, first)) return found;
    }
    current = first;  // (when t0 == 0: `a` on a face, rounding; trust the walk from here)
  }
  for (;;) {
    const double t = std::min({tmax[0], tmax[1], tmax[2]});
    if (t > t1) {
      // Leaves the image (or ends) inside the current voxel.
      if (t1 < 1.0 && current != 0) record(t1, current, 0);
      return found;
    }
    bool out_of_image = false;
    for (std::size_t i = 0; i < 3; ++i) {
      crossed[i] = tmax[i] == t;
      if (crossed[i]) {  // every tied axis at once (edge / corner crossing)
        face_u[i] = double(step[i] > 0 ? v[i] + 1 : v[i]);
        v[i] += step[i];
        tmax[i] += tdelta[i];
        if (v[i] < 0 || v[i] >= long(image_.dims[i])) out_of_image = true;
      }
    }
    if (out_of_image) {
      if (current != 0) record(std::min(t, 1.0), current, 0);
      return found;
    }
    const int l = voxel_label();
    if (l != current) {
      if (record(t, current, l)) return found;
      current = l;
    }
  }
}

std::vector<InitialPoint> LabelImageOracle::initial_points(std::size_t n_hint) const {
  const auto& d = image_.dims;
  const LabelComponents cc(image_);
  const auto& comps = cc.components();
  const auto& runs = cc.runs();
  std::vector<InitialPoint> out;
  auto center = [&](std::size_t i, std::size_t j, std::size_t k) {
    return Point3{image_.origin[0] + double(i) * image_.spacing[0],
                  image_.origin[1] + double(j) * image_.spacing[1],
                  image_.origin[2] + double(k) * image_.spacing[2]};
  };
  // Seed index of each component, -1 for the outside (label 0 touching the image border).
  std::vector<int> seed_of(comps.size(), -1);
  int seeds = 0;
  for (std::size_t c = 0; c < comps.size(); ++c) {
    if (comps[c].label == 0 && comps[c].border) continue;
    seed_of[c] = seeds;
    // The component's first voxel: nothing of it below its lower-z face.
    const std::size_t s = comps[c].first_voxel;
    Point3 p = center(s % d[0], (s / d[0]) % d[1], s / (d[0] * d[1]));
    p.z = face_coord(2, double(s / (d[0] * d[1])));
    out.push_back({p, seeds++});
  }
  // More points per component (FPS over up to kFaces of its boundary faces, spread over its
  // runs: the two x-faces of a run are boundary faces): a lone seed may have no restricted
  // facet around it.
  const std::size_t kmin = std::size_t(std::max(1, options_.min_points_per_component));
  if (kmin > 1) {
    constexpr std::size_t kFaces = 256;
    std::vector<std::vector<Point3>> faces(static_cast<std::size_t>(seeds));
    std::vector<std::size_t> seen(comps.size(), 0);
    for (std::size_t r = 0; r < d[1] * d[2]; ++r) {
      const std::size_t j = r % d[1], k = r / d[1];
      for (std::size_t x = cc.row_begin(r); x < cc.row_begin(r + 1); ++x) {
        const LabelRun& run = runs[x];
        const int sd = seed_of[run.comp];
        if (sd < 0) continue;
        const std::size_t stride = std::max<std::size_t>(1, 2 * comps[run.comp].runs / kFaces);
        if (seen[run.comp]++ % stride != 0) continue;
        Point3 lo = center(run.i0, j, k), hi = center(run.i1 - 1, j, k);
        lo.x = face_coord(0, double(run.i0));
        hi.x = face_coord(0, double(run.i1));
        faces[std::size_t(sd)].push_back(lo);
        faces[std::size_t(sd)].push_back(hi);
      }
    }
    const std::size_t nseeds = out.size();
    for (std::size_t sd = 0; sd < nseeds; ++sd) {
      const auto& f = faces[sd];
      const Point3 p = out[sd].point;
      std::vector<double> dist(f.size());
      for (std::size_t m = 0; m < f.size(); ++m) dist[m] = squared_distance(f[m], p);
      for (std::size_t added = 1; added < kmin && !f.empty(); ++added) {
        const std::size_t far = std::size_t(std::max_element(dist.begin(), dist.end()) - dist.begin());
        if (!(dist[far] > 0)) break;
        out.push_back({f[far], int(sd)});
        for (std::size_t m = 0; m < f.size(); ++m) dist[m] = std::min(dist[m], squared_distance(f[m], f[far]));
      }
    }
  }
  if (options_.interpolation == LabelInterpolation::Trilinear) snap_to_boundary(out);
  // Extras: farthest-point sampling over a strided sample of boundary faces (lower faces along
  // each axis between different labels, plus the image border).
  if (out.size() < n_hint) {
    auto inside = [&](long i, long j, long k) {
      return i >= 0 && j >= 0 && k >= 0 && i < long(d[0]) && j < long(d[1]) && k < long(d[2]);
    };
    auto label_or0 = [&](long i, long j, long k) -> int {
      if (!inside(i, j, k)) return 0;
      return image_.at(std::size_t(i), std::size_t(j), std::size_t(k));
    };
    // Seed index of the label component of voxel (i, j, k); -1 outside / for the outside.
    auto seed_at = [&](long i, long j, long k) -> int {
      if (!inside(i, j, k)) return -1;
      return seed_of[cc.component_at(std::size_t(i), std::size_t(j), std::size_t(k))];
    };
    // One scan collects the boundary faces (lower face along each axis between different
    // labels, and the image border) as (i, j, k, axis); a stride keeps about 20000 of them.
    struct Face {
      std::uint32_t i, j, k, ax;
    };
    std::vector<Face> all;
    {
      const std::int32_t* v = image_.labels.data();
      const std::size_t sy = d[0], sz = d[0] * d[1];
      for (long k = 0; k <= long(d[2]); ++k)
        for (long j = 0; j <= long(d[1]); ++j) {
          const bool row_in = k < long(d[2]) && j < long(d[1]);
          for (long i = 0; i <= long(d[0]); ++i) {
            if (row_in && i > 0 && j > 0 && k > 0 && i < long(d[0])) {  // interior: no bounds checks
              const std::size_t x = std::size_t(i) + sy * std::size_t(j) + sz * std::size_t(k);
              const std::int32_t here = v[x];
              if (here != v[x - 1]) all.push_back({std::uint32_t(i), std::uint32_t(j), std::uint32_t(k), 0});
              if (here != v[x - sy]) all.push_back({std::uint32_t(i), std::uint32_t(j), std::uint32_t(k), 1});
              if (here != v[x - sz]) all.push_back({std::uint32_t(i), std::uint32_t(j), std::uint32_t(k), 2});
              continue;
            }
            const int here = label_or0(i, j, k);
            const long nb[3][3] = {{i - 1, j, k}, {i, j - 1, k}, {i, j, k - 1}};
            for (std::uint32_t ax = 0; ax < 3; ++ax)
              if (here != label_or0(nb[ax][0], nb[ax][1], nb[ax][2]))
                all.push_back({std::uint32_t(i), std::uint32_t(j), std::uint32_t(k), ax});
          }
        }
    }
    {
      const std::size_t stride = std::max<std::size_t>(1, all.size() / 20000);
      std::vector<Point3> cand;
      std::vector<int> cand_comp;
      for (std::size_t m = 0; m < all.size(); m += stride) {
        const long i = long(all[m].i), j = long(all[m].j), k = long(all[m].k);
        const int ax = int(all[m].ax);
        const long nb[3][3] = {{i - 1, j, k}, {i, j - 1, k}, {i, j, k - 1}};
        Point3 p = center(std::size_t(i), std::size_t(j), std::size_t(k));
        // center() of an index one past the end is still the right arithmetic point.
        p[std::size_t(ax)] = face_coord(std::size_t(ax), double(ax == 0 ? i : ax == 1 ? j : k));
        cand.push_back(p);
        const int sa = seed_at(i, j, k);
        cand_comp.push_back(sa >= 0 ? sa : seed_at(nb[ax][0], nb[ax][1], nb[ax][2]));
      }
      std::vector<double> dist(cand.size(), std::numeric_limits<double>::infinity());
      for (const auto& o : out)
        for (std::size_t c = 0; c < cand.size(); ++c)
          dist[c] = std::min(dist[c], squared_distance(cand[c], o.point));
      // Farthest-point sampling over the voxel-face centres; with trilinear labels only the
      // chosen ones are snapped to the interpolated boundary (snapping all 20000 candidates, a
      // bisection each, was a third of the meshing time of a 100^3 image at 4-voxel size).
      std::vector<InitialPoint> chosen;
      while (out.size() + chosen.size() < n_hint && !cand.empty()) {
        const std::size_t far =
            std::size_t(std::max_element(dist.begin(), dist.end()) - dist.begin());
        if (!(dist[far] > 0)) break;
        chosen.push_back({cand[far], cand_comp[far]});
        for (std::size_t c = 0; c < cand.size(); ++c)
          dist[c] = std::min(dist[c], squared_distance(cand[c], cand[far]));
      }
      if (options_.interpolation == LabelInterpolation::Trilinear) snap_to_boundary(chosen);
      out.insert(out.end(), chosen.begin(), chosen.end());
    }
  }
  return out;
}

}  // namespace tessera::oracles
