// SPDX-License-Identifier: MIT
#pragma once
// Test helper: a triangulated sphere (subdivided icosahedron projected onto the sphere),
// outward oriented, and the exact volume of a closed triangle surface.
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "tessera/common/mesh_data.h"

namespace tessera::test {

/// Icosphere of the given centre and radius, `levels` 4:1 subdivisions (20 * 4^levels triangles).
inline TriangleSurface icosphere(Point3 center, double radius, int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Point3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<Index, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                         {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                         {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                         {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : v) p = (1.0 / norm(p)) * p;
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto m = [&](Index a, Index b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      Point3 p = 0.5 * (v[a] + v[b]);
      p = (1.0 / norm(p)) * p;
      v.push_back(p);
      return mid[key] = Index(v.size() - 1);
    };
    std::vector<std::array<Index, 3>> g;
    for (const auto& tr : f) {
      const Index a = m(tr[0], tr[1]), b = m(tr[1], tr[2]), c = m(tr[2], tr[0]);
      g.push_back({tr[0], a, c});
      g.push_back({tr[1], b, a});
      g.push_back({tr[2], c, b});
      g.push_back({a, b, c});
    }
    f = std::move(g);
  }
  TriangleSurface s;
  for (const auto& p : v) s.vertices.push_back(center + radius * p);
  s.triangles = std::move(f);
  return s;
}

/// Signed volume enclosed by a closed oriented triangle surface (divergence theorem).
inline double enclosed_volume(const TriangleSurface& s) {
  double vol = 0;
  const Point3 o = s.vertices[0];
  for (const auto& t : s.triangles)
    vol += dot(s.vertices[t[0]] - o, cross(s.vertices[t[1]] - o, s.vertices[t[2]] - o)) / 6;
  return vol;
}

}  // namespace tessera::test
