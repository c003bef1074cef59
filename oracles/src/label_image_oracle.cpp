// SPDX-License-Identifier: MIT
#include "tessera/oracles/label_image_oracle.h"

#include <algorithm>
#include <cmath>
#include <cstring>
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
    if (d[i] > kMaxVoxelsPerAxis)
      throw InvalidInput("image: dimension " + std::to_string(i) + " has " + std::to_string(d[i]) +
                         " voxels (at most " + std::to_string(kMaxVoxelsPerAxis) + " per axis)");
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
  for (std::size_t i = 0; i < 3; ++i) {
    inv_spacing_[i] = 1.0 / image_.spacing[i];
    dims_d_[i] = double(d[i]);
  }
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

}  // namespace tessera::oracles
