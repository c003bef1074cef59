// SPDX-License-Identifier: MIT
// LabelImageOracle::initial_points() (the method is documented in label_image_oracle.h): one
// point per label component, more per component by farthest-point sampling over its boundary
// faces, then extras by farthest-point sampling over a strided sample of all boundary faces.
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "tessera/oracles/label_components.h"
#include "tessera/oracles/label_image_oracle.h"

#include "farthest_point.h"

namespace tessera::oracles {

namespace {

/// A voxel face: the lower face of voxel (i, j, k) along axis ax (i, j, k may be one past the
/// end: the upper image border).
struct BoundaryFace {
  std::uint32_t i, j, k, ax;
};

/// Every face between two different labels (voxels outside the image count as label 0), in
/// scan order: k, j, i ascending (each up to one past the end), axes 0, 1, 2 per voxel.
/// Interior voxels are compared a machine word at a time (8 / sizeof(T) voxels: the labels at
/// x, x - 1, x - sy, x - sz XORed), so a run of voxels without a face costs one test per word.
template <class T>
void boundary_faces(const T* v, const std::array<std::size_t, 3>& d, std::vector<BoundaryFace>& all) {
  const long d0 = long(d[0]), d1 = long(d[1]), d2 = long(d[2]);
  const std::size_t sy = d[0], sz = d[0] * d[1];
  auto inside = [&](long i, long j, long k) {
    return i >= 0 && j >= 0 && k >= 0 && i < d0 && j < d1 && k < d2;
  };
  auto label_or0 = [&](long i, long j, long k) -> int {
    return inside(i, j, k) ? int(v[std::size_t(i) + sy * std::size_t(j) + sz * std::size_t(k)]) : 0;
  };
  auto slow = [&](long i, long j, long k) {
    const int here = label_or0(i, j, k);
    const long nb[3][3] = {{i - 1, j, k}, {i, j - 1, k}, {i, j, k - 1}};
    for (std::uint32_t ax = 0; ax < 3; ++ax)
      if (here != label_or0(nb[ax][0], nb[ax][1], nb[ax][2]))
        all.push_back({std::uint32_t(i), std::uint32_t(j), std::uint32_t(k), ax});
  };
  constexpr long W = long(sizeof(std::uint64_t) / sizeof(T));  // voxels per word
  auto word = [](const T* p) {
    std::uint64_t w;
    std::memcpy(&w, p, sizeof w);
    return w;
  };
  for (long k = 0; k <= d2; ++k)
    for (long j = 0; j <= d1; ++j) {
      if (!(k > 0 && j > 0 && k < d2 && j < d1)) {
        for (long i = 0; i <= d0; ++i) slow(i, j, k);
        continue;
      }
      // Interior row: voxel 0 and the border face at i = d0 by the slow path, 1 .. d0 - 1 here.
      slow(0, j, k);
      const T* row = v + sy * std::size_t(j) + sz * std::size_t(k);
      long i = 1;
      // (voxel i + b is byte group b of the word: little-endian only)
      for (; std::endian::native == std::endian::little && i + W <= d0; i += W) {
        const std::uint64_t w = word(row + i);
        const std::uint64_t m0 = w ^ word(row + i - 1), m1 = w ^ word(row + i - long(sy)),
                            m2 = w ^ word(row + i - long(sz));
        if ((m0 | m1 | m2) == 0) continue;
        for (long b = 0; b < W; ++b) {
          const unsigned sh = unsigned(b) * 8u * unsigned(sizeof(T));
          constexpr std::uint64_t mask = (std::uint64_t(1) << (8 * sizeof(T))) - 1;
          const auto ii = std::uint32_t(i + b), jj = std::uint32_t(j), kk = std::uint32_t(k);
          if ((m0 >> sh) & mask) all.push_back({ii, jj, kk, 0});
          if ((m1 >> sh) & mask) all.push_back({ii, jj, kk, 1});
          if ((m2 >> sh) & mask) all.push_back({ii, jj, kk, 2});
        }
      }
      for (; i < d0; ++i) {
        const std::size_t x = std::size_t(i);
        const T here = row[x];
        const auto ii = std::uint32_t(i), jj = std::uint32_t(j), kk = std::uint32_t(k);
        if (here != row[x - 1]) all.push_back({ii, jj, kk, 0});
        if (here != row[x - sy]) all.push_back({ii, jj, kk, 1});
        if (here != row[x - sz]) all.push_back({ii, jj, kk, 2});
      }
      slow(d0, j, k);
    }
}

}  // namespace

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
      std::size_t far = detail::first_max(dist);
      for (std::size_t added = 1; added < kmin && !f.empty(); ++added) {
        if (!(dist[far] > 0)) break;
        out.push_back({f[far], int(sd)});
        far = detail::shrink_and_argmax(f, f[far], dist);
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
    // Seed index of the label component of voxel (i, j, k); -1 outside / for the outside.
    auto seed_at = [&](long i, long j, long k) -> int {
      if (!inside(i, j, k)) return -1;
      return seed_of[cc.component_at(std::size_t(i), std::size_t(j), std::size_t(k))];
    };
    // One scan collects the boundary faces (lower face along each axis between different
    // labels, and the image border) as (i, j, k, axis); a stride keeps about 20000 of them.
    std::vector<BoundaryFace> all;
    if (!lab8_.empty())
      boundary_faces(lab8_.data(), d, all);
    else
      boundary_faces(lab16_.data(), d, all);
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
      std::size_t far = detail::first_max(dist);
      while (out.size() + chosen.size() < n_hint && !cand.empty()) {
        if (!(dist[far] > 0)) break;
        chosen.push_back({cand[far], cand_comp[far]});
        far = detail::shrink_and_argmax(cand, cand[far], dist);
      }
      if (options_.interpolation == LabelInterpolation::Trilinear) snap_to_boundary(chosen);
      out.insert(out.end(), chosen.begin(), chosen.end());
    }
  }
  return out;
}

}  // namespace tessera::oracles
