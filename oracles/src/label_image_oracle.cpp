// SPDX-License-Identifier: MIT
#include "tessera/oracles/label_image_oracle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "tessera/common/error.h"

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
  for (std::size_t i = 0; i < 3; ++i) {
    box_.lo[i] = image_.origin[i] - 0.5 * image_.spacing[i];
    box_.hi[i] = image_.origin[i] + (double(d[i]) - 0.5) * image_.spacing[i];
  }
  sphere_ = {0.5 * (box_.lo + box_.hi), 0.5 * distance(box_.lo, box_.hi) * (1 + 1e-12)};
}

int LabelImageOracle::label(const Point3& p) const {
  return options_.interpolation == LabelInterpolation::Trilinear ? trilinear_label(p) : nearest_label(p);
}

int LabelImageOracle::trilinear_label(const Point3& p) const {
  long i0[3];
  double f[3];
  for (std::size_t i = 0; i < 3; ++i) {
    const double u = (p[i] - image_.origin[i]) / image_.spacing[i];  // voxel centres at integers
    if (!(u > -1.0 && u < double(image_.dims[i]))) return 0;  // also rejects NaN
    const double fl = std::floor(u);
    i0[i] = long(fl);
    f[i] = u - fl;
  }
  // Interior cells (the common case): the eight corner labels by strides; one label, no weights.
  const auto& dm = image_.dims;
  if (i0[0] >= 0 && i0[1] >= 0 && i0[2] >= 0 && i0[0] + 1 < long(dm[0]) && i0[1] + 1 < long(dm[1]) &&
      i0[2] + 1 < long(dm[2])) {
    const std::size_t sy = dm[0], sz = dm[0] * dm[1];
    const std::int32_t* v = image_.labels.data() + image_.index(std::size_t(i0[0]), std::size_t(i0[1]), std::size_t(i0[2]));
    const std::int32_t l[8] = {v[0], v[1], v[sy], v[sy + 1], v[sz], v[sz + 1], v[sz + sy], v[sz + sy + 1]};
    if (l[0] == l[1] && l[0] == l[2] && l[0] == l[3] && l[0] == l[4] && l[0] == l[5] && l[0] == l[6] &&
        l[0] == l[7])
      return l[0];
  }
  int labs[8];
  double wsum[8];
  int n = 0;
  for (int c = 0; c < 8; ++c) {
    double w = 1.0;
    long idx[3];
    bool in = true;
    for (std::size_t i = 0; i < 3; ++i) {
      const int bit = (c >> i) & 1;
      idx[i] = i0[i] + bit;
      w *= bit ? f[i] : 1.0 - f[i];
      in = in && idx[i] >= 0 && idx[i] < long(image_.dims[i]);
    }
    const int l = in ? int(image_.at(std::size_t(idx[0]), std::size_t(idx[1]), std::size_t(idx[2]))) : 0;
    int k = 0;
    while (k < n && labs[k] != l) ++k;
    if (k == n) {
      labs[n] = l;
      wsum[n++] = 0.0;
    }
    wsum[k] += w;
  }
  int best = 0;
  for (int k = 1; k < n; ++k)
    if (wsum[k] > wsum[best] || (wsum[k] == wsum[best] && labs[k] < labs[best])) best = k;
  return labs[best];
}

int LabelImageOracle::nearest_label(const Point3& p) const {
  std::size_t idx[3];
  for (std::size_t i = 0; i < 3; ++i) {
    const double u = std::floor((p[i] - image_.origin[i]) / image_.spacing[i] + 0.5);
    if (!(u >= 0) || !(u < double(image_.dims[i]))) return 0;
    idx[i] = std::size_t(u);
  }
  return image_.at(idx[0], idx[1], idx[2]);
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

std::size_t LabelImageOracle::sampled_walk(const Point3& a, const Point3& b, Intersection* out,
                                           std::size_t capacity, bool count_all) const {
  const Point3 d = b - a;
  const double len = norm(d);
  if (!(len > 0)) return 0;
  // Outside the box every label is 0: sample only the part inside (and the end b).
  const auto span = clip_to_box(a, b, box_, 0.0, 1.0);
  if (!span) return 0;
  double voxels = 0;  // length of the clipped part in voxel units (largest axis)
  for (std::size_t i = 0; i < 3; ++i)
    voxels = std::max(voxels, std::abs(d[i]) * (span->second - span->first) / image_.spacing[i]);
  const long steps = std::max(1L, long(std::ceil(2.0 * voxels)));
  const double tol = accuracy() / len;  // bisection stops at this parameter width
  std::size_t found = 0;
  double prev_t = 0.0;
  int prev_l = label(a);
  auto at = [&](double t) { return t == 1.0 ? b : a + t * d; };
  for (long s = 0; s <= steps + 1; ++s) {
    double t;
    if (s == 0) t = span->first;
    else if (s <= steps) t = span->first + (span->second - span->first) * double(s) / double(steps);
    else t = 1.0;
    if (t <= prev_t && s > 0) continue;
    int l = label(at(t));
    while (l != prev_l) {
      // label(lo) == prev_l, label(hi) != prev_l.
      double lo = prev_t, hi = t;
      int lhi = l;
      for (int it = 0; it < 80 && hi - lo > tol; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (!(mid > lo && mid < hi)) break;
        const int lm = label(at(mid));
        if (lm == prev_l) {
          lo = mid;
        } else {
          hi = mid;
          lhi = lm;
        }
      }
      if (found < capacity) {
        Intersection& r = out[found];
        r.t = 0.5 * (lo + hi);
        r.point = at(r.t);
        r.patch = pair_patch_id(prev_l, lhi);
        r.label_before = prev_l;
        r.label_after = lhi;
      }
      ++found;
      if (!count_all && found >= capacity) return found;
      prev_t = hi;
      prev_l = lhi;
    }
    prev_t = t;
  }
  return found;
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
    return int(image_.at(std::size_t(v[0]), std::size_t(v[1]), std::size_t(v[2])));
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
            r.point[k] = std::clamp(image_.origin[k] + (face_u[k] - 0.5) * image_.spacing[k],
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

void LabelImageOracle::snap_to_boundary(std::vector<InitialPoint>& points) const {
  // Each point is the centre of a voxel face: bisect between the two voxel centres across it
  // (whose interpolated labels are their own voxels' labels) along the first axis where the
  // labels there differ.
  for (auto& ip : points) {
    for (std::size_t ax = 0; ax < 3; ++ax) {
      Point3 lo = ip.point, hi = ip.point;
      lo[ax] -= 0.5 * image_.spacing[ax];
      hi[ax] += 0.5 * image_.spacing[ax];
      const int llo = label(lo);
      if (llo == label(hi)) continue;
      for (int it = 0; it < 80 && distance(lo, hi) > accuracy(); ++it) {
        const Point3 mid = 0.5 * (lo + hi);
        if (label(mid) == llo) lo = mid; else hi = mid;
      }
      ip.point = 0.5 * (lo + hi);
      break;
    }
  }
}

std::vector<InitialPoint> LabelImageOracle::initial_points(std::size_t n_hint) const {
  const auto& d = image_.dims;
  const std::size_t n = image_.labels.size();
  std::vector<std::uint32_t> comp(n, UINT32_MAX);
  std::vector<std::uint64_t> queue;
  std::vector<InitialPoint> out;
  auto center = [&](std::size_t i, std::size_t j, std::size_t k) {
    return Point3{image_.origin[0] + double(i) * image_.spacing[0],
                  image_.origin[1] + double(j) * image_.spacing[1],
                  image_.origin[2] + double(k) * image_.spacing[2]};
  };
  std::uint32_t ncomp = 0;
  int seeds = 0;
  std::vector<int> seed_of;   // label component -> its seed index, -1 for the outside
  std::vector<Point3> faces;  // up to kFaces boundary-face centres of the current component
  constexpr std::size_t kFaces = 256;
  const std::size_t kmin = std::size_t(std::max(1, options_.min_points_per_component));
  // The queue holds voxel coordinates packed in 21 bits each (shifts, not divisions, to decode:
  // three divisions per voxel were most of the flood fill's time); dimensions < 2^21 (checked by
  // the constructor).
  auto pack = [](std::size_t i, std::size_t j, std::size_t k) {
    return std::uint64_t(i) | (std::uint64_t(j) << 21) | (std::uint64_t(k) << 42);
  };
  std::size_t s = 0;
  for (std::size_t k0 = 0; k0 < d[2]; ++k0)
  for (std::size_t j0 = 0; j0 < d[1]; ++j0)
  for (std::size_t i0 = 0; i0 < d[0]; ++i0, ++s) {
    if (comp[s] != UINT32_MAX) continue;
    const std::int32_t l = image_.labels[s];
    const std::uint32_t id = ncomp++;
    bool border = false;
    faces.clear();
    queue.clear();
    queue.push_back(pack(i0, j0, k0));
    comp[s] = id;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::uint64_t pq = queue[q];
      const std::size_t i = std::size_t(pq & 0x1fffff), j = std::size_t((pq >> 21) & 0x1fffff),
                        k = std::size_t(pq >> 42);
      const std::size_t x = i + d[0] * (j + d[1] * k);
      const std::size_t c[3] = {i, j, k};
      const std::size_t stride[3] = {1, d[0], d[0] * d[1]};
      for (std::size_t ax = 0; ax < 3; ++ax) {
        if (c[ax] == 0 || c[ax] + 1 == d[ax]) border = true;
        for (int side = -1; side <= 1; side += 2) {
          const bool inside = side < 0 ? c[ax] > 0 : c[ax] + 1 < d[ax];
          const std::size_t y = inside ? (side < 0 ? x - stride[ax] : x + stride[ax]) : 0;
          if (inside && image_.labels[y] == l) {
            if (comp[y] == UINT32_MAX) {
              comp[y] = id;
              std::size_t cy[3] = {i, j, k};
              cy[ax] = side < 0 ? cy[ax] - 1 : cy[ax] + 1;
              queue.push_back(pack(cy[0], cy[1], cy[2]));
            }
          } else if (faces.size() < kFaces) {  // a boundary face of the component
            Point3 p = center(i, j, k);
            p[ax] += 0.5 * double(side) * image_.spacing[ax];
            faces.push_back(p);
          }
        }
      }
    }
    seed_of.push_back(l == 0 && border ? -1 : seeds);
    if (l == 0 && border) continue;  // the outside
    // s is the component's first voxel: nothing of it below its lower-z face.
    const std::size_t i = s % d[0], j = (s / d[0]) % d[1], k = s / (d[0] * d[1]);
    Point3 p = center(i, j, k);
    p.z -= 0.5 * image_.spacing[2];
    const int seed = seeds++;
    out.push_back({p, seed});
    // More points on this component's boundary (FPS over its first boundary faces): a lone seed
    // may have no restricted facet around it.
    std::vector<double> dist(faces.size());
    for (std::size_t m = 0; m < faces.size(); ++m) dist[m] = squared_distance(faces[m], p);
    for (std::size_t added = 1; added < kmin && !faces.empty(); ++added) {
      const std::size_t far =
          std::size_t(std::max_element(dist.begin(), dist.end()) - dist.begin());
      if (!(dist[far] > 0)) break;
      out.push_back({faces[far], seed});
      for (std::size_t m = 0; m < faces.size(); ++m)
        dist[m] = std::min(dist[m], squared_distance(faces[m], faces[far]));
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
      return seed_of[comp[image_.index(std::size_t(i), std::size_t(j), std::size_t(k))]];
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
        p[std::size_t(ax)] -= 0.5 * image_.spacing[std::size_t(ax)];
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
